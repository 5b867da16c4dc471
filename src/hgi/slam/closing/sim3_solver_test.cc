#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hgi/slam/closing/sim3_optimizer.h"
#include "hgi/slam/closing/sim3_solver.h"

namespace hgi::slam {
namespace {

constexpr double kPi = 3.14159265358979323846;

const PinholeProjection kCamera{350, 350, 306, 92};

geometry::Sim3 TrueS12() {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized()));
  return geometry::Sim3(q, Eigen::Vector3d(1.5, -0.4, 2.0), 1.7);
}

// Points in front of both cameras with pixel noise, 3-D noise (as triangulated points have)
// and a share of wrong matches.
std::vector<Sim3Match> Correspondences(int n, double outlier_share, std::vector<bool>* is_outlier,
                                       std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-6, 6), y(-2, 2), z(6, 25), u01(0, 1);
  std::normal_distribution<double> pixel(0, 0.7), depth_noise(0, 0.01);
  const geometry::Sim3 S12 = TrueS12();
  std::vector<Sim3Match> out;
  is_outlier->clear();
  while (static_cast<int>(out.size()) < n) {
    const Eigen::Vector3d p2(x(rng), y(rng), z(rng));
    const Eigen::Vector3d p1 = S12 * p2;
    if (p1.z() < 1) continue;
    Sim3Match m;
    m.p2 = p2 * (1 + depth_noise(rng));
    m.p1 = p1 * (1 + depth_noise(rng));
    m.uv1 = kCamera.project(p1) + Eigen::Vector2d(pixel(rng), pixel(rng));
    m.uv2 = kCamera.project(p2) + Eigen::Vector2d(pixel(rng), pixel(rng));
    const bool outlier = u01(rng) < outlier_share;
    if (outlier) {
      // A wrong match: the second point is another point of the scene.
      m.p2 = Eigen::Vector3d(x(rng), y(rng), z(rng));
      m.uv2 = kCamera.project(m.p2);
    }
    m.max_error1 = m.max_error2 = 9.210;  // sigma 1 px at level 0
    out.push_back(m);
    is_outlier->push_back(outlier);
  }
  return out;
}

double RotationErrorDeg(const geometry::Sim3& a, const geometry::Sim3& b) {
  return Eigen::AngleAxisd(a.rotation() * b.rotation().conjugate()).angle() * 180 / kPi;
}

TEST(HornSimilarity, RecoversAnExactSimilarityFromThreePoints) {
  const geometry::Sim3 S12 = TrueS12();
  const std::vector<Eigen::Vector3d> p2{{1, 0, 5}, {-2, 1, 8}, {0.5, -1, 12}};
  std::vector<Eigen::Vector3d> p1;
  for (const auto& p : p2) p1.push_back(S12 * p);
  const geometry::Sim3 S = HornSimilarity(p1, p2);
  EXPECT_NEAR(S.scale(), 1.7, 1e-9);
  EXPECT_LT(RotationErrorDeg(S, S12), 1e-6);
  EXPECT_LT((S.translation() - S12.translation()).norm(), 1e-9);
}

TEST(Sim3Ransac, FindsTheSimilarityDespiteNoiseAndOutliers) {
  std::vector<bool> is_outlier;
  const auto matches = Correspondences(120, 0.4, &is_outlier, 3);
  Sim3RansacSettings settings;
  Sim3Ransac ransac(matches, kCamera, kCamera, settings, 1);
  std::optional<geometry::Sim3> S;
  while (!S && !ransac.exhausted()) S = ransac.iterate(settings.iterations_per_call);
  ASSERT_TRUE(S.has_value());
  EXPECT_NEAR(S->scale(), 1.7, 0.05 * 1.7);
  EXPECT_LT(RotationErrorDeg(*S, TrueS12()), 2.0);

  // Refinement: every true inlier kept, no outlier, and an accurate similarity.
  geometry::Sim3 refined = *S;
  std::vector<bool> inliers(matches.size(), true);
  const int n = OptimizeSim3(matches, kCamera, kCamera, &refined, &inliers);
  int true_inliers = 0, kept_true = 0, kept_outliers = 0;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    true_inliers += !is_outlier[i];
    kept_true += inliers[i] && !is_outlier[i];
    kept_outliers += inliers[i] && is_outlier[i];
  }
  std::printf("RANSAC scale %.4f, refined %.4f (true 1.7), rotation error %.3f deg; %d inliers: "
              "%d of %d true, %d outliers\n",
              S->scale(), refined.scale(), RotationErrorDeg(refined, TrueS12()), n, kept_true,
              true_inliers, kept_outliers);
  EXPECT_EQ(kept_outliers, 0);
  EXPECT_GE(kept_true, 0.9 * true_inliers);
  EXPECT_NEAR(refined.scale(), 1.7, 0.01 * 1.7);
  EXPECT_LT(RotationErrorDeg(refined, TrueS12()), 0.3);
  EXPECT_LT((refined.translation() - TrueS12().translation()).norm(), 0.05);
}

TEST(Sim3Ransac, GivesUpOnUnrelatedPoints) {
  std::vector<bool> is_outlier;
  const auto matches = Correspondences(60, 1.0, &is_outlier, 5);
  Sim3RansacSettings settings;
  Sim3Ransac ransac(matches, kCamera, kCamera, settings, 1);
  std::optional<geometry::Sim3> S;
  while (!S && !ransac.exhausted()) S = ransac.iterate(settings.iterations_per_call);
  EXPECT_FALSE(S.has_value());
  EXPECT_LT(ransac.numInliers(), settings.min_inliers);
}

TEST(Sim3Ransac, NeedsAtLeastMinInliersMatches) {
  std::vector<bool> is_outlier;
  const auto matches = Correspondences(10, 0.0, &is_outlier, 7);
  Sim3Ransac ransac(matches, kCamera, kCamera, Sim3RansacSettings{}, 1);
  EXPECT_TRUE(ransac.exhausted());
  EXPECT_FALSE(ransac.iterate(5).has_value());
}

}  // namespace
}  // namespace hgi::slam
