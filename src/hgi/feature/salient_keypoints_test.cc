#include <gtest/gtest.h>

#include <set>

#include <opencv2/imgproc.hpp>

#include "hgi/feature/salient_keypoints.h"

namespace hgi::feature {
namespace {

TEST(SalientKeypoints, FirstDrawFollowsTheWeights) {
  const std::vector<double> weights = {1, 0, 3, 6};  // P = 0.1, 0, 0.3, 0.6
  std::vector<int> first(weights.size(), 0);
  constexpr int kTrials = 20000;
  std::mt19937_64 rng(42);
  for (int t = 0; t < kTrials; ++t) {
    const auto order = WeightedDrawOrder(weights, rng);
    ASSERT_EQ(order.size(), 3u);  // zero-weight patches are never drawn
    ++first[static_cast<std::size_t>(order[0])];
  }
  // Binomial standard deviation at most sqrt(0.25 / 20000) = 0.0035: 4 sigma = 0.014.
  EXPECT_NEAR(first[0] / double(kTrials), 0.1, 0.014);
  EXPECT_EQ(first[1], 0);
  EXPECT_NEAR(first[2] / double(kTrials), 0.3, 0.014);
  EXPECT_NEAR(first[3] / double(kTrials), 0.6, 0.014);
}

TEST(SalientKeypoints, SecondDrawIsWithoutReplacement) {
  // After drawing index 2 (weight 3), index 0 comes next with probability 1 / (1 + 6).
  const std::vector<double> weights = {1, 3, 6};
  int second_zero_given_first_one = 0, first_one = 0;
  std::mt19937_64 rng(3);
  for (int t = 0; t < 40000; ++t) {
    const auto order = WeightedDrawOrder(weights, rng);
    if (order[0] != 1) continue;
    ++first_one;
    if (order[1] == 0) ++second_zero_given_first_one;
  }
  ASSERT_GT(first_one, 10000);
  EXPECT_NEAR(second_zero_given_first_one / double(first_one), 1.0 / 7.0, 0.015);
}

TEST(SalientKeypoints, PatchMeans) {
  cv::Mat m(16, 24, CV_32F, cv::Scalar(0));
  m(cv::Rect(8, 0, 8, 8)).setTo(2);
  m.at<float>(9, 17) = 64;
  const cv::Mat means = PatchMeans(m, 8);
  ASSERT_EQ(means.size(), cv::Size(3, 2));
  EXPECT_DOUBLE_EQ(means.at<double>(0, 1), 2);
  EXPECT_DOUBLE_EQ(means.at<double>(1, 2), 1);
  EXPECT_DOUBLE_EQ(means.at<double>(0, 0), 0);
}

TEST(SalientKeypoints, PixelSelectionUsesTheFinestLevelThatPasses) {
  SalientKeypointSettings s;
  s.border = 0;
  cv::Mat g(8, 8, CV_32F, cv::Scalar(1));
  g.at<float>(3, 5) = 20;  // a strong pixel: passes level 0 at threshold 10
  auto c = SelectPixelInPatch(g, {0, 0, 8, 8}, 10, s);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->pixel, cv::Point(5, 3));
  EXPECT_EQ(c->level, 0);

  // No single pixel passes 10, but a 2x2 cell averaging 8 passes 10 * 0.75 = 7.5; its best
  // pixel is returned.
  g.setTo(1);
  g(cv::Rect(2, 4, 2, 2)).setTo(8);
  g.at<float>(5, 3) = 9;
  c = SelectPixelInPatch(g, {0, 0, 8, 8}, 10, s);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->level, 1);
  EXPECT_EQ(c->pixel, cv::Point(3, 5));

  // Uniform weak gradient: the whole patch (level 3) passes 10 * 0.75^3 = 4.2 only if its
  // mean does; 1 does not, so the draw gives no keypoint.
  g.setTo(1);
  EXPECT_FALSE(SelectPixelInPatch(g, {0, 0, 8, 8}, 10, s));
  g.setTo(5);
  c = SelectPixelInPatch(g, {0, 0, 8, 8}, 10, s);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->level, 3);
}

TEST(SalientKeypoints, DetectionFollowsSaliencyEdgesWithoutDuplicates) {
  // Textured image; saliency is a bright disc, so its gradient (and the patch weights) lives
  // on the disc's rim only.
  cv::Mat gray(240, 320, CV_8U);
  cv::randu(gray, 0, 255);
  cv::Mat saliency(gray.size(), CV_32F, cv::Scalar(0));
  cv::circle(saliency, {160, 120}, 80, cv::Scalar(1), cv::FILLED);
  SalientKeypointSettings s;
  s.max_keypoints = 50;
  const SalientKeypoints result = DetectSalientKeypoints(gray, saliency, s);
  ASSERT_EQ(result.keypoints.size(), 50u);
  std::set<std::pair<int, int>> seen;
  for (const auto& kp : result.keypoints) {
    const double r = cv::norm(kp.pt - cv::Point2f(160, 120));
    EXPECT_NEAR(r, 80, 2 * s.patch_size) << kp.pt;  // inside a patch that straddles the rim
    EXPECT_TRUE(seen.insert({cvRound(kp.pt.x), cvRound(kp.pt.y)}).second) << "duplicate " << kp.pt;
  }
  // The same seed gives the same keypoints; no saliency gradient gives none.
  EXPECT_EQ(DetectSalientKeypoints(gray, saliency, s).keypoints.front().pt,
            result.keypoints.front().pt);
  EXPECT_TRUE(
      DetectSalientKeypoints(gray, cv::Mat::zeros(gray.size(), CV_32F), s).keypoints.empty());
}

TEST(SalientKeypoints, KeypointsKeepClearOfTheBorder) {
  cv::Mat gray(64, 64, CV_8U);
  cv::randu(gray, 0, 255);
  cv::Mat saliency(gray.size(), CV_32F);
  cv::randu(saliency, 0, 1);
  SalientKeypointSettings s;
  const auto kps = DetectSalientKeypoints(gray, saliency, s).keypoints;
  ASSERT_FALSE(kps.empty());
  for (const auto& kp : kps) {
    EXPECT_GE(kp.pt.x, s.border);
    EXPECT_GE(kp.pt.y, s.border);
    EXPECT_LE(kp.pt.x, 64 - s.border);
    EXPECT_LE(kp.pt.y, 64 - s.border);
  }
}

}  // namespace
}  // namespace hgi::feature
