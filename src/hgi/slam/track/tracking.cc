#include "hgi/slam/track/tracking.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/mapping/local_mapping.h"
#include "hgi/slam/match/orb_matcher.h"
#include "hgi/slam/optimize/pose_optimizer.h"
#include "hgi/slam/place/place_recognizer.h"
#include "hgi/util/thread_cpu_timer.h"

namespace hgi::slam {

namespace {

/// ORB-SLAM2 uses 30 keyframe-decision frames when the camera rate is unknown.
constexpr int kDefaultMaxFrames = 30;
/// Nearest-neighbour ratio of the motion-model search (ORBmatcher matcher(0.9, true)).
constexpr float kMotionModelNnRatio = 0.9f;

// Drops the outliers of a pose optimisation; returns matches to points seen by keyframes.
int DiscardOutliers(Frame& frame) {
  int map_matches = 0;
  for (std::size_t i = 0; i < frame.map_points.size(); ++i) {
    if (!frame.map_points[i]) continue;
    if (frame.outliers[i]) {
      frame.map_points[i].reset();
      frame.outliers[i] = false;
    } else if (frame.map_points[i]->numObservations() > 0) {
      ++map_matches;
    }
  }
  return map_matches;
}

}  // namespace

std::string ToString(TrackingState state) {
  switch (state) {
    case TrackingState::kNotInitialized:
      return "NOT_INITIALIZED";
    case TrackingState::kOk:
      return "OK";
    case TrackingState::kLost:
      return "LOST";
  }
  return "UNKNOWN";
}

Tracking::Tracking(const geometry::PinholeCamera& camera, const SlamSettings& settings, Map& map,
                   PlaceRecognizer& place, LocalMapping& mapping)
    : settings_(settings),
      extractor_(settings.orb),
      initial_extractor_(settings.orb.initialExtractorSettings()),
      camera_(CameraGeometry::Create(camera, extractor_)),
      map_(map),
      place_(place),
      mapping_(mapping),
      initializer_(settings.initializer, settings.matcher, settings.bundle_adjustment),
      relocalizer_(settings.relocalization, settings.matcher, settings.pose) {
  if (settings.tracking.max_frames > 0)
    max_frames_ = settings.tracking.max_frames;
  else if (settings.fps > 0)
    max_frames_ = static_cast<int>(std::lround(settings.fps));
  else
    max_frames_ = kDefaultMaxFrames;
}

FrameRecord Tracking::track(const cv::Mat& gray, double timestamp) {
  ThreadCpuTimer total;
  FrameRecord record;
  record.frame_id = next_frame_id_;
  record.timestamp = timestamp;
  ThreadCpuTimer orb_timer;
  // Only the feature count differs, so frames of either extractor share one camera geometry.
  const feature::OrbExtractor& extractor =
      state_ == TrackingState::kNotInitialized ? initial_extractor_ : extractor_;
  feature::OrbFeatures features = extractor.extract(gray);
  record.orb_ms = orb_timer.elapsedMs();
  record.keypoints = static_cast<int>(features.keypoints.size());
  Frame frame(next_frame_id_++, timestamp, std::move(features), camera_);

  // Recordings: the frame after a keyframe waits until local mapping has finished it, so every
  // keyframe decision sees the map it would see in sequential mode. Extraction above overlaps
  // the mapping; the wait happens before the map lock, which local mapping needs.
  if (!settings_.tracking.live && keyframe_pending_) {
    mapping_.waitUntilIdle();
    keyframe_pending_ = false;
  }
  bool reset = false;
  {
    std::lock_guard lock(map_.update_mutex);
    if (state_ == TrackingState::kNotInitialized)
      initialize(frame, &record);
    else
      reset = !trackInitialized(frame, &record);
  }
  if (reset) {
    resetMap();
    record.map_reset = true;
    record.state = TrackingState::kNotInitialized;
  }
  record.track_ms = total.elapsedMs();
  track_timing_.add(record.track_ms);
  orb_timing_.add(record.orb_ms);
  return record;
}

void Tracking::initialize(Frame& frame, FrameRecord* record) {
  InitializationOutcome outcome = initializer_.process(frame, map_, place_);
  record->status = outcome.status;
  record->state = TrackingState::kNotInitialized;
  if (!outcome.initialized) return;

  mapping_.insertKeyFrame(outcome.first);
  mapping_.insertKeyFrame(outcome.second);
  keyframe_pending_ = true;
  local_map_.set({outcome.second, outcome.first}, map_.mapPoints());
  reference_keyframe_ = outcome.second;
  last_keyframe_ = outcome.second;
  last_keyframe_frame_id_ = frame.id;
  velocity_.reset();
  state_ = TrackingState::kOk;
  // The reference frame is tracked in hindsight: it is the first keyframe.
  poses_.push_back({outcome.first->frame_id, outcome.first->timestamp, outcome.first->id,
                    geometry::SE3(), false});
  poses_.push_back({frame.id, frame.timestamp, outcome.second->id, geometry::SE3(), false});
  record->state = TrackingState::kOk;
  record->method = "initialization";
  record->keyframe = true;
  record->inliers = frame.trackedCount();
  record->T_cw = frame.T_cw;
  last_frame_ = std::move(frame);
}

bool Tracking::trackInitialized(Frame& frame, FrameRecord* record) {
  bool ok = false;
  if (state_ == TrackingState::kOk) {
    replaceReplacedPointsOfLastFrame();
    const bool just_relocalized =
        frame.id <
        last_relocalization_frame_id_ +
            static_cast<std::uint64_t>(settings_.tracking.frames_with_relocalisation_radius);
    if (!velocity_ || just_relocalized) {
      record->method = "reference keyframe";
      ok = trackReferenceKeyFrame(frame, &record->initial_matches);
    } else {
      record->method = "motion model";
      ok = trackWithMotionModel(frame, &record->initial_matches);
      if (!ok) {
        record->method = "reference keyframe";
        ok = trackReferenceKeyFrame(frame, &record->initial_matches);
      }
    }
  } else {
    record->method = "relocalisation";
    RelocalizationOutcome outcome = relocalizer_.relocalize(frame, place_);
    ok = outcome.success;
    relocalization_log_.insert(relocalization_log_.end(), outcome.attempts.begin(),
                               outcome.attempts.end());
    if (ok) {
      last_relocalization_frame_id_ = frame.id;
      ++relocalizations_;
      record->relocalized = true;
      // A map of at most mMaxFrames keyframes needs new keyframes at once (ORB-SLAM2 blocks
      // none there), so a trial, which blocks them, applies to larger maps only.
      if (map_.numKeyFrames() > static_cast<std::size_t>(max_frames_))
        trial_ = Trial{frame.id, relocalization_log_.size() - 1, poses_.size()};
      else
        relocalization_log_.back().outcome = "trusted";
    }
  }
  frame.reference_keyframe = reference_keyframe_;

  if (ok) ok = trackLocalMap(frame, record);
  const int inliers = record->inliers;
  state_ = ok ? TrackingState::kOk : TrackingState::kLost;
  record->state = state_;
  if (record->relocalized) relocalization_log_.back().local_map_inliers = inliers;
  if (record->relocalized && !ok) relocalization_log_.back().outcome = "lost_in_local_map";
  if (trial_) {
    RelocalizationAttempt& attempt = relocalization_log_[trial_->attempt];
    if (!ok && record->relocalized) {
      attempt.outcome = "lost_in_local_map";
      trial_.reset();
    } else if (!ok) {
      withdrawRelocalization();
    } else if (frame.id + 1 >= trial_->frame_id + static_cast<std::uint64_t>(trialFrames())) {
      attempt.outcome = "trusted";
      trial_.reset();
    }
  }

  if (ok) {
    velocity_ =
        last_frame_.T_cw ? std::optional(*frame.T_cw * last_frame_.T_cw->inverse()) : std::nullopt;
    if (needNewKeyFrame(frame, inliers)) {
      createKeyFrame(frame);
      record->keyframe = true;
    }
    DiscardOutliers(frame);
    record->T_cw = frame.T_cw;
  } else {
    velocity_.reset();
    if (map_.numKeyFrames() <= static_cast<std::size_t>(settings_.tracking.reset_max_keyframes))
      return false;
  }
  if (!frame.reference_keyframe) frame.reference_keyframe = reference_keyframe_;

  if (ok && frame.reference_keyframe) {
    poses_.push_back({frame.id, frame.timestamp, frame.reference_keyframe->id,
                      *frame.T_cw * frame.reference_keyframe->inversePose(), false});
  } else if (!poses_.empty()) {
    RelativePose lost = poses_.back();
    lost.frame_id = frame.id;
    lost.timestamp = frame.timestamp;
    lost.lost = true;
    poses_.push_back(lost);
  }
  last_frame_ = std::move(frame);
  return true;
}

void Tracking::replaceReplacedPointsOfLastFrame() {
  for (auto& point : last_frame_.map_points) {
    if (!point) continue;
    if (auto replacement = point->replacement()) point = std::move(replacement);
  }
}

void Tracking::updateLastFramePose() {
  // Local BA may have moved the reference keyframe since the last frame was tracked.
  if (poses_.empty() || poses_.back().frame_id != last_frame_.id || !poses_.back().reference)
    return;
  const RelativePose& last = poses_.back();
  const auto reference = map_.keyFrame(*last.reference);
  if (!reference || reference->isBad()) return;
  last_frame_.T_cw = last.T_cr * reference->pose();
}

bool Tracking::trackReferenceKeyFrame(Frame& frame, int* matches_out) {
  if (!reference_keyframe_ || !last_frame_.T_cw) return false;
  place_.describe(frame);
  frame.clearMatches();
  const int matches = place_.matchKeyFrame(*reference_keyframe_, frame,
                                           settings_.tracking.reference_nn_ratio, true);
  *matches_out = matches;
  if (matches < settings_.tracking.reference_min_matches) {
    frame.clearMatches();
    return false;
  }
  frame.T_cw = last_frame_.T_cw;
  OptimizePose(frame, settings_.pose);
  return DiscardOutliers(frame) >= settings_.tracking.min_map_matches;
}

bool Tracking::trackWithMotionModel(Frame& frame, int* matches_out) {
  updateLastFramePose();
  if (!last_frame_.T_cw) return false;
  const OrbMatcher matcher(kMotionModelNnRatio, true, settings_.matcher);
  frame.T_cw = *velocity_ * *last_frame_.T_cw;
  frame.clearMatches();
  const float radius = settings_.tracking.motion_model_radius;
  int matches = matcher.searchLastFrame(frame, last_frame_, radius);
  if (matches < settings_.tracking.motion_model_min_matches) {
    frame.clearMatches();
    matches = matcher.searchLastFrame(frame, last_frame_, 2 * radius);
  }
  *matches_out = matches;
  if (matches < settings_.tracking.motion_model_min_matches) return false;
  OptimizePose(frame, settings_.pose);
  return DiscardOutliers(frame) >= settings_.tracking.min_map_matches;
}

bool Tracking::trackLocalMap(Frame& frame, FrameRecord* record) {
  int* inliers = &record->inliers;
  if (auto reference = local_map_.update(frame, settings_.tracking)) {
    reference_keyframe_ = reference;
    frame.reference_keyframe = reference;
  }
  const auto candidates = local_map_.pointsInView(frame, settings_.tracking.frustum_min_view_cos);
  const bool just_relocalized =
      frame.id <
      last_relocalization_frame_id_ +
          static_cast<std::uint64_t>(settings_.tracking.frames_with_relocalisation_radius);
  record->local_candidates = static_cast<int>(candidates.size());
  if (!candidates.empty()) {
    const OrbMatcher matcher(settings_.tracking.local_nn_ratio, false, settings_.matcher);
    record->local_matches = matcher.searchLocalPoints(
        frame, candidates,
        just_relocalized ? settings_.tracking.local_radius_after_relocalisation
                         : settings_.tracking.local_radius);
  }
  OptimizePose(frame, settings_.pose);
  *inliers = 0;
  for (std::size_t i = 0; i < frame.map_points.size(); ++i) {
    const auto& point = frame.map_points[i];
    if (!point || frame.outliers[i]) continue;
    point->increaseFound();
    if (point->numObservations() > 0) ++*inliers;
  }
  const bool recently_relocalized =
      frame.id < last_relocalization_frame_id_ + static_cast<std::uint64_t>(max_frames_);
  if (recently_relocalized && *inliers < settings_.tracking.local_min_inliers_after_relocalisation)
    return false;
  return *inliers >= settings_.tracking.local_min_inliers;
}

int Tracking::trialFrames() const {
  const int trial = settings_.relocalization.trial_frames;
  return trial < 0 ? max_frames_ : std::max(trial, 1);  // 1: trusted on its own frame
}

void Tracking::withdrawRelocalization() {
  relocalization_log_[trial_->attempt].outcome = "withdrawn";
  // The trial's frames repeat the last pose before the relocalisation, as lost frames do.
  const std::size_t first = trial_->first_pose;
  for (std::size_t k = first; k < poses_.size(); ++k) {
    withdrawn_frames_.push_back(poses_[k].frame_id);
    if (first == 0) {
      poses_[k].lost = true;
      continue;
    }
    RelativePose lost = poses_[first - 1];
    lost.frame_id = poses_[k].frame_id;
    lost.timestamp = poses_[k].timestamp;
    lost.lost = true;
    poses_[k] = lost;
  }
  trial_.reset();
}

bool Tracking::needNewKeyFrame(const Frame& frame, int inliers) const {
  if (trial_) return false;  // nothing reaches the map before the relocalisation is trusted
  const auto keyframes = static_cast<int>(map_.numKeyFrames());
  const auto max_frames = static_cast<std::uint64_t>(max_frames_);
  if (frame.id < last_relocalization_frame_id_ + max_frames && keyframes > max_frames_)
    return false;
  if (!reference_keyframe_) return false;
  const int min_observations = keyframes <= 2 ? 2 : settings_.tracking.keyframe_min_observations;
  const int reference_matches = reference_keyframe_->trackedMapPoints(min_observations);
  const bool mapping_idle = mapping_.acceptsKeyFrames();
  // Live input needs an idle local mapping; recordings always have one (see track()).
  const bool mapping_ready = mapping_idle || !settings_.tracking.live;
  const bool waited_max = frame.id >= last_keyframe_frame_id_ + max_frames;
  const bool waited_min_and_ready =
      frame.id >=
          last_keyframe_frame_id_ + static_cast<std::uint64_t>(settings_.tracking.min_frames) &&
      mapping_ready;
  const bool tracking_weak = inliers < settings_.tracking.keyframe_reference_ratio *
                                           static_cast<float>(reference_matches) &&
                             inliers > settings_.tracking.keyframe_min_inliers;
  if (!(waited_max || waited_min_and_ready) || !tracking_weak) return false;
  if (mapping_idle || !settings_.tracking.live) return true;
  mapping_.interruptBA();
  return false;
}

void Tracking::createKeyFrame(Frame& frame) {
  auto keyframe = std::make_shared<KeyFrame>(map_.newKeyFrameId(), frame);
  if (!mapping_.insertKeyFrame(keyframe)) return;
  keyframe_pending_ = true;
  reference_keyframe_ = keyframe;
  frame.reference_keyframe = keyframe;
  last_keyframe_ = keyframe;
  last_keyframe_frame_id_ = frame.id;
}

void Tracking::resetMap() {
  mapping_.reset();
  if (reset_listener_) reset_listener_();
  map_.clear();
  place_.clear();
  initializer_.reset();
  local_map_.clear();
  state_ = TrackingState::kNotInitialized;
  last_frame_ = Frame();
  velocity_.reset();
  reference_keyframe_.reset();
  last_keyframe_.reset();
  last_keyframe_frame_id_ = 0;
  last_relocalization_frame_id_ = 0;
  trial_.reset();
  poses_.clear();
  keyframe_pending_ = false;
  ++resets_;
}

}  // namespace hgi::slam
