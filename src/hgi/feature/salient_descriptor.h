#pragma once
// Salient descriptor of the HGI paper (its Algorithm 1): a SIFT-like histogram of gradient
// orientations over a 16x16 region, without rotation or scale normalisation, smoothed by
// shifted cubic interpolation and normalised linearly to uint8[128].

#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace hgi::feature {

struct SalientDescriptorSettings {
  int blur_size = 5;         ///< HGI.SalientDescriptor.blurSize, Gaussian kernel side (paper: 5)
  double smoothing_w = 0.3;  ///< HGI.SalientDescriptor.w, shift of the cubic smoothing (paper: 0.3)
};

/// Region side, block side and orientation bins of Algorithm 1: 16x16 px in 4x4 blocks of
/// 4x4 px with 8 bins of pi/4 each, 16 * 8 = 128 values.
inline constexpr int kSalientRegion = 16;
inline constexpr int kSalientBlock = 4;
inline constexpr int kSalientBins = 8;
inline constexpr int kSalientDescriptorSize =
    (kSalientRegion / kSalientBlock) * (kSalientRegion / kSalientBlock) * kSalientBins;

/// Cubic (Catmull-Rom, Keys a = -0.5) interpolant of a circular histogram at position x.
double CircularCubic(const std::array<double, kSalientBins>& histogram, double x);
/// H[i] = (c(i - w) + c(i + w)) / 2 for each bin.
std::array<double, kSalientBins> SmoothHistogram(const std::array<double, kSalientBins>& histogram,
                                                 double w);

/// Gradient magnitude and orientation in [0, 2pi) of the blurred image (central differences),
/// computed once per image and shared by all its descriptors.
struct SalientGradients {
  cv::Mat magnitude;    ///< CV_32F
  cv::Mat orientation;  ///< CV_32F, radians
};
SalientGradients ComputeSalientGradients(const cv::Mat& gray,
                                         const SalientDescriptorSettings& settings);

/// True when the 16x16 region around the pixel lies inside the image (8 px from the border).
bool SalientDescriptorFits(cv::Point pixel, cv::Size image);

/// Descriptors of `keypoints` (rounded to pixels); keypoints whose region leaves the image
/// are skipped and their indices left out of `kept`. Returns CV_8U, one 128-byte row each.
cv::Mat ComputeSalientDescriptors(const cv::Mat& gray, const std::vector<cv::KeyPoint>& keypoints,
                                  const SalientDescriptorSettings& settings,
                                  std::vector<int>* kept = nullptr);
/// Same, from precomputed gradients.
cv::Mat ComputeSalientDescriptors(const SalientGradients& gradients,
                                  const std::vector<cv::KeyPoint>& keypoints,
                                  const SalientDescriptorSettings& settings,
                                  std::vector<int>* kept = nullptr);

}  // namespace hgi::feature
