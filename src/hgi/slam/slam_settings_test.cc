#include "hgi/slam/slam_settings.h"

#include <gtest/gtest.h>

#include <string>

#include "hgi/util/error.h"

namespace hgi::slam {
namespace {

geometry::PinholeCamera CameraWithFocalLength(double f) {
  geometry::PinholeCamera c;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = f;
  c.cx = 319.5;
  c.cy = 239.5;
  return c;
}

TEST(SlamSettings, AutomaticUpsampleBringsShortFocalLengthsToTheMinimum) {
  SlamSettings s;
  s.image_upsample = 0;  // automatic: minFocalLength 530 px, at most 2x
  EXPECT_NEAR(s.upsampleFor(CameraWithFocalLength(353.5)), 1.499, 1e-3);  // half-res KITTI
  EXPECT_NEAR(s.upsampleFor(CameraWithFocalLength(458.7)), 1.155, 1e-3);  // EuRoC
  EXPECT_EQ(s.upsampleFor(CameraWithFocalLength(707.1)), 1.0);            // full-res KITTI
  EXPECT_EQ(s.upsampleFor(CameraWithFocalLength(160.0)), 2.0);            // capped
}

TEST(SlamSettings, ExplicitUpsampleWinsOverTheAutomaticOne) {
  const auto s =
      SlamSettings::FromSettings(io::Settings::FromString("%YAML:1.0\nSystem.imageUpsample: 1\n"));
  EXPECT_EQ(s.upsampleFor(CameraWithFocalLength(353.5)), 1.0);  // ORB-SLAM2's behaviour
  EXPECT_NEAR(SlamSettings{}.upsampleFor(CameraWithFocalLength(353.5)), 1.499,
              1e-3);  // the default: automatic
  const auto t = SlamSettings::FromSettings(
      io::Settings::FromString("%YAML:1.0\nSystem.imageUpsample: 0\nSystem.minFocalLength: 707.0\n"
                               "System.maxImageUpsample: 3.0\n"));
  EXPECT_NEAR(t.upsampleFor(CameraWithFocalLength(235.7)), 3.0, 1e-3);
}

TEST(SlamSettings, InvalidUpsampleSettingsAreInputErrors) {
  for (const char* yaml :
       {"%YAML:1.0\nSystem.imageUpsample: 0.5\n", "%YAML:1.0\nSystem.minFocalLength: 0\n",
        "%YAML:1.0\nSystem.maxImageUpsample: 0.9\n"})
    EXPECT_THROW(SlamSettings::FromSettings(io::Settings::FromString(yaml)), InputError) << yaml;
}

TEST(SlamSettings, SearchWindowsGrowWithTheEnlargement) {
  const SlamSettings s;
  const SlamSettings t = s.withSearchRadiiScaled(1.5);
  EXPECT_FLOAT_EQ(t.tracking.motion_model_radius, 1.5f * s.tracking.motion_model_radius);
  EXPECT_FLOAT_EQ(t.tracking.local_radius, 1.5f * s.tracking.local_radius);
  EXPECT_FLOAT_EQ(t.relocalization.wide_radius, 1.5f * s.relocalization.wide_radius);
  EXPECT_FLOAT_EQ(t.mapping.fusion_radius, 1.5f * s.mapping.fusion_radius);
  EXPECT_FLOAT_EQ(t.loop_closing.projection_radius, 1.5f * s.loop_closing.projection_radius);
  EXPECT_FLOAT_EQ(t.loop_closing.fuse_radius, 1.5f * s.loop_closing.fuse_radius);
  EXPECT_FLOAT_EQ(t.loop_closing.covisible.radius, 1.5f * s.loop_closing.covisible.radius);
  // Thresholds that are not windows stay.
  EXPECT_EQ(t.loop_closing.min_projected_matches, s.loop_closing.min_projected_matches);
  EXPECT_FLOAT_EQ(t.mapping.triangulation_chi2, s.mapping.triangulation_chi2);
}

TEST(SlamSettings, LoopClosingBowRegionAndQueryRecordsAreSettings) {
  const auto s = SlamSettings::FromSettings(io::Settings::FromString(
      "%YAML:1.0\nLoopClosing.bowCandidateCovisibles: 10\nLoopClosing.recordQueries: 1\n"));
  EXPECT_EQ(s.loop_closing.bow_candidate_covisibles, 10u);  // ORB-SLAM3's nNumCovisibles
  EXPECT_EQ(SlamSettings{}.loop_closing.bow_candidate_covisibles, 10u);  // the default
  EXPECT_EQ(SlamSettings::FromSettings(
                io::Settings::FromString("%YAML:1.0\nLoopClosing.bowCandidateCovisibles: 0\n"))
                .loop_closing.bow_candidate_covisibles,
            0u);  // ORB-SLAM2's ComputeSim3
  EXPECT_TRUE(s.loop_closing.orb.record_queries);
  EXPECT_FALSE(SlamSettings{}.loop_closing.orb.record_queries);
  EXPECT_THROW(SlamSettings::FromSettings(
                   io::Settings::FromString("%YAML:1.0\nLoopClosing.bowCandidateCovisibles: -1\n")),
               InputError);
}

TEST(SlamSettings, LoopCorrectionRotationBoundIsASetting) {
  const auto s = SlamSettings::FromSettings(
      io::Settings::FromString("%YAML:1.0\nLoopClosing.maxCorrectionRotation: 15\n"));
  EXPECT_DOUBLE_EQ(s.loop_closing.max_correction_rotation_deg, 15.0);
  EXPECT_DOUBLE_EQ(SlamSettings{}.loop_closing.max_correction_rotation_deg, 10.0);
  EXPECT_DOUBLE_EQ(SlamSettings{}.loop_closing.max_correction_per_travel, 0.2);
  EXPECT_THROW(SlamSettings::FromSettings(
                   io::Settings::FromString("%YAML:1.0\nLoopClosing.maxCorrectionRotation: -1\n")),
               InputError);
}

TEST(SlamSettings, TemporalLoopConfirmationIsASetting) {
  const auto s = SlamSettings::FromSettings(io::Settings::FromString(
      "%YAML:1.0\nLoopClosing.confirmKeyFrames: 2\nLoopClosing.confirmMinReprojected: 80\n"));
  EXPECT_EQ(s.loop_closing.confirmation.keyframes, 2);
  EXPECT_EQ(s.loop_closing.confirmation.min_reprojected, 80);
  const LoopConfirmationSettings defaults = SlamSettings{}.loop_closing.confirmation;
  EXPECT_EQ(defaults.keyframes, 1);          // ORB-SLAM3's: the next keyframe must find it
  EXPECT_EQ(defaults.min_projected, 30);     // ORB-SLAM3's nProjMatches
  EXPECT_EQ(defaults.min_optimised, 50);     // nProjOptMatches
  EXPECT_EQ(defaults.min_reprojected, 100);  // nProjMatchesRep
  EXPECT_EQ(defaults.max_misses, 2);         // mnLoopNumNotFound >= 2
  EXPECT_THROW(SlamSettings::FromSettings(
                   io::Settings::FromString("%YAML:1.0\nLoopClosing.confirmKeyFrames: -1\n")),
               InputError);
  EXPECT_THROW(SlamSettings::FromSettings(
                   io::Settings::FromString("%YAML:1.0\nLoopClosing.confirmMaxMisses: 0\n")),
               InputError);
}

TEST(SlamSettings, LowTextureCountsAreSettings) {
  const auto expect_fractions = [](const LowTextureSettings& lt, double projected, double optimised,
                                   double reprojected, double min_scale) {
    EXPECT_DOUBLE_EQ(lt.projected_fraction, projected);
    EXPECT_DOUBLE_EQ(lt.optimised_fraction, optimised);
    EXPECT_DOUBLE_EQ(lt.reprojected_fraction, reprojected);
    EXPECT_DOUBLE_EQ(lt.min_scale, min_scale);
  };
  const auto s = SlamSettings::FromSettings(io::Settings::FromString(
      "%YAML:1.0\nLoopClosing.lowTexture.projectedFraction: 0.4\n"
      "LoopClosing.lowTexture.optimisedFraction: 0.2\n"
      "LoopClosing.lowTexture.reprojectedFraction: 0.3\nLoopClosing.lowTexture.minScale: 0.5\n"));
  const LowTextureSettings& lt = s.loop_closing.low_texture;
  expect_fractions(lt, 0.4, 0.2, 0.3, 0.5);
  // By hand: 0.4 of 150 points is 60 of verification's 80; 0.4 of 300 is 120, capped at 80;
  // 0.4 of 50 is 20, raised to half of 80; 0.2 of 201 is 40.2, so 41 of 50.
  EXPECT_EQ(lt.Threshold(80, lt.projected_fraction, 150), 60);
  EXPECT_EQ(lt.Threshold(80, lt.projected_fraction, 300), 80);
  EXPECT_EQ(lt.Threshold(80, lt.projected_fraction, 50), 40);
  EXPECT_EQ(lt.Threshold(50, lt.optimised_fraction, 201), 41);
  EXPECT_EQ(lt.Threshold(50, 0.0, 10), 50);  // a fraction of 0 keeps the count absolute
  const LowTextureSettings defaults = SlamSettings{}.loop_closing.low_texture;
  expect_fractions(defaults, 0.4, 0.15, 0.35, 0.4);
  // At the defaults a keyframe of 126 points (k07s2043's revisit) needs 20 optimised inliers
  // (0.15 of 126 is 19, raised to 0.4 of 50) and 45 reprojected matches; one of 500 points
  // ORB-SLAM3's 50 and 100.
  EXPECT_EQ(defaults.Threshold(50, defaults.optimised_fraction, 126), 20);
  EXPECT_EQ(defaults.Threshold(100, defaults.reprojected_fraction, 126), 45);
  EXPECT_EQ(defaults.Threshold(50, defaults.optimised_fraction, 500), 50);
  EXPECT_EQ(defaults.Threshold(100, defaults.reprojected_fraction, 500), 100);
  for (const char* bad :
       {"LoopClosing.lowTexture.projectedFraction: -0.1",
        "LoopClosing.lowTexture.optimisedFraction: 1.5", "LoopClosing.lowTexture.minScale: 0"})
    EXPECT_THROW(SlamSettings::FromSettings(
                     io::Settings::FromString(std::string("%YAML:1.0\n") + bad + "\n")),
                 InputError)
        << bad;
}

TEST(SlamSettings, LostMapResetBoundIsASetting) {
  const auto s = SlamSettings::FromSettings(
      io::Settings::FromString("%YAML:1.0\nTracking.resetMaxKeyFrames: 5\n"));
  EXPECT_EQ(s.tracking.reset_max_keyframes, 5);
  EXPECT_EQ(SlamSettings{}.tracking.reset_max_keyframes, 9);
}

}  // namespace
}  // namespace hgi::slam
