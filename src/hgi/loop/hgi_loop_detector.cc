#include "hgi/loop/hgi_loop_detector.h"

#include <algorithm>
#include <optional>
#include <set>
#include <vector>

namespace hgi::loop {

HgiLoopDetector::HgiLoopDetector(bow::Scoring geometric_scoring, bow::Scoring salient_scoring,
                                 const HgiLoopSettings& settings)
    : settings_(settings),
      geometric_(geometric_scoring, settings.geometric_normaliser),
      salient_(salient_scoring, settings.salient_normaliser),
      gate_(settings.gating),
      verifier_(settings.verification),
      consistency_(settings.consistency) {}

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
    struct Scored {
      bow::EntryId entry;
      double s, sg, ss, dg, ds;
    };
    std::vector<Scored> scored;
    {
      ScopedStage fusion(&q.times, "fusion");
      for (bow::EntryId e : union_of_candidates) {  // ascending: older entries first
        if (!gate_.admits(stored, e)) continue;
        const double sg = geometric_.score(words.geometric, e);
        const double ss = salient_.score(words.salient, e);
        const double dg = geometric_.distance(sg), ds = salient_.distance(ss);
        scored.push_back({e, FuseDistances(ds, dg, settings_.fusion), sg, ss, dg, ds});
      }
      // Highest s first; ties: the older entry (visited first) wins.
      std::stable_sort(scored.begin(), scored.end(),
                       [](const Scored& a, const Scored& b) { return a.s > b.s; });
    }
    const auto report = [&](const Scored& c, bool eligible) {
      q.match = static_cast<long>(frames_[c.entry]);
      q.score = c.s;
      q.geometric_score = c.sg;
      q.salient_score = c.ss;
      q.geometric_distance = c.dg;
      q.salient_distance = c.ds;
      q.eligible = eligible;
      q.accepted = eligible && c.s > settings_.fusion.threshold;
    };
    if (!scored.empty() && !verifier_.enabled()) report(scored.front(), true);
    if (!scored.empty() && verifier_.enabled()) {
      ScopedStage verification(&q.times, "verification");
      report(scored.front(), false);  // unverified: shown, never a loop
      const std::size_t n = std::min(scored.size(), verifier_.candidates());
      std::optional<VerificationResult> chosen;
      for (std::size_t i = 0; i < n; ++i) {
        const VerificationResult r =
            verifier_.verify(words.features, words.orb_features, scored[i].entry,
                             verifier_.toBeat(chosen ? &*chosen : nullptr));
        ++q.verified_candidates;
        q.addCheck(static_cast<long>(frames_[scored[i].entry]), scored[i].s, r, verifier_.passes(r));
        // The best candidate's inliers are shown should none pass.
        if (i == 0) q.showVerification(r);
        if (!verifier_.passes(r) || !verifier_.prefers(r, chosen ? &*chosen : nullptr)) continue;
        report(scored[i], true);
        q.showVerification(r);
        chosen = r;
        if (!verifier_.verifiesAll()) break;
      }
    }
  }
  if (!consistency_.update(q.eligible ? q.match : -1)) q.eligible = q.accepted = false;
  if (q.accepted) {
    const auto it = std::find(frames_.begin(), frames_.end(), static_cast<std::size_t>(q.match));
    gate_.markClosed(static_cast<std::size_t>(it - frames_.begin()));
  }
  std::optional<double> to_last;
  if (stored > 0) to_last = storageSimilarity(words, static_cast<bow::EntryId>(stored - 1));
  q.similarity_to_last_stored = to_last.value_or(-1);
  if (gate_.shouldStore(to_last)) {
    geometric_.add(words.geometric);
    salient_.add(words.salient);
    verifier_.store(words.features, words.orb_features);
    frames_.push_back(words.frame);
    q.stored = true;
  }
  geometric_.endQuery(words.geometric, best_geometric);
  salient_.endQuery(words.salient, best_salient);
  return q;
}

}  // namespace hgi::loop
