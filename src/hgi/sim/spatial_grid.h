#pragma once
// A uniform hash grid over the ground (x-z) plane holding integer ids, for the neighbour
// queries of the world builder (revisited roads, clearance from the path) and the renderer's
// visibility culling.

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace hgi::sim {

class SpatialGrid {
 public:
  explicit SpatialGrid(double cell_size) : cell_(cell_size) {}

  void insert(const Eigen::Vector3d& p, int id) {
    cells_[Key(Cell(p.x()), Cell(p.z()))].push_back(id);
  }

  /// Calls f(id) for every id whose cell overlaps the square of half-side `radius` around p.
  template <typename F>
  void forEachNear(const Eigen::Vector3d& p, double radius, F&& f) const {
    const std::int64_t x0 = Cell(p.x() - radius), x1 = Cell(p.x() + radius);
    const std::int64_t z0 = Cell(p.z() - radius), z1 = Cell(p.z() + radius);
    for (std::int64_t x = x0; x <= x1; ++x)
      for (std::int64_t z = z0; z <= z1; ++z) {
        const auto it = cells_.find(Key(x, z));
        if (it == cells_.end()) continue;
        for (int id : it->second) f(id);
      }
  }

  double cellSize() const { return cell_; }

 private:
  std::int64_t Cell(double v) const { return static_cast<std::int64_t>(std::floor(v / cell_)); }
  static std::uint64_t Key(std::int64_t x, std::int64_t z) {
    return (static_cast<std::uint64_t>(x) << 32) ^ (static_cast<std::uint64_t>(z) & 0xffffffffULL);
  }

  double cell_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

}  // namespace hgi::sim
