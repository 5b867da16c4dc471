#include "hgi/eval/rpe.h"

#include <cmath>

#include <gtest/gtest.h>

#include "hgi/util/error.h"

namespace hgi::eval {
namespace {

// Reference: 1 m steps along x, no rotation. Estimate: `step` m steps, and a yaw of `yaw`
// radians more at every frame.
AssociatedTrajectories Straight(int n, double step, double yaw) {
  io::Trajectory ref, est;
  for (int i = 0; i < n; ++i) {
    ref.poses.push_back(
        {1.0 * i, geometry::SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(i, 0, 0))});
    est.poses.push_back({1.0 * i, geometry::SE3(Eigen::Quaterniond(Eigen::AngleAxisd(
                                                    yaw * i, Eigen::Vector3d::UnitZ())),
                                                Eigen::Vector3d(step * i, 0, 0))});
  }
  return AssociateByIndex(ref, est);
}

TEST(Rpe, ScaleDriftGivesTheStepDifference) {
  RpeOptions options;
  const RpeResult r = ComputeRpe(Straight(11, 1.1, 0.0), options);
  ASSERT_EQ(r.errors.size(), 10u);
  for (double e : r.errors) EXPECT_NEAR(e, 0.1, 1e-12);
  options.delta = 2;
  const RpeResult r2 = ComputeRpe(Straight(11, 1.1, 0.0), options);
  EXPECT_EQ(r2.pairs, (IndexPairs{{0, 2}, {2, 4}, {4, 6}, {6, 8}, {8, 10}}));
  EXPECT_NEAR(r2.statistics.rmse, 0.2, 1e-12);
}

TEST(Rpe, RotationDriftMatchesTheHandComputedErrors) {
  // Pair (i, i+1): E = (Rz(a), Rz(-i a) e_x - e_x), so |E.t| = 2 sin(i a / 2) and the angle is a.
  const double a = 0.02;
  RpeOptions options;
  const RpeResult trans = ComputeRpe(Straight(20, 1.0, a), options);
  for (std::size_t i = 0; i < trans.errors.size(); ++i)
    EXPECT_NEAR(trans.errors[i], 2 * std::sin(i * a / 2), 1e-12);
  options.relation = PoseRelation::kRotationAngleDeg;
  const RpeResult rot = ComputeRpe(Straight(20, 1.0, a), options);
  for (double e : rot.errors) EXPECT_NEAR(e, a * 180 / M_PI, 1e-9);
}

TEST(Rpe, AllPairsUsesEveryStart) {
  RpeOptions options;
  options.delta = 3;
  options.all_pairs = true;
  const RpeResult r = ComputeRpe(Straight(6, 1.0, 0.0), options);
  EXPECT_EQ(r.pairs, (IndexPairs{{0, 3}, {1, 4}, {2, 5}}));
  EXPECT_NEAR(r.statistics.max, 0.0, 1e-12);
}

TEST(Rpe, NoPairThrows) {
  RpeOptions options;
  options.delta = 50;
  EXPECT_THROW(ComputeRpe(Straight(10, 1.0, 0.0), options), InputError);
  options.delta = 1.5;  // frames must be whole
  EXPECT_THROW(ComputeRpe(Straight(10, 1.0, 0.0), options), InputError);
}

std::vector<Eigen::Vector3d> Path(const std::vector<double>& steps) {
  std::vector<Eigen::Vector3d> p = {Eigen::Vector3d::Zero()};
  for (double s : steps) p.push_back(p.back() + Eigen::Vector3d(s, 0, 0));
  return p;
}

TEST(PairsByPath, ConsecutiveIdsAreEmittedWhenThePathReachesDelta) {
  // Steps 1 1 | 1 0 0 1 | 1 1 | 0.5: ids at poses 2, 6, 8 (the first id is not pose 0, as in evo).
  const auto p = Path({1, 1, 1, 0, 0, 1, 1, 1, 0.5});
  EXPECT_EQ(PairsByPath(p, 2.0, 0.0, false), (IndexPairs{{2, 6}, {6, 8}}));
}

TEST(PairsByPath, AllPairsTakeTheNearestPathWithinTolerance) {
  // Positions 0 1 2 2 2 3.5 4.5 (the vehicle waits at 2). From pose 0 a path of exactly 2 m ends
  // at poses 2, 3 and 4: the first wins. From every other pose the nearest path length is 0.5 m
  // or more away from 2 m, beyond the 0.2 m tolerance; with 0.5 m tolerance pose 1 pairs with 5
  // (2.5 m), and pose 2 with 5 (1.5 m, tied with 2.5 m at pose 6: the first wins).
  const auto p = Path({1, 1, 0, 0, 1.5, 1});
  EXPECT_EQ(PairsByPath(p, 2.0, 0.2, true), (IndexPairs{{0, 2}}));
  const IndexPairs loose = PairsByPath(p, 2.0, 0.5, true);
  ASSERT_GE(loose.size(), 3u);
  EXPECT_EQ(loose[1], (std::pair<std::size_t, std::size_t>{1, 5}));
  EXPECT_EQ(loose[2], (std::pair<std::size_t, std::size_t>{2, 5}));
}

TEST(Rpe, MetreDeltaPairsFromEstimateOrReference) {
  // The estimate's steps are 0.9 m: with a 2 m delta its ids are every third pose, the
  // reference's every second. evo takes the estimate's unless asked for the reference's.
  RpeOptions options;
  options.unit = DeltaUnit::kMetres;
  options.delta = 2;
  const AssociatedTrajectories pairs = Straight(11, 0.9, 0.0);
  const RpeResult from_est = ComputeRpe(pairs, options);
  EXPECT_EQ(from_est.pairs, (IndexPairs{{3, 6}, {6, 9}}));
  EXPECT_NEAR(from_est.statistics.rmse, 0.3, 1e-12);
  options.pairs_from_reference = true;
  const RpeResult from_ref = ComputeRpe(pairs, options);
  EXPECT_EQ(from_ref.pairs, (IndexPairs{{2, 4}, {4, 6}, {6, 8}, {8, 10}}));
  EXPECT_NEAR(from_ref.statistics.rmse, 0.2, 1e-12);
}

}  // namespace
}  // namespace hgi::eval
