#pragma once
// Descriptor matching and two-view checks used to measure feature quality: mutual nearest
// neighbours, and the share of matches consistent with an epipolar geometry or a homography.

#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/types.hpp>

namespace hgi::feature {

/// Pairs (i, j) where row j of `b` is the nearest (L2) to row i of `a` and row i of `a` is the
/// nearest to row j of `b`. Float or uint8 descriptors (compared as float).
std::vector<cv::DMatch> MutualNearestNeighbours(const cv::Mat& a, const cv::Mat& b);

struct EpipolarCheck {
  int matches = 0;
  int inliers = 0;
  double ratio() const { return matches > 0 ? double(inliers) / matches : 0.0; }
};

/// RANSAC fundamental matrix on the matched keypoints; inliers within `threshold_px` of their
/// epipolar line (README of the shared models: 1 px).
EpipolarCheck FundamentalInliers(const std::vector<cv::KeyPoint>& a,
                                 const std::vector<cv::KeyPoint>& b,
                                 const std::vector<cv::DMatch>& matches, double threshold_px);

/// Matches within `threshold_px` of their epipolar lines in both images under a known
/// fundamental matrix F (x_b^T F x_a = 0), e.g. one computed from ground-truth poses.
EpipolarCheck EpipolarConsistent(const std::vector<cv::KeyPoint>& a,
                                 const std::vector<cv::KeyPoint>& b,
                                 const std::vector<cv::DMatch>& matches, const cv::Matx33d& F,
                                 double threshold_px);

/// Matches whose keypoint in `a`, mapped by the homography H (a to b), lies within
/// `threshold_px` of its keypoint in `b`.
EpipolarCheck HomographyConsistent(const std::vector<cv::KeyPoint>& a,
                                   const std::vector<cv::KeyPoint>& b,
                                   const std::vector<cv::DMatch>& matches, const cv::Matx33d& H,
                                   double threshold_px);

}  // namespace hgi::feature
