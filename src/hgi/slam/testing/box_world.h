#pragma once
// A small synthetic world for tests and benchmarks without the simulator: the inside of an
// axis-aligned box whose six walls carry random high-contrast textures, rendered by casting
// one ray per pixel (mip-mapped texture lookups keep distant walls free of aliasing). Exact
// ground truth, deterministic for a seed.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "hgi/geometry/camera.h"
#include "hgi/geometry/se3.h"

namespace hgi::slam::testing {

struct BoxWorldSettings {
  Eigen::Vector3d min_corner{-5, -3, -10};
  Eigen::Vector3d max_corner{5, 2, 80};
  double texel_size = 0.02;  ///< metres per texel
  int texture_size = 2048;   ///< texels per side of a wall's texture tile
  int shapes = 20000;        ///< random shapes per texture
  std::uint64_t seed = 7;
};

class BoxWorld {
 public:
  explicit BoxWorld(BoxWorldSettings settings = {});
  /// Renders the 8-bit gray image seen by an undistorted pinhole camera at pose T_wc.
  cv::Mat render(const geometry::PinholeCamera& camera, const geometry::SE3& T_wc) const;
  /// Depth along the optical axis of the wall seen through pixel (u, v).
  double depth(const geometry::PinholeCamera& camera, const geometry::SE3& T_wc, double u,
               double v) const;
  const BoxWorldSettings& settings() const { return settings_; }

 private:
  BoxWorldSettings settings_;
  std::array<std::vector<cv::Mat>, 6> mipmaps_;  ///< per wall, 8-bit, level 0 first
};

/// A 640x480 camera with a 90-degree horizontal field of view.
geometry::PinholeCamera TestCamera(int width = 640, int height = 480);

/// Forward motion along +z with a lateral sway and a slow yaw: `frames` poses, `step` metres
/// apart, starting at z = z0.
std::vector<geometry::SE3> ForwardTrajectory(int frames, double step = 0.25, double z0 = 0.0);

/// Writes a KITTI-layout sequence (image_0/%06d.png, times.txt at 10 Hz, calib.txt) into
/// `root`/sequences/00 and the ground truth into `root`/poses/00.txt; returns the sequence
/// folder.
std::string WriteKittiSequence(const std::string& root, const BoxWorld& world,
                               const geometry::PinholeCamera& camera,
                               const std::vector<geometry::SE3>& poses);

}  // namespace hgi::slam::testing
