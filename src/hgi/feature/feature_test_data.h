#pragma once
// Shared real inputs for the feature tests: KITTI 06 frames with the ground-truth fundamental
// matrix between two of them, and the churchill homography pairs. Test-only (header only).

#include <cstdio>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "hgi/io/kitti_calib.h"
#include "hgi/io/trajectory.h"
#include "test_data.h"

namespace hgi::feature::test_data {

inline std::string KittiFramePath(int frame) {
  char name[48];
  std::snprintf(name, sizeof(name), "kitti_frames/kitti06-%02d.png", frame);
  return name;
}

/// F with x_b^T F x_a = 0 between KITTI 06 frames a and b, from the ground-truth poses and P0
/// in `kitti_dir` (the shared data's kitti folder).
inline cv::Matx33d KittiFundamental(const std::string& kitti_dir, int a, int b) {
  const io::Trajectory poses = io::ReadKittiPoses(kitti_dir + "/poses/06.txt");
  const io::KittiCalibration calib = io::ReadKittiCalibration(kitti_dir + "/calib/06.txt");
  const geometry::SE3 b_from_a = poses.poses.at(b).pose.inverse() * poses.poses.at(a).pose;
  const Eigen::Matrix3d R = b_from_a.rotationMatrix();
  const Eigen::Vector3d t = b_from_a.translation();
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d K = calib.P0.leftCols<3>();
  const Eigen::Matrix3d F = K.inverse().transpose() * tx * R * K.inverse();
  cv::Matx33d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = F(r, c);
  return out;
}

/// Homography from churchill image 1 to image k, read from `churchill_dir`.
inline cv::Matx33d ChurchillHomography(const std::string& churchill_dir, int k) {
  std::ifstream in(churchill_dir + "/H_1_" + std::to_string(k));
  cv::Matx33d H;
  for (int i = 0; i < 9; ++i) in >> H.val[i];
  return H;
}

}  // namespace hgi::feature::test_data
