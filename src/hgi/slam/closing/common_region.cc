#include "hgi/slam/closing/common_region.h"

#include <algorithm>
#include <unordered_set>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/place/place_recognizer.h"

namespace hgi::slam {

int CountMatches(const PointMatches& matches) {
  return static_cast<int>(std::count_if(matches.begin(), matches.end(),
                                        [](const auto& p) { return p != nullptr; }));
}

CommonRegion SearchCommonRegion(const KeyFrame& query, const std::shared_ptr<KeyFrame>& candidate,
                                PointMatches candidate_matches, std::size_t covisibles,
                                float nn_ratio, const PlaceRecognizer& place,
                                const MatcherSettings& matcher) {
  CommonRegion out;
  std::unordered_set<std::uint64_t> near{query.id};
  for (const auto& kf : query.covisibles()) near.insert(kf->id);
  std::vector<std::shared_ptr<KeyFrame>> region{candidate};
  for (const auto& kf : candidate->bestCovisibles(covisibles))
    if (kf && !kf->isBad()) region.push_back(kf);
  for (const auto& kf : region)
    if (near.count(kf->id)) out.near_query = true;
  std::vector<PointMatches> per_keyframe(region.size());
  per_keyframe[0] = std::move(candidate_matches);
  int most = CountMatches(per_keyframe[0]);
  out.reference = candidate;
  for (std::size_t k = 1; k < region.size(); ++k) {
    per_keyframe[k] = SearchKeyFrames(query, *region[k], place.triangulationGroups(query, *region[k]),
                                      nn_ratio, true, matcher);
    const int n = CountMatches(per_keyframe[k]);
    if (n > most) {
      most = n;
      out.reference = region[k];
    }
  }
  // Each point once (ORB-SLAM3's spMatchedMPi), each query keypoint the first keyframe's match.
  out.matches.assign(query.mapPoints().size(), nullptr);
  std::unordered_set<const MapPoint*> taken;
  for (const auto& matches : per_keyframe) {
    for (std::size_t i = 0; i < matches.size() && i < out.matches.size(); ++i) {
      const auto& p = matches[i];
      if (!p || p->isBad() || out.matches[i] || !taken.insert(p.get()).second) continue;
      out.matches[i] = p;
      ++out.count;
    }
  }
  return out;
}

}  // namespace hgi::slam
