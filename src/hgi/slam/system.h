#pragma once
// The SLAM system's facade (DESIGN.md Fig. 2): tracking in the caller's thread; local mapping,
// loop closing and the HGI loop thread each in their own thread (or everything in lockstep
// when `sequential`); the map and the place database. With an HGI thread, tracking hands it
// every frame and loop closing takes its candidates from it (ORB as the fallback).

#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/geometry/camera.h"
#include "hgi/slam/closing/loop_candidate_source.h"
#include "hgi/slam/hgi/hgi_loop_thread.h"
#include "hgi/slam/slam_settings.h"
#include "hgi/slam/track/tracking.h"

namespace hgi::slam {

class HgiLoopSource;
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
  /// go on to loop closing (in its own thread, or in lockstep when sequential). With an `hgi`
  /// thread (which needs a `loop_source`: the ORB fallback) every frame goes to it and loop
  /// closing's candidates come from it through an HgiLoopSource.
  System(const geometry::PinholeCamera& camera, const SlamSettings& settings,
         SystemOptions options = {}, std::unique_ptr<PlaceRecognizer> place = nullptr,
         std::unique_ptr<LoopCandidateSource> loop_source = nullptr,
         std::unique_ptr<HgiLoopThread> hgi = nullptr);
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
  /// Null without an HGI thread. Counts and reports are final after shutdown().
  const HgiLoopThread* hgiThread() const { return hgi_.get(); }
  const HgiLoopSource* hgiSource() const { return hgi_source_; }
  bool sequential() const { return options_.sequential; }
  /// The enlargement applied to every frame before tracking (SlamSettings::upsampleFor()).
  double upsample() const { return upsample_; }

 private:
  SystemOptions options_;
  double upsample_ = 1;  ///< SlamSettings::upsampleFor(camera)
  std::size_t frames_ = 0;  ///< frames given to track(): the input index the HGI triples use
  std::unique_ptr<PlaceRecognizer> place_;
  std::unique_ptr<Map> map_;
  std::unique_ptr<LocalMapping> mapping_;
  std::unique_ptr<Tracking> tracking_;
  std::unique_ptr<HgiLoopThread> hgi_;
  HgiLoopSource* hgi_source_ = nullptr;  ///< owned by loop closing
  std::unique_ptr<LoopClosing> loop_closing_;  ///< destroyed first: it uses all of the above
  bool shut_down_ = false;
};

}  // namespace hgi::slam
