#pragma once
// Match-quality figures of a geometric extractor on the shared real images, reported as
// benchmark counters beside the timings:
//   KITTI 06 frames 12-13 (consecutive, 1.19 m) and 1-12 (13.1 m apart): keypoints, mutual
//   nearest-neighbour matches, share fitting a RANSAC fundamental matrix (1 working pixel),
//   share consistent with the ground-truth epipolar geometry (1 and 2 working pixels);
//   churchill 1-k: share of mutual matches within 3 px of the ground-truth homography.

#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

#include "bench_data.h"
#include "hgi/feature/matching.h"
#include "hgi/feature/superpoint.h"
#include "hgi/io/kitti_calib.h"
#include "hgi/io/trajectory.h"

namespace hgi::bench {

// "A few pixels" (the homography data's README).
constexpr double kHomographyPx = 3.0;

inline cv::Mat SharedGray(const std::string& relative) {
  const auto path = FromEnv("HGI_DATA", relative);
  return path ? cv::imread(*path, cv::IMREAD_GRAYSCALE) : cv::Mat();
}

inline cv::Matx33d KittiGroundTruthF(int a, int b) {
  const std::string kitti = *FromEnv("HGI_DATA", "kitti");
  const io::Trajectory poses = io::ReadKittiPoses(kitti + "/poses/06.txt");
  const Eigen::Matrix3d K = io::ReadKittiCalibration(kitti + "/calib/06.txt").P0.leftCols<3>();
  const geometry::SE3 b_from_a = poses.poses.at(b).pose.inverse() * poses.poses.at(a).pose;
  const Eigen::Vector3d t = b_from_a.translation();
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d F = K.inverse().transpose() * tx * b_from_a.rotationMatrix() * K.inverse();
  cv::Matx33d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = F(r, c);
  return out;
}

/// Adds the KITTI counters; `working_px` is one working-resolution pixel in image pixels.
inline void AddKittiCounters(benchmark::State& state, feature::GeometricExtractor& extractor,
                             double working_px) {
  const cv::Mat f1 = SharedGray("kitti_frames/kitti06-01.png"),
                f12 = SharedGray("kitti_frames/kitti06-12.png"),
                f13 = SharedGray("kitti_frames/kitti06-13.png");
  if (f1.empty() || f12.empty() || f13.empty() || !FromEnv("HGI_DATA", "kitti/poses/06.txt"))
    return;
  const auto k1 = extractor.extract(f1), k12 = extractor.extract(f12), k13 = extractor.extract(f13);
  const auto near = feature::MutualNearestNeighbours(k12.descriptors, k13.descriptors);
  const auto far = feature::MutualNearestNeighbours(k1.descriptors, k12.descriptors);
  const cv::Matx33d F_near = KittiGroundTruthF(12, 13), F_far = KittiGroundTruthF(1, 12);
  state.counters["kp12"] = static_cast<double>(k12.size());
  state.counters["mnn12_13"] = static_cast<double>(near.size());
  state.counters["ransac12_13"] =
      feature::FundamentalInliers(k12.keypoints, k13.keypoints, near, working_px).ratio();
  state.counters["gt12_13"] =
      feature::EpipolarConsistent(k12.keypoints, k13.keypoints, near, F_near, working_px).ratio();
  state.counters["mnn1_12"] = static_cast<double>(far.size());
  const auto gt_far =
      feature::EpipolarConsistent(k1.keypoints, k12.keypoints, far, F_far, 2 * working_px);
  state.counters["gt1_12"] = gt_far.ratio();
  state.counters["gt1_12_n"] = gt_far.inliers;
}

/// Adds the churchill counters h2 .. h6 (share of mutual matches consistent with H_1_k).
inline void AddChurchillCounters(benchmark::State& state, feature::GeometricExtractor& extractor) {
  const cv::Mat base = SharedGray("homography/churchill/1.ppm");
  if (base.empty()) return;
  const auto a = extractor.extract(base);
  for (int k = 2; k <= 6; ++k) {
    const auto b =
        extractor.extract(SharedGray("homography/churchill/" + std::to_string(k) + ".ppm"));
    std::ifstream in(*FromEnv("HGI_DATA", "homography/churchill/H_1_" + std::to_string(k)));
    cv::Matx33d H;
    for (double& v : H.val) in >> v;
    const auto check = feature::HomographyConsistent(
        a.keypoints, b.keypoints, feature::MutualNearestNeighbours(a.descriptors, b.descriptors), H,
        kHomographyPx);
    state.counters["h" + std::to_string(k)] = check.ratio();
    state.counters["h" + std::to_string(k) + "_n"] = check.matches;
  }
}

}  // namespace hgi::bench
