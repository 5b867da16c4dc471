// Our ATE/RPE on a perturbed KITTI 07 ground truth against the same numbers computed by an
// independent numpy implementation of evo's definitions (association, Umeyama, APE, RPE) on the
// trajectory file `hgi_slam eval perturb` writes; see docs/EVALUATION.md. The remaining
// difference (below 1e-5 relative) comes from KITTI's rotation matrices being orthonormal to
// only about 1e-7: we project them onto SO(3), evo uses them as they are.

#include <gtest/gtest.h>

#include "hgi/eval/ate.h"
#include "hgi/eval/perturbation.h"
#include "hgi/eval/rpe.h"
#include "test_data.h"

namespace hgi::eval {
namespace {

constexpr double kRelativeTolerance = 1e-5;

// The perturbation of docs/EVALUATION.md: seed 7, default noise, frame scale 0.5, 30 degrees
// about y, translation (10, -5, 3).
io::Trajectory PerturbedKitti07(const io::Trajectory& gt) {
  PerturbationOptions options;
  options.seed = 7;
  options.frame = geometry::Sim3(
      Eigen::Quaterniond(Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitY())),
      Eigen::Vector3d(10, -5, 3), 0.5);
  return PerturbTrajectory(gt, options);
}

TEST(EvoAgreement, PerturbedKitti07MatchesNumpyEvo) {
  HGI_REQUIRE_DATA(poses, "kitti/poses/07.txt");
  HGI_REQUIRE_DATA(times, "kitti/times/07.txt");
  io::Trajectory gt = io::ReadKittiPoses(poses);
  io::AttachTimes(&gt, io::ReadTimes(times), times);
  const AssociatedTrajectories pairs = AssociateByTimestamp(gt, PerturbedKitti07(gt));
  ASSERT_EQ(pairs.size(), 1101u);

  const auto expect_close = [](double ours, double numpy, const char* what) {
    EXPECT_NEAR(ours, numpy, kRelativeTolerance * numpy) << what;
  };
  AteOptions sim3;
  const AteResult ate_sim3 = ComputeAte(pairs, sim3);
  expect_close(ate_sim3.statistics.rmse, 1.7017691398174144, "APE sim3 rmse");
  expect_close(ate_sim3.statistics.max, 4.284306849752185, "APE sim3 max");
  AteOptions se3;
  se3.alignment = AlignmentMode::kSe3;
  expect_close(ComputeAte(pairs, se3).statistics.rmse, 43.94079741470409, "APE se3 rmse");

  RpeOptions rpe;
  rpe.alignment = AlignmentMode::kSim3;
  const RpeResult frames = ComputeRpe(pairs, rpe);
  expect_close(frames.statistics.rmse, 0.01756673721303498, "RPE 1 frame rmse");
  expect_close(frames.statistics.max, 0.04813369719342463, "RPE 1 frame max");
  rpe.unit = DeltaUnit::kMetres;
  rpe.delta = 100;
  const RpeResult metres = ComputeRpe(pairs, rpe);
  EXPECT_EQ(metres.pairs.size(), 5u);
  expect_close(metres.statistics.rmse, 1.4574362361099116, "RPE 100 m rmse");
}

}  // namespace
}  // namespace hgi::eval
