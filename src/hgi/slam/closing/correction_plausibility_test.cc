#include <gtest/gtest.h>

#include <cmath>

#include "hgi/slam/closing/correction_plausibility.h"

namespace hgi::slam {
namespace {

// A query camera 40 m down a street (T_cw of a camera at x = 40 looking along +z), and the
// same camera turned by `degrees` about the vertical and shifted by `shift` metres.
geometry::SE3 Query() {
  return geometry::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(40, 0, 0)).inverse();
}

geometry::SE3 Corrected(double degrees, double shift) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return geometry::SE3(R, Eigen::Vector3d(40 + shift, 0, 0)).inverse();
}

TEST(CorrectionPlausibility, MeasuresTheCorrectionsMotionAndTurn) {
  const CorrectionPlausibility c =
      CheckCorrection(Query(), Corrected(30.0, 2.0), 50.0, LoopClosingSettings{});
  EXPECT_NEAR(c.moved, 2.0, 1e-9);
  EXPECT_NEAR(c.rotation_deg, 30.0, 1e-9);
}

TEST(CorrectionPlausibility, AcceptsADriftSizedCorrection) {
  // A true loop: a few degrees and a few metres after 50 m of travel.
  const LoopClosingSettings s;
  const CorrectionPlausibility c = CheckCorrection(Query(), Corrected(3.0, 2.0), 50.0, s);
  EXPECT_TRUE(c.translation_plausible);
  EXPECT_TRUE(c.rotation_plausible);
  EXPECT_TRUE(c.plausible());
}

TEST(CorrectionPlausibility, RejectsATurnNoDriftExplains) {
  // A look-alike facing elsewhere: the position is within the travel bound, the turn is not.
  const LoopClosingSettings s;
  const double turn = 2.0 * s.max_correction_rotation_deg;
  const CorrectionPlausibility c = CheckCorrection(Query(), Corrected(turn, 2.0), 50.0, s);
  EXPECT_TRUE(c.translation_plausible);
  EXPECT_FALSE(c.rotation_plausible);
  EXPECT_FALSE(c.plausible());
  // Just inside the bound is accepted.
  EXPECT_TRUE(
      CheckCorrection(Query(), Corrected(0.9 * s.max_correction_rotation_deg, 2.0), 50.0, s)
          .rotation_plausible);
}

TEST(CorrectionPlausibility, RejectsAMoveLongerThanTheTravelAllows) {
  const LoopClosingSettings s;
  const double travel = 10.0;
  const double shift = 2.0 * s.max_correction_per_travel * travel;
  const CorrectionPlausibility c = CheckCorrection(Query(), Corrected(1.0, shift), travel, s);
  EXPECT_FALSE(c.translation_plausible);
  EXPECT_TRUE(c.rotation_plausible);
  EXPECT_FALSE(c.plausible());
}

TEST(CorrectionPlausibility, ZeroTurnsEachBoundOff) {
  LoopClosingSettings s;
  s.max_correction_rotation_deg = 0;
  s.max_correction_per_travel = 0;
  EXPECT_TRUE(CheckCorrection(Query(), Corrected(120.0, 50.0), 1.0, s).plausible());
}

}  // namespace
}  // namespace hgi::slam
