#pragma once
// The part of the map tracking matches against (ORB-SLAM's UpdateLocalMap): keyframes that
// see the frame's current matches plus their covisibility neighbours, children and parents,
// and the points of those keyframes.

#include <memory>
#include <vector>

#include "hgi/slam/match/orb_matcher.h"
#include "hgi/slam/track/tracking_settings.h"

namespace hgi::slam {

class Frame;
class KeyFrame;
class MapPoint;

class LocalMap {
 public:
  /// Rebuilds the local keyframes and points around the frame's matches; returns the keyframe
  /// sharing most points with the frame (null when the frame has no matches).
  std::shared_ptr<KeyFrame> update(Frame& frame, const TrackingSettings& settings);
  /// Replaces the local map (after initialisation).
  void set(std::vector<std::shared_ptr<KeyFrame>> keyframes,
           std::vector<std::shared_ptr<MapPoint>> points);
  /// Local points not yet matched in the frame that fall inside its view (ORB-SLAM's
  /// isInFrustum), with their predicted positions; counts them as visible.
  std::vector<ProjectedPoint> pointsInView(Frame& frame, float min_view_cos) const;

  const std::vector<std::shared_ptr<KeyFrame>>& keyframes() const { return keyframes_; }
  const std::vector<std::shared_ptr<MapPoint>>& points() const { return points_; }
  void clear();

 private:
  std::vector<std::shared_ptr<KeyFrame>> keyframes_;
  std::vector<std::shared_ptr<MapPoint>> points_;
};

}  // namespace hgi::slam
