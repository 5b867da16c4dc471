#include "hgi/loop/bow_loop_detector.h"

#include <algorithm>
#include <stdexcept>

namespace hgi::loop {

BowLoopDetector::BowLoopDetector(LoopMode mode, bow::Scoring scoring,
                                 const BowLoopSettings& settings)
    : mode_(mode), settings_(settings), model_(scoring, settings.normaliser), gate_(settings.gating),
      verifier_(settings.verification), consistency_(settings.consistency) {
  if (mode != LoopMode::kGeometric && mode != LoopMode::kSalient)
    throw std::invalid_argument("BowLoopDetector: mode must be geometric or salient");
}

const bow::BowVector& BowLoopDetector::wordsOf(const LoopWords& words) const {
  return mode_ == LoopMode::kGeometric ? words.geometric : words.salient;
}

LoopQuery BowLoopDetector::process(const LoopWords& words) {
  const bow::BowVector& query = wordsOf(words);
  LoopQuery q;
  q.frame = words.frame;
  model_.beginQuery(query);
  const std::size_t stored = frames_.size();
  double best_raw = 0;
  bow::EntryId reported = 0;
  if (stored >= settings_.gating.temporal_window) {
    const auto max_entry = static_cast<bow::EntryId>(stored - settings_.gating.temporal_window);
    std::size_t verified = 0;
    std::optional<VerificationResult> chosen;
    for (const auto& r : model_.candidates(query, settings_.candidates, max_entry)) {
      best_raw = std::max(best_raw, r.score);
      if (!gate_.admits(stored, r.entry) || verified >= verifier_.candidates()) continue;
      // Results come highest score first: the first admitted (and verified) one is the best.
      VerificationResult v;
      if (verifier_.enabled()) {
        ScopedStage verification(&q.times, "verification");
        v = verifier_.verify(words.features, words.orb_features, r.entry,
                             verifier_.toBeat(chosen ? &*chosen : nullptr));
        ++q.verified_candidates;
        q.addCheck(static_cast<long>(frames_[r.entry]), FusionKernel(model_.distance(r.score)), v,
                   verifier_.passes(v));
      }
      const bool eligible = !verifier_.enabled() || verifier_.passes(v);
      const bool first = verified++ == 0;  // the first candidate is shown even unverified
      if (!first && !(eligible && verifier_.prefers(v, chosen ? &*chosen : nullptr))) continue;
      const double d = model_.distance(r.score);
      q.match = static_cast<long>(frames_[r.entry]);
      q.score = FusionKernel(d);
      (mode_ == LoopMode::kGeometric ? q.geometric_score : q.salient_score) = r.score;
      (mode_ == LoopMode::kGeometric ? q.geometric_distance : q.salient_distance) = d;
      q.eligible = eligible;
      if (verifier_.enabled()) q.showVerification(v);
      q.accepted = eligible && q.score > settings_.threshold;
      reported = r.entry;
      if (!eligible) continue;
      chosen = v;
      if (!verifier_.enabled() || !verifier_.verifiesAll()) break;
    }
  }
  if (!consistency_.update(q.eligible ? q.match : -1)) q.eligible = q.accepted = false;
  if (q.accepted) gate_.markClosed(reported);
  std::optional<double> to_last;
  if (stored > 0)
    to_last = FusionKernel(
        model_.constantDistance(model_.score(query, static_cast<bow::EntryId>(stored - 1))));
  q.similarity_to_last_stored = to_last.value_or(-1);
  if (gate_.shouldStore(to_last)) {
    model_.add(query);
    verifier_.store(words.features, words.orb_features);
    frames_.push_back(words.frame);
    q.stored = true;
  }
  model_.endQuery(query, best_raw);
  return q;
}

}  // namespace hgi::loop
