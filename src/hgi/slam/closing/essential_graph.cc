#include "hgi/slam/closing/essential_graph.h"

#include <algorithm>
#include <chrono>
#include <unordered_map>
#include <utility>

#include "hgi/bow/parallel_for.h"
#include "hgi/slam/closing/pose_graph.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/util/thread_cpu_timer.h"

namespace hgi::slam {

namespace {
/// Below this many points a second thread costs more than it saves (a thread start is ~50 us,
/// a point's update ~1 us).
constexpr std::size_t kMinPointsPerThread = 5000;
}  // namespace

geometry::SE3 ToSE3(const geometry::Sim3& S_cw) {
  return geometry::SE3(S_cw.rotation(), S_cw.translation() / S_cw.scale());
}

EssentialGraphStats OptimizeEssentialGraph(Map& map, const EssentialGraphInput& input,
                                           const EssentialGraphSettings& settings) {
  EssentialGraphStats stats;
  ThreadCpuTimer timer;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  for (const auto& kf : map.keyFrames())
    if (!kf->isBad()) keyframes.push_back(kf);
  std::unordered_map<std::uint64_t, std::size_t> node_of;
  PoseGraph graph;
  for (const auto& kf : keyframes) {
    node_of[kf->id] = graph.nodes.size();
    const auto it = input.corrected.find(kf->id);
    graph.nodes.push_back(it != input.corrected.end() ? it->second : geometry::Sim3(kf->pose()));
    graph.fixed.push_back(kf == input.loop_keyframe);
  }
  const std::vector<geometry::Sim3> initial = graph.nodes;
  // Relative measurements come from the poses before the correction where there was one.
  const auto before = [&](const std::shared_ptr<KeyFrame>& kf) {
    const auto it = input.non_corrected.find(kf->id);
    return it != input.non_corrected.end() ? it->second : initial[node_of.at(kf->id)];
  };
  std::set<std::pair<std::uint64_t, std::uint64_t>> inserted;
  const auto key = [](std::uint64_t a, std::uint64_t b) {
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  const auto add_edge = [&](std::size_t i, std::size_t j, const geometry::Sim3& S_iw,
                            const geometry::Sim3& S_jw) {
    graph.edges.push_back({i, j, S_jw * S_iw.inverse()});
  };

  // New loop connections, measured with the corrected poses.
  for (const auto& [id, others] : input.loop_connections) {
    const auto it_i = node_of.find(id);
    if (it_i == node_of.end()) continue;
    const auto& kf = keyframes[it_i->second];
    for (std::uint64_t other : others) {
      const auto it_j = node_of.find(other);
      if (it_j == node_of.end()) continue;
      const auto& kf2 = keyframes[it_j->second];
      const bool the_loop = kf == input.current_keyframe && kf2 == input.loop_keyframe;
      if (!the_loop && kf->weight(kf2) < settings.min_weight) continue;
      add_edge(it_i->second, it_j->second, initial[it_i->second], initial[it_j->second]);
      inserted.insert(key(id, other));
    }
  }
  // Spanning tree, loop edges and strong covisibility, measured before the correction.
  for (const auto& kf : keyframes) {
    const std::size_t i = node_of.at(kf->id);
    const geometry::Sim3 S_iw = before(kf);
    const auto parent = kf->parent();
    if (parent && node_of.count(parent->id)) {
      add_edge(i, node_of.at(parent->id), S_iw, before(parent));
      inserted.insert(key(kf->id, parent->id));
    }
    const auto loops = kf->loopEdges();
    for (const auto& other : loops) {
      if (other->id >= kf->id || !node_of.count(other->id)) continue;
      add_edge(i, node_of.at(other->id), S_iw, before(other));
      inserted.insert(key(kf->id, other->id));
    }
    const auto children = kf->children();
    for (const auto& other : kf->covisiblesWithWeight(settings.min_weight)) {
      if (other->isBad() || other->id >= kf->id || !node_of.count(other->id)) continue;
      if (other == parent || std::find(children.begin(), children.end(), other) != children.end())
        continue;
      if (std::find(loops.begin(), loops.end(), other) != loops.end()) continue;
      if (inserted.count(key(kf->id, other->id))) continue;
      add_edge(i, node_of.at(other->id), S_iw, before(other));
      inserted.insert(key(kf->id, other->id));
    }
  }
  stats.nodes = graph.nodes.size();
  stats.edges = graph.edges.size();
  stats.initial_cost = PoseGraphCost(graph);
  stats.graph_ms = timer.elapsedMs();
  PoseGraphReport report;
  stats.final_cost = OptimizePoseGraph(graph, settings.solver, &report);
  stats.iterations = report.iterations;
  stats.problem_ms = report.build_cpu_ms;
  stats.solve_ms = report.solve_cpu_ms;
  stats.solve_wall_ms = 1e3 * report.total_s;
  timer.restart();
  const auto update_start = std::chrono::steady_clock::now();

  for (std::size_t k = 0; k < keyframes.size(); ++k) keyframes[k]->setPose(ToSE3(graph.nodes[k]));
  // Points follow the keyframe they were corrected with, or their reference keyframe. Each
  // point reads only the keyframes' new poses and writes only itself: any split is the same.
  // A point of keyframe k moves by S_kw(new)^-1 S_kw(old): one similarity per keyframe.
  std::vector<geometry::Sim3> moves;
  moves.reserve(keyframes.size());
  for (std::size_t k = 0; k < keyframes.size(); ++k)
    moves.push_back(graph.nodes[k].inverse() * initial[k]);
  const auto points = map.mapPoints();
  const auto update = [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      const auto& point = points[p];
      if (point->isBad()) continue;
      std::uint64_t reference = 0;
      const auto it = input.corrected_point_reference.find(point->id);
      if (it != input.corrected_point_reference.end()) {
        reference = it->second;
      } else {
        const auto ref = point->referenceKeyFrame();
        if (!ref) continue;
        reference = ref->id;
      }
      const auto n = node_of.find(reference);
      if (n == node_of.end()) {
        // A culled reference: follow the first observing keyframe in the graph instead.
        bool found = false;
        for (const auto& [kf, index] : point->observations()) {
          (void)index;
          const auto m = node_of.find(kf->id);
          if (m == node_of.end()) continue;
          point->setPosition(moves[m->second] * point->position());
          found = true;
          break;
        }
        if (found) point->updateNormalAndDepth();
        continue;
      }
      point->setPosition(moves[n->second] * point->position());
      point->updateNormalAndDepth();
    }
  };
  bow::ParallelFor(points.size(), settings.update_threads, kMinPointsPerThread, update);
  stats.update_ms = timer.elapsedMs();
  stats.update_wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - update_start)
          .count();
  return stats;
}

}  // namespace hgi::slam
