#pragma once
// Settings for tests whose bounds were measured on frames as they come (ORB-SLAM2's way).

#include "hgi/slam/slam_settings.h"

namespace hgi::slam::testing {

/// The defaults with System.imageUpsample 1 instead of the automatic enlargement: the test
/// cameras' short focal lengths would enlarge every frame 1.5-2x (slower tests, other maps);
/// the enlargement has its own tests (SlamSettings.*, Factors/UpsampledSystem).
inline SlamSettings FramesAsTheyAre() {
  SlamSettings s;
  s.image_upsample = 1;
  return s;
}

}  // namespace hgi::slam::testing
