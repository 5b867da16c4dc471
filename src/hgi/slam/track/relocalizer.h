#pragma once
// Relocalisation (ORB-SLAM2's Tracking::Relocalization): keyframes that look like the frame
// are taken from the place database; for each, map point matches give a PnP RANSAC pose
// (EPnP inside OpenCV's RANSAC), refined by pose optimisation and extended by projection
// searches until enough inliers support it. Every candidate tried is recorded
// (relocalisations.csv) so acceptance rules can be judged offline against ground truth.

#include <cstdint>
#include <string>
#include <vector>

#include "hgi/slam/match/matcher_settings.h"
#include "hgi/slam/optimize/optimizer_settings.h"
#include "hgi/slam/track/tracking_settings.h"

namespace hgi::slam {

class Frame;
class PlaceRecognizer;

/// One candidate keyframe tried for a lost frame, and how far it got.
struct RelocalizationAttempt {
  std::uint64_t frame_id = 0;
  std::uint64_t keyframe_id = 0;
  std::uint64_t keyframe_frame = 0;  ///< the frame the candidate keyframe was made from
  int rank = 0;                      ///< place in the candidate list, most similar first
  int candidates = 0;                ///< candidates the frame had
  int bow_matches = 0;               ///< keyframe-to-frame matches (SearchByBoW)
  int pnp_inliers = 0;
  int optimised_inliers = 0;  ///< after the first pose optimisation
  int final_inliers = 0;      ///< after the projection searches and their optimisations
  int local_map_inliers = -1;  ///< accepted: the frame's local-map tracking (Tracking fills it)
  /// few_bow_matches, pnp_failed, few_pnp_inliers, low_pnp_inlier_ratio, few_optimised_inliers,
  /// few_final_inliers, accepted; Tracking then turns accepted into lost_in_local_map,
  /// withdrawn (lost during the trial frames) or trusted.
  std::string outcome;
};

struct RelocalizationOutcome {
  bool success = false;
  int candidates = 0;
  int inliers = 0;
  std::uint64_t keyframe_id = 0;  ///< the keyframe that relocalised the frame
  std::vector<RelocalizationAttempt> attempts;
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
