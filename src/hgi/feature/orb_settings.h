#pragma once
// ORB extractor settings under ORB-SLAM2's keys; defaults are ORB-SLAM2's, except the sub-pixel
// keypoint positions (ours, ORBextractor.subPixel).

#include "hgi/feature/orb_subpixel.h"
#include "hgi/io/settings.h"

namespace hgi::feature {

struct OrbSettings {
  int num_features = 2000;     ///< ORBextractor.nFeatures (ORB-SLAM2 KITTI: 2000)
  double scale_factor = 1.2;   ///< ORBextractor.scaleFactor
  int num_levels = 8;          ///< ORBextractor.nLevels
  int initial_fast_threshold = 20;  ///< ORBextractor.iniThFAST
  int min_fast_threshold = 7;       ///< ORBextractor.minThFAST
  /// While a monocular map is not initialised, frames are extracted with this many times the
  /// features (ORB-SLAM2's Tracking: mpIniORBextractor = new ORBextractor(2*nFeatures, ...),
  /// used in GrabImageMonocular while NOT_INITIALIZED or NO_IMAGES_YET; ORB-SLAM2 has no key).
  /// ORBextractor.initialFeatureFactor (ours); 1 = the tracking extractor throughout.
  double initial_feature_factor = 2.0;
  /// Diagnostic only: Gaussian noise of this sigma (level-0 pixels, times the level's scale)
  /// added to every keypoint position, from a fixed seed; measures how the map's scale
  /// depends on keypoint noise (docs/SLAM.md). ORBextractor.positionNoise; 0 = none.
  double position_noise = 0.0;
  /// Sub-pixel keypoint positions from the vertex of a corner score around each kept corner
  /// (orb_subpixel.h). ORBextractor.subPixel: none (default, ORB-SLAM2's whole
  /// pixels), fast or harris; ORBextractor.subPixelClimb: SubPixelSettings::climb_steps.
  SubPixelSettings sub_pixel;

  static OrbSettings FromSettings(const io::Settings& s);
  /// The settings of the initial extractor: num_features times initial_feature_factor.
  OrbSettings initialExtractorSettings() const;
};

}  // namespace hgi::feature
