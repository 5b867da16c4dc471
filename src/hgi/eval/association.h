#pragma once
// Pairs the poses of a reference and an estimated trajectory, as evo's
// sync.associate_trajectories does: every stamp of the shorter trajectory takes the nearest stamp
// of the longer one (the first on a tie; a long stamp may be taken twice) and the pair is kept
// when the difference is at most max_diff. Trajectories without timestamps (KITTI pose files)
// are paired by index and must have the same length.

#include <cstddef>
#include <string>
#include <vector>

#include "hgi/io/trajectory.h"

namespace hgi::eval {

struct AssociationOptions {
  double max_diff = 0.01;  ///< seconds; evo's --t_max_diff default
  double offset = 0.0;     ///< seconds added to the estimate's stamps (evo's --t_offset)
  std::string reference_name = "reference";  ///< names used in error messages
  std::string estimate_name = "estimate";
};

/// Both trajectories reduced to the matched poses, pair k being (reference[k], estimate[k]).
struct AssociatedTrajectories {
  io::Trajectory reference;
  io::Trajectory estimate;
  std::vector<std::size_t> reference_indices;  ///< index of each kept pose in the input
  std::vector<std::size_t> estimate_indices;
  bool by_timestamp = true;

  std::size_t size() const { return reference.size(); }
};

/// Throws InputError when no pair is within max_diff.
AssociatedTrajectories AssociateByTimestamp(const io::Trajectory& reference,
                                            const io::Trajectory& estimate,
                                            const AssociationOptions& options = {});

/// Pose k with pose k; throws InputError ("mismatched trajectory lengths") when sizes differ.
AssociatedTrajectories AssociateByIndex(const io::Trajectory& reference,
                                        const io::Trajectory& estimate,
                                        const AssociationOptions& options = {});

/// By timestamp when both trajectories have timestamps, by index otherwise.
AssociatedTrajectories Associate(const io::Trajectory& reference, const io::Trajectory& estimate,
                                 const AssociationOptions& options = {});

/// For each query stamp, the index of the nearest stamp in `stamps` (first on a tie) when the
/// absolute difference is at most max_diff; pairs (query index, stamp index).
std::vector<std::pair<std::size_t, std::size_t>> MatchNearestStamps(
    const std::vector<double>& queries, const std::vector<double>& stamps, double max_diff);

}  // namespace hgi::eval
