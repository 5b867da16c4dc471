#include "hgi/eval/rpe.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hgi/util/error.h"

namespace hgi::eval {

DeltaUnit ParseDeltaUnit(const std::string& name) {
  if (name == "frames" || name == "f") return DeltaUnit::kFrames;
  if (name == "m" || name == "metres" || name == "meters") return DeltaUnit::kMetres;
  throw InputError("", "unknown delta unit '" + name + "' (expected frames or m)");
}

std::string ToString(DeltaUnit unit) { return unit == DeltaUnit::kFrames ? "frames" : "m"; }

IndexPairs PairsByIndex(std::size_t count, std::size_t delta, bool all_pairs) {
  IndexPairs pairs;
  if (delta == 0) return pairs;
  if (all_pairs) {
    for (std::size_t i = 0; i + delta < count; ++i) pairs.emplace_back(i, i + delta);
  } else {
    for (std::size_t i = 0; i + delta < count; i += delta) pairs.emplace_back(i, i + delta);
  }
  return pairs;
}

IndexPairs PairsByPath(const std::vector<Eigen::Vector3d>& positions, double delta,
                       double tolerance, bool all_pairs) {
  IndexPairs pairs;
  if (positions.empty()) return pairs;
  if (!all_pairs) {
    std::vector<std::size_t> ids;
    double path = 0;
    for (std::size_t i = 1; i < positions.size(); ++i) {
      path += (positions[i] - positions[i - 1]).norm();
      if (path >= delta) {
        ids.push_back(i);
        path = 0;
      }
    }
    for (std::size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
    return pairs;
  }
  std::vector<double> distance(positions.size(), 0.0);  // accumulated path from pose 0
  for (std::size_t i = 1; i < positions.size(); ++i)
    distance[i] = distance[i - 1] + (positions[i] - positions[i - 1]).norm();
  for (std::size_t i = 0; i + 1 < positions.size(); ++i) {
    const auto residual = [&](std::size_t j) {
      return std::abs(distance[j] - distance[i] - delta);
    };
    // Path from i is non-decreasing in j: the nearest is beside the first j reaching delta.
    auto right = std::lower_bound(distance.begin() + static_cast<std::ptrdiff_t>(i) + 1,
                                  distance.end(), distance[i] + delta);
    std::size_t best = static_cast<std::size_t>(right - distance.begin());
    if (right != distance.begin() + static_cast<std::ptrdiff_t>(i) + 1) {
      // First index of the plateau left of `right`, so ties keep the smaller j.
      const auto left = std::lower_bound(distance.begin() + static_cast<std::ptrdiff_t>(i) + 1,
                                         right, *(right - 1));
      const std::size_t l = static_cast<std::size_t>(left - distance.begin());
      if (best == positions.size() || residual(l) <= residual(best)) best = l;
    }
    if (residual(best) <= tolerance) pairs.emplace_back(i, best);
  }
  return pairs;
}

RpeResult ComputeRpe(const AssociatedTrajectories& pairs, const RpeOptions& options) {
  RpeResult result;
  result.alignment =
      ComputeAlignment(pairs.reference, pairs.estimate, options.alignment, options.n_to_align);
  const io::Trajectory estimate = ApplyAlignment(result.alignment, pairs.estimate);
  const io::Trajectory& reference = pairs.reference;

  if (options.unit == DeltaUnit::kFrames) {
    if (options.delta < 1 || options.delta != std::floor(options.delta))
      throw InputError("", "a delta in frames must be a positive integer");
    result.pairs =
        PairsByIndex(reference.size(), static_cast<std::size_t>(options.delta), options.all_pairs);
  } else {
    if (!(options.delta > 0)) throw InputError("", "a delta in metres must be positive");
    const io::Trajectory& source = options.pairs_from_reference ? reference : estimate;
    result.pairs = PairsByPath(source.positions(), options.delta,
                               options.delta * options.relative_tolerance, options.all_pairs);
  }
  if (result.pairs.empty()) {
    std::ostringstream msg;
    msg << "delta " << options.delta << " " << ToString(options.unit) << " gives no pose pair in "
        << reference.size() << " poses; try a smaller delta";
    throw InputError("", msg.str());
  }

  result.errors.reserve(result.pairs.size());
  for (const auto& [i, j] : result.pairs) {
    const geometry::SE3 Q_rel = reference.poses[i].pose.inverse() * reference.poses[j].pose;
    const geometry::SE3 P_rel = estimate.poses[i].pose.inverse() * estimate.poses[j].pose;
    result.errors.push_back(PoseError(Q_rel.inverse() * P_rel, options.relation));
  }
  result.statistics = ComputeStatistics(result.errors);
  return result;
}

}  // namespace hgi::eval
