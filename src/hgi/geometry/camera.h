#pragma once
// Pinhole camera with optional lens distortion (OpenCV's radial-tangential model, as ORB-SLAM2's
// Camera.k1..k3/p1/p2 keys, or the equidistant fisheye model of EuRoC/Kalibr "equidistant").

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace hgi::geometry {

enum class DistortionModel { kNone, kRadialTangential, kEquidistant };

std::string ToString(DistortionModel model);

struct PinholeCamera {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  DistortionModel distortion = DistortionModel::kNone;
  /// Radial-tangential: k1 k2 p1 p2 k3. Equidistant: k1 k2 k3 k4 (last unused).
  std::array<double, 5> coeffs{0, 0, 0, 0, 0};

  bool valid() const { return width > 0 && height > 0 && fx > 0 && fy > 0; }
  bool hasDistortion() const;
  Eigen::Matrix3d K() const;
  cv::Mat cvK() const;
  cv::Mat cvDistortion() const;

  /// Projects a point in camera coordinates (z forward) to a pixel, distortion included.
  /// Returns false when the point is behind the camera.
  bool project(const Eigen::Vector3d& p_c, Eigen::Vector2d* pixel) const;
  /// Pixels to undistorted pixels (the ideal pinhole with the same K).
  std::vector<cv::Point2f> undistortPoints(const std::vector<cv::Point2f>& pixels) const;
  /// The same camera without distortion (K unchanged), for undistorted images and keypoints.
  PinholeCamera undistorted() const;
  /// A camera for the image scaled by factor (intrinsics scaled, distortion unchanged).
  PinholeCamera scaled(double factor) const;
  std::string describe() const;
};

/// Remaps a distorted image to the ideal pinhole camera with the same K. Maps are cached by
/// the caller through UndistortionMap.
class UndistortionMap {
 public:
  explicit UndistortionMap(const PinholeCamera& camera);
  cv::Mat apply(const cv::Mat& image) const;

 private:
  bool identity_ = true;
  cv::Mat map1_, map2_;
};

}  // namespace hgi::geometry
