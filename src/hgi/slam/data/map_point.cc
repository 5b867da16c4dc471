#include "hgi/slam/data/map_point.h"

#include <algorithm>
#include <cstring>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"

namespace hgi::slam {

namespace {
// The detection range widened by ORB-SLAM's 0.8 and 1.2 factors (scale prediction tolerance).
constexpr float kNearTolerance = 0.8f;
constexpr float kFarTolerance = 1.2f;
}  // namespace

bool KeyFrameIdLess::operator()(const std::shared_ptr<KeyFrame>& a,
                                const std::shared_ptr<KeyFrame>& b) const {
  return a->id < b->id;
}

MapPoint::MapPoint(std::uint64_t point_id, const Eigen::Vector3d& position,
                   const std::shared_ptr<KeyFrame>& reference_keyframe)
    : id(point_id),
      first_keyframe_id(reference_keyframe->id),
      first_frame_id(reference_keyframe->frame_id),
      position_(position),
      reference_keyframe_(reference_keyframe) {}

Eigen::Vector3d MapPoint::position() const {
  std::lock_guard lock(position_mutex_);
  return position_;
}

void MapPoint::setPosition(const Eigen::Vector3d& position) {
  std::lock_guard lock(position_mutex_);
  position_ = position;
}

Eigen::Vector3d MapPoint::normal() const {
  std::lock_guard lock(position_mutex_);
  return normal_;
}

float MapPoint::minDistance() const {
  std::lock_guard lock(position_mutex_);
  return kNearTolerance * min_distance_;
}

float MapPoint::maxDistance() const {
  std::lock_guard lock(position_mutex_);
  return kFarTolerance * max_distance_;
}

int MapPoint::predictLevel(float distance, const CameraGeometry& camera) const {
  float max_distance = 0;
  {
    std::lock_guard lock(position_mutex_);
    max_distance = max_distance_;
  }
  return camera.predictLevel(distance, max_distance);
}

MapPoint::ViewGeometry MapPoint::viewGeometry() const {
  std::lock_guard lock(position_mutex_);
  return {position_, normal_, kNearTolerance * min_distance_, kFarTolerance * max_distance_,
          max_distance_};
}

void MapPoint::addObservation(const std::shared_ptr<KeyFrame>& keyframe, std::size_t index) {
  std::lock_guard lock(features_mutex_);
  if (bad_) return;
  observations_.emplace(keyframe, index);
}

void MapPoint::eraseObservation(const std::shared_ptr<KeyFrame>& keyframe, Map& map) {
  bool now_bad = false;
  {
    std::lock_guard lock(features_mutex_);
    if (observations_.erase(keyframe) == 0) return;
    if (reference_keyframe_ == keyframe)
      reference_keyframe_ = observations_.empty() ? nullptr : observations_.begin()->first;
    // ORB-SLAM2's rule: a point that loses an observation and keeps two or fewer is erased.
    constexpr std::size_t kMinObservationsAfterErase = 3;
    now_bad = !bad_ && observations_.size() < kMinObservationsAfterErase;
  }
  if (now_bad) setBad(map);
}

Observations MapPoint::observations() const {
  std::lock_guard lock(features_mutex_);
  return observations_;
}

int MapPoint::numObservations() const {
  std::lock_guard lock(features_mutex_);
  return static_cast<int>(observations_.size());
}

int MapPoint::indexIn(const std::shared_ptr<KeyFrame>& keyframe) const {
  std::lock_guard lock(features_mutex_);
  const auto it = observations_.find(keyframe);
  return it == observations_.end() ? -1 : static_cast<int>(it->second);
}

bool MapPoint::isInKeyFrame(const std::shared_ptr<KeyFrame>& keyframe) const {
  return indexIn(keyframe) >= 0;
}

std::shared_ptr<KeyFrame> MapPoint::referenceKeyFrame() const {
  std::lock_guard lock(features_mutex_);
  return reference_keyframe_;
}

void MapPoint::setBad(Map& map) {
  Observations observations;
  std::shared_ptr<MapPoint> self;
  {
    std::lock_guard lock(features_mutex_);
    if (bad_) return;
    bad_ = true;
    observations.swap(observations_);
    reference_keyframe_.reset();
  }
  for (const auto& [keyframe, index] : observations) keyframe->eraseMapPoint(index);
  map.eraseMapPoint(id);
}

bool MapPoint::isBad() const { return bad_.load(std::memory_order_acquire); }

void MapPoint::replace(const std::shared_ptr<MapPoint>& other, Map& map) {
  if (other.get() == this) return;
  Observations observations;
  int visible = 0, found = 0;
  {
    std::lock_guard lock(features_mutex_);
    if (bad_) return;
    bad_ = true;
    observations.swap(observations_);
    visible = visible_;
    found = found_;
    replaced_by_ = other;
    reference_keyframe_.reset();
  }
  for (const auto& [keyframe, index] : observations) {
    if (!other->isInKeyFrame(keyframe)) {
      keyframe->replaceMapPoint(index, other);
      other->addObservation(keyframe, index);
    } else {
      keyframe->eraseMapPoint(index);
    }
  }
  other->increaseFound(found);
  other->increaseVisible(visible);
  other->computeDistinctiveDescriptor();
  map.eraseMapPoint(id);
}

std::shared_ptr<MapPoint> MapPoint::replacement() const {
  std::lock_guard lock(features_mutex_);
  return replaced_by_;
}

void MapPoint::releaseLinks() {
  std::lock_guard lock(features_mutex_);
  observations_.clear();
  reference_keyframe_.reset();
  replaced_by_.reset();
}

void MapPoint::increaseVisible(int n) { visible_.fetch_add(n, std::memory_order_relaxed); }

void MapPoint::increaseFound(int n) { found_.fetch_add(n, std::memory_order_relaxed); }

float MapPoint::foundRatio() const {
  return static_cast<float>(found_.load(std::memory_order_relaxed)) /
         static_cast<float>(visible_.load(std::memory_order_relaxed));
}

int MapPoint::visibleCount() const { return visible_.load(std::memory_order_relaxed); }

int MapPoint::foundCount() const { return found_.load(std::memory_order_relaxed); }

void MapPoint::computeDistinctiveDescriptor() {
  const Observations observations = this->observations();
  if (observations.empty()) return;
  std::vector<const std::uint8_t*> descriptors;
  descriptors.reserve(observations.size());
  for (const auto& [keyframe, index] : observations)
    if (!keyframe->isBad()) descriptors.push_back(keyframe->descriptor(index));
  if (descriptors.empty()) return;
  const std::size_t n = descriptors.size();
  std::vector<int> distances(n * n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      distances[i * n + j] = distances[j * n + i] =
          feature::HammingDistance(descriptors[i], descriptors[j]);
  int best_median = 256;
  std::size_t best = 0;
  std::vector<int> row(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy(distances.begin() + static_cast<long>(i * n),
              distances.begin() + static_cast<long>((i + 1) * n), row.begin());
    std::nth_element(row.begin(), row.begin() + static_cast<long>((n - 1) / 2), row.end());
    const int median = row[(n - 1) / 2];
    if (median < best_median) {
      best_median = median;
      best = i;
    }
  }
  std::lock_guard lock(features_mutex_);
  std::memcpy(descriptor_.data(), descriptors[best], descriptor_.size());
}

Descriptor MapPoint::descriptor() const {
  std::lock_guard lock(features_mutex_);
  return descriptor_;
}

void MapPoint::updateNormalAndDepth() {
  Observations observations;
  std::shared_ptr<KeyFrame> reference;
  {
    std::lock_guard lock(features_mutex_);
    if (bad_ || observations_.empty() || !reference_keyframe_) return;
    observations = observations_;
    reference = reference_keyframe_;
  }
  const Eigen::Vector3d p = position();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const auto& [keyframe, index] : observations)
    normal += (p - keyframe->cameraCenter()).normalized();
  const auto reference_index = observations.find(reference);
  if (reference_index == observations.end()) return;
  const float distance = static_cast<float>((p - reference->cameraCenter()).norm());
  const int level = reference->keypoints[reference_index->second].octave;
  const auto& camera = *reference->camera;
  const float level_scale = camera.scale_factors[static_cast<std::size_t>(level)];
  std::lock_guard lock(position_mutex_);
  max_distance_ = distance * level_scale;
  min_distance_ = max_distance_ / camera.scale_factors.back();
  normal_ = normal / static_cast<double>(observations.size());
}

}  // namespace hgi::slam
