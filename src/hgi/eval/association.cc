#include "hgi/eval/association.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hgi/util/error.h"

namespace hgi::eval {

namespace {

// Index of the first stamp at minimal distance to `query`, by binary search on sorted stamps.
std::size_t NearestInSorted(const std::vector<double>& stamps, double query) {
  const auto right = std::lower_bound(stamps.begin(), stamps.end(), query);
  if (right == stamps.begin()) return 0;
  // The first stamp of the run of equal values left of the query, so ties keep the first index.
  const auto left = std::lower_bound(stamps.begin(), right, *(right - 1));
  if (right == stamps.end()) return static_cast<std::size_t>(left - stamps.begin());
  const bool left_wins = std::abs(*left - query) <= std::abs(*right - query);
  return static_cast<std::size_t>((left_wins ? left : right) - stamps.begin());
}

std::size_t NearestByScan(const std::vector<double>& stamps, double query) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < stamps.size(); ++i)
    if (std::abs(stamps[i] - query) < std::abs(stamps[best] - query)) best = i;
  return best;
}

io::Trajectory Subset(const io::Trajectory& trajectory, const std::vector<std::size_t>& ids) {
  io::Trajectory out;
  out.has_timestamps = trajectory.has_timestamps;
  out.poses.reserve(ids.size());
  for (std::size_t i : ids) out.poses.push_back(trajectory.poses[i]);
  return out;
}

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> MatchNearestStamps(
    const std::vector<double>& queries, const std::vector<double>& stamps, double max_diff) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (stamps.empty()) return pairs;
  const bool sorted = std::is_sorted(stamps.begin(), stamps.end());
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const std::size_t k =
        sorted ? NearestInSorted(stamps, queries[q]) : NearestByScan(stamps, queries[q]);
    if (std::abs(stamps[k] - queries[q]) <= max_diff) pairs.emplace_back(q, k);
  }
  return pairs;
}

AssociatedTrajectories AssociateByTimestamp(const io::Trajectory& reference,
                                            const io::Trajectory& estimate,
                                            const AssociationOptions& options) {
  // evo iterates over the shorter trajectory (the estimate when both are equally long) and
  // shifts the longer one's stamps so that estimate + offset meets reference.
  const bool estimate_longer = estimate.size() > reference.size();
  std::vector<double> short_stamps =
      estimate_longer ? reference.timestamps() : estimate.timestamps();
  std::vector<double> long_stamps =
      estimate_longer ? estimate.timestamps() : reference.timestamps();
  const double shift = estimate_longer ? options.offset : -options.offset;
  for (double& t : long_stamps) t += shift;

  AssociatedTrajectories out;
  for (const auto& [s, l] : MatchNearestStamps(short_stamps, long_stamps, options.max_diff)) {
    out.reference_indices.push_back(estimate_longer ? s : l);
    out.estimate_indices.push_back(estimate_longer ? l : s);
  }
  if (out.reference_indices.empty()) {
    std::ostringstream msg;
    msg << "no overlapping timestamps between " << options.reference_name << " and "
        << options.estimate_name << " (max diff " << options.max_diff << " s, offset "
        << options.offset << " s)";
    throw InputError("", msg.str());
  }
  out.reference = Subset(reference, out.reference_indices);
  out.estimate = Subset(estimate, out.estimate_indices);
  out.by_timestamp = true;
  return out;
}

AssociatedTrajectories AssociateByIndex(const io::Trajectory& reference,
                                        const io::Trajectory& estimate,
                                        const AssociationOptions& options) {
  if (reference.size() != estimate.size())
    throw InputError("", "mismatched trajectory lengths: " + options.reference_name + " has " +
                             std::to_string(reference.size()) + " poses, " + options.estimate_name +
                             " has " + std::to_string(estimate.size()) +
                             " (files without timestamps are paired by index)");
  if (reference.empty()) throw InputError("", "no poses to compare");
  AssociatedTrajectories out;
  out.reference = reference;
  out.estimate = estimate;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    out.reference_indices.push_back(i);
    out.estimate_indices.push_back(i);
  }
  out.by_timestamp = false;
  return out;
}

AssociatedTrajectories Associate(const io::Trajectory& reference, const io::Trajectory& estimate,
                                 const AssociationOptions& options) {
  if (reference.has_timestamps && estimate.has_timestamps)
    return AssociateByTimestamp(reference, estimate, options);
  return AssociateByIndex(reference, estimate, options);
}

}  // namespace hgi::eval
