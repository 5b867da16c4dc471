#include "hgi/slam/closing/orb_loop_source.h"

#include <algorithm>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/place/bow_place_recognizer.h"
#include "hgi/slam/place/covisibility_groups.h"

namespace hgi::slam {

OrbLoopSource::OrbLoopSource(const BowPlaceRecognizer& place, OrbLoopSourceSettings settings)
    : place_(place), settings_(settings) {}

std::vector<LoopCandidate> OrbLoopSource::rawCandidates(
    const std::shared_ptr<KeyFrame>& keyframe) const {
  const auto connected = keyframe->covisibles();
  // The least similar covisible neighbour sets the bar (minScore).
  double min_score = 1;
  for (const auto& kf : connected) {
    if (kf->isBad()) continue;
    min_score = std::min(min_score, place_.score(*keyframe, *kf));
  }
  std::unordered_set<std::uint64_t> excluded{keyframe->id};
  for (const auto& kf : connected) excluded.insert(kf->id);

  std::vector<ScoredKeyFrame> sharing;
  std::uint32_t most_shared = 0;
  for (auto& s : place_.keyFramesSharingWords(*keyframe)) {
    // Keyframes newer than the query (threaded runs) are its neighbours in time, not loops.
    if (s.keyframe->isBad() || excluded.count(s.keyframe->id) || s.keyframe->id > keyframe->id)
      continue;
    most_shared = std::max(most_shared, s.shared_words);
    sharing.push_back(std::move(s));
  }
  if (sharing.empty()) return {};
  const auto min_common = static_cast<std::uint32_t>(settings_.min_common_words_ratio *
                                                     static_cast<float>(most_shared));
  std::unordered_map<std::uint64_t, double> score_of;  // keyframes with enough common words
  std::vector<std::shared_ptr<KeyFrame>> members;  // and at least the neighbours' score
  for (const auto& s : sharing) {
    if (s.shared_words <= min_common) continue;
    score_of[s.keyframe->id] = s.score;
    if (s.score >= min_score) members.push_back(s.keyframe);
  }
  std::vector<LoopCandidate> out;
  for (const auto& g : RankCovisibilityGroups(members, score_of, settings_.group_covisibles,
                                              settings_.min_accumulated_ratio))
    out.push_back({g.best, g.accumulated});
  return out;
}

std::vector<LoopCandidate> OrbLoopSource::candidates(const std::shared_ptr<KeyFrame>& keyframe) {
  const auto raw = rawCandidates(keyframe);
  if (raw.empty()) {
    groups_.clear();
    return {};
  }
  // Temporal consistency: a candidate's group (it and its covisible keyframes) must share a
  // keyframe with a group that was consistent for the previous keyframes.
  std::vector<ConsistentGroup> current;
  std::vector<bool> extended(groups_.size(), false);
  std::vector<LoopCandidate> consistent;
  for (const auto& candidate : raw) {
    std::set<std::uint64_t> group{candidate.keyframe->id};
    for (const auto& kf : candidate.keyframe->covisibles()) group.insert(kf->id);
    bool enough = false, matched_any = false;
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      const bool shares = std::any_of(group.begin(), group.end(), [&](std::uint64_t id) {
        return groups_[g].keyframes.count(id) > 0;
      });
      if (!shares) continue;
      matched_any = true;
      const int consistency = groups_[g].consistency + 1;
      if (!extended[g]) {
        current.push_back({group, consistency});
        extended[g] = true;
      }
      if (consistency >= settings_.consistency_threshold && !enough) {
        consistent.push_back(candidate);
        enough = true;
      }
    }
    if (!matched_any) current.push_back({group, 0});
  }
  groups_ = std::move(current);
  return consistent;
}

}  // namespace hgi::slam
