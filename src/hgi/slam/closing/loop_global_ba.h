#pragma once
// Global bundle adjustment after a loop correction (ORB-SLAM2's RunGlobalBundleAdjustment):
// the problem is copied from the map, solved without holding the map (a newer loop may
// interrupt it), and the result written back with local mapping paused; keyframes and points
// created while it ran follow their spanning-tree parent and reference keyframe.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hgi/geometry/se3.h"
#include "hgi/slam/optimize/optimizer_settings.h"

namespace hgi::slam {

class KeyFrame;
class Map;
class MapPoint;

struct GlobalBAResult {
  std::map<std::uint64_t, geometry::SE3> poses;            ///< T_cw by keyframe id
  std::map<std::uint64_t, Eigen::Vector3d> positions;      ///< by map point id
  std::vector<std::shared_ptr<MapPoint>> points;           ///< the optimised points
  std::size_t keyframes = 0, observations = 0;
  bool interrupted = false;
};

/// Copies the problem under map.update_mutex, then solves without it. `abort` may be null.
GlobalBAResult SolveGlobalBA(Map& map, int iterations, const std::atomic<bool>* abort,
                             const BundleAdjustmentSettings& settings);

/// Writes a finished result into the map; the caller holds map.update_mutex and keeps local
/// mapping paused. Keyframes not in the result move with their parent, points not in it with
/// their reference keyframe.
void ApplyGlobalBA(Map& map, const GlobalBAResult& result);

}  // namespace hgi::slam
