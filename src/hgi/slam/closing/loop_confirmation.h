#pragma once
// ORB-SLAM3's temporal confirmation of a loop (LoopClosing::DetectAndReffineSim3FromLastKF):
// the similarity verified at one keyframe is carried to the next keyframe through their
// relative pose, the loop's map points are projected into it, the similarity is optimised
// again on the matches found there and the points projected once more. A look-alike place
// fits the view it was verified from; a new view, further along, finds it again less often.

#include <memory>
#include <vector>

#include "hgi/geometry/se3.h"
#include "hgi/slam/closing/closing_settings.h"
#include "hgi/slam/closing/loop_matching.h"
#include "hgi/slam/closing/sim3_optimizer.h"
#include "hgi/slam/match/matcher_settings.h"

namespace hgi::slam {

class KeyFrame;
class MapPoint;

struct LoopConfirmation {
  bool confirmed = false;
  int projected = 0;     ///< matches with the carried similarity
  int optimised = -1;    ///< Sim(3) inliers after the optimisation on them (-1: not reached)
  int reprojected = -1;  ///< matches with the optimised similarity (-1: not reached)
  int keyframe_points = 0;  ///< the next keyframe's map points, which low texture scales by
  int min_optimised = 0, min_reprojected = 0;  ///< the counts asked for, after low texture
  /// The keyframe's corrected pose carried from the last one: what the loop is corrected with.
  geometry::Sim3 S_cw;
  /// The similarity optimised on the keyframe's own matches, under which the loop must be found
  /// again. ORB-SLAM3 optimises one too but reprojects with the carried similarity (its scale
  /// set to 1); we reproject with the optimised one, the stricter test (docs/SLAM.md,
  /// "Temporal confirmation").
  geometry::Sim3 S_cw_optimised;
  PointMatches matches;  ///< per keypoint of the keyframe: the loop point (when confirmed)
};

/// `S_lw`: the corrected pose of `last`, the keyframe that verified (or last confirmed) the
/// loop with `matched`; `loop_points`: the matched keyframe's neighbourhood. Tries to find the
/// loop again from `next`. `low_texture` may lower the optimised and reprojected counts for a
/// next keyframe with few map points.
LoopConfirmation ConfirmLoop(const KeyFrame& next, const KeyFrame& last, const geometry::Sim3& S_lw,
                             const KeyFrame& matched,
                             const std::vector<std::shared_ptr<MapPoint>>& loop_points,
                             const LoopConfirmationSettings& settings,
                             const LowTextureSettings& low_texture,
                             const Sim3OptimizationSettings& optimization,
                             const MatcherSettings& matcher);

}  // namespace hgi::slam
