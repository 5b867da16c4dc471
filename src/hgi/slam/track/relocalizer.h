#pragma once
// Relocalisation (ORB-SLAM2's Tracking::Relocalization): keyframes that look like the frame
// are taken from the place database; for each, map point matches give a PnP RANSAC pose
// (EPnP inside OpenCV's RANSAC), refined by pose optimisation and extended by projection
// searches until enough inliers support it.

#include <string>

#include "hgi/slam/match/matcher_settings.h"
#include "hgi/slam/optimize/optimizer_settings.h"
#include "hgi/slam/track/tracking_settings.h"

namespace hgi::slam {

class Frame;
class PlaceRecognizer;

struct RelocalizationOutcome {
  bool success = false;
  int candidates = 0;
  int inliers = 0;
  std::uint64_t keyframe_id = 0;  ///< the keyframe that relocalised the frame
};

class Relocalizer {
 public:
  Relocalizer(RelocalizationSettings settings, MatcherSettings matcher, PoseOptimizerSettings pose);
  /// On success the frame has a pose and inlier matches only.
  RelocalizationOutcome relocalize(Frame& frame, const PlaceRecognizer& place) const;

 private:
  RelocalizationSettings settings_;
  MatcherSettings matcher_;
  PoseOptimizerSettings pose_;
};

}  // namespace hgi::slam
