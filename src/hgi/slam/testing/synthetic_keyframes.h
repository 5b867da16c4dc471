#pragma once
// Synthetic keyframes for loop-closing tests: scene points seen by keyframes at chosen poses,
// one keypoint per point with a chosen descriptor, so that matching and verification can be
// tested without rendering.

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "hgi/feature/orb_extractor.h"
#include "hgi/geometry/se3.h"
#include "hgi/slam/data/camera_geometry.h"
#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/testing/box_world.h"

namespace hgi::slam::testing {

inline std::shared_ptr<const CameraGeometry> Camera() {
  static const feature::OrbExtractor extractor;
  return CameraGeometry::Create(testing::TestCamera(), extractor);
}

using Descriptors = std::vector<cv::Mat>;  // one 1x32 row per scene point

inline Descriptors RandomDescriptors(std::size_t n, std::mt19937& rng) {
  std::uniform_int_distribution<int> byte(0, 255);
  Descriptors out;
  for (std::size_t i = 0; i < n; ++i) {
    cv::Mat d(1, 32, CV_8U);
    for (int b = 0; b < 32; ++b) d.at<std::uint8_t>(0, b) = static_cast<std::uint8_t>(byte(rng));
    out.push_back(d);
  }
  return out;
}

// The same texture seen again: `bits` random bits of each descriptor flipped.
inline Descriptors Flipped(const Descriptors& in, int bits, std::mt19937& rng) {
  std::uniform_int_distribution<int> bit(0, 255);
  Descriptors out;
  for (const auto& d : in) {
    cv::Mat c = d.clone();
    for (int k = 0; k < bits; ++k) {
      const int b = bit(rng);
      c.at<std::uint8_t>(0, b / 8) ^= static_cast<std::uint8_t>(1 << (b % 8));
    }
    out.push_back(c);
  }
  return out;
}

// A keyframe at T_cw with one keypoint at the projection of each scene point, carrying the
// given descriptor.
inline std::shared_ptr<KeyFrame> Observe(Map& map, const std::vector<Eigen::Vector3d>& points,
                                         const Descriptors& descriptors,
                                         const geometry::SE3& T_cw) {
  const auto cam = Camera();
  feature::OrbFeatures f;
  f.descriptors = cv::Mat(static_cast<int>(points.size()), 32, CV_8U);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d px = cam->project(T_cw * points[i]);
    f.keypoints.emplace_back(cv::Point2f(static_cast<float>(px.x()), static_cast<float>(px.y())),
                             31.0f, 0.f, 0.f, 0);
    descriptors[i].copyTo(f.descriptors.row(static_cast<int>(i)));
  }
  Frame frame(map.newKeyFrameId(), 0, f, cam);
  frame.T_cw = T_cw;
  auto kf = std::make_shared<KeyFrame>(frame.id, frame);
  map.addKeyFrame(kf);
  return kf;
}

// Map points at `points`, observed by every keyframe of `kfs` at the same keypoint index.
inline std::vector<std::shared_ptr<MapPoint>> Triangulated(
    Map& map, const std::vector<Eigen::Vector3d>& points,
    const std::vector<std::shared_ptr<KeyFrame>>& kfs) {
  std::vector<std::shared_ptr<MapPoint>> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto p = std::make_shared<MapPoint>(map.newMapPointId(), points[i], kfs.front());
    for (const auto& kf : kfs) {
      kf->addMapPoint(p, i);
      p->addObservation(kf, i);
    }
    p->computeDistinctiveDescriptor();
    p->updateNormalAndDepth();
    map.addMapPoint(p);
    out.push_back(p);
  }
  for (const auto& kf : kfs) kf->updateConnections();
  return out;
}

}  // namespace hgi::slam::testing
