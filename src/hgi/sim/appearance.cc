#include "hgi/sim/appearance.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "hgi/sim/random.h"

namespace hgi::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr std::uint64_t kExposureStream = 101;
constexpr std::uint64_t kNoiseStream = 102;
// Sum of two uniforms has variance 1/6: this scale gives unit standard deviation.
constexpr float kTriangularToUnit = 2.449489743f;
}  // namespace

Appearance::Appearance(const AppearanceSettings& settings, const geometry::PinholeCamera& camera,
                       std::uint64_t seed)
    : settings_(settings), seed_(DeriveSeed(seed, kNoiseStream)) {
  Rng rng(DeriveSeed(seed, kExposureStream));
  for (int i = 0; i < settings.exposure_waves; ++i)
    waves_.push_back({rng.uniform(settings.exposure_period_min, settings.exposure_period_max),
                      rng.uniform(0, kTwoPi), rng.uniform(0.5, 1.0)});
  // Vignetting falls with the squared distance from the principal point, reaching
  // 1 - vignetting at the farthest corner.
  vignette_.create(camera.height, camera.width, CV_32F);
  const double r2_max =
      std::max({camera.cx * camera.cx, (camera.width - camera.cx) * (camera.width - camera.cx)}) +
      std::max({camera.cy * camera.cy, (camera.height - camera.cy) * (camera.height - camera.cy)});
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const double r2 = (x - camera.cx) * (x - camera.cx) + (y - camera.cy) * (y - camera.cy);
      vignette_.at<float>(y, x) = static_cast<float>(1.0 - settings.vignetting * r2 / r2_max);
    }
}

double Appearance::exposure(double t) const {
  double sum = 0, weights = 0;
  for (const auto& w : waves_) {
    sum += w.weight * std::sin(kTwoPi * t / w.period + w.phase);
    weights += w.weight;
  }
  return 1.0 + (weights > 0 ? settings_.exposure_amplitude * sum / weights : 0.0);
}

cv::Mat Appearance::apply(const cv::Mat& image, int frame, double time) const {
  cv::Mat work;
  if (settings_.blur_sigma > 0)
    cv::GaussianBlur(image, work, cv::Size(0, 0), settings_.blur_sigma, settings_.blur_sigma,
                     cv::BORDER_REFLECT);
  else
    work = image.clone();
  const auto gain = static_cast<float>(exposure(time));
  const auto sigma = static_cast<float>(settings_.noise_sigma) * kTriangularToUnit;
  const std::uint64_t frame_seed = Mix64(seed_ + static_cast<std::uint64_t>(frame));
  cv::Mat out(image.size(), CV_8U);
  for (int y = 0; y < work.rows; ++y) {
    const float* in = work.ptr<float>(y);
    const float* vig = vignette_.ptr<float>(y);
    auto* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < work.cols; ++x) {
      float v = in[x] * vig[x] * gain;
      if (sigma > 0) {
        const auto ux = static_cast<std::uint64_t>(x), uy = static_cast<std::uint64_t>(y);
        v += sigma * (HashUnit(frame_seed, uy, ux) + HashUnit(frame_seed ^ 1, uy, ux) - 1.f);
      }
      o[x] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
  return out;
}

}  // namespace hgi::sim
