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
#include <vector>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map_point.h"

namespace hgi::slam {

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
  std::uint64_t max_keyframe_id_ = 0;
  std::function<void(const std::shared_ptr<KeyFrame>&)> keyframe_erased_;
  std::atomic<std::uint64_t> next_keyframe_id_{0};
  std::atomic<std::uint64_t> next_point_id_{0};
};

}  // namespace hgi::slam
