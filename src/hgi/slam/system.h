#pragma once
// The SLAM system's facade: tracking in the caller's thread, local mapping in its own thread
// (or everything in lockstep when `sequential`), the map and the place database. Later stages
// (loop closing, HGI loop candidates) attach here.

#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/geometry/camera.h"
#include "hgi/slam/closing/loop_candidate_source.h"
#include "hgi/slam/slam_settings.h"
#include "hgi/slam/track/tracking.h"

namespace hgi::slam {

class LocalMapping;
class LoopClosing;
class Map;
class PlaceRecognizer;

struct SystemOptions {
  /// Every stage runs in the caller's thread, one after the other: reproducible runs.
  bool sequential = false;
  /// Frames come from a live camera: tracking never waits for local mapping, which skips
  /// work when it falls behind (ORB-SLAM2's behaviour). Off for recordings.
  bool live = false;
};

struct TrajectoryPoint {
  std::uint64_t frame_id = 0;
  double timestamp = 0;
  geometry::SE3 T_wc;
  bool lost = false;  ///< tracking was lost: the pose repeats the last relative pose
};

class System {
 public:
  /// `place` defaults to the exhaustive descriptor stand-in. With a `loop_source` keyframes
  /// go on to loop closing (in its own thread, or in lockstep when sequential).
  System(const geometry::PinholeCamera& camera, const SlamSettings& settings,
         SystemOptions options = {}, std::unique_ptr<PlaceRecognizer> place = nullptr,
         std::unique_ptr<LoopCandidateSource> loop_source = nullptr);
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  /// Tracks one gray image (distorted, as recorded).
  FrameRecord track(const cv::Mat& gray, double timestamp);
  /// Lets local mapping finish its queue and stops the threads. Idempotent.
  void shutdown();

  /// Every frame since initialisation, posed through its reference keyframe's final pose.
  std::vector<TrajectoryPoint> frameTrajectory() const;
  std::vector<TrajectoryPoint> keyFrameTrajectory() const;

  Map& map() { return *map_; }
  const Map& map() const { return *map_; }
  Tracking& tracking() { return *tracking_; }
  const Tracking& tracking() const { return *tracking_; }
  const LocalMapping& localMapping() const { return *mapping_; }
  LocalMapping& localMapping() { return *mapping_; }
  const PlaceRecognizer& place() const { return *place_; }
  /// Null without a loop candidate source.
  const LoopClosing* loopClosing() const { return loop_closing_.get(); }
  LoopClosing* loopClosing() { return loop_closing_.get(); }
  bool sequential() const { return options_.sequential; }

 private:
  SystemOptions options_;
  int upsample_ = 1;  ///< SlamSettings::image_upsample
  std::unique_ptr<PlaceRecognizer> place_;
  std::unique_ptr<Map> map_;
  std::unique_ptr<LocalMapping> mapping_;
  std::unique_ptr<Tracking> tracking_;
  std::unique_ptr<LoopClosing> loop_closing_;  ///< destroyed first: it uses all of the above
  bool shut_down_ = false;
};

}  // namespace hgi::slam
