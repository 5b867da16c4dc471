#include "hgi/eval/alignment.h"

#include <random>

#include <gtest/gtest.h>

#include "hgi/util/error.h"

namespace hgi::eval {
namespace {

std::vector<Eigen::Vector3d> RandomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-20, 20);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), 0.2 * u(rng));
  return pts;
}

geometry::Sim3 KnownSim3() {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1, 0.5).normalized()));
  return geometry::Sim3(q, Eigen::Vector3d(4, -2, 11), 2.5);
}

std::vector<Eigen::Vector3d> Transformed(const geometry::Sim3& S,
                                         const std::vector<Eigen::Vector3d>& pts) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : pts) out.push_back(S * p);
  return out;
}

TEST(Umeyama, RecoversAKnownSim3ExactlyFromNoiseFreePoints) {
  const auto src = RandomPoints(50, 1);
  const geometry::Sim3 truth = KnownSim3();
  const geometry::Sim3 S = Umeyama(src, Transformed(truth, src), /*with_scale=*/true);
  EXPECT_NEAR(S.scale(), truth.scale(), 1e-9);
  EXPECT_LT((S.rotationMatrix() - truth.rotationMatrix()).norm(), 1e-9);
  EXPECT_LT((S.translation() - truth.translation()).norm(), 1e-9);
}

TEST(Umeyama, RecoversARigidTransformWithoutScale) {
  const auto src = RandomPoints(30, 2);
  const geometry::Sim3 truth(KnownSim3().rotation(), KnownSim3().translation(), 1.0);
  const geometry::Sim3 S = Umeyama(src, Transformed(truth, src), /*with_scale=*/false);
  EXPECT_DOUBLE_EQ(S.scale(), 1.0);
  EXPECT_LT((S.rotationMatrix() - truth.rotationMatrix()).norm(), 1e-9);
  EXPECT_LT((S.translation() - truth.translation()).norm(), 1e-9);
}

TEST(Umeyama, ApproximatesTheTransformUnderNoise) {
  const auto src = RandomPoints(2000, 3);
  const geometry::Sim3 truth = KnownSim3();
  auto dst = Transformed(truth, src);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0, 0.05);  // 5 cm against a 100 m wide cloud
  for (auto& p : dst) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const geometry::Sim3 S = Umeyama(src, dst, true);
  EXPECT_NEAR(S.scale(), truth.scale(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(S.rotation().inverse() * truth.rotation()).angle(), 1e-3);
  EXPECT_LT((S.translation() - truth.translation()).norm(), 0.02);
}

TEST(Umeyama, KeepsARotationWhenTheBestFitIsAReflection) {
  // dst is src mirrored in z: the least-squares orthogonal map is a reflection, which eq. 43
  // replaces by the best proper rotation (determinant +1).
  auto src = RandomPoints(20, 5);
  auto dst = src;
  for (auto& p : dst) p.z() = -p.z();
  const geometry::Sim3 S = Umeyama(src, dst, false);
  EXPECT_NEAR(S.rotationMatrix().determinant(), 1.0, 1e-12);
}

TEST(Umeyama, RejectsDegenerateInput) {
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(Umeyama(same, same, true), InputError);
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 5; ++i) line.emplace_back(i, 0, 0);
  EXPECT_THROW(Umeyama(line, line, true), InputError);
  EXPECT_THROW(Umeyama(RandomPoints(3, 6), RandomPoints(4, 6), true), InputError);
}

io::Trajectory FromPositions(const std::vector<Eigen::Vector3d>& pts) {
  io::Trajectory t;
  for (std::size_t i = 0; i < pts.size(); ++i)
    t.poses.push_back(
        {static_cast<double>(i), geometry::SE3(Eigen::Quaterniond::Identity(), pts[i])});
  return t;
}

TEST(ComputeAlignment, ModesAndFirstNPoses) {
  const auto src = RandomPoints(40, 7);
  const geometry::Sim3 truth = KnownSim3();
  auto dst = Transformed(truth, src);
  for (std::size_t i = 10; i < dst.size(); ++i) dst[i] += Eigen::Vector3d(50, 0, 0);  // drift
  const io::Trajectory est = FromPositions(src), ref = FromPositions(dst);

  // Aligned on the first 10 (noise-free) pairs only, the truth comes back exactly.
  const geometry::Sim3 first = ComputeAlignment(ref, est, AlignmentMode::kSim3, 10);
  EXPECT_NEAR(first.scale(), truth.scale(), 1e-9);
  EXPECT_LT((first.translation() - truth.translation()).norm(), 1e-9);
  // On all pairs the drift pulls it away.
  EXPECT_GT(
      (ComputeAlignment(ref, est, AlignmentMode::kSim3).translation() - truth.translation()).norm(),
      1.0);

  const geometry::Sim3 none = ComputeAlignment(ref, est, AlignmentMode::kNone);
  EXPECT_EQ(none.scale(), 1.0);
  EXPECT_EQ(none.translation().norm(), 0.0);
  const geometry::Sim3 scale_only = ComputeAlignment(ref, est, AlignmentMode::kScale, 10);
  EXPECT_NEAR(scale_only.scale(), truth.scale(), 1e-9);
  EXPECT_EQ(scale_only.translation().norm(), 0.0);
  EXPECT_NEAR(scale_only.rotation().angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
}

TEST(ApplyAlignment, ComposesRotationAndMapsPosition) {
  const geometry::Sim3 S = KnownSim3();
  io::Trajectory t;
  const geometry::SE3 pose(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY())),
                           Eigen::Vector3d(1, 2, 3));
  t.poses.push_back({0.0, pose});
  const io::Trajectory out = ApplyAlignment(S, t);
  EXPECT_LT((out.poses[0].pose.translation() - S * pose.translation()).norm(), 1e-12);
  EXPECT_LT(out.poses[0].pose.rotation().angularDistance(S.rotation() * pose.rotation()), 1e-12);
}

TEST(AlignmentMode, ParsesNamesAndRejectsOthers) {
  EXPECT_EQ(ParseAlignmentMode("sim3"), AlignmentMode::kSim3);
  EXPECT_EQ(ParseAlignmentMode("se3"), AlignmentMode::kSe3);
  EXPECT_EQ(ParseAlignmentMode("none"), AlignmentMode::kNone);
  EXPECT_THROW(ParseAlignmentMode("affine"), InputError);
}

}  // namespace
}  // namespace hgi::eval
