#pragma once
// Local mapping (ORB-SLAM2's LocalMapping): for each new keyframe, adds its observations and
// covisibility links, culls recently created points that fail to be re-found, triangulates new
// points with its neighbours, fuses duplicates, runs local bundle adjustment and culls
// redundant keyframes. Runs in its own thread, fed by a bounded queue, or in lockstep in the
// caller's thread (sequential mode).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <thread>

#include "hgi/slam/mapping/mapping_settings.h"
#include "hgi/slam/match/matcher_settings.h"
#include "hgi/slam/optimize/optimizer_settings.h"
#include "hgi/util/bounded_queue.h"
#include "hgi/util/timing_stats.h"

namespace hgi::slam {

class KeyFrame;
class Map;
class MapPoint;
class PlaceRecognizer;

class LocalMapping {
 public:
  LocalMapping(MappingSettings settings, MatcherSettings matcher, BundleAdjustmentSettings ba,
               Map& map, PlaceRecognizer& place);
  ~LocalMapping();
  LocalMapping(const LocalMapping&) = delete;
  LocalMapping& operator=(const LocalMapping&) = delete;

  void startThread();
  /// Processes what is queued, then ends the thread.
  void stopThread();
  bool threaded() const { return thread_.joinable(); }

  /// Queues a keyframe (never blocks); false when the queue is full.
  bool insertKeyFrame(const std::shared_ptr<KeyFrame>& keyframe);
  /// Every inserted keyframe processed: tracking may insert a keyframe now.
  bool acceptsKeyFrames() const;
  /// Blocks the caller until every inserted keyframe has been processed.
  void waitUntilIdle();
  /// Asks a running local bundle adjustment to stop early.
  void interruptBA() { abort_ba_ = true; }
  std::size_t queued() const { return queue_.size(); }

  /// Holds local mapping between keyframes while the lock lives (loop correction): waits for
  /// the keyframe in progress, and no other starts until the lock is released.
  std::unique_lock<std::mutex> pause() { return std::unique_lock(work_mutex_); }
  /// Called with every keyframe finished (and not culled), e.g. to hand it to loop closing.
  void setKeyFrameListener(std::function<void(const std::shared_ptr<KeyFrame>&)> listener) {
    listener_ = std::move(listener);
  }

  /// Sequential mode: processes every queued keyframe in the caller's thread.
  void processQueued();
  /// Forgets queued keyframes and recent points; waits for the thread to do it.
  void reset();

  /// CPU time per processed keyframe (ms) and counters.
  const TimingStats& timing() const { return timing_; }
  const TimingStats& bundleAdjustmentTiming() const { return ba_timing_; }
  int keyframesCulled() const { return keyframes_culled_; }
  int pointsCreated() const { return points_created_; }

 private:
  void run();
  void process(const std::shared_ptr<KeyFrame>& keyframe);
  void processNewKeyFrame(const std::shared_ptr<KeyFrame>& keyframe);
  void cullRecentPoints(const std::shared_ptr<KeyFrame>& keyframe);
  void createNewMapPoints(const std::shared_ptr<KeyFrame>& keyframe);
  void searchInNeighbors(const std::shared_ptr<KeyFrame>& keyframe);
  void cullKeyFrames(const std::shared_ptr<KeyFrame>& keyframe);
  void clearState();
  void markFinished();

  MappingSettings settings_;
  MatcherSettings matcher_;
  BundleAdjustmentSettings ba_;
  Map& map_;
  PlaceRecognizer& place_;

  /// Queued keyframes; a null entry asks the thread to reset.
  BoundedQueue<std::shared_ptr<KeyFrame>> queue_;
  std::thread thread_;
  mutable std::mutex progress_mutex_;
  std::condition_variable progress_cv_;
  std::uint64_t inserted_ = 0, finished_ = 0;  ///< keyframes handed in and processed
  bool thread_running_ = false;
  std::atomic<bool> abort_ba_{false};
  std::list<std::shared_ptr<MapPoint>> recent_points_;  ///< mapping thread only
  std::mutex work_mutex_;  ///< held while a keyframe is processed (see pause())
  std::function<void(const std::shared_ptr<KeyFrame>&)> listener_;

  std::mutex reset_mutex_;
  std::condition_variable reset_done_;
  bool reset_pending_ = false;

  TimingStats timing_, ba_timing_;
  std::atomic<int> keyframes_culled_{0}, points_created_{0};
};

}  // namespace hgi::slam
