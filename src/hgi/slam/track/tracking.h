#pragma once
// Tracking (ORB-SLAM2's Tracking for a monocular camera), in the caller's thread: extracts ORB
// features, initialises the map, then per frame estimates the pose with the constant-velocity
// motion model (falling back to the reference keyframe, or relocalisation when lost), refines
// it against the local map and decides whether the frame becomes a keyframe.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/feature/orb_extractor.h"
#include "hgi/geometry/se3.h"
#include "hgi/slam/data/frame.h"
#include "hgi/slam/init/map_initializer.h"
#include "hgi/slam/slam_settings.h"
#include "hgi/slam/track/local_map.h"
#include "hgi/slam/track/relocalizer.h"
#include "hgi/util/timing_stats.h"

namespace hgi::slam {

class KeyFrame;
class LocalMapping;
class Map;
class PlaceRecognizer;

enum class TrackingState { kNotInitialized, kOk, kLost };
std::string ToString(TrackingState state);

/// What happened to one frame.
struct FrameRecord {
  std::uint64_t frame_id = 0;
  double timestamp = 0;
  TrackingState state = TrackingState::kNotInitialized;
  std::string method;        ///< initialisation, motion model, reference keyframe, relocalisation
  int inliers = 0;           ///< local-map inliers after pose optimisation
  int initial_matches = 0;   ///< matches of the first pose estimate (motion model, ...)
  int local_candidates = 0;  ///< local-map points predicted inside the frame
  int local_matches = 0;     ///< of them, matched by the projection search
  bool keyframe = false;
  bool relocalized = false;
  bool map_reset = false;
  int keypoints = 0;                  ///< extracted (the initial extractor's while initialising)
  double orb_ms = 0;                  ///< thread CPU time of ORB extraction
  double track_ms = 0;                ///< thread CPU time of the whole frame, extraction included
  std::string status;                 ///< initialiser status while not initialised
  std::optional<geometry::SE3> T_cw;  ///< as estimated at the time
};

/// A frame's pose relative to its reference keyframe (ORB-SLAM's mlRelativeFramePoses), so the
/// final trajectory follows later keyframe corrections.
struct RelativePose {
  std::uint64_t frame_id = 0;
  double timestamp = 0;
  /// The reference keyframe's id (Map::keyFramePose finds it, culled or not): an id rather than
  /// the keyframe, so that culled keyframes are freed.
  std::optional<std::uint64_t> reference;
  geometry::SE3 T_cr;
  bool lost = false;
};

class Tracking {
 public:
  Tracking(const geometry::PinholeCamera& camera, const SlamSettings& settings, Map& map,
           PlaceRecognizer& place, LocalMapping& mapping);

  FrameRecord track(const cv::Mat& gray, double timestamp);

  TrackingState state() const { return state_; }
  const std::vector<RelativePose>& relativePoses() const { return poses_; }
  /// Relocalisations accepted by the relocaliser (those lost at once in the local map and those
  /// withdrawn in their trial included).
  int relocalizations() const { return relocalizations_; }
  /// Every candidate tried for every lost frame (relocalisations.csv).
  const std::vector<RelocalizationAttempt>& relocalizationLog() const {
    return relocalization_log_;
  }
  /// Frames tracked in the trial of a relocalisation that was then withdrawn: lost after all.
  const std::vector<std::uint64_t>& withdrawnFrames() const { return withdrawn_frames_; }
  int resets() const { return resets_; }
  /// Called on a map reset once local mapping has dropped its queue and before the map is
  /// cleared (System: loop closing drops its queue and state there, as ORB-SLAM2's Reset).
  void setMapResetListener(std::function<void()> listener) {
    reset_listener_ = std::move(listener);
  }
  const TimingStats& trackTiming() const { return track_timing_; }
  const TimingStats& orbTiming() const { return orb_timing_; }
  const feature::OrbExtractor& extractor() const { return extractor_; }
  const std::shared_ptr<const CameraGeometry>& camera() const { return camera_; }

 private:
  /// Returns false when the map must be reset (lost too early).
  bool trackInitialized(Frame& frame, FrameRecord* record);
  void initialize(Frame& frame, FrameRecord* record);
  bool trackWithMotionModel(Frame& frame, int* matches);
  bool trackReferenceKeyFrame(Frame& frame, int* matches);
  bool trackLocalMap(Frame& frame, FrameRecord* record);
  bool needNewKeyFrame(const Frame& frame, int inliers) const;
  void createKeyFrame(Frame& frame);
  void updateLastFramePose();
  void replaceReplacedPointsOfLastFrame();
  void resetMap();
  /// Lost during a relocalisation's trial: its frames become lost frames.
  void withdrawRelocalization();
  /// Frames a relocalisation stays on trial, its own included.
  int trialFrames() const;

  SlamSettings settings_;
  feature::OrbExtractor extractor_;
  /// Extracts while the map is not initialised (OrbSettings::initial_feature_factor).
  feature::OrbExtractor initial_extractor_;
  std::shared_ptr<const CameraGeometry> camera_;
  Map& map_;
  PlaceRecognizer& place_;
  LocalMapping& mapping_;
  MapInitializer initializer_;
  Relocalizer relocalizer_;
  LocalMap local_map_;
  int max_frames_;

  TrackingState state_ = TrackingState::kNotInitialized;
  std::uint64_t next_frame_id_ = 0;
  Frame last_frame_;
  std::optional<geometry::SE3> velocity_;  ///< T_cl of the last step
  std::shared_ptr<KeyFrame> reference_keyframe_;
  std::shared_ptr<KeyFrame> last_keyframe_;
  std::uint64_t last_keyframe_frame_id_ = 0;
  std::uint64_t last_relocalization_frame_id_ = 0;
  bool keyframe_pending_ = false;  ///< a keyframe went to local mapping since the last frame
  std::vector<RelativePose> poses_;
  int relocalizations_ = 0, resets_ = 0;
  /// A relocalisation on trial (RelocalizationSettings::trial_frames).
  struct Trial {
    std::uint64_t frame_id = 0;  ///< the relocalised frame
    std::size_t attempt = 0;     ///< its row of relocalization_log_
    std::size_t first_pose = 0;  ///< its entry of poses_
  };
  std::optional<Trial> trial_;
  std::vector<RelocalizationAttempt> relocalization_log_;
  std::vector<std::uint64_t> withdrawn_frames_;
  std::function<void()> reset_listener_;
  TimingStats track_timing_, orb_timing_;
};

}  // namespace hgi::slam
