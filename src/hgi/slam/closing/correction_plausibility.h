#pragma once
// Bounds on what a loop's correction may do to the query keyframe, given the path travelled
// since the matched keyframe. Drift, the only thing a true loop corrects, is small in rotation
// and grows with the path in translation; a place that only looks the same (the renders'
// repeated facades and textures) is elsewhere and faces elsewhere. Ours, not ORB-SLAM2's.

#include "hgi/geometry/se3.h"
#include "hgi/slam/closing/closing_settings.h"

namespace hgi::slam {

struct CorrectionPlausibility {
  double moved = 0;         ///< how far the correction moves the query's camera centre
  double rotation_deg = 0;  ///< the rotation the correction applies to the query
  bool translation_plausible = true;  ///< moved <= max_correction_per_travel * travel
  bool rotation_plausible = true;     ///< rotation_deg <= max_correction_rotation_deg
  bool plausible() const { return translation_plausible && rotation_plausible; }
};

/// T_cw: the query keyframe's pose now; corrected_T_cw: its pose after the loop's correction;
/// travel: the keyframe path from the matched keyframe to the query (map units).
CorrectionPlausibility CheckCorrection(const geometry::SE3& T_cw,
                                       const geometry::SE3& corrected_T_cw, double travel,
                                       const LoopClosingSettings& settings);

}  // namespace hgi::slam
