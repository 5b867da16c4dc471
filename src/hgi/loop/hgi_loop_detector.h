#pragma once
// The HGI detector (DESIGN.md section 3): a geometric and a salient bag-of-words database; the
// union of both databases' top candidates is scored by the fusion formula
//   s = F(|d_s - d_g|) F(w_s d_s + w_g d_g),
// the best candidate is a loop when s > s_th. With verification on, the top candidates by s
// are verified best first and the first that passes (or the one with the most inliers) is the
// one the threshold applies to; with a consistency test (consistency.h) it counts only when the
// queries before it chain. Gating (temporal window, already closed) and the storage policy are
// those of gating.h.
//
// The temporal window counts stored frames, not HGI frames: a stopped camera stores nothing
// new (its frames are too similar to the last stored one), so the place where it stopped stays
// inside the window and cannot come back as a "loop" of itself (the stationary-camera guard).

#include <vector>

#include "hgi/loop/consistency.h"
#include "hgi/loop/fusion.h"
#include "hgi/loop/gating.h"
#include "hgi/loop/loop_detector.h"
#include "hgi/loop/model_database.h"

namespace hgi::loop {

struct HgiLoopSettings {
  FusionSettings fusion;  ///< w_s 0.3, w_g 0.7, s_th 0.82 (paper)
  NormaliserSettings geometric_normaliser;
  NormaliserSettings salient_normaliser;
  GatingSettings gating;
  /// Top candidates taken from each database before fusion (ours; DLoopDetector keeps the best
  /// 50 of one database, the union of two such lists is fused here).
  std::size_t candidates_per_model = 50;
  /// Geometric verification of the top fused candidates (off: the best fused candidate).
  VerificationSettings verification;
  /// Verified candidates of consecutive queries must chain (consistency.h; 1 query: off).
  ConsistencySettings consistency;
};

class HgiLoopDetector : public LoopDetector {
 public:
  HgiLoopDetector(bow::Scoring geometric_scoring, bow::Scoring salient_scoring,
                  const HgiLoopSettings& settings = {});
  LoopMode mode() const override { return LoopMode::kHgi; }
  LoopQuery process(const LoopWords& words) override;
  std::size_t size() const override { return frames_.size(); }
  double threshold() const override { return settings_.fusion.threshold; }

  /// Fused similarity of the query to stored entry `entry` with the constant normalisers (what
  /// the storage policy compares).
  double storageSimilarity(const LoopWords& words, bow::EntryId entry) const;

 private:
  HgiLoopSettings settings_;
  ModelDatabase geometric_;
  ModelDatabase salient_;
  CandidateGate gate_;
  CandidateVerifier verifier_;
  ConsistencyFilter consistency_;
  std::vector<std::size_t> frames_;  ///< frame index of each stored entry
};

}  // namespace hgi::loop
