#pragma once
// Where loop candidates come from: a keyframe goes in, keyframes that may show the same place
// come out, each with the source's score. The ORB bag-of-words detector is one source; the
// HGI detector hands its candidates in through the same interface. Verification (Sim(3) on
// ORB matches) is the same for every source.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hgi::slam {

class KeyFrame;

struct LoopCandidate {
  std::shared_ptr<KeyFrame> keyframe;
  double score = 0;
  std::string source = "orb";  ///< which source produced it (written with an accepted loop)
};

/// What became of one keyframe that shares words with a query (the run's loop_queries.csv,
/// with `LoopClosing.recordQueries`): the stage of the candidate source that dropped it.
struct LoopQueryRecord {
  std::uint64_t query_keyframe = 0, query_frame = 0;
  std::uint64_t keyframe = 0, frame = 0;
  std::uint32_t shared_words = 0, most_shared = 0;
  double score = 0, min_score = 0;  ///< its score and the bar (the least similar covisible)
  double accumulated = 0;           ///< its group's accumulated score (members only)
  /// covisible (excluded), few_common_words, below_min_score, low_group_score (a member whose
  /// group is under the ratio of the best), grouped (a member of a kept group it does not
  /// represent), inconsistent (a group's representative, not consistent yet) or consistent.
  std::string stage;
};

class LoopCandidateSource {
 public:
  virtual ~LoopCandidateSource() = default;
  virtual std::string name() const = 0;
  /// Called once for every new keyframe, in order (it is in the place database already).
  /// Candidates must not include the keyframe itself nor its covisible neighbours.
  virtual std::vector<LoopCandidate> candidates(const std::shared_ptr<KeyFrame>& keyframe) = 0;
  /// A keyframe skipped by loop closing (too soon after the last loop): no query, but a source
  /// with temporal state may want to know.
  virtual void skipped(const std::shared_ptr<KeyFrame>& keyframe) { (void)keyframe; }
  /// The map was reset: forget every keyframe seen so far (ids start again at 0).
  virtual void reset() {}
  /// Per query, every keyframe sharing words with it and the stage that dropped it (sources
  /// that record them; empty otherwise).
  virtual std::vector<LoopQueryRecord> queryRecords() const { return {}; }
};

}  // namespace hgi::slam
