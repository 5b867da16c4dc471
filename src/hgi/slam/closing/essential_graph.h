#pragma once
// The essential graph of the map (ORB-SLAM2's Optimizer::OptimizeEssentialGraph): every
// keyframe a Sim(3) node, edges from the spanning tree, the loop edges, the new loop
// connections and the strong covisibility edges (weight >= 100); the loop keyframe is fixed.
// After the optimisation keyframe poses take the rotation and translation / scale of their
// node and every map point moves with its reference keyframe.

#include <cstdint>
#include <map>
#include <memory>
#include <set>

#include "hgi/geometry/se3.h"
#include "hgi/slam/closing/pose_graph.h"

namespace hgi::slam {

class KeyFrame;
class Map;

using KeyFrameSim3s = std::map<std::uint64_t, geometry::Sim3>;  ///< by keyframe id: S_iw

struct EssentialGraphInput {
  std::shared_ptr<KeyFrame> loop_keyframe, current_keyframe;
  KeyFrameSim3s non_corrected;  ///< poses of the corrected keyframes before the correction
  KeyFrameSim3s corrected;      ///< and after (their keyframes carry these poses already)
  /// The links the loop created (keyframe id -> keyframe ids).
  std::map<std::uint64_t, std::set<std::uint64_t>> loop_connections;
  /// Points corrected with the loop, and the keyframe whose correction they followed.
  std::map<std::uint64_t, std::uint64_t> corrected_point_reference;
};

struct EssentialGraphSettings {
  int min_weight = 100;  ///< covisibility edges of the essential graph (minFeat)
  /// The solver's choices (the loop closing's defaults: LoopClosingSettings::essential_solver).
  PoseGraphSettings solver;
  /// Threads moving the map points afterwards (each point alone: the result is the same).
  int update_threads = 1;
};

struct EssentialGraphStats {
  std::size_t nodes = 0, edges = 0;
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
  /// CPU ms of this thread: collecting the graph from the map, adding the residual blocks,
  /// Ceres' solve, moving keyframes and points.
  double graph_ms = 0, problem_ms = 0, solve_ms = 0, update_ms = 0;
  /// Wall ms of the solve and of the update (with threads, the CPU ms above are one thread's).
  double solve_wall_ms = 0, update_wall_ms = 0;
};

/// Optimises and writes the result into the map; the caller holds map.update_mutex.
EssentialGraphStats OptimizeEssentialGraph(Map& map, const EssentialGraphInput& input,
                                           const EssentialGraphSettings& settings = {});

/// SE(3) pose from a world-to-camera similarity (rotation, translation / scale).
geometry::SE3 ToSE3(const geometry::Sim3& S_cw);

}  // namespace hgi::slam
