#include "hgi/feature/salient_descriptor.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace hgi::feature {

namespace {

constexpr double kTwoPi = 2.0 * CV_PI;
constexpr double kBinWidth = kTwoPi / kSalientBins;
// Keys' cubic convolution parameter a = -0.5 gives the Catmull-Rom spline.
constexpr double kCubicA = -0.5;

double CubicKernel(double s) {
  s = std::abs(s);
  if (s < 1) return (kCubicA + 2) * s * s * s - (kCubicA + 3) * s * s + 1;
  if (s < 2) return kCubicA * s * s * s - 5 * kCubicA * s * s + 8 * kCubicA * s - 4 * kCubicA;
  return 0;
}

}  // namespace

double CircularCubic(const std::array<double, kSalientBins>& h, double x) {
  const int base = static_cast<int>(std::floor(x));
  double value = 0;
  for (int k = base - 1; k <= base + 2; ++k) {
    const int bin = ((k % kSalientBins) + kSalientBins) % kSalientBins;
    value += h[bin] * CubicKernel(x - k);
  }
  return value;
}

std::array<double, kSalientBins> SmoothHistogram(const std::array<double, kSalientBins>& h,
                                                 double w) {
  std::array<double, kSalientBins> out{};
  for (int i = 0; i < kSalientBins; ++i)
    out[i] = 0.5 * (CircularCubic(h, i - w) + CircularCubic(h, i + w));
  return out;
}

SalientGradients ComputeSalientGradients(const cv::Mat& gray, const SalientDescriptorSettings& s) {
  CV_Assert(gray.type() == CV_8U);
  cv::Mat blurred;
  gray.convertTo(blurred, CV_32F);
  cv::GaussianBlur(blurred, blurred, cv::Size(s.blur_size, s.blur_size), 0, 0,
                   cv::BORDER_REPLICATE);
  // Central differences, as SIFT computes them: I(x+1) - I(x-1).
  const cv::Mat kernel = (cv::Mat_<float>(1, 3) << -1, 0, 1);
  cv::Mat dx, dy;
  cv::filter2D(blurred, dx, CV_32F, kernel, {-1, -1}, 0, cv::BORDER_REPLICATE);
  cv::filter2D(blurred, dy, CV_32F, kernel.t(), {-1, -1}, 0, cv::BORDER_REPLICATE);
  SalientGradients g;
  cv::cartToPolar(dx, dy, g.magnitude, g.orientation);  // angle in [0, 2pi)
  return g;
}

bool SalientDescriptorFits(cv::Point p, cv::Size image) {
  const int half = kSalientRegion / 2;
  return p.x >= half && p.y >= half && p.x + half <= image.width && p.y + half <= image.height;
}

cv::Mat ComputeSalientDescriptors(const cv::Mat& gray, const std::vector<cv::KeyPoint>& keypoints,
                                  const SalientDescriptorSettings& s, std::vector<int>* kept) {
  return ComputeSalientDescriptors(ComputeSalientGradients(gray, s), keypoints, s, kept);
}

cv::Mat ComputeSalientDescriptors(const SalientGradients& g,
                                  const std::vector<cv::KeyPoint>& keypoints,
                                  const SalientDescriptorSettings& s, std::vector<int>* kept) {
  constexpr int kBlocksPerSide = kSalientRegion / kSalientBlock;
  cv::Mat out(0, kSalientDescriptorSize, CV_8U);
  if (kept) kept->clear();
  std::vector<double> values(kSalientDescriptorSize);
  cv::Mat row(1, kSalientDescriptorSize, CV_8U);
  for (std::size_t k = 0; k < keypoints.size(); ++k) {
    const cv::Point centre(cvRound(keypoints[k].pt.x), cvRound(keypoints[k].pt.y));
    if (!SalientDescriptorFits(centre, g.magnitude.size())) continue;
    const cv::Point origin = centre - cv::Point(kSalientRegion / 2, kSalientRegion / 2);
    for (int by = 0; by < kBlocksPerSide; ++by) {
      for (int bx = 0; bx < kBlocksPerSide; ++bx) {
        std::array<double, kSalientBins> histogram{};
        for (int y = 0; y < kSalientBlock; ++y) {
          const int py = origin.y + by * kSalientBlock + y;
          const float* mag = g.magnitude.ptr<float>(py);
          const float* ori = g.orientation.ptr<float>(py);
          for (int x = 0; x < kSalientBlock; ++x) {
            const int px = origin.x + bx * kSalientBlock + x;
            const int bin = std::min(kSalientBins - 1, static_cast<int>(ori[px] / kBinWidth));
            histogram[bin] += mag[px];
          }
        }
        const auto smoothed = SmoothHistogram(histogram, s.smoothing_w);
        std::copy(smoothed.begin(), smoothed.end(),
                  values.begin() + (by * kBlocksPerSide + bx) * kSalientBins);
      }
    }
    // Linear normalisation to [0, 1], then to bytes; a flat region gives all zeros.
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    const double range = *hi - *lo;
    for (int i = 0; i < kSalientDescriptorSize; ++i) {
      const double unit = range > 0 ? (values[i] - *lo) / range : 0.0;
      row.at<uchar>(i) = cv::saturate_cast<uchar>(std::lround(unit * 255.0));
    }
    out.push_back(row);
    if (kept) kept->push_back(static_cast<int>(k));
  }
  return out;
}

}  // namespace hgi::feature
