#pragma once
// Every setting of the SLAM backbone, one typed struct per concern with ORB-SLAM2's defaults
// in code; read from a settings file with ORB-SLAM2's keys and our own dotted ones.

#include "hgi/feature/orb_settings.h"
#include "hgi/geometry/camera.h"
#include "hgi/io/settings.h"
#include "hgi/slam/closing/closing_settings.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/hgi/hgi_settings.h"
#include "hgi/slam/init/initializer_settings.h"
#include "hgi/slam/mapping/mapping_settings.h"
#include "hgi/slam/match/matcher_settings.h"
#include "hgi/slam/optimize/optimizer_settings.h"
#include "hgi/slam/place/bow_place_recognizer.h"
#include "hgi/slam/place/descriptor_place_recognizer.h"
#include "hgi/slam/track/tracking_settings.h"

namespace hgi::slam {

struct SlamSettings {
  feature::OrbSettings orb;
  InitializerSettings initializer;
  TrackingSettings tracking;
  RelocalizationSettings relocalization;
  MappingSettings mapping;
  MatcherSettings matcher;
  PoseOptimizerSettings pose;
  BundleAdjustmentSettings bundle_adjustment;
  DescriptorPlaceSettings place;
  BowPlaceSettings bow;
  LoopClosingSettings loop_closing;
  HgiSlamSettings hgi;  ///< the HGI loop thread and its candidates (HGI.thread.*, HGI.source.*)
  double fps = 0;  ///< Camera.fps; 0 = unknown
  /// Frames are enlarged by this factor (bilinear, pixel centres kept) before feature
  /// extraction, the camera with them; poses are unchanged. FAST positions are whole pixels
  /// of each pyramid level, and on cameras of short focal length (the half-resolution KITTI
  /// renders, fx 354 px) that quantisation alone makes the map's scale shrink; the ATE falls
  /// about as 1/factor^2 and the extraction cost grows as factor^2 (docs/SLAM.md, "Scale
  /// drift"). System.imageUpsample: 0 = automatic (upsampleFor()), the default: on the
  /// training renders it lowers the ATE both without loop closing (2.59% -> 1.22%) and with
  /// loops closed (0.34% -> 0.20%, 0.12% -> 0.04%, 0.45% -> 0.15%; docs/SLAM.md); it leaves
  /// cameras of 530 px and longer focal length (full-resolution KITTI, TUM) as they are.
  /// 1 = off, as ORB-SLAM2.
  double image_upsample = 0;
  /// System.minFocalLength, px: the automatic factor (System.imageUpsample: 0) enlarges frames
  /// whose camera has a shorter focal length up to this one. 530 px = 1.5 x the
  /// half-resolution KITTI renders' 354 px, the factor chosen on a training render's
  /// ATE-against-factor curve (docs/SLAM.md); full-resolution KITTI (707 px) and TUM
  /// (517-535 px) stay as they are, EuRoC (458 px) gets 1.16.
  double min_focal_length = 530;
  /// System.maxImageUpsample: the automatic factor's ceiling. 2 is the largest factor measured
  /// (docs/SLAM.md); the extraction costs 4 times more there.
  double max_image_upsample = 2;
  /// The enlargement for frames of this camera: image_upsample when set, else
  /// min_focal_length / min(fx, fy) clamped to [1, max_image_upsample].
  double upsampleFor(const geometry::PinholeCamera& camera) const;
  /// These settings with every search window given in pixels (tracking, relocalisation, loop
  /// verification and fusion) multiplied by factor: the windows bound the error of a predicted
  /// position, an angle, which spans factor times more pixels of frames enlarged by factor.
  /// Without it, enlarged frames lose track in fast turns (docs/SLAM.md, "Scale drift").
  SlamSettings withSearchRadiiScaled(double factor) const;

  static SlamSettings FromSettings(const io::Settings& s);
};

}  // namespace hgi::slam
