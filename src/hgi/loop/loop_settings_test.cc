// The Loop.* keys of a settings file reach the detectors, and out-of-range values are input
// errors naming the file.

#include "hgi/loop/loop_settings.h"

#include <gtest/gtest.h>

#include "hgi/util/error.h"

namespace hgi::loop {
namespace {

TEST(LoopSettings, FewestGeometricPointsAreReadAndChecked) {
  EXPECT_EQ(LoopSettings().verification().min_geometric_points,
            LoopSettings::kVerificationMinGeometricPoints);
  const LoopSettings read = LoopSettings::FromSettings(
      io::Settings::FromString("%YAML:1.0\nLoop.verify.minGeometricPoints: 30\n", "points.yaml"));
  EXPECT_EQ(read.hgi.verification.min_geometric_points, 30);
  EXPECT_EQ(read.geometric.verification.min_geometric_points, 30);
  read.validate("points.yaml");
  EXPECT_THROW(LoopSettings::FromSettings(
                   io::Settings::FromString("%YAML:1.0\nLoop.verify.minGeometricPoints: -1\n",
                                            "negative.yaml"))
                   .validate("negative.yaml"),
               InputError);
}

TEST(LoopSettings, OrbOnlyInliersAreReadAndChecked) {
  const LoopSettings defaults;
  EXPECT_EQ(defaults.verification().min_orb_only_inliers,
            LoopSettings::kVerificationMinOrbOnlyInliers);
  const LoopSettings read = LoopSettings::FromSettings(io::Settings::FromString(
      "%YAML:1.0\nLoop.verify.minOrbOnlyInliers: 120\n", "orb-only.yaml"));
  // Every mode verifies with it.
  EXPECT_EQ(read.hgi.verification.min_orb_only_inliers, 120);
  EXPECT_EQ(read.geometric.verification.min_orb_only_inliers, 120);
  EXPECT_EQ(read.salient.verification.min_orb_only_inliers, 120);
  EXPECT_EQ(read.orb.verification.min_orb_only_inliers, 120);
  read.validate("orb-only.yaml");
  // Below the ORB inliers that both sets need, it would accept on less evidence than both.
  LoopSettings low = read;
  VerificationSettings v = low.verification();
  v.min_orb_only_inliers = v.min_inliers - 1;
  low.setVerification(v);
  EXPECT_THROW(low.validate("low.yaml"), InputError);
  v.min_orb_only_inliers = 0;  // off
  low.setVerification(v);
  EXPECT_NO_THROW(low.validate("off.yaml"));
}

TEST(LoopSettings, UnverifiedDefaultsTakeTheirOwnThresholdsAndTheFileStillWins) {
  const LoopSettings unverified = LoopSettings::Unverified();
  for (const VerificationSettings* v :
       {&unverified.hgi.verification, &unverified.geometric.verification,
        &unverified.salient.verification, &unverified.orb.verification})
    EXPECT_FALSE(v->enabled);
  EXPECT_DOUBLE_EQ(unverified.hgi.fusion.threshold, LoopSettings::kUnverifiedHgiThreshold);
  EXPECT_DOUBLE_EQ(unverified.geometric.threshold, LoopSettings::kUnverifiedSingleModelThreshold);
  EXPECT_DOUBLE_EQ(unverified.salient.threshold, LoopSettings::kUnverifiedSingleModelThreshold);
  // Everything else stays the verified defaults' (consistency, gating).
  EXPECT_EQ(unverified.consistency().queries, LoopSettings::kConsistencyQueries);
  EXPECT_EQ(unverified.hgi.gating.temporal_window, LoopSettings::kTemporalWindow);
  // Keys in the file are read over the base.
  const LoopSettings read = LoopSettings::FromSettings(
      io::Settings::FromString("%YAML:1.0\nLoop.hgi.threshold: 0.7\n", "t.yaml"), unverified);
  EXPECT_DOUBLE_EQ(read.hgi.fusion.threshold, 0.7);
  EXPECT_FALSE(read.verification().enabled);
  const LoopSettings on = LoopSettings::FromSettings(
      io::Settings::FromString("%YAML:1.0\nLoop.verify: 1\n", "v.yaml"), unverified);
  EXPECT_TRUE(on.verification().enabled);
  EXPECT_DOUBLE_EQ(on.hgi.fusion.threshold, LoopSettings::kUnverifiedHgiThreshold);
}

TEST(LoopSettings, GeometricRatioIsReadAndChecked) {
  EXPECT_EQ(LoopSettings().verification().geometric_ratio, LoopSettings::kVerificationGeometricRatio);
  const LoopSettings read = LoopSettings::FromSettings(
      io::Settings::FromString("%YAML:1.0\nLoop.verify.geometricRatio: 0.9\n", "ratio.yaml"));
  EXPECT_DOUBLE_EQ(read.hgi.verification.geometric_ratio, 0.9);
  EXPECT_DOUBLE_EQ(read.hgi.verification.ratio, 0.8);  // the ORB set's stays
  LoopSettings bad = read;
  VerificationSettings v = bad.verification();
  v.geometric_ratio = 1.5;
  bad.setVerification(v);
  EXPECT_THROW(bad.validate("bad.yaml"), InputError);
}

TEST(LoopSettings, VerificationSetWidthIsReadAndChecked) {
  EXPECT_EQ(LoopSettings().verification().geometric_width, LoopSettings::kVerificationGeometricWidth);
  const LoopSettings read = LoopSettings::FromSettings(
      io::Settings::FromString("%YAML:1.0\nLoop.verify.geometricWidth: 512\n", "width.yaml"));
  EXPECT_EQ(read.hgi.verification.geometric_width, 512);
  EXPECT_EQ(read.orb.verification.geometric_width, 512);
  EXPECT_NO_THROW(read.validate("width.yaml"));
  for (const int bad : {-8, 500}) {  // SuperPoint's working width is a multiple of 8
    LoopSettings b = read;
    VerificationSettings v = b.verification();
    v.geometric_width = bad;
    b.setVerification(v);
    EXPECT_THROW(b.validate("bad.yaml"), InputError) << bad;
  }
}

TEST(LoopSettings, ConsistencyMissesAreReadAndChecked) {
  EXPECT_EQ(LoopSettings().consistency().max_misses, LoopSettings::kConsistencyMaxMisses);
  const LoopSettings read = LoopSettings::FromSettings(
      io::Settings::FromString("%YAML:1.0\nLoop.consistencyMisses: 2\n", "misses.yaml"));
  EXPECT_EQ(read.hgi.consistency.max_misses, 2u);
  EXPECT_EQ(read.geometric.consistency.max_misses, 2u);
  EXPECT_EQ(read.hgi.consistency.queries, LoopSettings::kConsistencyQueries);
  EXPECT_THROW(LoopSettings::FromSettings(io::Settings::FromString(
                   "%YAML:1.0\nLoop.consistencyMisses: -1\n", "negative.yaml")),
               InputError);
}

TEST(LoopSettings, FeatureWidthIsTheOptionElseTheFileElseLoopDetections) {
  const auto empty = io::Settings::FromString("%YAML:1.0\n");
  const auto file = io::Settings::FromString("%YAML:1.0\nHGI.SuperPoint.width: 416\n");
  EXPECT_EQ(LoopFeatureSettings(empty, -1).superpoint.width, LoopSettings::kSuperPointWidth);
  EXPECT_EQ(LoopFeatureSettings(file, -1).superpoint.width, 416);
  EXPECT_EQ(LoopFeatureSettings(file, 512).superpoint.width, 512);
  EXPECT_EQ(LoopFeatureSettings(file, 0).superpoint.width, 0);  // native
  EXPECT_THROW(LoopFeatureSettings(empty, 321), InputError);    // not a multiple of 8
}

}  // namespace
}  // namespace hgi::loop
