#include "hgi/slam/data/keyframe.h"

#include <algorithm>
#include <utility>

#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/map.h"

namespace hgi::slam {

KeyFrame::KeyFrame(std::uint64_t keyframe_id, const Frame& frame)
    : id(keyframe_id),
      frame_id(frame.id),
      timestamp(frame.timestamp),
      camera(frame.camera),
      keypoints(frame.keypoints),
      descriptors(frame.descriptors.clone()),
      grid(frame.grid),
      place_(frame.place),
      map_points_(frame.map_points) {
  setPose(*frame.T_cw);
  // Outliers of the frame are not carried into the keyframe.
  for (std::size_t i = 0; i < map_points_.size(); ++i)
    if (frame.outliers[i]) map_points_[i].reset();
}

std::shared_ptr<const PlaceDescription> KeyFrame::place() const {
  std::lock_guard lock(place_mutex_);
  return place_;
}

void KeyFrame::setPlace(std::shared_ptr<const PlaceDescription> place) {
  std::lock_guard lock(place_mutex_);
  if (!place_) place_ = std::move(place);
}

geometry::SE3 KeyFrame::pose() const {
  std::lock_guard lock(pose_mutex_);
  return T_cw_;
}

geometry::SE3 KeyFrame::inversePose() const {
  std::lock_guard lock(pose_mutex_);
  return T_wc_;
}

Eigen::Vector3d KeyFrame::cameraCenter() const {
  std::lock_guard lock(pose_mutex_);
  return T_wc_.translation();
}

void KeyFrame::setPose(const geometry::SE3& T_cw) {
  std::lock_guard lock(pose_mutex_);
  T_cw_ = T_cw;
  T_wc_ = T_cw.inverse();
}

void KeyFrame::addMapPoint(const std::shared_ptr<MapPoint>& point, std::size_t index) {
  std::lock_guard lock(features_mutex_);
  map_points_[index] = point;
}

void KeyFrame::eraseMapPoint(std::size_t index) {
  std::lock_guard lock(features_mutex_);
  map_points_[index].reset();
}

void KeyFrame::eraseMapPoint(const std::shared_ptr<MapPoint>& point) {
  const int index = point->indexIn(shared_from_this());
  if (index >= 0) eraseMapPoint(static_cast<std::size_t>(index));
}

void KeyFrame::replaceMapPoint(std::size_t index, const std::shared_ptr<MapPoint>& point) {
  std::lock_guard lock(features_mutex_);
  map_points_[index] = point;
}

std::shared_ptr<MapPoint> KeyFrame::mapPoint(std::size_t index) const {
  std::lock_guard lock(features_mutex_);
  return map_points_[index];
}

std::vector<std::shared_ptr<MapPoint>> KeyFrame::mapPoints() const {
  std::lock_guard lock(features_mutex_);
  return map_points_;
}

int KeyFrame::trackedMapPoints(int min_observations) const {
  int n = 0;
  for (const auto& p : mapPoints())
    if (p && !p->isBad() && p->numObservations() >= min_observations) ++n;
  return n;
}

float KeyFrame::sceneMedianDepth(int q) const {
  const auto points = mapPoints();
  const geometry::SE3 T_cw = pose();
  const Eigen::Vector3d r_z = T_cw.rotationMatrix().row(2).transpose();
  const double t_z = T_cw.translation().z();
  std::vector<float> depths;
  depths.reserve(points.size());
  for (const auto& p : points)
    if (p) depths.push_back(static_cast<float>(r_z.dot(p->position()) + t_z));
  if (depths.empty()) return -1.0f;
  const auto k = static_cast<long>((depths.size() - 1) / static_cast<std::size_t>(q));
  std::nth_element(depths.begin(), depths.begin() + k, depths.end());
  return depths[static_cast<std::size_t>(k)];
}

void KeyFrame::addConnection(const std::shared_ptr<KeyFrame>& other, int weight) {
  std::lock_guard lock(connections_mutex_);
  if (bad_) return;
  auto it = connection_weights_.find(other);
  if (it != connection_weights_.end() && it->second == weight) return;
  connection_weights_[other] = weight;
  sortConnectionsLocked();
}

void KeyFrame::eraseConnection(const std::shared_ptr<KeyFrame>& other) {
  std::lock_guard lock(connections_mutex_);
  if (connection_weights_.erase(other) > 0) sortConnectionsLocked();
}

void KeyFrame::sortConnectionsLocked() {
  std::vector<std::pair<int, std::shared_ptr<KeyFrame>>> pairs;
  pairs.reserve(connection_weights_.size());
  for (const auto& [kf, w] : connection_weights_) pairs.emplace_back(w, kf);
  // Heaviest first; ties by id for reproducible order.
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second->id < b.second->id;
  });
  ordered_connections_.clear();
  ordered_weights_.clear();
  for (auto& [w, kf] : pairs) {
    ordered_weights_.push_back(w);
    ordered_connections_.push_back(std::move(kf));
  }
}

void KeyFrame::updateConnections(const CovisibilitySettings& settings) {
  std::map<std::shared_ptr<KeyFrame>, int, KeyFrameIdLess> counter;
  const auto self = shared_from_this();
  for (const auto& p : mapPoints()) {
    if (!p || p->isBad()) continue;
    for (const auto& [kf, index] : p->observations())
      if (kf->id != id) ++counter[kf];
  }
  if (counter.empty()) return;

  int max_weight = 0;
  std::shared_ptr<KeyFrame> max_keyframe;
  std::map<std::shared_ptr<KeyFrame>, int, KeyFrameIdLess> strong;
  for (const auto& [kf, w] : counter) {
    if (w > max_weight) {
      max_weight = w;
      max_keyframe = kf;
    }
    if (w >= settings.min_shared_points) {
      strong[kf] = w;
      kf->addConnection(self, w);
    }
  }
  // Without a strong edge, keep the single best one so the keyframe stays connected.
  if (strong.empty()) {
    strong[max_keyframe] = max_weight;
    max_keyframe->addConnection(self, max_weight);
  }
  std::shared_ptr<KeyFrame> new_parent;
  {
    std::lock_guard lock(connections_mutex_);
    if (bad_) return;
    connection_weights_ = std::move(strong);
    sortConnectionsLocked();
    if (first_connection_ && id != 0 && !ordered_connections_.empty()) {
      parent_ = ordered_connections_.front();
      new_parent = parent_;
      first_connection_ = false;
    }
  }
  if (new_parent) new_parent->addChild(self);
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::covisibles() const {
  std::lock_guard lock(connections_mutex_);
  return ordered_connections_;
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::bestCovisibles(std::size_t n) const {
  std::lock_guard lock(connections_mutex_);
  const std::size_t m = std::min(n, ordered_connections_.size());
  return {ordered_connections_.begin(), ordered_connections_.begin() + static_cast<long>(m)};
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::covisiblesWithWeight(int min_weight) const {
  std::lock_guard lock(connections_mutex_);
  std::vector<std::shared_ptr<KeyFrame>> out;
  for (std::size_t i = 0; i < ordered_connections_.size() && ordered_weights_[i] >= min_weight; ++i)
    out.push_back(ordered_connections_[i]);
  return out;
}

int KeyFrame::weight(const std::shared_ptr<KeyFrame>& other) const {
  std::lock_guard lock(connections_mutex_);
  const auto it = connection_weights_.find(other);
  return it == connection_weights_.end() ? 0 : it->second;
}

std::shared_ptr<KeyFrame> KeyFrame::parent() const {
  std::lock_guard lock(connections_mutex_);
  return parent_;
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::children() const {
  std::lock_guard lock(connections_mutex_);
  std::vector<std::shared_ptr<KeyFrame>> out;
  for (const auto& [child_id, weak] : children_)
    if (auto child = weak.lock()) out.push_back(std::move(child));
  return out;
}

void KeyFrame::addChild(const std::shared_ptr<KeyFrame>& child) {
  std::lock_guard lock(connections_mutex_);
  children_[child->id] = child;
}

void KeyFrame::eraseChild(const std::shared_ptr<KeyFrame>& child) {
  std::lock_guard lock(connections_mutex_);
  children_.erase(child->id);
}

void KeyFrame::changeParent(const std::shared_ptr<KeyFrame>& parent) {
  {
    std::lock_guard lock(connections_mutex_);
    parent_ = parent;
  }
  parent->addChild(shared_from_this());
}

void KeyFrame::addLoopEdge(const std::shared_ptr<KeyFrame>& other) {
  std::lock_guard lock(connections_mutex_);
  not_erase_ = true;
  loop_edges_.insert(other);
}

std::vector<std::shared_ptr<KeyFrame>> KeyFrame::loopEdges() const {
  std::lock_guard lock(connections_mutex_);
  return {loop_edges_.begin(), loop_edges_.end()};
}

void KeyFrame::setNotErase() {
  std::lock_guard lock(connections_mutex_);
  not_erase_ = true;
}

void KeyFrame::setErase(Map& map) {
  bool erase_now = false;
  {
    std::lock_guard lock(connections_mutex_);
    if (loop_edges_.empty()) not_erase_ = false;
    erase_now = to_be_erased_ && !not_erase_;
  }
  if (erase_now) setBad(map);
}

void KeyFrame::setBad(Map& map) {
  const auto self = shared_from_this();
  std::vector<std::shared_ptr<KeyFrame>> connected;
  {
    std::lock_guard lock(connections_mutex_);
    if (id == 0 || bad_) return;
    if (not_erase_) {
      to_be_erased_ = true;
      return;
    }
    for (const auto& [kf, w] : connection_weights_) connected.push_back(kf);
  }
  for (const auto& kf : connected) kf->eraseConnection(self);
  std::vector<std::shared_ptr<MapPoint>> points;
  {
    std::lock_guard lock(features_mutex_);
    points.swap(map_points_);
    map_points_.assign(keypoints.size(), nullptr);
  }
  for (const auto& p : points)
    if (p) p->eraseObservation(self, map);

  // Hand each child to the candidate parent (this one's parent, or an already re-parented
  // sibling) it shares most points with, as ORB-SLAM2 does.
  std::shared_ptr<KeyFrame> parent;
  std::vector<std::shared_ptr<KeyFrame>> children;
  {
    std::lock_guard lock(connections_mutex_);
    connection_weights_.clear();
    ordered_connections_.clear();
    ordered_weights_.clear();
    parent = parent_;
    for (const auto& [child_id, weak] : children_)
      if (auto child = weak.lock()) children.push_back(std::move(child));
    children_.clear();
  }
  if (parent) {
    std::set<std::shared_ptr<KeyFrame>, KeyFrameIdLess> candidates{parent};
    while (!children.empty()) {
      int best_weight = -1;
      std::size_t best_child = 0;
      std::shared_ptr<KeyFrame> best_parent;
      for (std::size_t c = 0; c < children.size(); ++c) {
        if (children[c]->isBad()) continue;
        for (const auto& kf : children[c]->covisibles()) {
          if (!candidates.count(kf)) continue;
          const int w = children[c]->weight(kf);
          if (w > best_weight) {
            best_weight = w;
            best_child = c;
            best_parent = kf;
          }
        }
      }
      if (!best_parent) break;
      children[best_child]->changeParent(best_parent);
      candidates.insert(children[best_child]);
      children.erase(children.begin() + static_cast<long>(best_child));
    }
    for (const auto& child : children) child->changeParent(parent);
    parent->eraseChild(self);
  }
  const geometry::SE3 T_cp = parent ? pose() * parent->inversePose() : geometry::SE3();
  {
    std::lock_guard lock(connections_mutex_);
    T_cp_ = T_cp;
    bad_ = true;
  }
  map.recordCulled(
      id, parent ? CulledKeyFrame{parent->id, T_cp} : CulledKeyFrame{std::nullopt, pose()});
  map.eraseKeyFrame(self);
}

bool KeyFrame::isBad() const {
  std::lock_guard lock(connections_mutex_);
  return bad_;
}

geometry::SE3 KeyFrame::poseRelativeToParent() const {
  std::lock_guard lock(connections_mutex_);
  return T_cp_;
}

void KeyFrame::releaseLinks() {
  {
    std::lock_guard lock(features_mutex_);
    map_points_.assign(keypoints.size(), nullptr);
  }
  std::lock_guard lock(connections_mutex_);
  connection_weights_.clear();
  ordered_connections_.clear();
  ordered_weights_.clear();
  loop_edges_.clear();
  children_.clear();
  // The parent link is kept: trajectories of culled keyframes are chained through it, and it
  // points towards the root, so it forms no cycle.
}

}  // namespace hgi::slam
