#pragma once
// Relative pose and structure from two views (ORB-SLAM's Initializer): a homography and a
// fundamental matrix are estimated by RANSAC in parallel on the same minimal sets, scored by
// symmetric transfer errors, one is picked by the score ratio, and the motion hypotheses it
// yields are tested by triangulation (points in front of both cameras, reprojection error,
// parallax). Ambiguous or low-parallax configurations are rejected.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "hgi/slam/init/initializer_settings.h"

namespace hgi::slam {

struct TwoViewResult {
  bool success = false;
  std::string model;                                  ///< "homography" or "fundamental"
  Eigen::Matrix3d R21 = Eigen::Matrix3d::Identity();  ///< x2 = R21 x1 + t21
  Eigen::Vector3d t21 = Eigen::Vector3d::Zero();      ///< unit norm
  std::vector<Eigen::Vector3d> points;  ///< per keypoint of view 1, in camera-1 coordinates
  std::vector<bool> triangulated;       ///< per keypoint of view 1
  // Why a reconstruction failed or how good it is, for status lines and tests.
  float score_ratio = 0;   ///< SH / (SH + SF)
  float parallax_deg = 0;  ///< of the chosen hypothesis
  int inliers = 0;         ///< of the chosen model
  int homography_inliers = 0, fundamental_inliers = 0;  ///< of each model's best RANSAC fit
  int good_points = 0;     ///< triangulated by the best hypothesis
  std::string reason;      ///< empty on success
};

class TwoViewReconstruction {
 public:
  TwoViewReconstruction(const Eigen::Matrix3d& K, InitializerSettings settings);

  /// keypoints1/2: undistorted keypoints; matches12[i] is the index in view 2 or -1.
  TwoViewResult reconstruct(const std::vector<cv::KeyPoint>& keypoints1,
                            const std::vector<cv::KeyPoint>& keypoints2,
                            const std::vector<int>& matches12) const;

 private:
  Eigen::Matrix3d K_;
  InitializerSettings settings_;
};

// Building blocks, exposed for tests.

/// Translates to zero mean and scales to unit mean absolute deviation; returns T (x' = T x).
Eigen::Matrix3d NormalizePoints(const std::vector<Eigen::Vector2d>& points,
                                std::vector<Eigen::Vector2d>* normalized);
/// DLT homography x2 ~ H21 x1 from four or more correspondences.
Eigen::Matrix3d HomographyDlt(const std::vector<Eigen::Vector2d>& p1,
                              const std::vector<Eigen::Vector2d>& p2);
/// Eight-point fundamental matrix x2^T F21 x1 = 0, rank 2 enforced.
Eigen::Matrix3d FundamentalEightPoint(const std::vector<Eigen::Vector2d>& p1,
                                      const std::vector<Eigen::Vector2d>& p2);
/// The fundamental matrix of the essential matrix K^T F21 K with its two non-zero singular
/// values made equal: the closest one a camera motion (R, t) gives (Hartley-Zisserman 9.6.1).
Eigen::Matrix3d ProjectToEssential(const Eigen::Matrix3d& F21, const Eigen::Matrix3d& K);
/// The four (R, t) from an essential matrix: (R1, t), (R2, t), (R1, -t), (R2, -t).
void DecomposeEssential(const Eigen::Matrix3d& E, Eigen::Matrix3d* R1, Eigen::Matrix3d* R2,
                        Eigen::Vector3d* t);
/// The eight (R, t, n) of Faugeras' homography decomposition (t unit norm).
struct HomographyMotion {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  Eigen::Vector3d n;
};
std::vector<HomographyMotion> DecomposeHomography(const Eigen::Matrix3d& H21,
                                                  const Eigen::Matrix3d& K);

}  // namespace hgi::slam
