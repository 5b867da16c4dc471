#include <gtest/gtest.h>

#include <cmath>

#include "hgi/loop/fusion.h"

namespace hgi::loop {
namespace {

TEST(Fusion, KernelValues) {
  EXPECT_DOUBLE_EQ(FusionKernel(0.0), 1.0);
  EXPECT_NEAR(FusionKernel(1.0), 1.0 - std::exp(-1.0), 1e-15);  // 0.632121
  EXPECT_NEAR(FusionKernel(0.5), 1.0 - std::exp(-2.0), 1e-15);  // 0.864665
  EXPECT_NEAR(FusionKernel(0.1), 1.0 - std::exp(-10.0), 1e-15);
  // Decreasing in x.
  EXPECT_GT(FusionKernel(0.2), FusionKernel(0.3));
}

TEST(Fusion, HandComputedScores) {
  const FusionSettings s;  // w_s 0.3, w_g 0.7
  // Both models certain (distance 0): s = F(0) * F(0) = 1.
  EXPECT_DOUBLE_EQ(FuseDistances(0.0, 0.0, s), 1.0);
  // d_s = 0.2, d_g = 0.1: |diff| = 0.1, weighted = 0.06 + 0.07 = 0.13.
  // F(0.1) = 1 - e^-10 = 0.9999546, F(0.13) = 1 - e^-7.6923 = 0.9995432; s = 0.9994983.
  EXPECT_NEAR(FuseDistances(0.2, 0.1, s), (1 - std::exp(-10.0)) * (1 - std::exp(-1 / 0.13)), 1e-12);
  EXPECT_NEAR(FuseDistances(0.2, 0.1, s), 0.9994983, 1e-6);
  // d_s = 0.6, d_g = 0.9: |diff| = 0.3, weighted = 0.18 + 0.63 = 0.81.
  // F(0.3) = 0.9643260, F(0.81) = 0.7090395; s = 0.6837453: below s_th = 0.82.
  EXPECT_NEAR(FuseDistances(0.6, 0.9, s), 0.6837453, 1e-6);
  EXPECT_LT(FuseDistances(0.6, 0.9, s), s.threshold);
  // Both distances 1 (nothing in common): s = F(0) * F(1) = 0.632: the floor DESIGN.md notes
  // for equal distances; disagreement lowers it further, to F(1)^2 ~ 0.40 at worst.
  EXPECT_NEAR(FuseDistances(1.0, 1.0, s), 1 - std::exp(-1.0), 1e-12);
  EXPECT_NEAR(FuseDistances(0.0, 1.0, s), (1 - std::exp(-1.0)) * (1 - std::exp(-1 / 0.7)), 1e-12);
}

TEST(Fusion, ScoreToDistanceClamps) {
  EXPECT_DOUBLE_EQ(ScoreToDistance(0.05, 0.1), 0.5);
  EXPECT_DOUBLE_EQ(ScoreToDistance(0.3, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(ScoreToDistance(0.0, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(ScoreToDistance(0.5, 0.0), 1.0);
}

TEST(ScoreNormaliser, Kinds) {
  NormaliserSettings c;
  c.constant = 0.2;
  EXPECT_DOUBLE_EQ(ScoreNormaliser(c).normaliser(0.9), 0.2);

  NormaliserSettings p;
  p.kind = NormaliserKind::kPreviousFrame;
  EXPECT_DOUBLE_EQ(ScoreNormaliser(p).normaliser(0.4), 0.4);
  EXPECT_DOUBLE_EQ(ScoreNormaliser(p).normaliser(0.0), p.min_normaliser);
  EXPECT_DOUBLE_EQ(ScoreNormaliser(p).normaliser(-1.0), p.constant);  // no previous frame

  NormaliserSettings q;
  q.kind = NormaliserKind::kRunningQuantile;
  q.quantile = 0.5;
  q.window = 5;
  ScoreNormaliser n(q);
  for (double v : {0.9, 0.1, 0.2, 0.3, 0.4, 0.5}) n.observeBestScore(v);  // 0.9 falls out
  EXPECT_DOUBLE_EQ(n.normaliser(-1), 0.3);
}

}  // namespace
}  // namespace hgi::loop
