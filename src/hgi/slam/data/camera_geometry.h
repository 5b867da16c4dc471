#pragma once
// What every frame of one camera shares: the calibration, the bounds of the undistorted image,
// the feature grid's cell size and the ORB pyramid's scale tables. Built once per run and held
// by frames and keyframes through a shared pointer to const.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hgi/feature/orb_extractor.h"
#include "hgi/geometry/camera.h"

namespace hgi::slam {

/// Features are binned into a grid of this many cells for window searches (ORB-SLAM2's
/// FRAME_GRID_COLS and FRAME_GRID_ROWS).
inline constexpr int kGridCols = 64;
inline constexpr int kGridRows = 48;

struct CameraGeometry {
  geometry::PinholeCamera calibrated;  ///< as calibrated, distortion included
  geometry::PinholeCamera pinhole;     ///< the ideal camera keypoints are undistorted to
  float fx = 0, fy = 0, cx = 0, cy = 0, inv_fx = 0, inv_fy = 0;
  float min_x = 0, max_x = 0, min_y = 0, max_y = 0;  ///< undistorted image bounds
  float grid_cells_per_pixel_x = 0, grid_cells_per_pixel_y = 0;

  int num_levels = 0;
  float scale_factor = 1;
  float log_scale_factor = 0;
  std::vector<float> scale_factors, inv_scale_factors, level_sigma2, inv_level_sigma2;

  static std::shared_ptr<const CameraGeometry> Create(const geometry::PinholeCamera& camera,
                                                      const feature::OrbExtractor& extractor);

  bool inImage(float u, float v) const {
    return u >= min_x && u < max_x && v >= min_y && v < max_y;
  }
  /// Grid cell of an undistorted pixel; false when outside the grid.
  bool cellOf(float u, float v, int* col, int* row) const;
  /// Pinhole projection of a point in camera coordinates (z > 0 assumed).
  Eigen::Vector2d project(const Eigen::Vector3d& p_c) const {
    return {fx * p_c.x() / p_c.z() + cx, fy * p_c.y() / p_c.z() + cy};
  }
  /// Bearing (z = 1) of an undistorted pixel.
  Eigen::Vector3d unproject(float u, float v) const {
    return {(u - cx) * inv_fx, (v - cy) * inv_fy, 1.0};
  }
  /// Pyramid level at which a point with the given depth limit would be seen at `distance`.
  int predictLevel(float distance, float max_distance) const;
};

}  // namespace hgi::slam
