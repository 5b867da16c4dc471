#pragma once
// A keyframe: a frame kept in the map. Its features are immutable; the pose, the map point
// matches and the graph links (covisibility, spanning tree, loop edges) are guarded by their
// own mutexes so that tracking, local mapping and loop closing may share it.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/geometry/se3.h"
#include "hgi/slam/data/camera_geometry.h"
#include "hgi/slam/data/feature_grid.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/place/place_description.h"

namespace hgi::slam {

class Frame;
class Map;

struct CovisibilitySettings {
  /// Shared map points for a covisibility edge (ORB-SLAM2's UpdateConnections th = 15).
  int min_shared_points = 15;
};

class KeyFrame : public std::enable_shared_from_this<KeyFrame> {
 public:
  KeyFrame(std::uint64_t id, const Frame& frame);

  const std::uint64_t id;
  const std::uint64_t frame_id;
  const double timestamp;
  const std::shared_ptr<const CameraGeometry> camera;
  const std::vector<cv::KeyPoint> keypoints;  ///< undistorted
  const cv::Mat descriptors;
  const FeatureGrid grid;

  std::size_t size() const { return keypoints.size(); }
  const std::uint8_t* descriptor(std::size_t i) const {
    return descriptors.ptr<std::uint8_t>(static_cast<int>(i));
  }
  std::vector<std::size_t> featuresInArea(float x, float y, float radius) const {
    return grid.featuresInArea(keypoints, x, y, radius, *camera);
  }

  // Place description (bag of words), set once by whoever computes it first.
  std::shared_ptr<const PlaceDescription> place() const;
  void setPlace(std::shared_ptr<const PlaceDescription> place);

  // Pose.
  geometry::SE3 pose() const;         ///< T_cw
  geometry::SE3 inversePose() const;  ///< T_wc
  Eigen::Vector3d cameraCenter() const;
  void setPose(const geometry::SE3& T_cw);

  // Map point matches, one slot per keypoint.
  void addMapPoint(const std::shared_ptr<MapPoint>& point, std::size_t index);
  void eraseMapPoint(std::size_t index);
  void eraseMapPoint(const std::shared_ptr<MapPoint>& point);
  void replaceMapPoint(std::size_t index, const std::shared_ptr<MapPoint>& point);
  std::shared_ptr<MapPoint> mapPoint(std::size_t index) const;
  std::vector<std::shared_ptr<MapPoint>> mapPoints() const;
  /// Calls f(point) for each slot (null where unmatched) under the keyframe's lock, without
  /// the copy mapPoints() makes (tracking gathers the local map's points every frame); f must
  /// not call back into this keyframe or lock a map point.
  template <class F>
  void forEachMapPoint(F&& f) const {
    std::lock_guard lock(features_mutex_);
    for (const auto& point : map_points_) f(point);
  }
  /// Good map points observed by at least `min_observations` keyframes.
  int trackedMapPoints(int min_observations) const;
  /// Depth below which a fraction q of the points lie (q = 2: the median).
  float sceneMedianDepth(int q) const;

  // Covisibility graph.
  void addConnection(const std::shared_ptr<KeyFrame>& other, int weight);
  void eraseConnection(const std::shared_ptr<KeyFrame>& other);
  /// Recounts shared map points with every other keyframe and rebuilds the edges; links the
  /// keyframe into the spanning tree on its first call.
  void updateConnections(const CovisibilitySettings& settings = {});
  std::vector<std::shared_ptr<KeyFrame>> covisibles() const;  ///< by weight, descending
  std::vector<std::shared_ptr<KeyFrame>> bestCovisibles(std::size_t n) const;
  std::vector<std::shared_ptr<KeyFrame>> covisiblesWithWeight(int min_weight) const;
  int weight(const std::shared_ptr<KeyFrame>& other) const;

  // Spanning tree and loop edges.
  std::shared_ptr<KeyFrame> parent() const;
  std::vector<std::shared_ptr<KeyFrame>> children() const;
  void addChild(const std::shared_ptr<KeyFrame>& child);
  void eraseChild(const std::shared_ptr<KeyFrame>& child);
  void changeParent(const std::shared_ptr<KeyFrame>& parent);
  void addLoopEdge(const std::shared_ptr<KeyFrame>& other);
  std::vector<std::shared_ptr<KeyFrame>> loopEdges() const;

  // Life cycle. A keyframe protected by setNotErase (loop closing at work) is culled only
  // when the protection is lifted.
  void setNotErase();
  void setErase(Map& map);
  /// Unlinks the keyframe from the graph, its points and the map; the spanning tree children
  /// are handed to other parents. The first keyframe is never culled.
  void setBad(Map& map);
  bool isBad() const;
  /// T_cp: pose relative to the spanning-tree parent, kept when the keyframe is culled.
  geometry::SE3 poseRelativeToParent() const;
  /// Breaks every shared_ptr link to other keyframes and points (map teardown).
  void releaseLinks();

  // Scratch marks, each written by one thread only (named after it).
  std::uint64_t track_reference_for_frame = 0;  ///< tracking: local keyframe of this frame
  std::uint64_t reloc_query_frame = 0;          ///< tracking: relocalisation candidate
  std::uint64_t ba_local_for_keyframe = 0;      ///< local mapping: local BA member
  std::uint64_t ba_fixed_for_keyframe = 0;      ///< local mapping: fixed in local BA
  std::uint64_t fuse_target_for_keyframe = 0;   ///< local mapping: fusion target

 private:
  void sortConnectionsLocked();

  mutable std::mutex place_mutex_;
  std::shared_ptr<const PlaceDescription> place_;

  mutable std::mutex pose_mutex_;
  geometry::SE3 T_cw_, T_wc_;

  mutable std::mutex features_mutex_;
  std::vector<std::shared_ptr<MapPoint>> map_points_;

  mutable std::mutex connections_mutex_;
  std::map<std::shared_ptr<KeyFrame>, int, KeyFrameIdLess> connection_weights_;
  std::vector<std::shared_ptr<KeyFrame>> ordered_connections_;
  std::vector<int> ordered_weights_;
  bool first_connection_ = true;
  std::shared_ptr<KeyFrame> parent_;
  std::map<std::uint64_t, std::weak_ptr<KeyFrame>> children_;
  std::set<std::shared_ptr<KeyFrame>, KeyFrameIdLess> loop_edges_;
  bool not_erase_ = false, to_be_erased_ = false, bad_ = false;
  geometry::SE3 T_cp_;
};

}  // namespace hgi::slam
