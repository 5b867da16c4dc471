#pragma once
// Keypoints binned into kGridCols x kGridRows cells of the undistorted image, stored as one
// index array sorted by cell (offsets per cell), so a window search touches only nearby cells.

#include <cstdint>
#include <vector>

#include <opencv2/core/types.hpp>

#include "hgi/slam/data/camera_geometry.h"

namespace hgi::slam {

class FeatureGrid {
 public:
  FeatureGrid() = default;
  FeatureGrid(const std::vector<cv::KeyPoint>& keypoints, const CameraGeometry& camera);

  /// Indices of keypoints within the square window of half-size `radius` around (x, y), with
  /// pyramid level in [min_level, max_level] (a negative bound means no limit on that side).
  std::vector<std::size_t> featuresInArea(const std::vector<cv::KeyPoint>& keypoints, float x,
                                          float y, float radius, const CameraGeometry& camera,
                                          int min_level = -1, int max_level = -1) const;
  /// As featuresInArea, appending to *out (cleared first) to reuse its storage in hot loops.
  void featuresInArea(const std::vector<cv::KeyPoint>& keypoints, float x, float y, float radius,
                      const CameraGeometry& camera, int min_level, int max_level,
                      std::vector<std::size_t>* out) const;
  bool empty() const { return offsets_.empty(); }

 private:
  std::vector<std::uint32_t> offsets_;  ///< kGridCols * kGridRows + 1 entries, row-major cells
  std::vector<std::uint32_t> indices_;  ///< keypoint indices grouped by cell
};

}  // namespace hgi::slam
