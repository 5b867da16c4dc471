#include "hgi/slam/optimize/bundle_adjustment.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <vector>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/optimize/reprojection_cost.h"
#include "hgi/slam/optimize/stop_flag_callback.h"

namespace hgi::slam {

namespace {

struct Observation {
  std::shared_ptr<KeyFrame> keyframe;
  std::shared_ptr<MapPoint> point;
  std::size_t pose_index, point_index, keypoint;
  Eigen::Vector2d observed;
  double information;
};

// The problem's data, copied from the map so the solve runs without holding map locks.
struct Problem {
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  std::vector<bool> fixed;
  std::vector<PoseBlock> poses;
  std::vector<std::shared_ptr<MapPoint>> points;
  std::vector<Eigen::Vector3d> positions;
  std::vector<Observation> observations;
};

// Builds and solves one Ceres problem over the observations flagged active.
bool Solve(Problem& p, const std::vector<bool>& active, bool robust, int iterations,
           const BundleAdjustmentSettings& settings, const std::atomic<bool>* abort) {
  ceres::Problem::Options options;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(options);
  PoseManifold manifold;
  ceres::HuberLoss huber(std::sqrt(settings.chi2));
  std::vector<bool> pose_used(p.poses.size(), false);
  int residuals = 0;
  for (std::size_t i = 0; i < p.observations.size(); ++i) {
    if (!active[i]) continue;
    const Observation& o = p.observations[i];
    const CameraGeometry& cam = *o.keyframe->camera;
    auto* cost =
        new ReprojectionCost(o.observed, std::sqrt(o.information), cam.fx, cam.fy, cam.cx, cam.cy);
    problem.AddResidualBlock(cost, robust ? &huber : nullptr, p.poses[o.pose_index].data,
                             p.positions[o.point_index].data());
    pose_used[o.pose_index] = true;
    ++residuals;
  }
  if (residuals == 0) return false;
  for (std::size_t k = 0; k < p.poses.size(); ++k) {
    if (!pose_used[k]) continue;
    problem.SetManifold(p.poses[k].data, &manifold);
    if (p.fixed[k]) problem.SetParameterBlockConstant(p.poses[k].data);
  }
  ceres::Solver::Options solver;
  const auto free_keyframes = std::count(p.fixed.begin(), p.fixed.end(), false);
  solver.linear_solver_type =
      free_keyframes <= settings.dense_schur_max_keyframes ? ceres::DENSE_SCHUR : ceres::SPARSE_SCHUR;
  solver.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  solver.max_num_iterations = iterations;
  solver.num_threads = settings.threads;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  StopFlagCallback callback(abort, ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  if (abort) solver.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  return true;
}

// Squared, information-weighted error and depth of one observation at the current estimate.
void Evaluate(const Problem& p, const Observation& o, double* chi2, double* depth) {
  const geometry::SE3 T = p.poses[o.pose_index].toSE3();
  const Eigen::Vector3d pc = T * p.positions[o.point_index];
  *depth = pc.z();
  if (pc.z() <= 0) {
    *chi2 = 1e12;
    return;
  }
  const CameraGeometry& cam = *o.keyframe->camera;
  *chi2 = (o.observed - cam.project(pc)).squaredNorm() * o.information;
}

void AddObservations(Problem& p, const std::map<std::uint64_t, std::size_t>& pose_of_keyframe) {
  for (std::size_t j = 0; j < p.points.size(); ++j) {
    for (const auto& [kf, index] : p.points[j]->observations()) {
      const auto it = pose_of_keyframe.find(kf->id);
      if (it == pose_of_keyframe.end() || kf->isBad()) continue;
      const cv::KeyPoint& kp = kf->keypoints[index];
      p.observations.push_back({kf,
                                p.points[j],
                                it->second,
                                j,
                                index,
                                {kp.pt.x, kp.pt.y},
                                kf->camera->inv_level_sigma2[static_cast<std::size_t>(kp.octave)]});
    }
  }
}

}  // namespace

LocalBundleAdjustmentStats LocalBundleAdjustment(const std::shared_ptr<KeyFrame>& keyframe,
                                                 Map& map, const std::atomic<bool>* abort,
                                                 const BundleAdjustmentSettings& settings) {
  LocalBundleAdjustmentStats stats;
  const std::uint64_t tag = keyframe->id + 1;  // marks are 0 when unset
  Problem p;
  std::map<std::uint64_t, std::size_t> pose_of_keyframe;
  const auto add_pose = [&](const std::shared_ptr<KeyFrame>& kf, bool fixed) {
    pose_of_keyframe[kf->id] = p.poses.size();
    p.keyframes.push_back(kf);
    p.fixed.push_back(fixed);
    p.poses.push_back(PoseBlock::From(kf->pose()));
  };
  // Local keyframes: the keyframe and its covisible neighbours.
  keyframe->ba_local_for_keyframe = tag;
  add_pose(keyframe, keyframe->id == 0);
  for (const auto& kf : keyframe->covisibles()) {
    if (kf->isBad()) continue;
    kf->ba_local_for_keyframe = tag;
    add_pose(kf, kf->id == 0);
  }
  stats.local_keyframes = static_cast<int>(p.poses.size());
  // Local points: seen by a local keyframe.
  for (std::size_t k = 0; k < p.keyframes.size(); ++k) {
    for (const auto& point : p.keyframes[k]->mapPoints()) {
      if (!point || point->isBad() || point->ba_local_for_keyframe == tag) continue;
      point->ba_local_for_keyframe = tag;
      p.points.push_back(point);
      p.positions.push_back(point->position());
    }
  }
  // Fixed keyframes: see local points but are not local.
  for (const auto& point : p.points) {
    for (const auto& [kf, index] : point->observations()) {
      if (kf->ba_local_for_keyframe == tag || kf->ba_fixed_for_keyframe == tag || kf->isBad())
        continue;
      kf->ba_fixed_for_keyframe = tag;
      add_pose(kf, true);
    }
  }
  stats.fixed_keyframes = static_cast<int>(p.poses.size()) - stats.local_keyframes;
  stats.points = static_cast<int>(p.points.size());
  AddObservations(p, pose_of_keyframe);
  stats.observations = static_cast<int>(p.observations.size());
  if (p.observations.empty()) return stats;

  std::vector<bool> active(p.observations.size(), true);
  if (!Solve(p, active, true, settings.local_iterations_robust, settings, abort)) return stats;
  const bool aborted = abort && abort->load();
  if (!aborted) {
    // Second pass: without the outliers of the first and without the kernel.
    for (std::size_t i = 0; i < p.observations.size(); ++i) {
      double chi2 = 0, depth = 0;
      Evaluate(p, p.observations[i], &chi2, &depth);
      if (chi2 > settings.chi2 || depth <= 0) active[i] = false;
    }
    Solve(p, active, false, settings.local_iterations_refine, settings, abort);
  }
  stats.aborted = abort && abort->load();

  std::vector<std::size_t> outliers;
  for (std::size_t i = 0; i < p.observations.size(); ++i) {
    double chi2 = 0, depth = 0;
    Evaluate(p, p.observations[i], &chi2, &depth);
    if (chi2 > settings.chi2 || depth <= 0) outliers.push_back(i);
  }
  stats.outliers_removed = static_cast<int>(outliers.size());

  std::lock_guard lock(map.update_mutex);
  for (std::size_t i : outliers) {
    const Observation& o = p.observations[i];
    o.keyframe->eraseMapPoint(o.keypoint);
    o.point->eraseObservation(o.keyframe, map);
  }
  for (std::size_t k = 0; k < p.keyframes.size(); ++k)
    if (!p.fixed[k]) p.keyframes[k]->setPose(p.poses[k].toSE3());
  for (std::size_t j = 0; j < p.points.size(); ++j) {
    if (p.points[j]->isBad()) continue;
    p.points[j]->setPosition(p.positions[j]);
    p.points[j]->updateNormalAndDepth();
  }
  return stats;
}

void GlobalBundleAdjustment(Map& map, int iterations, const BundleAdjustmentSettings& settings) {
  Problem p;
  std::map<std::uint64_t, std::size_t> pose_of_keyframe;
  bool first = true;
  for (const auto& kf : map.keyFrames()) {
    if (kf->isBad()) continue;
    pose_of_keyframe[kf->id] = p.poses.size();
    p.keyframes.push_back(kf);
    p.fixed.push_back(first);
    p.poses.push_back(PoseBlock::From(kf->pose()));
    first = false;
  }
  for (const auto& point : map.mapPoints()) {
    if (point->isBad()) continue;
    p.points.push_back(point);
    p.positions.push_back(point->position());
  }
  AddObservations(p, pose_of_keyframe);
  const std::vector<bool> active(p.observations.size(), true);
  if (!Solve(p, active, true, iterations, settings, nullptr)) return;
  for (std::size_t k = 0; k < p.keyframes.size(); ++k)
    if (!p.fixed[k]) p.keyframes[k]->setPose(p.poses[k].toSE3());
  for (std::size_t j = 0; j < p.points.size(); ++j) {
    p.points[j]->setPosition(p.positions[j]);
    p.points[j]->updateNormalAndDepth();
  }
}

}  // namespace hgi::slam
