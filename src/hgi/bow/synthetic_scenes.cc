#include "hgi/bow/synthetic_scenes.h"

#include <vector>

#include <opencv2/imgproc.hpp>

namespace hgi::bow {

namespace {

// Scene: blurred noise (sigma in px) under this many shapes of this size range (px).
constexpr double kBackgroundBlurSigma = 3.0;
constexpr int kShapes = 120;
constexpr int kMinShapeSize = 4;
constexpr int kMaxShapeSize = 40;
constexpr int kShapeKinds = 3;  // circle, rectangle, triangle
constexpr int kTriangleCorners = 3;

}  // namespace

cv::Mat SyntheticScene(std::uint64_t seed, cv::Size size) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_8U);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat img;
  cv::GaussianBlur(noise, img, cv::Size(0, 0), kBackgroundBlurSigma);
  cv::normalize(img, img, 0, 255, cv::NORM_MINMAX);
  for (int i = 0; i < kShapes; ++i) {
    const cv::Point p(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Scalar color(rng.uniform(0, 256));
    const int r = rng.uniform(kMinShapeSize, kMaxShapeSize);
    switch (rng.uniform(0, kShapeKinds)) {
      case 0:
        cv::circle(img, p, r, color, cv::FILLED, cv::LINE_AA);
        break;
      case 1:
        cv::rectangle(img, p, p + cv::Point(r, rng.uniform(kMinShapeSize, kMaxShapeSize)), color,
                      cv::FILLED);
        break;
      default: {
        std::vector<cv::Point> triangle;
        for (int v = 0; v < kTriangleCorners; ++v)
          triangle.push_back(p + cv::Point(rng.uniform(-r, r), rng.uniform(-r, r)));
        cv::fillConvexPoly(img, triangle, color, cv::LINE_AA);
      }
    }
  }
  return img;
}

RevisitChange RevisitChange::Hard() {
  RevisitChange c;
  c.max_rotation_deg = 12.0;
  c.max_scale = 1.2;
  c.max_shift_px = 60.0;
  c.max_perspective = 1e-4;
  c.max_gain_change = 0.3;
  c.max_offset = 30.0;
  c.noise_sigma = 8.0;
  c.blur_sigma = 1.0;
  return c;
}

cv::Mat SyntheticRevisit(const cv::Mat& scene, std::uint64_t seed, const RevisitChange& change) {
  cv::RNG rng(seed);
  const double angle = rng.uniform(-change.max_rotation_deg, change.max_rotation_deg);
  const double scale = rng.uniform(1.0 / change.max_scale, change.max_scale);
  const cv::Point2f centre(scene.cols / 2.f, scene.rows / 2.f);
  cv::Mat h = cv::Mat::eye(3, 3, CV_64F);
  cv::getRotationMatrix2D(centre, angle, scale).copyTo(h.rowRange(0, 2));
  h.at<double>(0, 2) += rng.uniform(-change.max_shift_px, change.max_shift_px);
  h.at<double>(1, 2) += rng.uniform(-change.max_shift_px, change.max_shift_px);
  h.at<double>(2, 0) = rng.uniform(-change.max_perspective, change.max_perspective);
  h.at<double>(2, 1) = rng.uniform(-change.max_perspective, change.max_perspective);
  cv::Mat warped;
  cv::warpPerspective(scene, warped, h, scene.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  if (change.blur_sigma > 0) cv::GaussianBlur(warped, warped, cv::Size(0, 0), change.blur_sigma);
  cv::Mat noise(scene.size(), CV_16S);
  rng.fill(noise, cv::RNG::NORMAL, 0, change.noise_sigma);
  cv::Mat out;
  const double gain = rng.uniform(1.0 - change.max_gain_change, 1.0 + change.max_gain_change);
  warped.convertTo(out, CV_16S, gain, rng.uniform(-change.max_offset, change.max_offset));
  out += noise;
  out.convertTo(out, CV_8U);
  return out;
}

}  // namespace hgi::bow
