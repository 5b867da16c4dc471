#include "hgi/eval/loop_ground_truth.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "hgi/util/error.h"

namespace hgi::eval {

LoopRule LoopRule::FrameGapOnly() const {
  LoopRule r = *this;
  r.min_travel = 0;
  return r;
}

std::string LoopRule::Describe() const {
  std::ostringstream s;
  s << "within " << radius << " m, more than " << min_gap << " frames apart";
  if (min_travel > 0) s << ", at least " << min_travel << " m travelled";
  return s.str();
}

namespace {

// A hash grid with cells as wide as the search radius: a radius search looks at the 27 cells
// around the query's own, so every point within the radius is found.
class PointGrid {
 public:
  PointGrid(double cell, const std::vector<Eigen::Vector3d>* points)
      : cell_(cell), points_(points) {}

  void Insert(std::size_t id) { cells_[Key(Cell((*points_)[id]))].push_back(id); }

  /// Calls visit(id) for the points within `radius` of p until it returns false; whether any
  /// was visited.
  template <typename Visit>
  bool VisitWithin(const Eigen::Vector3d& p, double radius, Visit visit) const {
    const Eigen::Vector3i c = Cell(p);
    bool any = false;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(Key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (std::size_t id : it->second) {
            if (((*points_)[id] - p).norm() > radius) continue;
            any = true;
            if (!visit(id)) return true;
          }
        }
    return any;
  }

 private:
  Eigen::Vector3i Cell(const Eigen::Vector3d& p) const {
    return (p / cell_).array().floor().cast<int>();
  }
  static std::int64_t Key(const Eigen::Vector3i& c) {
    // 21 bits per axis: cells up to +-1e6 radii from the origin, far beyond any trajectory.
    constexpr std::int64_t kMask = (std::int64_t{1} << 21) - 1;
    return ((c.x() & kMask) << 42) | ((c.y() & kMask) << 21) | (c.z() & kMask);
  }

  double cell_;
  const std::vector<Eigen::Vector3d>* points_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

}  // namespace

LoopGroundTruth::LoopGroundTruth(std::vector<Eigen::Vector3d> positions, const LoopRule& rule)
    : LoopGroundTruth(std::move(positions), {}, rule) {}

LoopGroundTruth::LoopGroundTruth(std::vector<Eigen::Vector3d> positions,
                                 std::vector<Eigen::Vector3d> directions, const LoopRule& rule)
    : positions_(std::move(positions)), directions_(std::move(directions)), rule_(rule) {
  if (!(rule_.radius > 0)) throw InputError("", "loop radius must be positive");
  if (rule_.min_gap < 0) throw InputError("", "loop minimum frame gap must not be negative");
  if (rule_.min_travel < 0) throw InputError("", "loop minimum travel must not be negative");
  if (!(rule_.same_direction_deg >= 0 && rule_.same_direction_deg <= 180))
    throw InputError("", "same-direction angle must be within [0, 180] degrees");
  path_.assign(positions_.size(), 0.0);
  for (std::size_t i = 1; i < positions_.size(); ++i)
    path_[i] = path_[i - 1] + (positions_[i] - positions_[i - 1]).norm();
  MarkQueriesWithLoop();
}

namespace {

std::vector<Eigen::Vector3d> ViewingDirections(const io::Trajectory& poses) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(poses.size());
  for (const auto& p : poses.poses) out.push_back(p.pose.rotation() * Eigen::Vector3d::UnitZ());
  return out;
}

}  // namespace

LoopGroundTruth::LoopGroundTruth(const io::Trajectory& poses, const LoopRule& rule)
    : LoopGroundTruth(poses.positions(), ViewingDirections(poses), rule) {}

std::optional<double> LoopGroundTruth::RevisitAngleDeg(std::size_t query) const {
  if (directions_.empty() || !has_loop_.at(query)) return std::nullopt;
  return revisit_angle_deg_.at(query);
}

bool LoopGroundTruth::HasSameDirectionLoop(std::size_t query) const {
  const auto angle = RevisitAngleDeg(query);
  return angle && *angle <= rule_.same_direction_deg;
}

bool LoopGroundTruth::IsLoopPair(long query, long match) const {
  const long n = static_cast<long>(positions_.size());
  if (query < 0 || match < 0 || query >= n || match >= n) return false;
  if (query - match <= rule_.min_gap) return false;
  const auto i = static_cast<std::size_t>(query), j = static_cast<std::size_t>(match);
  if (path_[i] - path_[j] < rule_.min_travel) return false;
  return (positions_[i] - positions_[j]).norm() <= rule_.radius;
}

void LoopGroundTruth::MarkQueriesWithLoop() {
  // The frames j allowed for query i form a prefix [0, last(i)]: i - j > min_gap and the path
  // condition both hold for all smaller j, and last(i) never decreases. So frames are inserted
  // into the grid once, as they become allowed, and each query is one radius search.
  has_loop_.assign(positions_.size(), false);
  revisit_angle_deg_.assign(directions_.empty() ? 0 : positions_.size(),
                            std::numeric_limits<double>::quiet_NaN());
  PointGrid grid(rule_.radius, &positions_);
  std::size_t inserted = 0;
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    while (inserted<i&& static_cast<long>(i) - static_cast<long>(inserted)> rule_.min_gap &&
           path_[i] - path_[inserted] >= rule_.min_travel) {
      grid.Insert(inserted);
      ++inserted;
    }
    if (directions_.empty()) {
      has_loop_[i] =
          grid.VisitWithin(positions_[i], rule_.radius, [](std::size_t) { return false; });
      continue;
    }
    double best_cos = -1;  // the revisit seen most nearly the same way
    has_loop_[i] = grid.VisitWithin(positions_[i], rule_.radius, [&](std::size_t j) {
      best_cos = std::max(best_cos, directions_[i].dot(directions_[j]));
      return true;
    });
    if (has_loop_[i])
      revisit_angle_deg_[i] = std::acos(std::clamp(best_cos, -1.0, 1.0)) * 180.0 / M_PI;
  }
}

std::size_t LoopGroundTruth::CountLoopQueries() const {
  std::size_t n = 0;
  for (bool b : has_loop_) n += b;
  return n;
}

}  // namespace hgi::eval
