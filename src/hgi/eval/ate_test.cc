#include "hgi/eval/ate.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hgi::eval {
namespace {

// A reference of 2k poses where poses 2m and 2m+1 share a position (the vehicle pauses), and an
// estimate displaced by +d and -d along a fixed direction at the two poses of each pause. The
// displacements cancel in the mean and in the cross-covariance, so the best rigid alignment
// is the identity and every error is exactly d; the best similarity shrinks by
// c = var / (var + d^2), giving rmse^2 = (1 - c)^2 var + c^2 d^2 (var: mean squared distance of
// the reference positions from their centroid).
struct PausingTrajectories {
  io::Trajectory reference, estimate;
  double d = 0.5;
  double variance = 0;
};

PausingTrajectories MakePausing() {
  PausingTrajectories t;
  const Eigen::Vector3d direction = Eigen::Vector3d(1, 2, 2) / 3.0;
  std::vector<Eigen::Vector3d> stops;
  for (int k = 0; k < 40; ++k) {
    const double a = 0.15 * k;
    stops.emplace_back(30 * std::cos(a), 0.5 * std::sin(3 * a), 20 * std::sin(a) + k);
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : stops) centroid += p;
  centroid /= static_cast<double>(stops.size());
  for (const auto& p : stops) t.variance += (p - centroid).squaredNorm();
  t.variance /= static_cast<double>(stops.size());
  double stamp = 0;
  for (const auto& p : stops) {
    for (int sign : {+1, -1}) {
      const geometry::SE3 pose(
          Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * stamp, Eigen::Vector3d::UnitY())), p);
      t.reference.poses.push_back({stamp, pose});
      t.estimate.poses.push_back(
          {stamp, geometry::SE3(pose.rotation(), p + sign * t.d * direction)});
      stamp += 0.1;
    }
  }
  return t;
}

// Moves the estimate into another frame (and scale), which alignment must undo.
io::Trajectory Transform(const io::Trajectory& t, const geometry::Sim3& S) {
  return ApplyAlignment(S, t);
}

const geometry::Sim3 kSomeSimilarity(
    Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 1, 0).normalized())),
    Eigen::Vector3d(100, -50, 3), 0.37);

TEST(Ate, Se3AlignedErrorEqualsTheHandComputedDisplacement) {
  PausingTrajectories t = MakePausing();
  const geometry::Sim3 rigid(kSomeSimilarity.rotation(), kSomeSimilarity.translation(), 1.0);
  const auto pairs = AssociateByTimestamp(t.reference, Transform(t.estimate, rigid));
  AteOptions options;
  options.alignment = AlignmentMode::kSe3;
  const AteResult r = ComputeAte(pairs, options);
  EXPECT_EQ(r.statistics.count, 80u);
  EXPECT_NEAR(r.statistics.rmse, t.d, 1e-9);
  EXPECT_NEAR(r.statistics.max, t.d, 1e-9);
  EXPECT_NEAR(r.statistics.std, 0.0, 1e-9);
  EXPECT_NEAR(r.alignment.scale(), 1.0, 1e-12);
}

TEST(Ate, Sim3AlignedRmseEqualsTheHandComputedValue) {
  PausingTrajectories t = MakePausing();
  const auto pairs = AssociateByTimestamp(t.reference, Transform(t.estimate, kSomeSimilarity));
  const AteResult r = ComputeAte(pairs, AteOptions{});  // default: Sim(3)
  const double c = t.variance / (t.variance + t.d * t.d);
  const double expected = std::sqrt((1 - c) * (1 - c) * t.variance + c * c * t.d * t.d);
  EXPECT_NEAR(r.statistics.rmse, expected, 1e-9);
  // The alignment undoes the similarity (scale 1/0.37) and the shrink c.
  EXPECT_NEAR(r.alignment.scale(), c / kSomeSimilarity.scale(), 1e-9);
}

TEST(Ate, UnalignedErrorsAreThePlainDistances) {
  PausingTrajectories t = MakePausing();
  AteOptions options;
  options.alignment = AlignmentMode::kNone;
  const AteResult r = ComputeAte(AssociateByTimestamp(t.reference, t.estimate), options);
  EXPECT_NEAR(r.statistics.rmse, t.d, 1e-12);
  ASSERT_EQ(r.errors.size(), 80u);
  for (double e : r.errors) EXPECT_NEAR(e, t.d, 1e-12);
  EXPECT_DOUBLE_EQ(r.timestamps[1], 0.1);
}

TEST(Ate, ExactSimilarityCopyHasZeroErrorAfterSim3ButNotAfterSe3) {
  PausingTrajectories t = MakePausing();
  const auto pairs = AssociateByTimestamp(t.reference, Transform(t.reference, kSomeSimilarity));
  EXPECT_LT(ComputeAte(pairs).statistics.rmse, 1e-9);
  AteOptions se3;
  se3.alignment = AlignmentMode::kSe3;
  EXPECT_GT(ComputeAte(pairs, se3).statistics.rmse, 1.0);
}

TEST(Ate, RotationAndFullRelations) {
  // Same positions, estimate rotated by a known angle about a fixed axis at each pose.
  io::Trajectory ref, est;
  std::vector<double> angles = {0.0, 0.1, 0.2, 0.05};
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const geometry::SE3 q(Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ())),
                          Eigen::Vector3d(static_cast<double>(i), 2.0 * i * i, 1));
    ref.poses.push_back({static_cast<double>(i), q});
    const Eigen::Quaterniond extra(Eigen::AngleAxisd(angles[i], Eigen::Vector3d::UnitX()));
    est.poses.push_back(
        {static_cast<double>(i), geometry::SE3(q.rotation() * extra, q.translation())});
  }
  AteOptions options;
  options.alignment = AlignmentMode::kNone;
  options.relation = PoseRelation::kRotationAngleDeg;
  const AteResult rot = ComputeAte(AssociateByIndex(ref, est), options);
  for (std::size_t i = 0; i < angles.size(); ++i)
    EXPECT_NEAR(rot.errors[i], angles[i] * 180 / M_PI, 1e-9);
  options.relation = PoseRelation::kFullTransformation;
  const AteResult full = ComputeAte(AssociateByIndex(ref, est), options);
  // E = [Rx(-a) 0; 0 1]: |E - I|_F^2 = 2 (1 - cos a)^2 + 2 sin^2 a = 4 (1 - cos a).
  for (std::size_t i = 0; i < angles.size(); ++i)
    EXPECT_NEAR(full.errors[i], std::sqrt(4 * (1 - std::cos(angles[i]))), 1e-9);
}

}  // namespace
}  // namespace hgi::eval
