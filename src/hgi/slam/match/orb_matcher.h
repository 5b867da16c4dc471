#pragma once
// ORB matching as ORB-SLAM2 does it: window searches around predicted positions (by the grid),
// best-to-second-best ratio and descriptor thresholds, optional rotation consistency check.

#include <memory>
#include <unordered_set>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "hgi/slam/match/matcher_settings.h"

namespace hgi::slam {

class Frame;
class KeyFrame;
class Map;
class MapPoint;

/// A local-map point predicted inside the current frame (ORB-SLAM's mTrackProj*).
struct ProjectedPoint {
  std::shared_ptr<MapPoint> point;
  float u = 0, v = 0;
  int level = 0;
  float view_cos = 1;
};

class OrbMatcher {
 public:
  /// `nn_ratio`: best distance must be below this fraction of the second best.
  explicit OrbMatcher(float nn_ratio = 0.6f, bool check_orientation = true,
                      MatcherSettings settings = {});

  /// Local map into a frame with a pose: the predicted positions of `points`; the window is
  /// `radius_factor` times the viewing-angle radius. Returns the matches added.
  int searchLocalPoints(Frame& frame, const std::vector<ProjectedPoint>& points,
                        float radius_factor) const;
  /// Motion model: last frame's points projected with the current pose, window `radius`
  /// pixels at level 0 scaled by each keypoint's level.
  int searchLastFrame(Frame& current, const Frame& last, float radius) const;
  /// Relocalisation: a keyframe's points not in `already_found`, window `radius` at level 0,
  /// descriptor distance at most `max_distance`.
  int searchKeyFrame(Frame& frame, const KeyFrame& keyframe,
                     const std::unordered_set<const MapPoint*>& already_found, float radius,
                     int max_distance) const;
  /// Initialisation: level-0 keypoints of f1 searched in f2 around `prev_matched` within
  /// `window` pixels. Fills matches12 (index in f2 or -1) and moves prev_matched to the match.
  int searchForInitialization(const Frame& f1, const Frame& f2,
                              std::vector<cv::Point2f>* prev_matched, std::vector<int>* matches12,
                              float window) const;
  /// Wide-baseline alternative to searchForInitialization: every keypoint of f1, at any level,
  /// against every keypoint of f2 (ratio test, TH_LOW, one match per keypoint of f2).
  int searchExhaustive(const Frame& f1, const Frame& f2, std::vector<int>* matches12) const;
  /// Matches between the unmatched keypoints of two keyframes that satisfy the epipolar
  /// constraint x1^T F12 x2 = 0 (for triangulation).
  std::vector<std::pair<std::size_t, std::size_t>> searchForTriangulation(
      const KeyFrame& kf1, const KeyFrame& kf2, const Eigen::Matrix3d& F12) const;
  /// Projects points into a keyframe and merges each with the point already matched there
  /// (the one with more observations survives) or adds the observation. Returns fusions.
  int fuse(const std::shared_ptr<KeyFrame>& keyframe,
           const std::vector<std::shared_ptr<MapPoint>>& points, Map& map,
           float radius = 3.0f) const;
  /// Matches a keyframe's map points to a frame's features by descriptor alone (exhaustive;
  /// the stand-in for the bag-of-words search). Sets frame.map_points; returns matches.
  int searchByDescriptor(const KeyFrame& keyframe, Frame& frame) const;

  const MatcherSettings& settings() const { return settings_; }

 private:
  float nn_ratio_;
  bool check_orientation_;
  MatcherSettings settings_;
};

}  // namespace hgi::slam
