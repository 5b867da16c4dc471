#pragma once
// ORB-SLAM3's geometric verification of a loop with the query's covisible keyframes
// (LoopClosing::DetectCommonRegionsFromBoW, DetectCommonRegionsFromLastKF): the loop's map
// points, projected with the correction into each of the query's best covisible keyframes
// (each keeping its pose relative to the query), must be found there too. A look-alike place
// matches the query's own view; it rarely holds from the neighbours' viewpoints as well.

#include <memory>
#include <vector>

#include "hgi/geometry/se3.h"
#include "hgi/slam/closing/closing_settings.h"
#include "hgi/slam/match/matcher_settings.h"

namespace hgi::slam {

class KeyFrame;
class MapPoint;

struct CovisibleVerification {
  std::vector<int> matches;  ///< per covisible keyframe examined (best covisibility first)
  int verified = 0;          ///< keyframes with at least `min_matches`
  bool passed = false;       ///< verified >= min_keyframes (always true when the check is off)
};

/// Projects `loop_points` through S_jw = T_jq * S_qw into the query's best covisible keyframes.
CovisibleVerification VerifyInCovisibles(const KeyFrame& query, const geometry::Sim3& S_qw,
                                         const std::vector<std::shared_ptr<MapPoint>>& loop_points,
                                         const CovisibleVerificationSettings& settings,
                                         const MatcherSettings& matcher);

}  // namespace hgi::slam
