#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hgi/feature/salient_descriptor.h"

namespace hgi::feature {
namespace {

constexpr int kSide = 64;

// A linear ramp whose gradient points along angle `theta` (image axes: x right, y down).
cv::Mat Ramp(double theta, double slope = 3.0) {
  cv::Mat img(kSide, kSide, CV_8U);
  for (int y = 0; y < kSide; ++y)
    for (int x = 0; x < kSide; ++x)
      img.at<uchar>(y, x) = cv::saturate_cast<uchar>(
          128 + slope * (std::cos(theta) * (x - 32) + std::sin(theta) * (y - 32)));
  return img;
}

std::array<double, kSalientBins> Delta(int bin) {
  std::array<double, kSalientBins> h{};
  h[bin] = 1;
  return h;
}

TEST(SalientDescriptor, SmoothingMatchesHandComputedCubicValues) {
  // Catmull-Rom kernel W(s) = 1.5|s|^3 - 2.5|s|^2 + 1 (|s| < 1), -0.5|s|^3 + 2.5|s|^2 - 4|s| + 2
  // (1 <= |s| < 2). A unit spike at bin 0 with w = 0.3:
  //   H[0] = W(0.3) = 0.8155,  H[1] = (W(0.7) + W(1.3)) / 2 = (0.2895 - 0.0735) / 2 = 0.108,
  //   H[2] = (W(1.7) + W(2.3)) / 2 = (-0.0315 + 0) / 2 = -0.01575, and H[7] = H[1] by symmetry.
  const auto h = SmoothHistogram(Delta(0), 0.3);
  EXPECT_NEAR(h[0], 0.8155, 1e-12);
  EXPECT_NEAR(h[1], 0.108, 1e-12);
  EXPECT_NEAR(h[7], 0.108, 1e-12);
  EXPECT_NEAR(h[2], -0.01575, 1e-12);
  EXPECT_NEAR(h[6], -0.01575, 1e-12);
  EXPECT_NEAR(h[4], 0.0, 1e-12);
  // The interpolant passes through the samples and wraps around the circle.
  const std::array<double, kSalientBins> ramp = {0, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_NEAR(CircularCubic(ramp, 3), 3, 1e-12);
  EXPECT_NEAR(CircularCubic(ramp, 3.5), 3.5, 1e-12);  // linear data between interior samples
  EXPECT_NEAR(CircularCubic(Delta(0), 8), 1, 1e-12);
  // w = 0 is the identity.
  const auto same = SmoothHistogram(ramp, 0);
  for (int i = 0; i < kSalientBins; ++i) EXPECT_NEAR(same[i], ramp[i], 1e-12);
}

TEST(SalientDescriptor, SingleOrientationGradientLandsInItsBin) {
  const SalientDescriptorSettings s;
  for (int bin = 0; bin < kSalientBins; ++bin) {
    const double theta = (bin + 0.5) * CV_PI / 4;  // the middle of the bin
    std::vector<int> kept;
    const cv::Mat d = ComputeSalientDescriptors(Ramp(theta), {cv::KeyPoint(32, 32, 8)}, s, &kept);
    ASSERT_EQ(d.rows, 1);
    // All sixteen blocks peak at `bin` with (nearly, as pixel rounding varies the magnitude a
    // little from block to block) 255; the neighbours of the spike get
    // (0.108 + 0.01575) / (0.8155 + 0.01575) = 0.149 of the range, i.e. 38.
    for (int block = 0; block < 16; ++block) {
      const uchar* h = d.ptr<uchar>(0) + block * kSalientBins;
      EXPECT_EQ(std::max_element(h, h + kSalientBins) - h, bin) << "block " << block;
      EXPECT_GE(h[bin], 250) << "bin " << bin << " block " << block;
      EXPECT_NEAR(h[(bin + 1) % 8], 38, 2) << "bin " << bin;
      EXPECT_NEAR(h[(bin + 7) % 8], 38, 2) << "bin " << bin;
      EXPECT_EQ(h[(bin + 2) % 8], 0);
      EXPECT_NEAR(h[(bin + 4) % 8], 5, 1);  // zero bins: 0.01575 / 0.83125 * 255 = 4.8
    }
    EXPECT_EQ(*std::max_element(d.ptr<uchar>(0), d.ptr<uchar>(0) + d.cols), 255);
  }
}

TEST(SalientDescriptor, RangeLengthAndBorder) {
  cv::Mat img(kSide, kSide, CV_8U);
  cv::randu(img, 0, 255);
  const std::vector<cv::KeyPoint> kps = {
      {{8.f, 8.f}, 8}, {{7.f, 20.f}, 8}, {{56.f, 56.f}, 8}, {{57.f, 30.f}, 8}, {{30.4f, 30.6f}, 8}};
  std::vector<int> kept;
  const cv::Mat d = ComputeSalientDescriptors(img, kps, {}, &kept);
  EXPECT_EQ(d.type(), CV_8U);
  EXPECT_EQ(d.cols, kSalientDescriptorSize);
  EXPECT_EQ(kSalientDescriptorSize, 128);
  EXPECT_EQ(kept, (std::vector<int>{0, 2, 4}));  // 7 px and 57 px (> 64 - 8) are too close
  for (int r = 0; r < d.rows; ++r) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(d.row(r), &lo, &hi);
    EXPECT_EQ(lo, 0);  // linear normalisation spans the full byte range
    EXPECT_EQ(hi, 255);
  }
  // A flat region has no gradient: all zeros, not NaN.
  const cv::Mat flat =
      ComputeSalientDescriptors(cv::Mat(kSide, kSide, CV_8U, cv::Scalar(90)), {kps[2]}, {});
  EXPECT_EQ(cv::countNonZero(flat), 0);
}

TEST(SalientDescriptor, NoRotationNormalisation) {
  // The paper's descriptor is not rotated to a dominant orientation: turning the gradient
  // by a quarter turn moves the peak by two bins.
  const cv::Mat a = ComputeSalientDescriptors(Ramp(CV_PI / 8), {cv::KeyPoint(32, 32, 8)}, {});
  const cv::Mat b =
      ComputeSalientDescriptors(Ramp(CV_PI / 8 + CV_PI / 2), {cv::KeyPoint(32, 32, 8)}, {});
  EXPECT_GE(a.at<uchar>(0, 0), 250);
  EXPECT_GE(b.at<uchar>(0, 2), 250);
  EXPECT_LT(a.at<uchar>(0, 2), 10);
  EXPECT_LT(b.at<uchar>(0, 0), 10);
}

}  // namespace
}  // namespace hgi::feature
