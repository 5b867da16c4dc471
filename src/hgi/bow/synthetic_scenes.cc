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

}  // namespace hgi::bow
