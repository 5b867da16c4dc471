#pragma once
// The loop detectors behind one interface (DESIGN.md sections 1 and 3). Every detector sees the
// same HGI frames (the centre of each frame triple), one after another, and answers for each
// with its best candidate among the frames it stored earlier: only the past is used.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "hgi/bow/bow_vector.h"
#include "hgi/bow/scoring.h"
#include "hgi/loop/geometric_verification.h"
#include "hgi/util/stage_timer.h"

namespace hgi::loop {

/// The bags of words of one HGI frame, one per model (empty when a model is not in use).
struct LoopWords {
  std::size_t frame = 0;     ///< the HGI frame's index in the input sequence
  bow::BowVector orb;        ///< ORB features of the centre frame (ORB vocabulary)
  bow::BowVector geometric;  ///< merged geometric set of the triple (SuperPoint or SIFT vocabulary)
  bow::BowVector salient;    ///< salient set of the centre frame (salient vocabulary)
  /// The merged geometric set itself, for geometric verification (empty when it is off).
  VerificationFeatures features;
  /// The ORB features of the centre frame (binary descriptors), the other set verification
  /// can use (VerificationSettings::features; empty when verification is off).
  VerificationFeatures orb_features;
};

/// One verified candidate of a query, to see which check lost a true revisit.
struct CandidateCheck {
  long match = -1;             ///< frame of the candidate
  double score = 0;            ///< its score (mode-specific, as LoopQuery::score)
  int geometric_inliers = -1;  ///< VerificationResult's, -1: not computed
  int matches = 0, inliers = 0;
  bool passed = false;  ///< passed the verification
};

/// A detector's answer for one query.
struct LoopQuery {
  std::size_t frame = 0;
  long match = -1;   ///< frame of the best candidate, -1 when there is none
  double score = 0;  ///< the value the threshold applies to (mode-specific)
  /// Raw bag-of-words scores of the best candidate and its distances (-1: model not used).
  double geometric_score = -1, salient_score = -1;
  double geometric_distance = -1, salient_distance = -1;
  /// The candidate passed every check but the threshold (a PR curve over the threshold keeps
  /// the other checks fixed).
  bool eligible = false;
  bool accepted = false;  ///< eligible and above the threshold: a loop
  bool stored = false;    ///< the query was added to the detector's database
  /// What the storage policy compared: the query's similarity to the last stored frame
  /// (-1: nothing stored yet).
  double similarity_to_last_stored = -1;
  /// Geometric verification: inliers of the reported candidate (-1: not verified) and how
  /// many candidates were verified.
  int inliers = -1;
  int homography_inliers = -1;  ///< of the reported candidate (VerificationResult)
  int matches = -1;             ///< ratio-test matches of the reported candidate
  int geometric_inliers = -1;   ///< with both feature sets: the geometric set's inliers
  int verified_candidates = 0;
  /// Every verified candidate, in the order verified (best score first).
  std::vector<CandidateCheck> checks;
  StageTimes times;  ///< the detector's own stages ("fusion", "verification")
  /// Shows a verification result (inliers, matches, ...) as the reported candidate's.
  /// Keeps a verified candidate's result among `checks`.
  void addCheck(long candidate, double candidate_score, const VerificationResult& r, bool passed) {
    checks.push_back({candidate, candidate_score, r.geometric_inliers, r.matches, r.inliers, passed});
  }
  void showVerification(const VerificationResult& r) {
    inliers = r.inliers;
    homography_inliers = r.homography_inliers;
    matches = r.matches;
    geometric_inliers = r.geometric_inliers;
  }
};

enum class LoopMode { kOrb, kGeometric, kSalient, kHgi };
/// orb, geometric, salient, hgi; throws InputError for anything else.
LoopMode ParseLoopMode(const std::string& name);
std::string ToString(LoopMode mode);

class LoopDetector {
 public:
  virtual ~LoopDetector() = default;
  virtual LoopMode mode() const = 0;
  /// Queries the database with `words`, then decides whether to store them. Frames must come
  /// in increasing order.
  virtual LoopQuery process(const LoopWords& words) = 0;
  /// Number of stored frames.
  virtual std::size_t size() const = 0;
  /// The threshold acceptance uses.
  virtual double threshold() const = 0;
};

}  // namespace hgi::loop
