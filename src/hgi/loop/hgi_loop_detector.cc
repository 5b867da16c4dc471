#include "hgi/loop/hgi_loop_detector.h"

#include <algorithm>
#include <set>

namespace hgi::loop {

HgiLoopDetector::HgiLoopDetector(bow::Scoring geometric_scoring, bow::Scoring salient_scoring,
                                 const HgiLoopSettings& settings)
    : settings_(settings),
      geometric_(geometric_scoring, settings.geometric_normaliser),
      salient_(salient_scoring, settings.salient_normaliser),
      gate_(settings.gating) {}

double HgiLoopDetector::storageSimilarity(const LoopWords& words, bow::EntryId entry) const {
  const double dg = geometric_.constantDistance(geometric_.score(words.geometric, entry));
  const double ds = salient_.constantDistance(salient_.score(words.salient, entry));
  return FuseDistances(ds, dg, settings_.fusion);
}

LoopQuery HgiLoopDetector::process(const LoopWords& words) {
  LoopQuery q;
  q.frame = words.frame;
  geometric_.beginQuery(words.geometric);
  salient_.beginQuery(words.salient);
  const std::size_t stored = frames_.size();
  double best_geometric = 0, best_salient = 0;  // best raw scores, for the running quantile
  if (stored >= settings_.gating.temporal_window) {
    const auto max_entry = static_cast<bow::EntryId>(stored - settings_.gating.temporal_window);
    std::set<bow::EntryId> union_of_candidates;
    for (const auto& r :
         geometric_.candidates(words.geometric, settings_.candidates_per_model, max_entry)) {
      union_of_candidates.insert(r.entry);
      best_geometric = std::max(best_geometric, r.score);
    }
    for (const auto& r :
         salient_.candidates(words.salient, settings_.candidates_per_model, max_entry)) {
      union_of_candidates.insert(r.entry);
      best_salient = std::max(best_salient, r.score);
    }
    ScopedStage fusion(&q.times, "fusion");
    double best = -1;
    for (bow::EntryId e : union_of_candidates) {
      if (!gate_.admits(stored, e)) continue;
      const double sg = geometric_.score(words.geometric, e);
      const double ss = salient_.score(words.salient, e);
      const double dg = geometric_.distance(sg), ds = salient_.distance(ss);
      const double s = FuseDistances(ds, dg, settings_.fusion);
      if (s <= best) continue;  // ties: the older entry (visited first) wins
      best = s;
      q.match = static_cast<long>(frames_[e]);
      q.score = s;
      q.geometric_score = sg;
      q.salient_score = ss;
      q.geometric_distance = dg;
      q.salient_distance = ds;
      q.eligible = true;
      q.accepted = s > settings_.fusion.threshold;
    }
    if (q.accepted) {
      const auto it = std::find(frames_.begin(), frames_.end(), static_cast<std::size_t>(q.match));
      gate_.markClosed(static_cast<std::size_t>(it - frames_.begin()));
    }
  }
  std::optional<double> to_last;
  if (stored > 0) to_last = storageSimilarity(words, static_cast<bow::EntryId>(stored - 1));
  q.similarity_to_last_stored = to_last.value_or(-1);
  if (gate_.shouldStore(to_last)) {
    geometric_.add(words.geometric);
    salient_.add(words.salient);
    frames_.push_back(words.frame);
    q.stored = true;
  }
  geometric_.endQuery(words.geometric, best_geometric);
  salient_.endQuery(words.salient, best_salient);
  return q;
}

}  // namespace hgi::loop
