#include "hgi/eval/perturbation.h"

#include <gtest/gtest.h>

#include "hgi/eval/ate.h"

namespace hgi::eval {
namespace {

io::Trajectory Lap() {
  io::Trajectory t;
  for (int i = 0; i < 300; ++i) {
    const double a = 2 * M_PI * i / 300;
    t.poses.push_back(
        {0.1 * i, geometry::SE3(Eigen::Quaterniond(Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY())),
                                Eigen::Vector3d(50 * std::cos(a), 0, 50 * std::sin(a)))});
  }
  return t;
}

TEST(Perturbation, NoNoiseAndIdentityFrameReproducesTheInput) {
  PerturbationOptions options;
  options.translation_noise = 0;
  options.rotation_noise_deg = 0;
  options.scale_drift_per_100m = 0;
  const io::Trajectory gt = Lap();
  const io::Trajectory out = PerturbTrajectory(gt, options);
  ASSERT_EQ(out.size(), gt.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_LT((out.poses[i].pose.translation() - gt.poses[i].pose.translation()).norm(), 1e-9);
    EXPECT_EQ(out.poses[i].timestamp, gt.poses[i].timestamp);
  }
}

TEST(Perturbation, IsDeterministicAndTheFrameIsUndoneBySim3Alignment) {
  PerturbationOptions options;
  options.frame =
      geometry::Sim3(Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())),
                     Eigen::Vector3d(5, 6, 7), 0.3);
  const io::Trajectory gt = Lap();
  const io::Trajectory a = PerturbTrajectory(gt, options), b = PerturbTrajectory(gt, options);
  EXPECT_EQ((a.poses.back().pose.translation() - b.poses.back().pose.translation()).norm(), 0.0);
  const AteResult ate = ComputeAte(AssociateByTimestamp(gt, a));
  EXPECT_NEAR(ate.alignment.scale(), 1 / 0.3, 0.1);
  EXPECT_GT(ate.statistics.rmse, 0.01);  // drift is there
  EXPECT_LT(ate.statistics.rmse, 3.0);   // but small against a 314 m lap
  options.seed = 2;
  EXPECT_GT((PerturbTrajectory(gt, options).poses.back().pose.translation() -
             a.poses.back().pose.translation())
                .norm(),
            1e-6);
}

}  // namespace
}  // namespace hgi::eval
