#pragma once
// The similarity between two keyframes from matched map points (ORB-SLAM2's Sim3Solver):
// Horn's closed-form absolute orientation with scale on three points inside RANSAC, inliers
// by reprojection into both images.

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "hgi/geometry/se3.h"
#include "hgi/slam/closing/closing_settings.h"

namespace hgi::slam {

/// The pinhole projection of one keyframe's undistorted image.
struct PinholeProjection {
  double fx = 1, fy = 1, cx = 0, cy = 0;
  Eigen::Vector2d project(const Eigen::Vector3d& p_c) const {
    return {fx * p_c.x() / p_c.z() + cx, fy * p_c.y() / p_c.z() + cy};
  }
};

/// One map point seen by both keyframes: its position in each camera's frame, the keypoint it
/// is matched to in each image, the squared pixel error allowed there and the information
/// (1 / sigma^2 of the keypoint's pyramid level).
struct Sim3Match {
  Eigen::Vector3d p1, p2;
  Eigen::Vector2d uv1, uv2;
  double max_error1 = 0, max_error2 = 0;
  double information1 = 1, information2 = 1;
};

/// Horn (1987), closed form with quaternions: the S12 minimising sum |p1 - S12 p2|^2 over
/// at least three pairs (scale from the ratio of the centred spreads, as ORB-SLAM2 does).
geometry::Sim3 HornSimilarity(const std::vector<Eigen::Vector3d>& p1,
                              const std::vector<Eigen::Vector3d>& p2);

class Sim3Ransac {
 public:
  Sim3Ransac(std::vector<Sim3Match> matches, PinholeProjection camera1,
             PinholeProjection camera2, Sim3RansacSettings settings, std::uint32_t seed = 0);

  /// Runs up to `iterations` more hypotheses; returns S12 (p1 = S12 p2) as soon as one has
  /// at least min_inliers inliers. exhausted() tells when no iteration is left.
  std::optional<geometry::Sim3> iterate(int iterations);
  bool exhausted() const { return iterations_done_ >= max_iterations_; }
  /// Inliers of the hypothesis returned last.
  const std::vector<bool>& inliers() const { return best_inliers_; }
  int numInliers() const { return best_count_; }
  const std::vector<Sim3Match>& matches() const { return matches_; }

 private:
  int countInliers(const geometry::Sim3& S12, std::vector<bool>* inliers) const;

  std::vector<Sim3Match> matches_;
  PinholeProjection camera1_, camera2_;
  Sim3RansacSettings settings_;
  std::mt19937 rng_;
  int max_iterations_ = 0, iterations_done_ = 0;
  std::vector<bool> best_inliers_;
  int best_count_ = 0;
};

}  // namespace hgi::slam
