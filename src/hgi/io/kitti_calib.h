#pragma once
// KITTI odometry calib.txt: lines "P0: 12 numbers" (3x4 projection matrices of the cameras).

#include <string>

#include <Eigen/Core>

#include "hgi/geometry/camera.h"

namespace hgi::io {

struct KittiCalibration {
  Eigen::Matrix<double, 3, 4> P0 = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Matrix<double, 3, 4> P1 = Eigen::Matrix<double, 3, 4>::Zero();
  bool has_P1 = false;
  /// Intrinsics of the left gray camera (image size unknown until an image is read).
  geometry::PinholeCamera leftCamera() const;
  /// Stereo baseline in metres from P1 (-P1(0,3) / fx); 0 without P1.
  double baseline() const;
};

KittiCalibration ReadKittiCalibration(const std::string& path);
/// Writes P0..P3 (P1, P3: a stereo partner `baseline` metres to the right) and Tr.
void WriteKittiCalibration(const std::string& path, const geometry::PinholeCamera& camera, double baseline);

}  // namespace hgi::io
