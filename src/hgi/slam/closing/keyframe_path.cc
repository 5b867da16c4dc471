#include "hgi/slam/closing/keyframe_path.h"

#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <utility>

#include <Eigen/Core>

namespace hgi::slam {

double ShortestKeyFramePath(const std::vector<std::shared_ptr<KeyFrame>>& keyframes,
                            std::uint64_t first, std::uint64_t last) {
  // The good keyframes as nodes 0..n-1, in id order.
  std::vector<const KeyFrame*> nodes;
  std::vector<Eigen::Vector3d> centres;
  std::unordered_map<std::uint64_t, std::size_t> node_of;
  for (const auto& kf : keyframes) {
    if (!kf || kf->isBad()) continue;
    node_of.emplace(kf->id, nodes.size());
    nodes.push_back(kf.get());
    centres.push_back(kf->cameraCenter());
  }
  const auto from = node_of.find(first);
  const auto to = node_of.find(last);
  if (from == node_of.end() || to == node_of.end()) return 0;

  std::vector<std::vector<std::size_t>> neighbours(nodes.size());
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
    neighbours[i].push_back(i + 1);
    neighbours[i + 1].push_back(i);
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (const auto& other : nodes[i]->loopEdges()) {
      const auto j = node_of.find(other->id);
      if (j == node_of.end()) continue;
      neighbours[i].push_back(j->second);
      neighbours[j->second].push_back(i);  // an edge held by one end only counts too
    }
  }

  // Dijkstra from `first`.
  constexpr double kUnreached = std::numeric_limits<double>::infinity();
  std::vector<double> distance(nodes.size(), kUnreached);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  distance[from->second] = 0;
  open.emplace(0.0, from->second);
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (i == to->second) return d;
    if (d > distance[i]) continue;
    for (const std::size_t j : neighbours[i]) {
      const double through = d + (centres[j] - centres[i]).norm();
      if (through < distance[j]) {
        distance[j] = through;
        open.emplace(through, j);
      }
    }
  }
  return distance[to->second];  // the id chain joins every node: reached above
}

}  // namespace hgi::slam
