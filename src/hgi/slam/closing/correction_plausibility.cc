#include "hgi/slam/closing/correction_plausibility.h"

#include <cmath>

namespace hgi::slam {

CorrectionPlausibility CheckCorrection(const geometry::SE3& T_cw,
                                       const geometry::SE3& corrected_T_cw, double travel,
                                       const LoopClosingSettings& settings) {
  CorrectionPlausibility c;
  c.moved = (corrected_T_cw.inverse().translation() - T_cw.inverse().translation()).norm();
  c.rotation_deg = (corrected_T_cw * T_cw.inverse()).rotationAngle() * 180.0 / M_PI;
  c.translation_plausible = !(settings.max_correction_per_travel > 0 &&
                              c.moved > settings.max_correction_per_travel * travel);
  c.rotation_plausible = !(settings.max_correction_rotation_deg > 0 &&
                           c.rotation_deg > settings.max_correction_rotation_deg);
  return c;
}

}  // namespace hgi::slam
