#include "hgi/slam/track/tracking_settings.h"

namespace hgi::slam {

TrackingSettings TrackingSettings::FromSettings(const io::Settings& s) {
  TrackingSettings o;
  o.min_frames = s.getInt("Tracking.minFrames", o.min_frames);
  o.max_frames = s.getInt("Tracking.maxFrames", o.max_frames);
  o.max_local_keyframes = s.getInt("Tracking.maxLocalKeyFrames", o.max_local_keyframes);
  o.keyframe_reference_ratio = static_cast<float>(
      s.getDouble("Tracking.keyFrameReferenceRatio", o.keyframe_reference_ratio));
  o.motion_model_radius =
      static_cast<float>(s.getDouble("Tracking.motionModelRadius", o.motion_model_radius));
  o.local_radius = static_cast<float>(s.getDouble("Tracking.localRadius", o.local_radius));
  o.reset_max_keyframes = s.getInt("Tracking.resetMaxKeyFrames", o.reset_max_keyframes);
  return o;
}

RelocalizationSettings RelocalizationSettings::FromSettings(const io::Settings& s) {
  RelocalizationSettings o;
  o.pnp_iterations = s.getInt("Relocalization.pnpIterations", o.pnp_iterations);
  o.pnp_reprojection_error =
      s.getDouble("Relocalization.pnpReprojectionError", o.pnp_reprojection_error);
  o.target_inliers = s.getInt("Relocalization.targetInliers", o.target_inliers);
  o.pnp_min_inliers = s.getInt("Relocalization.pnpMinInliers", o.pnp_min_inliers);
  o.pnp_min_inlier_ratio =
      static_cast<float>(s.getDouble("Relocalization.pnpMinInlierRatio", o.pnp_min_inlier_ratio));
  o.trial_frames = s.getInt("Relocalization.trialFrames", o.trial_frames);
  return o;
}

}  // namespace hgi::slam
