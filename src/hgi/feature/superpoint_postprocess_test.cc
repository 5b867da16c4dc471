#include <gtest/gtest.h>

#include <cmath>

#include "hgi/feature/superpoint_postprocess.h"
#include "hgi/util/error.h"

namespace hgi::feature {
namespace {

constexpr int kCells = 4;  // a 32x32 px network input

// semi with every cell's dustbin logit high (no keypoint) unless set by Peak().
cv::Mat EmptySemi(int hc = kCells, int wc = kCells) {
  const int size[] = {1, kSuperPointSemiChannels, hc, wc};
  cv::Mat semi(4, size, CV_32F, cv::Scalar(0));
  for (int y = 0; y < hc; ++y)
    for (int x = 0; x < wc; ++x)
      semi.at<float>(cv::Vec4i(0, kSuperPointSemiChannels - 1, y, x)) = 10;
  return semi;
}

// Makes pixel (x, y) of the full-resolution map a keypoint with the given logit.
void Peak(cv::Mat& semi, int x, int y, float logit) {
  const int channel = (y % kSuperPointCell) * kSuperPointCell + x % kSuperPointCell;
  semi.at<float>(cv::Vec4i(0, channel, y / kSuperPointCell, x / kSuperPointCell)) = logit;
}

TEST(SuperPointPostprocess, ProbeOutputsGiveTheDescriptorSizeOrAClearError) {
  static_assert(kSuperPointProbeSide / kSuperPointCell == kCells);
  const int desc_size[] = {1, 128, kCells, kCells};
  const cv::Mat desc(4, desc_size, CV_32F, cv::Scalar(0));
  EXPECT_EQ(SuperPointProbeDescriptorSize({EmptySemi(), desc}, "m.onnx"), 128);
  // semi with a wrong cell grid, desc missing.
  EXPECT_THROW(SuperPointProbeDescriptorSize({EmptySemi(kCells, kCells + 1), desc}, "m.onnx"),
               InputError);
  EXPECT_THROW(SuperPointProbeDescriptorSize({EmptySemi(), cv::Mat()}, "m.onnx"), InputError);
  const int small_desc[] = {1, 128, kCells - 1, kCells};
  try {
    SuperPointProbeDescriptorSize({EmptySemi(), cv::Mat(4, small_desc, CV_32F, cv::Scalar(0))},
                                  "m.onnx");
    ADD_FAILURE() << "a desc on the wrong grid was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "m.onnx");
  }
  const int semi_size[] = {1, kSuperPointSemiChannels - 1, kCells, kCells};
  EXPECT_THROW(
      SuperPointProbeDescriptorSize({cv::Mat(4, semi_size, CV_32F, cv::Scalar(0)), desc}, "m.onnx"),
      InputError);
}

TEST(SuperPointPostprocess, HeatmapIsSoftmaxWithDustbinDroppedAndDepthToSpace) {
  cv::Mat semi = EmptySemi();
  Peak(semi, 13, 10, 12);  // cell (1, 1), channel 2 * 8 + 5
  const cv::Mat heat = SuperPointHeatmap(semi);
  ASSERT_EQ(heat.size(), cv::Size(32, 32));
  // Softmax over 65 logits: 12 at the peak, 10 at the dustbin, 0 elsewhere.
  const double denominator = std::exp(12.0) + std::exp(10.0) + 63.0;
  EXPECT_NEAR(heat.at<float>(10, 13), std::exp(12.0) / denominator, 1e-5);
  EXPECT_NEAR(heat.at<float>(10, 12), 1.0 / denominator, 1e-9);
  // A cell without a peak: every position gets 1 / (e^10 + 64).
  EXPECT_NEAR(heat.at<float>(0, 0), 1.0 / (std::exp(10.0) + 64.0), 1e-9);
}

TEST(SuperPointPostprocess, ThresholdNmsBorderAndTopK) {
  cv::Mat semi = EmptySemi();
  Peak(semi, 13, 10, 14);  // strongest
  Peak(semi, 17, 10, 13);  // 4 px from the strongest, inside its NMS box: suppressed
  Peak(semi, 22, 20, 12);  // far enough: kept
  Peak(semi, 2, 16, 14);   // inside the 4 px border: removed
  Peak(semi, 9, 26, 5);    // probability 0.007, below 0.015: dropped by the threshold
  SuperPointPostprocessSettings s;
  auto kps = SuperPointKeypoints(SuperPointHeatmap(semi), s);
  ASSERT_EQ(kps.size(), 2u);
  EXPECT_EQ(kps[0].pt, cv::Point2f(13, 10));
  EXPECT_EQ(kps[1].pt, cv::Point2f(22, 20));
  EXPECT_GT(kps[0].response, kps[1].response);

  s.max_keypoints = 1;
  kps = SuperPointKeypoints(SuperPointHeatmap(semi), s);
  ASSERT_EQ(kps.size(), 1u);
  EXPECT_EQ(kps[0].pt, cv::Point2f(13, 10));

  s.nms_radius = 1;  // the second peak (4 px away) survives a smaller radius
  s.max_keypoints = 0;
  EXPECT_EQ(SuperPointKeypoints(SuperPointHeatmap(semi), s).size(), 3u);
}

TEST(SuperPointPostprocess, DescriptorsAreBilinearAndUnitLength) {
  // Two channels; cell (x, y) holds the direction (cos a, sin a) with a growing along x, so
  // per-cell normalisation keeps it and bilinear sampling between cell centres mixes it.
  const int size[] = {1, 2, 1, 2};
  cv::Mat desc(4, size, CV_32F);
  desc.at<float>(cv::Vec4i(0, 0, 0, 0)) = 3;  // cell 0: (1, 0) scaled by 3
  desc.at<float>(cv::Vec4i(0, 1, 0, 0)) = 0;
  desc.at<float>(cv::Vec4i(0, 0, 0, 1)) = 0;  // cell 1: (0, 1) scaled by 5
  desc.at<float>(cv::Vec4i(0, 1, 0, 1)) = 5;
  const std::vector<cv::KeyPoint> kps = {
      {{3.5f, 3.5f}, 8}, {{11.5f, 3.5f}, 8}, {{7.5f, 3.5f}, 8}, {{0.f, 0.f}, 8}};
  const cv::Mat d = SampleSuperPointDescriptors(desc, kps);
  ASSERT_EQ(d.size(), cv::Size(2, 4));
  EXPECT_NEAR(d.at<float>(0, 0), 1, 1e-6);  // on cell 0's centre
  EXPECT_NEAR(d.at<float>(1, 1), 1, 1e-6);  // on cell 1's centre
  // Half-way: (0.5, 0.5) after per-cell normalisation, then unit length.
  EXPECT_NEAR(d.at<float>(2, 0), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(d.at<float>(2, 1), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(d.at<float>(3, 0), 1, 1e-6);  // left of the first centre: clamped
  for (int r = 0; r < d.rows; ++r) EXPECT_NEAR(cv::norm(d.row(r)), 1.0, 1e-6);
}

TEST(SuperPointPostprocess, WholeChainGivesOneDescriptorPerKeypoint) {
  cv::Mat semi = EmptySemi();
  Peak(semi, 13, 10, 14);
  Peak(semi, 22, 20, 12);
  const int size[] = {1, 256, kCells, kCells};
  cv::Mat desc(4, size, CV_32F);
  cv::randu(desc, -1, 1);
  const GeometricFeatures f = PostprocessSuperPoint({semi, desc}, {});
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f.descriptors.size(), cv::Size(256, 2));
}

}  // namespace
}  // namespace hgi::feature
