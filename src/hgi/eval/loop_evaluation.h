#pragma once
// Precision and recall of a loop detector against pose ground truth (DESIGN.md section 5).
//
// Each evaluated query keeps its best-scoring candidate; it is accepted when score >= threshold.
// An accepted candidate is a true positive only if the pair (query, match) meets the loop rule,
// otherwise a false positive. Recall divides the true positives by the number of evaluated
// queries that have a ground-truth loop. With nothing accepted, precision is 1 (the usual
// convention at the top of a PR curve).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "hgi/eval/loop_detections.h"
#include "hgi/eval/loop_ground_truth.h"

namespace hgi::eval {

/// Which frames count as queries: every frame, the frames listed in the detection file, or
/// every `stride`-th frame starting at `offset` (HGI queries the centre of each frame triple:
/// stride 3, offset 1).
struct QuerySelection {
  enum class Mode { kAll, kListed, kStride };
  Mode mode = Mode::kAll;
  int stride = 1;
  int offset = 0;

  std::string Describe() const;
};

/// "all", "listed", "stride:N" or "stride:N:OFFSET".
QuerySelection ParseQuerySelection(const std::string& text);

/// Sorted, unique query frames in [0, frame_count).
std::vector<std::size_t> SelectQueries(const QuerySelection& selection, std::size_t frame_count,
                                       const std::vector<LoopDetection>& detections);

struct PrecisionRecall {
  double threshold = 0;
  std::size_t true_positives = 0;
  std::size_t false_positives = 0;
  std::size_t positives = 0;  ///< evaluated queries with a ground-truth loop
  double precision = 1;
  double recall = 0;
  double f1 = 0;
};

/// Recall over the loop queries whose revisit is seen the same way (LoopGroundTruth), at the
/// threshold: the part of the recall a view-matching detector can reach at all.
struct SameDirectionRecall {
  double max_angle_deg = 0;        ///< the rule's same-direction angle
  std::size_t positives = 0;       ///< evaluated loop queries with a same-direction revisit
  std::size_t true_positives = 0;  ///< of those, accepted and true
  double recall = 0;               ///< true_positives / positives
  double reachable = 0;            ///< positives / all loop queries: the recall ceiling
};

struct LoopEvaluation {
  LoopRule rule;
  std::size_t queries = 0;  ///< evaluated query frames
  std::size_t queries_with_candidate = 0;
  std::size_t ignored_detections = 0;  ///< rows for frames that are not evaluated queries, or
                                       ///< a query's lower-scoring extra candidates
  PrecisionRecall at_threshold;
  std::vector<PrecisionRecall> curve;  ///< one point per distinct score, highest first
  double max_recall_at_full_precision = 0;
  double threshold_at_max_recall = 0;  ///< lowest threshold reaching it (if recall > 0)
  /// Present when the ground truth knows viewing directions (built from poses).
  std::optional<SameDirectionRecall> same_direction;
};

/// Throws InputError when a detection names a frame outside the ground truth.
LoopEvaluation EvaluateLoops(const std::vector<LoopDetection>& detections,
                             const LoopGroundTruth& ground_truth, const QuerySelection& selection,
                             double threshold);

}  // namespace hgi::eval
