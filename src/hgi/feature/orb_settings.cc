#include "hgi/feature/orb_settings.h"

#include <cmath>

#include "hgi/util/error.h"

namespace hgi::feature {

OrbSettings OrbSettings::FromSettings(const io::Settings& s) {
  OrbSettings o;
  o.num_features = s.getInt("ORBextractor.nFeatures", o.num_features);
  o.scale_factor = s.getDouble("ORBextractor.scaleFactor", o.scale_factor);
  o.num_levels = s.getInt("ORBextractor.nLevels", o.num_levels);
  o.initial_fast_threshold = s.getInt("ORBextractor.iniThFAST", o.initial_fast_threshold);
  o.min_fast_threshold = s.getInt("ORBextractor.minThFAST", o.min_fast_threshold);
  o.initial_feature_factor =
      s.getDouble("ORBextractor.initialFeatureFactor", o.initial_feature_factor);
  o.position_noise = s.getDouble("ORBextractor.positionNoise", o.position_noise);
  const std::string sub_pixel = s.getString("ORBextractor.subPixel", ToString(o.sub_pixel.score));
  const auto score = ParseSubPixelScore(sub_pixel);
  if (!score)
    throw InputError(s.path(), "ORBextractor.subPixel '" + sub_pixel + "' is not none, fast or harris");
  o.sub_pixel.score = *score;
  o.sub_pixel.climb_steps = s.getInt("ORBextractor.subPixelClimb", o.sub_pixel.climb_steps);
  if (o.sub_pixel.climb_steps < 0)
    throw InputError(s.path(), "ORBextractor.subPixelClimb must be >= 0");
  if (o.num_features <= 0) throw InputError(s.path(), "ORBextractor.nFeatures must be positive");
  if (!(o.initial_feature_factor >= 1))
    throw InputError(s.path(), "ORBextractor.initialFeatureFactor must be at least 1");
  if (o.position_noise < 0) throw InputError(s.path(), "ORBextractor.positionNoise must be >= 0");
  if (o.scale_factor <= 1.0) throw InputError(s.path(), "ORBextractor.scaleFactor must be above 1");
  if (o.num_levels <= 0) throw InputError(s.path(), "ORBextractor.nLevels must be positive");
  if (o.min_fast_threshold <= 0 || o.initial_fast_threshold < o.min_fast_threshold)
    throw InputError(s.path(), "ORBextractor FAST thresholds must satisfy 0 < minThFAST <= iniThFAST");
  return o;
}

OrbSettings OrbSettings::initialExtractorSettings() const {
  OrbSettings o = *this;
  o.num_features = static_cast<int>(std::lround(num_features * initial_feature_factor));
  return o;
}

}  // namespace hgi::feature
