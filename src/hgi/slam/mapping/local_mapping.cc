#include "hgi/slam/mapping/local_mapping.h"

#include <cmath>

#include <spdlog/spdlog.h>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/init/triangulation.h"
#include "hgi/slam/match/orb_matcher.h"
#include "hgi/slam/optimize/bundle_adjustment.h"
#include "hgi/slam/place/place_recognizer.h"
#include "hgi/util/thread_cpu_timer.h"

namespace hgi::slam {

namespace {

// F12 with x1^T F12 x2 = 0 between two keyframes.
Eigen::Matrix3d FundamentalBetween(const KeyFrame& kf1, const KeyFrame& kf2) {
  const geometry::SE3 T1 = kf1.pose(), T2 = kf2.pose();
  const Eigen::Matrix3d R1 = T1.rotationMatrix(), R2 = T2.rotationMatrix();
  const Eigen::Matrix3d R12 = R1 * R2.transpose();
  const Eigen::Vector3d t12 = -R12 * T2.translation() + T1.translation();
  const Eigen::Matrix3d K_inv = kf1.camera->pinhole.K().inverse();
  return K_inv.transpose() * geometry::Hat(t12) * R12 * K_inv;
}

Eigen::Matrix<double, 3, 4> ProjectionMatrix(const geometry::SE3& T_cw) { return T_cw.matrix3x4(); }

}  // namespace

LocalMapping::LocalMapping(MappingSettings settings, MatcherSettings matcher,
                           BundleAdjustmentSettings ba, Map& map, PlaceRecognizer& place)
    : settings_(settings),
      matcher_(matcher),
      ba_(ba),
      map_(map),
      place_(place),
      queue_(settings.queue_capacity) {}

LocalMapping::~LocalMapping() { stopThread(); }

void LocalMapping::startThread() {
  if (thread_.joinable()) return;
  {
    std::lock_guard lock(progress_mutex_);
    thread_running_ = true;
  }
  thread_ = std::thread([this] { run(); });
}

void LocalMapping::stopThread() {
  if (!thread_.joinable()) return;
  queue_.close();
  thread_.join();
  {
    std::lock_guard lock(progress_mutex_);
    thread_running_ = false;
  }
  progress_cv_.notify_all();
}

bool LocalMapping::insertKeyFrame(const std::shared_ptr<KeyFrame>& keyframe) {
  if (settings_.live) abort_ba_ = true;
  {
    // Counted before the push so that the worker can never finish an uncounted keyframe.
    std::lock_guard lock(progress_mutex_);
    ++inserted_;
  }
  if (queue_.tryPush(keyframe)) return true;
  std::lock_guard lock(progress_mutex_);
  --inserted_;
  return false;
}

bool LocalMapping::acceptsKeyFrames() const {
  std::lock_guard lock(progress_mutex_);
  return finished_ == inserted_;
}

void LocalMapping::waitUntilIdle() {
  std::unique_lock lock(progress_mutex_);
  // Without a running thread nobody else will process the queue: the caller does (sequential).
  progress_cv_.wait(lock, [&] { return finished_ == inserted_ || !thread_running_; });
}

void LocalMapping::markFinished() {
  {
    std::lock_guard lock(progress_mutex_);
    ++finished_;
  }
  progress_cv_.notify_all();
}

void LocalMapping::run() {
  while (auto keyframe = queue_.pop()) {
    if (!*keyframe) {
      clearState();
      std::lock_guard lock(reset_mutex_);
      reset_pending_ = false;
      reset_done_.notify_all();
      continue;
    }
    process(*keyframe);
    markFinished();
  }
}

void LocalMapping::processQueued() {
  while (auto keyframe = queue_.tryPop()) {
    if (!*keyframe) continue;
    process(*keyframe);
    markFinished();
  }
}

void LocalMapping::reset() {
  if (!thread_.joinable()) {
    clearState();
    return;
  }
  std::unique_lock lock(reset_mutex_);
  reset_pending_ = true;
  lock.unlock();
  if (!queue_.push(nullptr)) return;  // closed: the thread is ending
  lock.lock();
  reset_done_.wait(lock, [&] { return !reset_pending_; });
}

void LocalMapping::clearState() {
  while (auto keyframe = queue_.tryPop())
    if (*keyframe) markFinished();
  recent_points_.clear();
}

void LocalMapping::process(const std::shared_ptr<KeyFrame>& keyframe) {
  std::unique_lock work(work_mutex_);
  ThreadCpuTimer timer;
  processNewKeyFrame(keyframe);
  cullRecentPoints(keyframe);
  createNewMapPoints(keyframe);
  const bool skip = settings_.live && !queue_.empty();
  if (!skip && settings_.fuse_duplicates) searchInNeighbors(keyframe);
  abort_ba_ = false;
  if (!(settings_.live && !queue_.empty())) {
    if (map_.numKeyFrames() > 2) {
      ThreadCpuTimer ba_timer;
      // In lockstep nothing can interrupt, so the result does not depend on timing.
      const auto stats =
          LocalBundleAdjustment(keyframe, map_, threaded() ? &abort_ba_ : nullptr, ba_);
      spdlog::debug(
          "local BA at keyframe {}: {} local, {} fixed keyframes, {} points, {} observations, {} "
          "outliers{}",
          keyframe->id, stats.local_keyframes, stats.fixed_keyframes, stats.points,
          stats.observations, stats.outliers_removed, stats.aborted ? ", aborted" : "");
      ba_timing_.add(ba_timer.elapsedMs());
    }
    if (settings_.cull_keyframes) cullKeyFrames(keyframe);
  }
  if (!keyframe->isBad()) place_.add(keyframe);
  timing_.add(timer.elapsedMs());
  work.unlock();
  if (listener_ && !keyframe->isBad()) listener_(keyframe);
}

void LocalMapping::processNewKeyFrame(const std::shared_ptr<KeyFrame>& keyframe) {
  place_.describe(*keyframe);
  const auto points = keyframe->mapPoints();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& point = points[i];
    if (!point || point->isBad()) continue;
    if (!point->isInKeyFrame(keyframe)) {
      point->addObservation(keyframe, i);
      point->updateNormalAndDepth();
      point->computeDistinctiveDescriptor();
    } else {
      // Created together with this keyframe (initial map): watched like new points.
      recent_points_.push_back(point);
    }
  }
  keyframe->updateConnections(settings_.covisibility);
  map_.addKeyFrame(keyframe);
}

void LocalMapping::cullRecentPoints(const std::shared_ptr<KeyFrame>& keyframe) {
  for (auto it = recent_points_.begin(); it != recent_points_.end();) {
    const auto& point = *it;
    const auto age = static_cast<int>(keyframe->id - point->first_keyframe_id);
    if (point->isBad()) {
      it = recent_points_.erase(it);
    } else if (point->foundRatio() < settings_.min_found_ratio) {
      point->setBad(map_);
      it = recent_points_.erase(it);
    } else if (age >= settings_.culling_keyframe_span &&
               point->numObservations() <= settings_.culling_min_observations) {
      point->setBad(map_);
      it = recent_points_.erase(it);
    } else if (age >= settings_.culling_watch_span) {
      it = recent_points_.erase(it);
    } else {
      ++it;
    }
  }
}

void LocalMapping::createNewMapPoints(const std::shared_ptr<KeyFrame>& keyframe) {
  const auto neighbours = keyframe->bestCovisibles(settings_.triangulation_neighbours);
  const OrbMatcher matcher(settings_.triangulation_nn_ratio,
                           settings_.triangulation_check_orientation, matcher_);
  const CameraGeometry& cam = *keyframe->camera;
  const geometry::SE3 T1 = keyframe->pose();
  const Eigen::Matrix3d R1 = T1.rotationMatrix();
  const Eigen::Matrix<double, 3, 4> P1 = ProjectionMatrix(T1);
  const Eigen::Vector3d O1 = keyframe->cameraCenter();
  const float ratio_factor = settings_.scale_consistency_factor * cam.scale_factor;

  for (std::size_t n = 0; n < neighbours.size(); ++n) {
    if (settings_.live && n > 0 && !queue_.empty()) return;
    const auto& other = neighbours[n];
    if (other->isBad()) continue;
    const Eigen::Vector3d O2 = other->cameraCenter();
    const double baseline = (O2 - O1).norm();
    const float median_depth = other->sceneMedianDepth(2);
    if (median_depth <= 0 || baseline / median_depth < settings_.min_baseline_depth_ratio) continue;

    const auto pairs =
        matcher.searchForTriangulation(*keyframe, *other, FundamentalBetween(*keyframe, *other),
                                       place_.triangulationGroups(*keyframe, *other));
    const geometry::SE3 T2 = other->pose();
    const Eigen::Matrix3d R2 = T2.rotationMatrix();
    const Eigen::Matrix<double, 3, 4> P2 = ProjectionMatrix(T2);
    for (const auto& [i1, i2] : pairs) {
      const cv::KeyPoint& k1 = keyframe->keypoints[i1];
      const cv::KeyPoint& k2 = other->keypoints[i2];
      const Eigen::Vector3d xn1 = cam.unproject(k1.pt.x, k1.pt.y);
      const Eigen::Vector3d xn2 = cam.unproject(k2.pt.x, k2.pt.y);
      const Eigen::Vector3d ray1 = R1.transpose() * xn1, ray2 = R2.transpose() * xn2;
      const double cos_parallax = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
      if (!(cos_parallax > 0 && cos_parallax < settings_.max_parallax_cos)) continue;
      const Eigen::Vector3d X = TriangulateLinear(P1, P2, xn1.head<2>(), xn2.head<2>());
      if (!X.allFinite()) continue;
      const Eigen::Vector3d X1 = T1 * X, X2 = T2 * X;
      if (X1.z() <= 0 || X2.z() <= 0) continue;
      const auto level1 = static_cast<std::size_t>(k1.octave),
                 level2 = static_cast<std::size_t>(k2.octave);
      const Eigen::Vector2d e1 = cam.project(X1) - Eigen::Vector2d(k1.pt.x, k1.pt.y);
      if (e1.squaredNorm() > settings_.triangulation_chi2 * cam.level_sigma2[level1]) continue;
      const Eigen::Vector2d e2 = cam.project(X2) - Eigen::Vector2d(k2.pt.x, k2.pt.y);
      if (e2.squaredNorm() > settings_.triangulation_chi2 * cam.level_sigma2[level2]) continue;
      // Distances must agree with the pyramid levels the point was detected at.
      const double dist1 = (X - O1).norm(), dist2 = (X - O2).norm();
      if (dist1 <= 0 || dist2 <= 0) continue;
      const double ratio_dist = dist2 / dist1;
      const double ratio_octave = cam.scale_factors[level1] / cam.scale_factors[level2];
      if (ratio_dist * ratio_factor < ratio_octave || ratio_dist > ratio_octave * ratio_factor)
        continue;

      auto point = std::make_shared<MapPoint>(map_.newMapPointId(), X, keyframe);
      point->addObservation(keyframe, i1);
      point->addObservation(other, i2);
      keyframe->addMapPoint(point, i1);
      other->addMapPoint(point, i2);
      point->computeDistinctiveDescriptor();
      point->updateNormalAndDepth();
      map_.addMapPoint(point);
      recent_points_.push_back(point);
      ++points_created_;
    }
  }
}

void LocalMapping::searchInNeighbors(const std::shared_ptr<KeyFrame>& keyframe) {
  const std::uint64_t tag = keyframe->id + 1;  // marks are 0 when unset
  std::vector<std::shared_ptr<KeyFrame>> targets;
  for (const auto& kf : keyframe->bestCovisibles(settings_.fusion_neighbours)) {
    if (kf->isBad() || kf->fuse_target_for_keyframe == tag) continue;
    kf->fuse_target_for_keyframe = tag;
    targets.push_back(kf);
  }
  const std::size_t first_ring = targets.size();
  for (std::size_t k = 0; k < first_ring; ++k) {
    for (const auto& kf2 : targets[k]->bestCovisibles(settings_.fusion_second_neighbours)) {
      if (kf2->isBad() || kf2->fuse_target_for_keyframe == tag || kf2->id == keyframe->id) continue;
      kf2->fuse_target_for_keyframe = tag;
      targets.push_back(kf2);
    }
  }
  const OrbMatcher matcher(0.6f, true, matcher_);
  // This keyframe's points into the neighbours, then the neighbours' points into it.
  const auto points = keyframe->mapPoints();
  for (const auto& kf : targets) matcher.fuse(kf, points, map_, settings_.fusion_radius);
  std::vector<std::shared_ptr<MapPoint>> candidates;
  for (const auto& kf : targets) {
    for (const auto& point : kf->mapPoints()) {
      if (!point || point->isBad() || point->fuse_candidate_for_keyframe == tag) continue;
      point->fuse_candidate_for_keyframe = tag;
      candidates.push_back(point);
    }
  }
  matcher.fuse(keyframe, candidates, map_, settings_.fusion_radius);
  for (const auto& point : keyframe->mapPoints()) {
    if (!point || point->isBad()) continue;
    point->computeDistinctiveDescriptor();
    point->updateNormalAndDepth();
  }
  keyframe->updateConnections(settings_.covisibility);
}

void LocalMapping::cullKeyFrames(const std::shared_ptr<KeyFrame>& keyframe) {
  for (const auto& kf : keyframe->covisibles()) {
    if (kf->id == 0 || kf->isBad()) continue;
    const auto points = kf->mapPoints();
    int total = 0, redundant = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& point = points[i];
      if (!point || point->isBad()) continue;
      ++total;
      if (point->numObservations() <= settings_.redundancy_observers) continue;
      const int level = kf->keypoints[i].octave;
      int observers = 0;
      for (const auto& [other, index] : point->observations()) {
        if (other == kf) continue;
        // Seen by the other keyframe at the same or a finer scale.
        if (other->keypoints[index].octave <= level + 1 &&
            ++observers >= settings_.redundancy_observers)
          break;
      }
      if (observers >= settings_.redundancy_observers) ++redundant;
    }
    if (redundant > settings_.redundancy_ratio * total) {
      kf->setBad(map_);
      ++keyframes_culled_;
    }
  }
}

}  // namespace hgi::slam
