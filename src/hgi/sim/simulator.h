#pragma once
// The synthetic city sequence: a trajectory, the world built along it, vehicles and the
// camera. Frames render independently of each other (any frame, any thread, any order gives
// the same bytes), which the sequence writer uses to render on all cores.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/geometry/camera.h"
#include "hgi/io/trajectory.h"
#include "hgi/sim/appearance.h"
#include "hgi/sim/rasterizer.h"
#include "hgi/sim/vehicles.h"
#include "hgi/sim/world.h"

namespace hgi::sim {

struct SimSettings {
  WorldSettings world;
  TextureSettings textures;
  RasterSettings raster;
  AppearanceSettings appearance;
  VehicleSettings vehicles;
  std::uint64_t seed = 1;
  int threads = 2;                   ///< world building and rendering threads
  double lateral_offset = 0.0;       ///< metres to the right while revisiting (0: none)
  double revisit_radius = 8.0;       ///< a frame this close to an earlier one revisits, metres
  int revisit_min_gap = 50;          ///< ... if more than this many frames apart
  double revisit_min_travel = 30.0;  ///< ... and with this much travel between, metres
  int offset_ramp_frames = 25;       ///< the offset fades in and out over this many frames
  double stereo_baseline = 0.54;     ///< for P1 in calib.txt, metres (KITTI)
};

/// Per-thread buffers of the renderer.
class RenderContext {
 public:
  explicit RenderContext(const geometry::PinholeCamera& canvas, const RasterSettings& raster)
      : rasterizer(canvas, raster) {}
  Rasterizer rasterizer;
  std::vector<Triangle> vehicles;
};

class Simulator {
 public:
  /// `trajectory`: camera-to-world poses in the KITTI convention (y down, world = first
  /// camera frame) with timestamps. `camera`: the output camera, distortion allowed.
  Simulator(const io::Trajectory& trajectory, const geometry::PinholeCamera& camera,
            const SimSettings& settings);

  std::size_t frameCount() const { return ground_truth_.size(); }
  /// The poses actually rendered (lateral revisit offsets included).
  const io::Trajectory& groundTruth() const { return ground_truth_; }
  const geometry::PinholeCamera& camera() const { return camera_; }
  const World& world() const { return *world_; }
  const SimSettings& settings() const { return settings_; }
  /// Lateral offset applied at each frame, metres.
  const std::vector<double>& lateralOffsets() const { return offsets_; }

  std::unique_ptr<RenderContext> makeContext() const;
  /// Renders one frame as an 8-bit gray image of the camera's size.
  cv::Mat render(std::size_t frame, RenderContext* context) const;

 private:
  void computeOffsets(const io::Trajectory& trajectory);
  void prepareDistortion();

  SimSettings settings_;
  geometry::PinholeCamera camera_;
  geometry::PinholeCamera canvas_;  ///< ideal pinhole the rasteriser draws (larger if distorted)
  cv::Mat map_x_, map_y_;           ///< distorted output pixel -> canvas pixel
  io::Trajectory ground_truth_;
  std::vector<double> offsets_;
  std::unique_ptr<World> world_;
  std::unique_ptr<VehiclePlan> vehicles_;
  std::unique_ptr<Appearance> appearance_;
};

/// Frames i that revisit a place: some j < i - min_gap lies within radius, with at least
/// min_travel metres driven between them.
std::vector<bool> FindRevisits(const std::vector<Eigen::Vector3d>& positions, double radius,
                               int min_gap, double min_travel);

}  // namespace hgi::sim
