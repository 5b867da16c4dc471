#pragma once
// The city, built once from the whole trajectory: road ribbons along the path (a stretch that
// is driven again reuses the road already there, found through a spatial hash), sidewalks,
// building boxes on both sides with unique facades, poles with street signs, and parking
// slots. Nothing stands within a clearance of any path point, and a place visited twice is
// the same geometry with the same textures, so revisits are real loops.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hgi/sim/scene.h"
#include "hgi/sim/spatial_grid.h"
#include "hgi/sim/texture_bank.h"
#include "hgi/sim/textures.h"

namespace hgi::sim {

struct WorldSettings {
  double camera_height = 1.65;      ///< camera above the road, metres (KITTI)
  double sample_spacing = 2.0;      ///< road centreline samples along the path, metres
  double road_half_width = 7.0;     ///< two lanes and two parking lanes, metres
  double parking_lane_width = 2.2;  ///< metres, at each road edge
  double sidewalk_width = 5.0;      ///< beyond the road edge, reaching under the buildings
  double cover_radius = 7.0;        ///< a path sample this close to an existing road reuses it
  double cover_exclusion = 14.0;    ///< path within this arc length is not a revisit, metres
  /// Passes over one street whose ground-truth heights differ by more than this are two
  /// levels (an overpass) and get a road each, at its own height; closer ones are one street
  /// whose GPS heights differ (KITTI 00 and 05 by up to 1.6 m, 02, 08 and the end of 09 by
  /// 3-5 m) and share one road. 4.5 m is the least clearance under a bridge deck over a
  /// road (the usual design minimum, e.g. UK and US highways): the upper road is then
  /// 2.85 m above the lower camera, more than ClearanceCheckSettings::min_clearance_above.
  double overpass_clearance = 4.5;
  /// Passes once apart stay apart, sample after sample along the path, until they come
  /// within this height of each other (hysteresis, so the road does not alternate between
  /// shared and separate where the difference wavers about overpass_clearance): the
  /// camera's 1.65 m plus the 2.5 m of ClearanceCheckSettings::min_clearance_above.
  double level_exit = 4.15;
  /// Ground this much above or below the camera's own road is of another level: painted
  /// before the camera's own (Triangle::stacked, within level_reach), and buildings beside
  /// an upper road reach down to it. The camera's 1.65 m plus 1.35 m, so the other level's
  /// road is at least a car's roof (1.5 m) above the lower camera.
  double level_clearance = 3.0;
  /// The road shared by passes of different heights (their mean) is lowered so that no
  /// pass's camera is closer to it than this, metres (passes 3 m apart would leave 0.15 m). KITTI
  /// 00's mean leaves 0.75 m at worst: the bound lies just below, so its renders stay as they were.
  double min_camera_height = 0.7;
  /// Consecutive road samples (2 m apart) further apart in height than this are not joined:
  /// where two levels part, the road they shared (lowered for the lower pass) and the upper
  /// level's road going on would make a step that cuts through the lower camera's view. No
  /// street is that steep (50%); KITTI 00's mean heights change by under 0.8 m a sample.
  double road_step_max = 1.0;
  /// No road is steeper than this (rise over ground distance): where the ground truth climbs
  /// faster, the road stays below the path and the camera rises above it (KITTI 08's first
  /// 50 frames rise 9 m over 13 m of ground, its GPS height drifting while the car waits;
  /// followed, the road was a staircase through the view). 50% is road_step_max's bound,
  /// steeper than any street; KITTI 00-10 elsewhere stay under it.
  double max_grade = 0.3;
  /// A street that leaves or meets a shared road at another height than its own pass ramps
  /// to the shared road at this grade, a steep street's (10%), instead of starting with a
  /// step in the other pass's view (only steps above road_step_max: KITTI 00's are smaller).
  double junction_grade = 0.1;
  /// Ground ribbons of two levels this close (ground distance, metres) may overlap on screen:
  /// both ribbons' full width, road and sidewalks (2 x (7 + 5)).
  double level_reach = 24.0;
  double inner_curve_limit = 0.9;  ///< lateral extent on the inside of a curve, x radius
  double setback_min = 9.0;        ///< facade distance from the road centreline, metres
  double setback_max = 13.0;
  double building_width_min = 8.0;  ///< along the street, metres
  double building_width_max = 24.0;
  double building_height_min = 7.0;  ///< metres
  double building_height_max = 26.0;
  double building_depth_min = 8.0;  ///< away from the street, metres
  double building_depth_max = 18.0;
  double gap_probability = 0.12;  ///< chance that a lot is left empty (side street, yard)
  double gap_min = 8.0;           ///< metres
  double gap_max = 16.0;
  double building_spacing_max = 1.5;  ///< random space between neighbours, metres
  double clearance = 8.0;             ///< no building closer than this to any path point, m
  double object_clearance = 2.6;      ///< poles and parked cars, from any path point, metres
  double plinth_sink = 0.3;           ///< facades reach this far below the lower road end, m
  double pole_spacing = 26.0;         ///< metres between poles along one side
  double pole_inset = 0.6;            ///< from the road edge onto the sidewalk, metres
  double pole_height = 5.5;           ///< metres
  double pole_width = 0.2;            ///< metres
  double sign_probability = 0.5;      ///< a pole carries a sign plate
  double sign_size = 0.75;            ///< plate side, metres
  double sign_height = 2.4;           ///< plate centre above the road, metres
  double parking_slot_length = 6.5;   ///< metres between parking slots
  double road_period = 112.0;         ///< road texture repeats every this many metres
  double sidewalk_period = 8.0;       ///< metres
  int road_variants = 3;              ///< distinct asphalt textures
  int side_wall_variants = 12;        ///< distinct side-wall textures
  int sign_variants = 32;             ///< distinct sign plates
  int car_variants = 16;              ///< distinct vehicle textures
  double grid_cell = 24.0;            ///< culling grid cell, metres
  Lighting lighting;
};

/// A building's ground rectangle: front edge (a, b) toward the road, extending `depth`
/// along `outward`.
struct Footprint {
  Eigen::Vector3d a, b, outward;
  double depth = 0;
  Eigen::Vector3d centre() const { return (a + b) / 2 + outward * (depth / 2); }
  /// Ground-plane distance from p to the rectangle (0 inside).
  double distance(const Eigen::Vector3d& p) const;
  /// Ground-plane distance from the segment p-q to the rectangle (0 when they meet).
  double distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q) const;
  bool overlaps(const Footprint& other, double margin) const;
};

struct Building {
  Footprint footprint;
  double height = 0;
  int facade_texture = -1;
};

struct ParkingSlot {
  Eigen::Vector3d position;  ///< on the road surface
  Eigen::Vector3d forward;   ///< unit, along the road
};

class World {
 public:
  /// Builds the city along `path` (camera positions, in order). `keep_clear` are polylines
  /// nothing may be placed on (the path itself and any offset copies actually rendered);
  /// distances are to their segments, so how a path is sampled does not move a building.
  static World Build(const std::vector<Eigen::Vector3d>& path,
                     const std::vector<std::vector<Eigen::Vector3d>>& keep_clear,
                     const WorldSettings& settings, const TextureSettings& texture_settings,
                     std::uint64_t seed, int threads = 1);

  const std::vector<Triangle>& triangles() const { return triangles_; }
  const std::vector<Building>& buildings() const { return buildings_; }
  const std::vector<ParkingSlot>& parkingSlots() const { return slots_; }
  const TextureBank& textures() const { return textures_; }
  const std::vector<int>& carTextures() const { return car_textures_; }
  const WorldSettings& settings() const { return settings_; }
  int roadChunks() const { return road_chunks_; }
  /// Road samples that got a road of their own because the road there was at another level.
  int separatedSamples() const { return separated_samples_; }
  double roadLength() const { return road_length_; }

  /// Ids of triangles that may lie within `radius` (ground distance) of p.
  template <typename F>
  void forEachTriangleNear(const Eigen::Vector3d& p, double radius, F&& f) const {
    grid_.forEachNear(p, radius + max_triangle_radius_, f);
  }
  /// Ids of parking slots within `radius` of p (cell-accurate).
  template <typename F>
  void forEachSlotNear(const Eigen::Vector3d& p, double radius, F&& f) const {
    slot_grid_.forEachNear(p, radius, f);
  }

 private:
  explicit World(const WorldSettings& s)
      : settings_(s), grid_(s.grid_cell), slot_grid_(s.grid_cell) {}
  void indexTriangles();

  WorldSettings settings_;
  std::vector<Triangle> triangles_;
  std::vector<Building> buildings_;
  std::vector<ParkingSlot> slots_;
  TextureBank textures_;
  std::vector<int> car_textures_;
  SpatialGrid grid_;
  SpatialGrid slot_grid_;
  double max_triangle_radius_ = 0;
  int road_chunks_ = 0;
  int separated_samples_ = 0;
  double road_length_ = 0;
  friend class WorldBuilder;
};

}  // namespace hgi::sim
