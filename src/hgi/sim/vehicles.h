#pragma once
// Vehicles that differ between visits. Parked cars fill the world's parking slots; a slot's
// car (or its absence) is drawn anew for every visit, a visit being a run of frames in which
// the slot is within drawing range, so cars never appear or vanish in view but a place seen
// again has other cars. Oncoming cars drive the other lane toward the camera.

#include <cstdint>
#include <vector>

#include "hgi/geometry/se3.h"
#include "hgi/sim/scene.h"

namespace hgi::sim {

class World;

struct VehicleSettings {
  bool enabled = true;
  double parked_probability = 0.45;  ///< chance that a slot holds a car on a visit
  double visit_range = 205.0;        ///< a slot within this distance is being visited, m
  double jitter_along = 0.8;         ///< random shift of a parked car in its slot, metres
  double jitter_yaw = 0.05;          ///< random yaw of a parked car, radians
  double moving_rate = 0.08;         ///< oncoming cars spawned per second
  double moving_speed = 9.0;         ///< their speed along the path, m/s
  double moving_lateral = -3.5;      ///< their lane, metres to the right of the path
  double spawn_ahead = 140.0;        ///< they appear this far ahead along the path, metres
  double length = 4.3;               ///< car box, metres
  double width = 1.8;
  double height = 1.5;
};

class VehiclePlan {
 public:
  /// `poses` are the rendered camera poses, `times` their timestamps (seconds).
  VehiclePlan(const World& world, const std::vector<geometry::SE3>& poses,
              const std::vector<double>& times, const VehicleSettings& settings,
              double camera_height, std::uint64_t seed);

  /// Appends the vehicles present at `frame` (near the camera) to `out`.
  void addTriangles(int frame, std::vector<Triangle>* out) const;
  int parkedVisits() const { return total_visits_; }

 private:
  struct Oncoming {
    double spawn_time, spawn_arc;
    int texture;
  };
  void addCar(const Eigen::Vector3d& base, const Eigen::Vector3d& forward, int texture,
              std::vector<Triangle>* out) const;
  Eigen::Vector3d pathPoint(double arc, Eigen::Vector3d* tangent) const;

  const World& world_;
  VehicleSettings settings_;
  double camera_height_;
  std::uint64_t seed_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<double> times_;
  std::vector<double> arc_;                     ///< camera arc length at each frame
  std::vector<std::vector<int>> visit_starts_;  ///< per slot, the frame each visit begins
  std::vector<Oncoming> oncoming_;
  int total_visits_ = 0;
};

}  // namespace hgi::sim
