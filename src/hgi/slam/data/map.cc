#include "hgi/slam/data/map.h"

#include <algorithm>
#include <utility>

namespace hgi::slam {

Map::~Map() { clear(); }

void Map::addKeyFrame(const std::shared_ptr<KeyFrame>& keyframe) {
  std::lock_guard lock(mutex_);
  keyframes_[keyframe->id] = keyframe;
  max_keyframe_id_ = std::max(max_keyframe_id_, keyframe->id);
}

void Map::eraseKeyFrame(const std::shared_ptr<KeyFrame>& keyframe) {
  std::function<void(const std::shared_ptr<KeyFrame>&)> listener;
  {
    std::lock_guard lock(mutex_);
    if (keyframes_.erase(keyframe->id) == 0) return;
    listener = keyframe_erased_;
  }
  if (listener) listener(keyframe);
}

void Map::recordCulled(std::uint64_t id, const CulledKeyFrame& culled) {
  std::lock_guard lock(mutex_);
  culled_[id] = culled;
}

std::shared_ptr<KeyFrame> Map::keyFrame(std::uint64_t id) const {
  std::lock_guard lock(mutex_);
  const auto it = keyframes_.find(id);
  return it == keyframes_.end() ? nullptr : it->second;
}

std::optional<geometry::SE3> Map::keyFramePose(std::uint64_t id) const {
  geometry::SE3 T_chain;  // T_{culled, ancestor}, composed down the chain
  std::shared_ptr<KeyFrame> kf;
  {
    std::lock_guard lock(mutex_);
    for (;;) {
      const auto it = keyframes_.find(id);
      if (it != keyframes_.end()) {
        kf = it->second;
        break;
      }
      const auto c = culled_.find(id);
      if (c == culled_.end()) return std::nullopt;
      T_chain = T_chain * c->second.T_cp;
      if (!c->second.parent_id) return T_chain;  // culled without a parent: its own pose
      id = *c->second.parent_id;
    }
  }
  return T_chain * kf->pose();
}

void Map::addMapPoint(const std::shared_ptr<MapPoint>& point) {
  std::lock_guard lock(mutex_);
  points_[point->id] = point;
}

void Map::eraseMapPoint(std::uint64_t point_id) {
  std::lock_guard lock(mutex_);
  points_.erase(point_id);
}

std::vector<std::shared_ptr<KeyFrame>> Map::keyFrames() const {
  std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<KeyFrame>> out;
  out.reserve(keyframes_.size());
  for (const auto& [id, kf] : keyframes_) out.push_back(kf);
  return out;
}

std::vector<std::shared_ptr<MapPoint>> Map::mapPoints() const {
  std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<MapPoint>> out;
  out.reserve(points_.size());
  for (const auto& [id, p] : points_) out.push_back(p);
  return out;
}

std::size_t Map::numKeyFrames() const {
  std::lock_guard lock(mutex_);
  return keyframes_.size();
}

std::size_t Map::numMapPoints() const {
  std::lock_guard lock(mutex_);
  return points_.size();
}

std::uint64_t Map::maxKeyFrameId() const {
  std::lock_guard lock(mutex_);
  return max_keyframe_id_;
}

void Map::setKeyFrameErasedListener(
    std::function<void(const std::shared_ptr<KeyFrame>&)> listener) {
  std::lock_guard lock(mutex_);
  keyframe_erased_ = std::move(listener);
}

void Map::clear() {
  std::map<std::uint64_t, std::shared_ptr<KeyFrame>> keyframes;
  std::map<std::uint64_t, std::shared_ptr<MapPoint>> points;
  {
    std::lock_guard lock(mutex_);
    keyframes.swap(keyframes_);
    points.swap(points_);
    culled_.clear();
    max_keyframe_id_ = 0;
  }
  for (auto& [id, kf] : keyframes) kf->releaseLinks();
  for (auto& [id, p] : points) p->releaseLinks();
}

}  // namespace hgi::slam
