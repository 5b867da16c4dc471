#include <gtest/gtest.h>

#include <random>

#include "hgi/slam/data/feature_grid.h"
#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/testing/box_world.h"

namespace hgi::slam {
namespace {

std::shared_ptr<const CameraGeometry> Camera() {
  static const feature::OrbExtractor extractor;
  return CameraGeometry::Create(testing::TestCamera(), extractor);
}

// A frame with keypoints at given pixels and random descriptors.
Frame MakeFrame(std::uint64_t id, const std::vector<cv::Point2f>& pixels, int seed = 1) {
  feature::OrbFeatures f;
  std::mt19937 rng(static_cast<unsigned>(seed));
  for (const auto& p : pixels)
    f.keypoints.emplace_back(p, 31.0f, 0.0f, 0.0f, static_cast<int>(rng() % 3));
  f.descriptors = cv::Mat(static_cast<int>(pixels.size()), 32, CV_8U);
  cv::randu(f.descriptors, 0, 255);
  Frame frame(id, 0.1 * static_cast<double>(id), f, Camera());
  frame.T_cw = geometry::SE3();
  return frame;
}

TEST(FeatureGrid, WindowSearchEqualsBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> x(0, 640), y(0, 480);
  std::vector<cv::Point2f> pixels;
  for (int i = 0; i < 3000; ++i) pixels.emplace_back(x(rng), y(rng));
  const Frame frame = MakeFrame(0, pixels);
  for (int trial = 0; trial < 50; ++trial) {
    const float cx = x(rng), cy = y(rng), r = 5.0f + static_cast<float>(trial);
    auto found = frame.featuresInArea(cx, cy, r, 1, 2);
    std::sort(found.begin(), found.end());
    std::vector<std::size_t> expected;
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const auto& k = frame.keypoints[i];
      if (k.octave >= 1 && k.octave <= 2 && std::fabs(k.pt.x - cx) < r &&
          std::fabs(k.pt.y - cy) < r)
        expected.push_back(i);
    }
    EXPECT_EQ(found, expected) << "window at " << cx << "," << cy << " r " << r;
  }
}

TEST(Frame, UndistortsKeypointsWithTheCalibration) {
  geometry::PinholeCamera cam = testing::TestCamera();
  cam.distortion = geometry::DistortionModel::kRadialTangential;
  cam.coeffs = {-0.28, 0.07, 0.0002, 0.00002, 0};
  const feature::OrbExtractor extractor;
  feature::OrbFeatures f;
  f.keypoints.emplace_back(cv::Point2f(20, 20), 31.0f);
  f.keypoints.emplace_back(cv::Point2f(cam.cx, cam.cy), 31.0f);
  f.descriptors = cv::Mat::zeros(2, 32, CV_8U);
  const Frame frame(0, 0, f, CameraGeometry::Create(cam, extractor));
  // The corner moves outwards under barrel-distortion removal; the centre stays.
  EXPECT_LT(frame.keypoints[0].pt.x, 20.0f);
  EXPECT_NEAR(frame.keypoints[1].pt.x, cam.cx, 1e-3);
  // Reprojecting the undistorted point through the distortion model returns the raw pixel.
  const Eigen::Vector3d ray((frame.keypoints[0].pt.x - cam.cx) / cam.fx,
                            (frame.keypoints[0].pt.y - cam.cy) / cam.fy, 1);
  Eigen::Vector2d px;
  ASSERT_TRUE(cam.project(ray, &px));
  EXPECT_NEAR(px.x(), 20.0, 0.05);
  EXPECT_NEAR(px.y(), 20.0, 0.05);
}

// Three keyframes sharing points: 0-1 share 30, 1-2 share 20, 0-2 share 5.
struct SmallMap {
  Map map;
  std::vector<std::shared_ptr<KeyFrame>> kfs;
  SmallMap() {
    std::vector<cv::Point2f> pixels;
    for (int i = 0; i < 60; ++i)
      pixels.emplace_back(10.0f + 10.0f * static_cast<float>(i % 60), 240.0f);
    for (int k = 0; k < 3; ++k) {
      Frame f = MakeFrame(static_cast<std::uint64_t>(k), pixels, k);
      kfs.push_back(std::make_shared<KeyFrame>(map.newKeyFrameId(), f));
      map.addKeyFrame(kfs.back());
    }
    auto share = [&](std::vector<int> which, std::size_t slot) {
      auto p = std::make_shared<MapPoint>(map.newMapPointId(), Eigen::Vector3d(0, 0, 5),
                                          kfs[static_cast<std::size_t>(which[0])]);
      for (int k : which) {
        kfs[static_cast<std::size_t>(k)]->addMapPoint(p, slot);
        p->addObservation(kfs[static_cast<std::size_t>(k)], slot);
      }
      map.addMapPoint(p);
    };
    std::size_t slot = 0;
    for (int i = 0; i < 25; ++i) share({0, 1}, slot++);
    for (int i = 0; i < 5; ++i) share({0, 1, 2}, slot++);
    for (int i = 0; i < 15; ++i) share({1, 2}, slot++);
    for (auto& kf : kfs) kf->updateConnections();
  }
};

TEST(KeyFrame, CovisibilityWeightsAndSpanningTree) {
  SmallMap m;
  EXPECT_EQ(m.kfs[0]->weight(m.kfs[1]), 30);
  EXPECT_EQ(m.kfs[1]->weight(m.kfs[2]), 20);
  // Below the 15-point threshold: no edge between 0 and 2 ...
  EXPECT_EQ(m.kfs[2]->weight(m.kfs[0]), 0);
  ASSERT_EQ(m.kfs[1]->covisibles().size(), 2u);
  EXPECT_EQ(m.kfs[1]->covisibles()[0], m.kfs[0]);  // heaviest first
  // ... and each keyframe's parent is its strongest neighbour at its first connection.
  EXPECT_EQ(m.kfs[1]->parent(), m.kfs[0]);
  EXPECT_EQ(m.kfs[2]->parent(), m.kfs[1]);
  EXPECT_EQ(m.kfs[0]->parent(), nullptr);
}

TEST(KeyFrame, CullingHandsChildrenToTheParentAndUnlinksPoints) {
  SmallMap m;
  const std::size_t points_before = m.map.numMapPoints();
  m.kfs[1]->setBad(m.map);
  EXPECT_TRUE(m.kfs[1]->isBad());
  EXPECT_EQ(m.map.numKeyFrames(), 2u);
  EXPECT_EQ(m.kfs[2]->parent(), m.kfs[0]);
  // Points seen only by 0 and 1 (or 1 and 2) lost a view and were erased.
  EXPECT_LT(m.map.numMapPoints(), points_before);
  for (const auto& p : m.map.mapPoints()) EXPECT_FALSE(p->isInKeyFrame(m.kfs[1]));
  // The culled keyframe keeps its pose relative to the parent for trajectory output.
  const geometry::SE3 T = m.kfs[1]->poseRelativeToParent() * m.kfs[0]->pose();
  EXPECT_LT((T.translation() - m.kfs[1]->pose().translation()).norm(), 1e-9);
  // The first keyframe is never culled.
  m.kfs[0]->setBad(m.map);
  EXPECT_FALSE(m.kfs[0]->isBad());
}

TEST(Map, CulledKeyFrameIsFreedAndItsPoseStillFollowsItsParent) {
  SmallMap m;
  const geometry::SE3 T_1w = m.kfs[1]->pose();
  const std::weak_ptr<KeyFrame> culled = m.kfs[1];
  const std::uint64_t id = m.kfs[1]->id;
  m.kfs[1]->setBad(m.map);
  m.kfs[1].reset();
  // Nothing in the map holds it any more: the keyframe and its features are freed.
  EXPECT_TRUE(culled.expired());
  EXPECT_EQ(m.map.keyFrame(id), nullptr);
  // Its pose is still found, through the parent it was culled with ...
  auto T = m.map.keyFramePose(id);
  ASSERT_TRUE(T.has_value());
  EXPECT_LT((T->translation() - T_1w.translation()).norm(), 1e-9);
  // ... and follows that parent when a correction moves it.
  const geometry::SE3 shift(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, 0, 0));
  m.kfs[0]->setPose(m.kfs[0]->pose() * shift);
  T = m.map.keyFramePose(id);
  ASSERT_TRUE(T.has_value());
  const geometry::SE3 expected = T_1w * shift;
  EXPECT_LT((T->translation() - expected.translation()).norm(), 1e-9);
  // A keyframe the map never had has no pose.
  EXPECT_FALSE(m.map.keyFramePose(id + 100).has_value());
}

TEST(MapPoint, ReplaceMovesObservations) {
  SmallMap m;
  const auto a = m.kfs[0]->mapPoint(0);   // seen by 0 and 1
  const auto b = m.kfs[1]->mapPoint(40);  // seen by 1 and 2
  a->replace(b, m.map);
  EXPECT_TRUE(a->isBad());
  EXPECT_EQ(a->replacement(), b);
  EXPECT_TRUE(b->isInKeyFrame(m.kfs[0]));
  EXPECT_EQ(m.kfs[0]->mapPoint(0), b);
  EXPECT_EQ(b->numObservations(), 3);
}

TEST(Map, ClearBreaksReferenceCycles) {
  std::weak_ptr<KeyFrame> weak;
  {
    SmallMap m;
    weak = m.kfs[0];
  }
  EXPECT_TRUE(weak.expired());
}

}  // namespace
}  // namespace hgi::slam
