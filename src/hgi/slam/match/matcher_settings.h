#pragma once
// Descriptor distance thresholds and window sizes of ORB matching; defaults are ORB-SLAM2's.

#include "hgi/io/settings.h"

namespace hgi::slam {

struct MatcherSettings {
  int th_high = 100;                  ///< ORBmatcher::TH_HIGH: loose matches (projection searches)
  int th_low = 50;                    ///< ORBmatcher::TH_LOW: strict matches (BoW, triangulation)
  int histogram_bins = 30;            ///< ORBmatcher::HISTO_LENGTH: rotation consistency bins
  float secondary_peak_ratio = 0.1f;  ///< ComputeThreeMaxima: minor bins kept above this
  /// SearchByProjection (local map): window radius when the viewing angle is close to the
  /// mean one (cos > narrow_view_cos) and otherwise (RadiusByViewingCos: 2.5, 4.0, 0.998).
  float narrow_view_radius = 2.5f;
  float wide_view_radius = 4.0f;
  float narrow_view_cos = 0.998f;
  /// Chi-square bound (2 dof, 95%) on keypoint-projection distance when fusing (5.99).
  float fuse_chi2 = 5.99f;
  /// Chi-square bound (1 dof, 95%) on the distance to the epipolar line (3.84).
  float epipolar_chi2 = 3.84f;
  /// Triangulation candidates closer than sqrt(this * scale) pixels to the epipole are
  /// skipped: their depth is ill-conditioned (ORB-SLAM2's SearchForTriangulation: 100).
  float epipole_min_distance2 = 100.0f;
  /// Fused points must be seen within this angle of their mean direction (cos 0.5 = 60 deg).
  float fuse_min_view_cos = 0.5f;

  static MatcherSettings FromSettings(const io::Settings& s);
};

}  // namespace hgi::slam
