#include "hgi/slam/closing/loop_confirmation.h"

#include "hgi/slam/closing/common_region.h"
#include "hgi/slam/closing/sim3_correspondences.h"
#include "hgi/slam/closing/sim3_optimizer.h"
#include "hgi/slam/data/keyframe.h"

namespace hgi::slam {

LoopConfirmation ConfirmLoop(const KeyFrame& next, const KeyFrame& last, const geometry::Sim3& S_lw,
                             const KeyFrame& matched,
                             const std::vector<std::shared_ptr<MapPoint>>& loop_points,
                             const LoopConfirmationSettings& settings,
                             const LowTextureSettings& low_texture,
                             const Sim3OptimizationSettings& optimization,
                             const MatcherSettings& matcher) {
  LoopConfirmation out;
  out.keyframe_points = next.trackedMapPoints(1);
  out.min_optimised = low_texture.Threshold(settings.min_optimised, low_texture.optimised_fraction,
                                            out.keyframe_points);
  out.min_reprojected = low_texture.Threshold(
      settings.min_reprojected, low_texture.reprojected_fraction, out.keyframe_points);
  // The next keyframe keeps its pose relative to the last one (gScw = gScl * mg2oLoopSlw).
  out.S_cw = geometry::Sim3(next.pose() * last.inversePose()) * S_lw;
  PointMatches matches = FindMatchesByProjection(next, out.S_cw, loop_points, settings.radius,
                                                 settings.hamming_ratio, matcher);
  out.projected = CountMatches(matches);
  if (out.projected < settings.min_projected) return out;

  // OptimizeSim3 between the next keyframe and the matched one on those matches (the points
  // matched in the matched keyframe's neighbours count too: bAllPoints).
  const geometry::Sim3 S_mw(matched.pose());
  geometry::Sim3 S_nm = out.S_cw * S_mw.inverse();
  std::vector<std::size_t> slots;
  const auto corr = Sim3Correspondences(next, matched, matches, optimization.chi2, &slots, true);
  std::vector<bool> kept(corr.size(), true);
  out.optimised =
      OptimizeSim3(corr, ProjectionOf(next), ProjectionOf(matched), &S_nm, &kept, optimization);
  if (out.optimised < out.min_optimised) return out;

  out.S_cw_optimised = S_nm * S_mw;
  matches = FindMatchesByProjection(next, out.S_cw_optimised, loop_points, settings.radius,
                                    settings.hamming_ratio, matcher);
  out.reprojected = CountMatches(matches);
  if (out.reprojected < out.min_reprojected) return out;
  out.confirmed = true;
  out.matches = std::move(matches);
  return out;
}

}  // namespace hgi::slam
