#pragma once
// A set of geometric keypoints with one float descriptor row per keypoint.

#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/types.hpp>

namespace hgi::feature {

struct GeometricFeatures {
  std::vector<cv::KeyPoint> keypoints;  ///< image coordinates; response = detector confidence
  cv::Mat descriptors;                  ///< CV_32F, one L2-normalised row per keypoint

  std::size_t size() const { return keypoints.size(); }
  bool empty() const { return keypoints.empty(); }
  /// The subset at `indices`, in that order.
  GeometricFeatures select(const std::vector<int>& indices) const;
};

/// Divides each row by its L2 norm (rows of norm 0 stay 0).
void NormalizeRowsL2(cv::Mat& rows);

}  // namespace hgi::feature
