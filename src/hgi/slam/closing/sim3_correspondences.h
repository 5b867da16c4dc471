#pragma once
// The correspondences a loop's similarity is solved and optimised on (ORB-SLAM2's ComputeSim3,
// ORB-SLAM3's OptimizeSim3 with bAllPoints): at each matched keypoint of kf1, its own map point
// and the matched point, each in its camera's frame, with the error bounds of their levels.

#include <cstddef>
#include <vector>

#include "hgi/slam/closing/loop_matching.h"
#include "hgi/slam/closing/sim3_solver.h"

namespace hgi::slam {

class KeyFrame;

PinholeProjection ProjectionOf(const KeyFrame& kf);

/// `slots` receives the kf1 keypoint of each correspondence. With `observed_elsewhere`, matched
/// points kf2 does not observe are kept too, their kf2 side the point's own projection (matched
/// in one of kf2's covisible keyframes: ORB-SLAM3's DetectCommonRegionsFromBoW).
std::vector<Sim3Match> Sim3Correspondences(const KeyFrame& kf1, const KeyFrame& kf2,
                                           const PointMatches& matches, double chi2,
                                           std::vector<std::size_t>* slots,
                                           bool observed_elsewhere);

}  // namespace hgi::slam
