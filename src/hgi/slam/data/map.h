#pragma once
// The map: every keyframe and map point, by id. Containers have their own mutex; `update_mutex`
// is the coarse lock that keeps tracking from reading a map that local mapping (or, later,
// loop closing) is changing in several steps (bundle adjustment results, culling, fusion).

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <vector>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map_point.h"

namespace hgi::slam {

/// What a culled keyframe leaves behind: its spanning-tree parent and its pose relative to it
/// at the culling, so the frames it was the reference of keep their poses. ORB-SLAM2 keeps the
/// whole keyframe for that (features, descriptors, bag of words: about 230 KB at 2000
/// features); this is 64 bytes, and the keyframe itself is freed.
struct CulledKeyFrame {
  std::optional<std::uint64_t> parent_id;  ///< none: culled without a parent
  geometry::SE3 T_cp;                      ///< T_cw itself when there is no parent
};

class Map {
 public:
  Map() = default;
  ~Map();
  Map(const Map&) = delete;
  Map& operator=(const Map&) = delete;

  std::uint64_t newKeyFrameId() { return next_keyframe_id_++; }
  std::uint64_t newMapPointId() { return next_point_id_++; }

  void addKeyFrame(const std::shared_ptr<KeyFrame>& keyframe);
  void eraseKeyFrame(const std::shared_ptr<KeyFrame>& keyframe);
  void addMapPoint(const std::shared_ptr<MapPoint>& point);
  void eraseMapPoint(std::uint64_t point_id);

  /// Records a keyframe culled with `parent_id` as its parent (KeyFrame::setBadFlag).
  void recordCulled(std::uint64_t id, const CulledKeyFrame& culled);
  /// A keyframe of the map by id; null when culled or unknown.
  std::shared_ptr<KeyFrame> keyFrame(std::uint64_t id) const;
  /// T_cw of keyframe `id`, in the map or culled (reached through the parents it was culled
  /// with, as ORB-SLAM2 walks a bad keyframe's parents); nothing when the map never had it.
  std::optional<geometry::SE3> keyFramePose(std::uint64_t id) const;

  /// Snapshots in id order.
  std::vector<std::shared_ptr<KeyFrame>> keyFrames() const;
  std::vector<std::shared_ptr<MapPoint>> mapPoints() const;
  std::size_t numKeyFrames() const;
  std::size_t numMapPoints() const;
  std::uint64_t maxKeyFrameId() const;

  /// Called for every keyframe leaving the map (so the place database can forget it).
  void setKeyFrameErasedListener(std::function<void(const std::shared_ptr<KeyFrame>&)> listener);

  /// Removes everything and breaks the keyframe/point reference cycles.
  void clear();

  std::mutex update_mutex;

 private:
  mutable std::mutex mutex_;
  std::map<std::uint64_t, std::shared_ptr<KeyFrame>> keyframes_;
  std::map<std::uint64_t, std::shared_ptr<MapPoint>> points_;
  std::unordered_map<std::uint64_t, CulledKeyFrame> culled_;
  std::uint64_t max_keyframe_id_ = 0;
  std::function<void(const std::shared_ptr<KeyFrame>&)> keyframe_erased_;
  std::atomic<std::uint64_t> next_keyframe_id_{0};
  std::atomic<std::uint64_t> next_point_id_{0};
};

}  // namespace hgi::slam
