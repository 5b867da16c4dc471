#include "hgi/slam/closing/loop_global_ba.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <mutex>
#include <unordered_map>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/optimize/schur_bundle_adjuster.h"

namespace hgi::slam {

GlobalBAResult SolveGlobalBA(Map& map, int iterations, const std::atomic<bool>* abort,
                             const BundleAdjustmentSettings& settings) {
  GlobalBAResult result;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  // The problem is the observations (24 bytes each) and the estimates; the matrix-free
  // solver keeps nothing per observation beyond them (schur_bundle_adjuster.h).
  BAProblem problem;
  {
    std::lock_guard lock(map.update_mutex);
    std::unordered_map<std::uint64_t, std::size_t> pose_of;
    std::unordered_map<const CameraGeometry*, std::uint32_t> intrinsics_of;
    for (const auto& kf : map.keyFrames()) {
      if (kf->isBad()) continue;
      pose_of[kf->id] = problem.poses.size();
      keyframes.push_back(kf);
      problem.poses.push_back(PoseBlock::From(kf->pose()));
    }
    for (const auto& point : map.mapPoints()) {
      if (point->isBad()) continue;
      const auto j = static_cast<std::uint32_t>(problem.points.size());
      std::size_t added = 0;
      for (const auto& [kf, index] : point->observations()) {
        const auto it = pose_of.find(kf->id);
        if (it == pose_of.end() || kf->isBad()) continue;
        const CameraGeometry* cam = kf->camera.get();
        const auto [k, inserted] =
            intrinsics_of.emplace(cam, static_cast<std::uint32_t>(problem.intrinsics.size()));
        if (inserted) problem.intrinsics.push_back({cam->fx, cam->fy, cam->cx, cam->cy});
        const cv::KeyPoint& kp = kf->keypoints[index];
        problem.observations.push_back(
            {static_cast<std::uint32_t>(it->second), j, k->second, kp.pt.x, kp.pt.y,
             std::sqrt(cam->inv_level_sigma2[static_cast<std::size_t>(kp.octave)])});
        ++added;
      }
      if (added == 0) continue;
      result.points.push_back(point);
      problem.points.push_back(point->position());
    }
  }
  result.keyframes = keyframes.size();
  result.observations = problem.observations.size();
  if (problem.observations.empty()) return result;
  // The oldest keyframe with observations fixes the gauge (the first keyframe of the map).
  problem.fixed.assign(problem.poses.size(), false);
  std::uint32_t oldest = problem.observations.front().pose;
  for (const auto& o : problem.observations) oldest = std::min(oldest, o.pose);
  problem.fixed[oldest] = true;

  SchurBAOptions options;
  options.max_iterations = iterations;
  options.huber_delta = std::sqrt(settings.chi2);
  const SchurBASummary summary = SolveSchurBA(problem, options, abort);
  result.interrupted = summary.aborted || (abort && abort->load());
  if (result.interrupted) return result;
  for (std::size_t k = 0; k < keyframes.size(); ++k)
    result.poses[keyframes[k]->id] = problem.poses[k].toSE3();
  for (std::size_t j = 0; j < result.points.size(); ++j)
    result.positions[result.points[j]->id] = problem.points[j];
  return result;
}

void ApplyGlobalBA(Map& map, const GlobalBAResult& result) {
  // New poses for every keyframe: from the result, or carried from the parent (the relative
  // pose it has now) for keyframes created during the solve. Breadth first from the roots.
  std::unordered_map<std::uint64_t, geometry::SE3> after, before;
  const auto keyframes = map.keyFrames();
  std::deque<std::shared_ptr<KeyFrame>> queue;
  for (const auto& kf : keyframes) {
    if (kf->isBad()) continue;
    before[kf->id] = kf->pose();
    const auto it = result.poses.find(kf->id);
    if (it != result.poses.end()) after[kf->id] = it->second;
    if (!kf->parent() || kf->parent()->isBad()) queue.push_back(kf);
  }
  while (!queue.empty()) {
    const auto kf = queue.front();
    queue.pop_front();
    if (!after.count(kf->id)) continue;  // a root created during the solve: leave it
    const geometry::SE3 T_wp_before = before.at(kf->id).inverse();
    for (const auto& child : kf->children()) {
      if (child->isBad() || !before.count(child->id)) continue;
      if (!after.count(child->id))
        after[child->id] = before.at(child->id) * T_wp_before * after.at(kf->id);
      queue.push_back(child);
    }
  }
  for (const auto& kf : keyframes) {
    const auto it = after.find(kf->id);
    if (it != after.end() && !kf->isBad()) kf->setPose(it->second);
  }
  for (const auto& point : map.mapPoints()) {
    if (point->isBad()) continue;
    const auto it = result.positions.find(point->id);
    if (it != result.positions.end()) {
      point->setPosition(it->second);
    } else {
      const auto ref = point->referenceKeyFrame();
      if (!ref || !after.count(ref->id) || !before.count(ref->id)) continue;
      const Eigen::Vector3d p_c = before.at(ref->id) * point->position();
      point->setPosition(after.at(ref->id).inverse() * p_c);
    }
    point->updateNormalAndDepth();
  }
}

}  // namespace hgi::slam
