#pragma once
// What makes a revisit differ from the first visit besides the vehicles: slow exposure
// drift, lens blur, vignetting and sensor noise. All of it is a function of the frame index
// and the seed, so the same arguments give the same bytes.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/geometry/camera.h"

namespace hgi::sim {

struct AppearanceSettings {
  double blur_sigma = 0.6;           ///< lens blur, output pixels (0: none)
  double vignetting = 0.3;           ///< darkening at the image corners, fraction
  double noise_sigma = 2.0;          ///< sensor noise, gray levels (0: none)
  double exposure_amplitude = 0.15;  ///< peak relative exposure change
  double exposure_period_min = 40;   ///< seconds, shortest drift wave
  double exposure_period_max = 160;  ///< seconds, longest drift wave
  int exposure_waves = 3;            ///< sum of this many slow sine waves
};

class Appearance {
 public:
  Appearance(const AppearanceSettings& settings, const geometry::PinholeCamera& camera,
             std::uint64_t seed);

  /// Relative exposure at time t (seconds), around 1.
  double exposure(double t) const;
  /// Applies blur, vignetting, exposure and noise to a CV_32F image; returns CV_8U.
  cv::Mat apply(const cv::Mat& image, int frame, double time) const;

 private:
  struct Wave {
    double period, phase, weight;
  };
  AppearanceSettings settings_;
  std::uint64_t seed_;
  std::vector<Wave> waves_;
  cv::Mat vignette_;  ///< CV_32F gain per pixel
};

}  // namespace hgi::sim
