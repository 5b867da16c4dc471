#pragma once
// A 3-D landmark: world position, the keyframes observing it (and at which keypoint), its
// most distinctive descriptor, mean viewing direction and the distance range over which the
// ORB pyramid can detect it. Thread-safe: position and observations have their own mutexes.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include <Eigen/Core>

#include "hgi/slam/data/camera_geometry.h"
#include "hgi/slam/data/descriptor.h"

namespace hgi::slam {

class KeyFrame;
class Map;

/// Orders keyframes by id so that iteration (and so every result) is reproducible.
struct KeyFrameIdLess {
  bool operator()(const std::shared_ptr<KeyFrame>& a, const std::shared_ptr<KeyFrame>& b) const;
};
using Observations = std::map<std::shared_ptr<KeyFrame>, std::size_t, KeyFrameIdLess>;

class MapPoint {
 public:
  MapPoint(std::uint64_t id, const Eigen::Vector3d& position,
           const std::shared_ptr<KeyFrame>& reference_keyframe);

  const std::uint64_t id;
  const std::uint64_t first_keyframe_id;  ///< id of the keyframe that created it
  const std::uint64_t first_frame_id;

  Eigen::Vector3d position() const;
  void setPosition(const Eigen::Vector3d& position);
  Eigen::Vector3d normal() const;
  float minDistance() const;
  float maxDistance() const;
  /// Pyramid level at which a camera at `distance` would detect the point.
  int predictLevel(float distance, const CameraGeometry& camera) const;

  /// What the frustum test needs, read under one lock (tracking tests every local-map point
  /// each frame): position, normal, the widened detection range of minDistance() and
  /// maxDistance(), and the level the point would be seen at from `distance`.
  struct ViewGeometry {
    Eigen::Vector3d position, normal;
    float min_distance = 0, max_distance = 0;
    float level_max_distance = 0;  ///< unwidened, for CameraGeometry::predictLevel
  };
  ViewGeometry viewGeometry() const;

  void addObservation(const std::shared_ptr<KeyFrame>& keyframe, std::size_t index);
  /// Removes the observation; a point left with fewer than two observations is erased.
  void eraseObservation(const std::shared_ptr<KeyFrame>& keyframe, Map& map);
  Observations observations() const;
  /// Calls f(keyframe, index) for each observation under the point's lock, without the copy
  /// observations() makes (tracking visits every matched point's observations each frame);
  /// f must not call back into this point.
  template <class F>
  void forEachObservation(F&& f) const {
    std::lock_guard lock(features_mutex_);
    for (const auto& [keyframe, index] : observations_) f(keyframe, index);
  }
  int numObservations() const;
  /// Keypoint index in `keyframe`, or -1.
  int indexIn(const std::shared_ptr<KeyFrame>& keyframe) const;
  bool isInKeyFrame(const std::shared_ptr<KeyFrame>& keyframe) const;
  std::shared_ptr<KeyFrame> referenceKeyFrame() const;

  /// Removes the point from every observing keyframe and from the map.
  void setBad(Map& map);
  bool isBad() const;
  /// Hands the observations over to `other` (duplicate fusion) and marks this point bad.
  void replace(const std::shared_ptr<MapPoint>& other, Map& map);
  std::shared_ptr<MapPoint> replacement() const;
  /// Breaks every shared_ptr link to keyframes and points (map teardown).
  void releaseLinks();

  /// Visible: inside a tracked frame's frustum; found: matched there.
  void increaseVisible(int n = 1);
  void increaseFound(int n = 1);
  float foundRatio() const;
  int visibleCount() const;
  int foundCount() const;

  /// Picks, among the observations' descriptors, the one with the least median distance to
  /// the others.
  void computeDistinctiveDescriptor();
  Descriptor descriptor() const;
  /// Mean viewing direction and depth limits from the observations and the reference
  /// keyframe's pyramid level.
  void updateNormalAndDepth();

  // Scratch marks, each written by one thread only (named after it).
  std::uint64_t track_reference_for_frame = 0;    ///< tracking: in the local map of this frame
  std::uint64_t track_last_seen_frame = 0;        ///< tracking: matched in this frame
  std::uint64_t ba_local_for_keyframe = 0;        ///< local mapping: in this local BA
  std::uint64_t fuse_candidate_for_keyframe = 0;  ///< local mapping: fusion candidate

 private:
  mutable std::mutex position_mutex_;
  Eigen::Vector3d position_;
  Eigen::Vector3d normal_ = Eigen::Vector3d::Zero();
  float min_distance_ = 0, max_distance_ = 0;

  mutable std::mutex features_mutex_;
  Observations observations_;
  Descriptor descriptor_{};
  std::shared_ptr<KeyFrame> reference_keyframe_;
  std::shared_ptr<MapPoint> replaced_by_;
  // Written under features_mutex_, read without it: tracking asks isBad() of every local-map
  // point each frame, and a flag read under a lock is no fresher once the lock is released.
  std::atomic<bool> bad_{false};
  // Statistics only (ORB-SLAM2's found ratio), counted without a lock for the same reason.
  std::atomic<int> visible_{1}, found_{1};
};

}  // namespace hgi::slam
