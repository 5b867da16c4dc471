#pragma once
// ORB-SLAM3's bag-of-words stage of loop verification (LoopClosing::DetectCommonRegionsFromBoW):
// the query is matched against the candidate and its best covisible keyframes, each map point
// counted once, so a place the first pass saw over several keyframes reaches the Sim(3) stage
// even when no single keyframe of it shares 20 matches with the query.

#include <cstddef>
#include <memory>

#include "hgi/slam/closing/loop_matching.h"

namespace hgi::slam {

class KeyFrame;
class PlaceRecognizer;

/// Number of slots holding a point.
int CountMatches(const PointMatches& matches);

struct CommonRegion {
  /// The keyframe with the most matches of its own (ORB-SLAM3's pMostBoWMatchesKF): the
  /// reference the Sim(3) is solved against.
  std::shared_ptr<KeyFrame> reference;
  PointMatches matches;  ///< per query keypoint, a point of the region (first keyframe wins)
  int count = 0;         ///< distinct points matched (ORB-SLAM3's numBoWMatches)
  /// One of the region's keyframes is the query or covisible with it (ORB-SLAM3's
  /// bAbortByNearKF: the candidate is dropped).
  bool near_query = false;
};

/// `candidate_matches` are the query's matches with the candidate itself (SearchKeyFrames);
/// the candidate's `covisibles` best covisible keyframes are searched the same way.
CommonRegion SearchCommonRegion(const KeyFrame& query, const std::shared_ptr<KeyFrame>& candidate,
                                PointMatches candidate_matches, std::size_t covisibles,
                                float nn_ratio, const PlaceRecognizer& place,
                                const MatcherSettings& matcher);

}  // namespace hgi::slam
