#include "hgi/slam/closing/covisible_verification.h"

#include "hgi/slam/closing/common_region.h"
#include "hgi/slam/closing/loop_matching.h"
#include "hgi/slam/data/keyframe.h"

namespace hgi::slam {

CovisibleVerification VerifyInCovisibles(const KeyFrame& query, const geometry::Sim3& S_qw,
                                         const std::vector<std::shared_ptr<MapPoint>>& loop_points,
                                         const CovisibleVerificationSettings& settings,
                                         const MatcherSettings& matcher) {
  CovisibleVerification out;
  const geometry::SE3 T_wq = query.inversePose();
  for (const auto& kf : query.bestCovisibles(settings.keyframes)) {
    if (!kf || kf->isBad()) continue;
    const geometry::Sim3 S_jw = geometry::Sim3(kf->pose() * T_wq) * S_qw;
    const int n = CountMatches(FindMatchesByProjection(*kf, S_jw, loop_points, settings.radius,
                                                       settings.hamming_ratio, matcher));
    out.matches.push_back(n);
    out.verified += n >= settings.min_matches;
  }
  out.passed = settings.min_keyframes <= 0 || out.verified >= settings.min_keyframes;
  return out;
}

}  // namespace hgi::slam
