#include "hgi/slam/closing/orb_loop_source.h"

#include <algorithm>
#include <iterator>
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
    const std::shared_ptr<KeyFrame>& keyframe, std::vector<LoopQueryRecord>* trace) const {
  const auto connected = keyframe->covisibles();
  // The least similar covisible neighbour sets the bar (minScore).
  double min_score = 1;
  for (const auto& kf : connected) {
    if (kf->isBad()) continue;
    min_score = std::min(min_score, place_.score(*keyframe, *kf));
  }
  std::unordered_set<std::uint64_t> excluded{keyframe->id};
  for (const auto& kf : connected) excluded.insert(kf->id);

  std::vector<ScoredKeyFrame> sharing, covisible_sharing;
  std::uint32_t most_shared = 0;
  for (auto& s : place_.keyFramesSharingWords(*keyframe)) {
    // Keyframes newer than the query (threaded runs) are its neighbours in time, not loops.
    if (s.keyframe->isBad() || s.keyframe->id > keyframe->id) continue;
    if (excluded.count(s.keyframe->id)) {
      if (trace && s.keyframe != keyframe) covisible_sharing.push_back(std::move(s));
      continue;
    }
    most_shared = std::max(most_shared, s.shared_words);
    sharing.push_back(std::move(s));
  }
  const auto record = [&](const ScoredKeyFrame& s, std::uint32_t shared_max, double accumulated,
                          const char* stage) {
    LoopQueryRecord r;
    r.query_keyframe = keyframe->id;
    r.query_frame = keyframe->frame_id;
    r.keyframe = s.keyframe->id;
    r.frame = s.keyframe->frame_id;
    r.shared_words = s.shared_words;
    r.most_shared = shared_max;
    r.score = s.score;
    r.min_score = min_score;
    r.accumulated = accumulated;
    r.stage = stage;
    trace->push_back(std::move(r));
  };
  if (trace)
    for (const auto& s : covisible_sharing) record(s, most_shared, 0, "covisible");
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
  std::vector<double> accumulated;
  double best_accumulated = 0;
  std::vector<LoopCandidate> out;
  for (const auto& g : RankCovisibilityGroups(members, score_of, settings_.group_covisibles,
                                              settings_.min_accumulated_ratio, &accumulated,
                                              &best_accumulated))
    out.push_back({g.best, g.accumulated});
  if (trace) {
    std::unordered_map<std::uint64_t, double> member_accumulated;
    for (std::size_t m = 0; m < members.size(); ++m)
      member_accumulated[members[m]->id] = accumulated[m];
    std::unordered_set<std::uint64_t> representatives;
    for (const auto& c : out) representatives.insert(c.keyframe->id);
    for (const auto& s : sharing) {
      const auto it = member_accumulated.find(s.keyframe->id);
      const double acc = it != member_accumulated.end() ? it->second : 0;
      const char* stage = representatives.count(s.keyframe->id) ? "inconsistent"
                          : s.shared_words <= min_common            ? "few_common_words"
                          : s.score < min_score                     ? "below_min_score"
                          : acc <= settings_.min_accumulated_ratio * best_accumulated
                              ? "low_group_score"
                              : "grouped";
      record(s, most_shared, acc, stage);
    }
  }
  return out;
}

std::vector<LoopQueryRecord> OrbLoopSource::queryRecords() const {
  std::lock_guard lock(records_mutex_);
  return records_;
}

std::vector<LoopCandidate> OrbLoopSource::candidates(const std::shared_ptr<KeyFrame>& keyframe) {
  std::vector<LoopQueryRecord> trace;
  const auto raw = rawCandidates(keyframe, settings_.record_queries ? &trace : nullptr);
  const auto keep_trace = [&](const std::vector<LoopCandidate>& consistent) {
    if (!settings_.record_queries) return;
    for (auto& r : trace)
      for (const auto& c : consistent)
        if (c.keyframe->id == r.keyframe) r.stage = "consistent";
    std::lock_guard lock(records_mutex_);
    records_.insert(records_.end(), std::make_move_iterator(trace.begin()),
                    std::make_move_iterator(trace.end()));
  };
  if (raw.empty()) {
    groups_.clear();
    keep_trace({});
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
  keep_trace(consistent);
  return consistent;
}

}  // namespace hgi::slam
