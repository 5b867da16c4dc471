#pragma once
// Relative pose error (evo's RPE): for pose pairs (i, j) chosen by a frame or path-length delta,
// E = inv(inv(Q_i) Q_j) * inv(P_i) P_j, Q the reference and P the (optionally aligned) estimate.
// As in evo, the pairs are taken from the estimate unless pairs_from_reference is set; the
// choice only matters for a delta in metres.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "hgi/eval/alignment.h"
#include "hgi/eval/association.h"
#include "hgi/eval/error_statistics.h"
#include "hgi/eval/pose_relation.h"

namespace hgi::eval {

enum class DeltaUnit { kFrames, kMetres };

/// "frames"/"f" or "m"/"metres"/"meters".
DeltaUnit ParseDeltaUnit(const std::string& name);
std::string ToString(DeltaUnit unit);

using IndexPairs = std::vector<std::pair<std::size_t, std::size_t>>;

struct RpeOptions {
  PoseRelation relation = PoseRelation::kTranslationPart;
  double delta = 1;  ///< evo's --delta default
  DeltaUnit unit = DeltaUnit::kFrames;
  bool all_pairs = false;             ///< every start pose instead of consecutive sub-sequences
  double relative_tolerance = 0.1;    ///< all-pairs path tolerance, fraction of delta (evo's -t)
  bool pairs_from_reference = false;  ///< evo's --pairs_from_reference
  AlignmentMode alignment = AlignmentMode::kNone;  ///< evo's RPE is unaligned by default
  int n_to_align = -1;
};

struct RpeResult {
  ErrorStatistics statistics;
  std::vector<double> errors;  ///< one per pair
  IndexPairs pairs;            ///< indices into the associated trajectories
  geometry::Sim3 alignment;
};

/// evo's filter_pairs_by_index: (0, d), (d, 2d), ... or, with all_pairs, every (i, i + d).
IndexPairs PairsByIndex(std::size_t count, std::size_t delta, bool all_pairs);

/// evo's filter_pairs_by_path. Consecutive: an id is emitted each time the path travelled since
/// the last id (from pose 0 for the first) reaches delta; pairs join consecutive ids. All pairs:
/// for every i, the j > i whose path length from i is nearest to delta (first on a tie), kept
/// when within tolerance.
IndexPairs PairsByPath(const std::vector<Eigen::Vector3d>& positions, double delta,
                       double tolerance, bool all_pairs);

/// Throws InputError when the options produce no pair.
RpeResult ComputeRpe(const AssociatedTrajectories& pairs, const RpeOptions& options = {});

}  // namespace hgi::eval
