#pragma once
// A single-model detector, the paper's ablations: geometric-only (SuperPoint or SIFT words) or
// salient-only. It has its own vocabulary and database and scores a candidate with the fusion
// formula reduced to one model (d_s = d_g = d): s = F(0) F(d) = F(d), so that its threshold
// reads like the HGI one. Gating and storage as the HGI detector (hgi_loop_detector.h).

#include <vector>

#include "hgi/loop/consistency.h"
#include "hgi/loop/fusion.h"
#include "hgi/loop/gating.h"
#include "hgi/loop/loop_detector.h"
#include "hgi/loop/model_database.h"

namespace hgi::loop {

struct BowLoopSettings {
  double threshold = 0.82;  ///< on F(d): the HGI default s_th (paper), until measured
  NormaliserSettings normaliser;
  GatingSettings gating;
  std::size_t candidates = 50;  ///< top database results examined (DLoopDetector: 50)
  /// Geometric verification of the top candidates (off: the best candidate).
  VerificationSettings verification;
  /// Verified candidates of consecutive queries must chain (consistency.h; 1 query: off).
  ConsistencySettings consistency;
};

class BowLoopDetector : public LoopDetector {
 public:
  /// `mode` is kGeometric or kSalient: which of the LoopWords vectors is used.
  BowLoopDetector(LoopMode mode, bow::Scoring scoring, const BowLoopSettings& settings = {});
  LoopMode mode() const override { return mode_; }
  LoopQuery process(const LoopWords& words) override;
  std::size_t size() const override { return frames_.size(); }
  double threshold() const override { return settings_.threshold; }

 private:
  const bow::BowVector& wordsOf(const LoopWords& words) const;

  LoopMode mode_;
  BowLoopSettings settings_;
  ModelDatabase model_;
  CandidateGate gate_;
  CandidateVerifier verifier_;
  ConsistencyFilter consistency_;
  std::vector<std::size_t> frames_;
};

}  // namespace hgi::loop
