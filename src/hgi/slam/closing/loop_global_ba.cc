#include "hgi/slam/closing/loop_global_ba.h"

#include <cmath>
#include <cstdint>
#include <deque>
#include <mutex>
#include <unordered_map>

#include <ceres/ceres.h>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/optimize/reprojection_cost.h"
#include "hgi/slam/optimize/stop_flag_callback.h"

namespace hgi::slam {

namespace {

// One observation, 32 bytes: the problem of a KITTI 00 loop has about 1.75 million of them,
// held until the Ceres problem is built (keypoints are floats, so nothing is lost).
struct Observation {
  std::uint32_t pose, point;
  float u, v;
  int octave;
  const CameraGeometry* camera;
};

}  // namespace

GlobalBAResult SolveGlobalBA(Map& map, int iterations, const std::atomic<bool>* abort,
                             const BundleAdjustmentSettings& settings) {
  GlobalBAResult result;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  std::vector<PoseBlock> poses;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Observation> observations;
  {
    std::lock_guard lock(map.update_mutex);
    std::unordered_map<std::uint64_t, std::size_t> pose_of;
    for (const auto& kf : map.keyFrames()) {
      if (kf->isBad()) continue;
      pose_of[kf->id] = poses.size();
      keyframes.push_back(kf);
      poses.push_back(PoseBlock::From(kf->pose()));
    }
    for (const auto& point : map.mapPoints()) {
      if (point->isBad()) continue;
      const std::size_t j = positions.size();
      std::size_t added = 0;
      for (const auto& [kf, index] : point->observations()) {
        const auto it = pose_of.find(kf->id);
        if (it == pose_of.end() || kf->isBad()) continue;
        const cv::KeyPoint& kp = kf->keypoints[index];
        observations.push_back({static_cast<std::uint32_t>(it->second),
                                static_cast<std::uint32_t>(j), kp.pt.x, kp.pt.y, kp.octave,
                                kf->camera.get()});
        ++added;
      }
      if (added == 0) continue;
      result.points.push_back(point);
      positions.push_back(point->position());
    }
  }
  result.keyframes = keyframes.size();
  result.observations = observations.size();
  if (observations.empty()) return result;

  ceres::Problem::Options options;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  // The residuals live in one deque (stable addresses, no allocation each), not one heap
  // block per residual as Ceres' ownership would have it.
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  std::deque<ReprojectionCost> costs;
  ceres::Problem problem(options);
  PoseManifold manifold;
  ceres::HuberLoss huber(std::sqrt(settings.chi2));
  std::vector<bool> used(poses.size(), false);
  for (const auto& o : observations) {
    const CameraGeometry& cam = *o.camera;
    costs.emplace_back(Eigen::Vector2d(o.u, o.v),
                       std::sqrt(cam.inv_level_sigma2[static_cast<std::size_t>(o.octave)]), cam.fx,
                       cam.fy, cam.cx, cam.cy);
    problem.AddResidualBlock(&costs.back(), &huber, poses[o.pose].data, positions[o.point].data());
    used[o.pose] = true;
  }
  // The copy is in the problem now; free it before the solve, the run's memory peak.
  std::vector<Observation>().swap(observations);
  bool first = true;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    if (!used[k]) continue;
    problem.SetManifold(poses[k].data, &manifold);
    // The oldest keyframe fixes the gauge (the first keyframe of the map).
    if (first) problem.SetParameterBlockConstant(poses[k].data);
    first = false;
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_SCHUR;
  solver.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  solver.max_num_iterations = iterations;
  solver.num_threads = settings.threads;
  solver.logging_type = ceres::SILENT;
  StopFlagCallback callback(abort, ceres::SOLVER_ABORT);
  if (abort) solver.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  result.interrupted = (abort && abort->load()) || summary.termination_type == ceres::USER_FAILURE;
  if (result.interrupted) return result;
  for (std::size_t k = 0; k < keyframes.size(); ++k)
    result.poses[keyframes[k]->id] = poses[k].toSE3();
  for (std::size_t j = 0; j < result.points.size(); ++j)
    result.positions[result.points[j]->id] = positions[j];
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
