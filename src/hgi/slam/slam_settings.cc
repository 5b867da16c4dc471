#include "hgi/slam/slam_settings.h"

#include <algorithm>

#include "hgi/util/error.h"

namespace hgi::slam {

SlamSettings SlamSettings::FromSettings(const io::Settings& s) {
  SlamSettings o;
  o.orb = feature::OrbSettings::FromSettings(s);
  o.initializer = InitializerSettings::FromSettings(s);
  o.tracking = TrackingSettings::FromSettings(s);
  o.relocalization = RelocalizationSettings::FromSettings(s);
  o.mapping = MappingSettings::FromSettings(s);
  o.matcher = MatcherSettings::FromSettings(s);
  o.pose = PoseOptimizerSettings::FromSettings(s);
  o.bundle_adjustment = BundleAdjustmentSettings::FromSettings(s);
  o.place = DescriptorPlaceSettings::FromSettings(s);
  o.bow = BowPlaceSettings::FromSettings(s);
  o.loop_closing = LoopClosingSettings::FromSettings(s);
  o.hgi = HgiSlamSettings::FromSettings(s);
  o.fps = io::FpsFromSettings(s).value_or(0.0);
  o.image_upsample = s.getDouble("System.imageUpsample", o.image_upsample);
  if (o.image_upsample != 0 && o.image_upsample < 1)
    throw InputError(s.path(), "System.imageUpsample must be 0 (automatic) or a factor of at least 1");
  o.min_focal_length = s.getDouble("System.minFocalLength", o.min_focal_length);
  if (!(o.min_focal_length > 0))
    throw InputError(s.path(), "System.minFocalLength must be positive");
  o.max_image_upsample = s.getDouble("System.maxImageUpsample", o.max_image_upsample);
  if (o.max_image_upsample < 1)
    throw InputError(s.path(), "System.maxImageUpsample must be at least 1");
  return o;
}

double SlamSettings::upsampleFor(const geometry::PinholeCamera& camera) const {
  if (image_upsample >= 1) return image_upsample;
  return std::clamp(min_focal_length / std::min(camera.fx, camera.fy), 1.0, max_image_upsample);
}

SlamSettings SlamSettings::withSearchRadiiScaled(double factor) const {
  SlamSettings s = *this;
  const auto f = static_cast<float>(factor);
  s.tracking.motion_model_radius *= f;
  s.tracking.local_radius *= f;
  s.tracking.local_radius_after_relocalisation *= f;
  s.relocalization.wide_radius *= f;
  s.relocalization.narrow_radius *= f;
  s.mapping.fusion_radius *= f;
  s.loop_closing.sim3_search_radius *= f;
  s.loop_closing.projection_radius *= f;
  s.loop_closing.region_guided_radius *= f;
  s.loop_closing.fuse_radius *= f;
  s.loop_closing.covisible.radius *= f;
  return s;
}

}  // namespace hgi::slam
