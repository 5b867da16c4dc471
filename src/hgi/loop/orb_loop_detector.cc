#include "hgi/loop/orb_loop_detector.h"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>

namespace hgi::loop {

namespace {
NormaliserSettings RawScores() { return {}; }  // constant 1: raw L1 scores
}  // namespace

OrbLoopDetector::OrbLoopDetector(bow::Scoring scoring, const OrbLoopSettings& settings)
    : settings_(settings), model_(scoring, RawScores()), gate_(settings.gating),
      verifier_(settings.verification) {}

std::set<bow::EntryId> OrbLoopDetector::groupOf(bow::EntryId entry, bow::EntryId max_entry) const {
  const auto half = static_cast<bow::EntryId>(settings_.group_neighbours / 2);
  const bow::EntryId first = entry > half ? entry - half : 0;
  const bow::EntryId last = std::min<bow::EntryId>(entry + half, max_entry);
  std::set<bow::EntryId> group;
  for (bow::EntryId e = first; e <= last; ++e) group.insert(e);
  return group;
}

LoopQuery OrbLoopDetector::process(const LoopWords& words) {
  LoopQuery q;
  q.frame = words.frame;
  model_.beginQuery(words.orb);
  const std::size_t stored = frames_.size();
  std::vector<ConsistentGroup> current_groups;
  if (stored >= settings_.gating.temporal_window && !words.orb.empty()) {
    const auto max_entry = static_cast<bow::EntryId>(stored - settings_.gating.temporal_window);
    // 1. The lowest score against the temporal neighbours (the window's stored frames).
    double min_score = 0;
    if (settings_.use_min_neighbour_score) {
      min_score = std::numeric_limits<double>::max();
      for (std::size_t e = max_entry + 1; e < stored; ++e)
        min_score = std::min(min_score, model_.score(words.orb, static_cast<bow::EntryId>(e)));
      if (min_score == std::numeric_limits<double>::max()) min_score = 0;
    }
    // 2. Candidates sharing enough words, at least as similar as the neighbours.
    const auto results = model_.candidates(words.orb, stored, max_entry);
    std::uint32_t most_shared = 0;
    for (const auto& r : results)
      if (gate_.admits(stored, r.entry)) most_shared = std::max(most_shared, r.shared_words);
    const auto min_shared = static_cast<std::uint32_t>(settings_.min_common_words_ratio *
                                                       static_cast<float>(most_shared));
    std::map<bow::EntryId, double> score_of;
    for (const auto& r : results)
      if (gate_.admits(stored, r.entry) && r.shared_words >= min_shared && r.score >= min_score)
        score_of[r.entry] = r.score;
    // 3. Scores accumulated over each candidate's neighbours; best member per group.
    struct Group {
      double accumulated = 0;
      bow::EntryId best = 0;
    };
    std::vector<Group> groups;
    double best_accumulated = 0;
    for (const auto& [entry, score] : score_of) {
      Group g{0, entry};
      double best_score = -1;
      for (bow::EntryId n : groupOf(entry, max_entry)) {
        const auto it = score_of.find(n);
        if (it == score_of.end()) continue;
        g.accumulated += it->second;
        if (it->second > best_score) best_score = it->second, g.best = n;
      }
      best_accumulated = std::max(best_accumulated, g.accumulated);
      groups.push_back(g);
    }
    std::sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) {
      return a.accumulated != b.accumulated ? a.accumulated > b.accumulated : a.best < b.best;
    });
    // 4. Consistency with the previous query's groups. The reported candidate is the best
    // consistent one, else the best group's.
    std::set<bow::EntryId> taken;
    std::vector<bow::EntryId> consistent_bests;  // best group first, for the verification
    std::vector<bool> previous_extended(consistent_groups_.size(), false);
    bool have_consistent = false;
    for (const auto& g : groups) {
      if (g.accumulated <= settings_.min_accumulated_ratio * best_accumulated) break;
      if (!taken.insert(g.best).second) continue;
      const std::set<bow::EntryId> members = groupOf(g.best, max_entry);
      bool extends_any = false, consistent = false;
      for (std::size_t i = 0; i < consistent_groups_.size(); ++i) {
        const auto& previous = consistent_groups_[i].members;
        const bool overlaps = std::any_of(members.begin(), members.end(),
                                          [&](bow::EntryId e) { return previous.count(e) > 0; });
        if (!overlaps) continue;
        extends_any = true;
        const int consistency = consistent_groups_[i].consistency + 1;
        if (!previous_extended[i]) {
          current_groups.push_back({members, consistency});
          previous_extended[i] = true;
        }
        if (consistency >= settings_.consistency) consistent = true;
      }
      if (!extends_any) current_groups.push_back({members, 0});
      if (settings_.consistency <= 0) consistent = true;
      if (consistent) consistent_bests.push_back(g.best);
      const bool report = (consistent && !have_consistent) || q.match < 0;
      if (!report) continue;
      q.match = static_cast<long>(frames_[g.best]);
      q.score = score_of[g.best];
      q.eligible = consistent;
      have_consistent = have_consistent || consistent;
    }
    if (verifier_.enabled() && !consistent_bests.empty()) {
      ScopedStage verification(&q.times, "verification");
      q.eligible = false;  // the best consistent candidate stays reported, unverified
      const std::size_t n = std::min(consistent_bests.size(), verifier_.candidates());
      std::optional<VerificationResult> chosen;
      for (std::size_t i = 0; i < n; ++i) {
        const VerificationResult r =
            verifier_.verify(words.features, words.orb_features, consistent_bests[i],
                             verifier_.toBeat(chosen ? &*chosen : nullptr));
        ++q.verified_candidates;
        q.addCheck(static_cast<long>(frames_[consistent_bests[i]]), score_of[consistent_bests[i]], r,
                   verifier_.passes(r));
        if (i == 0) q.showVerification(r);
        if (!verifier_.passes(r) || !verifier_.prefers(r, chosen ? &*chosen : nullptr)) continue;
        q.match = static_cast<long>(frames_[consistent_bests[i]]);
        q.score = score_of[consistent_bests[i]];
        q.eligible = true;
        q.showVerification(r);
        chosen = r;
        if (!verifier_.verifiesAll()) break;
      }
    }
    q.accepted = q.eligible && q.score > settings_.threshold;
    if (q.accepted) {
      const auto it = std::find(frames_.begin(), frames_.end(), static_cast<std::size_t>(q.match));
      gate_.markClosed(static_cast<std::size_t>(it - frames_.begin()));
    }
  }
  consistent_groups_ = std::move(current_groups);
  if (stored > 0)
    q.similarity_to_last_stored = model_.score(words.orb, static_cast<bow::EntryId>(stored - 1));
  const bool store = stored == 0 || q.similarity_to_last_stored < settings_.storage_threshold;
  if (store) {
    model_.add(words.orb);
    verifier_.store(words.features, words.orb_features);
    frames_.push_back(words.frame);
    q.stored = true;
  }
  model_.endQuery(words.orb, 0);
  return q;
}

}  // namespace hgi::loop
