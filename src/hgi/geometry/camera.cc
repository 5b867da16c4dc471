#include "hgi/geometry/camera.h"

#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace hgi::geometry {

namespace {
// Fixed-point iterations of the radial-tangential inverse and their convergence bound
// (normalised coordinates): enough for EuRoC-strength barrel distortion at the corners.
constexpr int kUndistortIterations = 40;
constexpr double kUndistortEpsilon = 1e-10;
}  // namespace

std::string ToString(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone: return "none";
    case DistortionModel::kRadialTangential: return "radial-tangential";
    case DistortionModel::kEquidistant: return "equidistant";
  }
  return "unknown";
}

bool PinholeCamera::hasDistortion() const {
  if (distortion == DistortionModel::kNone) return false;
  for (double c : coeffs)
    if (c != 0.0) return true;
  return false;
}

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

cv::Mat PinholeCamera::cvK() const { return (cv::Mat_<double>(3, 3) << fx, 0, cx, 0, fy, cy, 0, 0, 1); }

cv::Mat PinholeCamera::cvDistortion() const {
  if (distortion == DistortionModel::kEquidistant)
    return (cv::Mat_<double>(4, 1) << coeffs[0], coeffs[1], coeffs[2], coeffs[3]);
  return (cv::Mat_<double>(5, 1) << coeffs[0], coeffs[1], coeffs[2], coeffs[3], coeffs[4]);
}

bool PinholeCamera::project(const Eigen::Vector3d& p_c, Eigen::Vector2d* pixel) const {
  if (p_c.z() <= 0) return false;
  double x = p_c.x() / p_c.z();
  double y = p_c.y() / p_c.z();
  if (distortion == DistortionModel::kRadialTangential) {
    const double r2 = x * x + y * y;
    const double radial = 1 + coeffs[0] * r2 + coeffs[1] * r2 * r2 + coeffs[4] * r2 * r2 * r2;
    const double xd = x * radial + 2 * coeffs[2] * x * y + coeffs[3] * (r2 + 2 * x * x);
    const double yd = y * radial + coeffs[2] * (r2 + 2 * y * y) + 2 * coeffs[3] * x * y;
    x = xd;
    y = yd;
  } else if (distortion == DistortionModel::kEquidistant) {
    const double r = std::sqrt(x * x + y * y);
    if (r > 1e-12) {
      const double th = std::atan(r);
      const double th2 = th * th;
      const double thd = th * (1 + th2 * (coeffs[0] + th2 * (coeffs[1] + th2 * (coeffs[2] + th2 * coeffs[3]))));
      x *= thd / r;
      y *= thd / r;
    }
  }
  *pixel = Eigen::Vector2d(fx * x + cx, fy * y + cy);
  return true;
}

std::vector<cv::Point2f> PinholeCamera::undistortPoints(const std::vector<cv::Point2f>& pixels) const {
  if (!hasDistortion() || pixels.empty()) return pixels;
  std::vector<cv::Point2f> out;
  const cv::Mat K = cvK();
  if (distortion == DistortionModel::kEquidistant)
    cv::fisheye::undistortPoints(pixels, out, K, cvDistortion(), cv::noArray(), K);
  else  // OpenCV's default 5 iterations leave tenths of a pixel near strongly distorted corners.
    cv::undistortPoints(pixels, out, K, cvDistortion(), cv::noArray(), K,
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, kUndistortIterations,
                                         kUndistortEpsilon));
  return out;
}

PinholeCamera PinholeCamera::undistorted() const {
  PinholeCamera c = *this;
  c.distortion = DistortionModel::kNone;
  c.coeffs = {0, 0, 0, 0, 0};
  return c;
}

PinholeCamera PinholeCamera::scaled(double factor) const {
  PinholeCamera c = *this;
  c.width = static_cast<int>(std::lround(width * factor));
  c.height = static_cast<int>(std::lround(height * factor));
  // Pixel centres: the continuous coordinate of pixel (0,0)'s centre is 0.5 before and after.
  c.fx = fx * factor;
  c.fy = fy * factor;
  c.cx = (cx + 0.5) * factor - 0.5;
  c.cy = (cy + 0.5) * factor - 0.5;
  return c;
}

std::string PinholeCamera::describe() const {
  std::ostringstream s;
  s << width << "x" << height << " fx=" << fx << " fy=" << fy << " cx=" << cx << " cy=" << cy
    << " distortion=" << ToString(distortion);
  if (distortion != DistortionModel::kNone) {
    s << " [";
    for (size_t i = 0; i < coeffs.size(); ++i) s << (i ? " " : "") << coeffs[i];
    s << "]";
  }
  return s.str();
}

UndistortionMap::UndistortionMap(const PinholeCamera& camera) {
  identity_ = !camera.hasDistortion();
  if (identity_) return;
  const cv::Size size(camera.width, camera.height);
  const cv::Mat K = camera.cvK();
  if (camera.distortion == DistortionModel::kEquidistant)
    cv::fisheye::initUndistortRectifyMap(K, camera.cvDistortion(), cv::Mat(), K, size, CV_16SC2, map1_, map2_);
  else
    cv::initUndistortRectifyMap(K, camera.cvDistortion(), cv::Mat(), K, size, CV_16SC2, map1_, map2_);
}

cv::Mat UndistortionMap::apply(const cv::Mat& image) const {
  if (identity_) return image;
  cv::Mat out;
  cv::remap(image, out, map1_, map2_, cv::INTER_LINEAR);
  return out;
}

}  // namespace hgi::geometry
