#include "hgi/slam/track/local_map.h"

#include <algorithm>
#include <unordered_map>

#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map_point.h"

namespace hgi::slam {

void LocalMap::clear() {
  keyframes_.clear();
  points_.clear();
}

void LocalMap::set(std::vector<std::shared_ptr<KeyFrame>> keyframes,
                   std::vector<std::shared_ptr<MapPoint>> points) {
  keyframes_ = std::move(keyframes);
  points_ = std::move(points);
}

std::shared_ptr<KeyFrame> LocalMap::update(Frame& frame, const TrackingSettings& settings) {
  // Keyframes observing the frame's points, with how many of them each sees; counted by
  // address, then ordered by id so that runs are reproducible.
  std::unordered_map<const KeyFrame*, int> votes;
  std::vector<std::shared_ptr<KeyFrame>> voters;
  for (std::size_t i = 0; i < frame.map_points.size(); ++i) {
    auto& point = frame.map_points[i];
    if (!point) continue;
    if (point->isBad()) {
      point.reset();
      continue;
    }
    point->forEachObservation([&](const std::shared_ptr<KeyFrame>& kf, std::size_t) {
      if (votes[kf.get()]++ == 0) voters.push_back(kf);
    });
  }
  if (voters.empty()) return nullptr;
  std::sort(voters.begin(), voters.end(), KeyFrameIdLess{});

  const std::uint64_t tag = frame.id + 1;  // marks are 0 when unset
  keyframes_.clear();
  int max_votes = 0;
  std::shared_ptr<KeyFrame> reference;
  for (const auto& kf : voters) {
    if (kf->isBad()) continue;
    const int count = votes[kf.get()];
    if (count > max_votes) {
      max_votes = count;
      reference = kf;
    }
    keyframes_.push_back(kf);
    kf->track_reference_for_frame = tag;
  }
  // Widen by one neighbour, one child and the parent of each (ORB-SLAM2's scheme).
  const auto add = [&](const std::shared_ptr<KeyFrame>& kf) {
    if (!kf || kf->isBad() || kf->track_reference_for_frame == tag) return false;
    kf->track_reference_for_frame = tag;
    keyframes_.push_back(kf);
    return true;
  };
  const std::size_t direct = keyframes_.size();
  for (std::size_t k = 0; k < direct; ++k) {
    if (keyframes_.size() >= static_cast<std::size_t>(settings.max_local_keyframes)) break;
    const auto kf = keyframes_[k];
    for (const auto& n : kf->bestCovisibles(static_cast<std::size_t>(settings.local_neighbours)))
      if (add(n)) break;
    for (const auto& child : kf->children())
      if (add(child)) break;
    add(kf->parent());
  }

  points_.clear();
  for (const auto& kf : keyframes_) {
    kf->forEachMapPoint([&](const std::shared_ptr<MapPoint>& point) {
      if (!point || point->track_reference_for_frame == tag) return;
      point->track_reference_for_frame = tag;
      points_.push_back(point);
    });
  }
  // Outside the keyframes' locks: isBad takes the point's.
  points_.erase(std::remove_if(points_.begin(), points_.end(),
                               [](const auto& point) { return point->isBad(); }),
                points_.end());
  return reference;
}

std::vector<ProjectedPoint> LocalMap::pointsInView(Frame& frame, float min_view_cos) const {
  const CameraGeometry& camera = *frame.camera;
  const Eigen::Matrix3d R_cw = frame.T_cw->rotationMatrix();
  const Eigen::Vector3d t_cw = frame.T_cw->translation();
  const Eigen::Vector3d center = frame.cameraCenter();
  // Points already matched are not searched again.
  const std::uint64_t seen = frame.id + 1;
  for (const auto& point : frame.map_points) {
    if (!point || point->isBad()) continue;
    point->increaseVisible();
    point->track_last_seen_frame = seen;
  }
  std::vector<ProjectedPoint> out;
  for (const auto& point : points_) {
    if (point->track_last_seen_frame == seen || point->isBad()) continue;
    const MapPoint::ViewGeometry view = point->viewGeometry();
    const Eigen::Vector3d p_c = R_cw * view.position + t_cw;
    if (p_c.z() <= 0) continue;
    const Eigen::Vector2d uv = camera.project(p_c);
    const auto u = static_cast<float>(uv.x()), v = static_cast<float>(uv.y());
    if (!camera.inImage(u, v)) continue;
    const Eigen::Vector3d ray = view.position - center;
    const auto distance = static_cast<float>(ray.norm());
    if (distance < view.min_distance || distance > view.max_distance) continue;
    const auto view_cos = static_cast<float>(ray.dot(view.normal) / distance);
    if (view_cos < min_view_cos) continue;
    point->increaseVisible();
    out.push_back({point, u, v, camera.predictLevel(distance, view.level_max_distance), view_cos});
  }
  return out;
}

}  // namespace hgi::slam
