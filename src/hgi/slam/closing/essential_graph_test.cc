#include <gtest/gtest.h>

#include <random>

#include "hgi/slam/closing/essential_graph.h"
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

// Three keyframes 1 m apart on a line, each seeing every one of 12,000 points (enough for the
// update to split over two threads), the points' reference keyframes taken in turn; then a
// loop from the last keyframe to the first whose Sim(3) moves the last one 0.3 m and scales it.
struct LoopMap {
  static constexpr int kPoints = 12000;
  Map map;
  std::vector<std::shared_ptr<KeyFrame>> kfs;
  EssentialGraphInput input;

  LoopMap() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> px(0, 640), py(0, 480);
    std::uniform_real_distribution<double> xy(-5, 5), z(5, 20);
    for (int k = 0; k < 3; ++k) {
      feature::OrbFeatures f;
      for (int i = 0; i < kPoints; ++i)
        f.keypoints.emplace_back(cv::Point2f(px(rng), py(rng)), 31.0f, 0.0f, 0.0f,
                                 static_cast<int>(rng() % 3));
      f.descriptors = cv::Mat(kPoints, 32, CV_8U);
      cv::randu(f.descriptors, 0, 255);
      Frame frame(static_cast<std::uint64_t>(k), 0.1 * k, f, Camera());
      frame.T_cw = geometry::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-1.0 * k, 0, 0));
      kfs.push_back(std::make_shared<KeyFrame>(map.newKeyFrameId(), frame));
      map.addKeyFrame(kfs.back());
    }
    for (int i = 0; i < kPoints; ++i) {
      auto p =
          std::make_shared<MapPoint>(map.newMapPointId(), Eigen::Vector3d(xy(rng), xy(rng), z(rng)),
                                     kfs[static_cast<std::size_t>(i % 3)]);
      for (const auto& kf : kfs) {
        kf->addMapPoint(p, static_cast<std::size_t>(i));
        p->addObservation(kf, static_cast<std::size_t>(i));
      }
      p->updateNormalAndDepth();
      map.addMapPoint(p);
    }
    for (auto& kf : kfs) kf->updateConnections();
    const auto& last = kfs.back();
    input.loop_keyframe = kfs.front();
    input.current_keyframe = last;
    input.non_corrected[last->id] = geometry::Sim3(last->pose());
    const geometry::Sim3 corrected(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-1.7, 0.1, 0),
                                   0.9);
    input.corrected[last->id] = corrected;
    last->setPose(ToSE3(corrected));
    input.loop_connections[last->id].insert(kfs.front()->id);
  }
};

TEST(EssentialGraph, UpdateOnTwoThreadsMovesPointsAsOne) {
  // Each point reads only the new keyframe poses and writes only itself: splitting the points
  // over threads changes nothing, bit for bit.
  LoopMap one, two;
  EssentialGraphSettings settings;
  settings.update_threads = 1;
  const EssentialGraphStats a = OptimizeEssentialGraph(one.map, one.input, settings);
  settings.update_threads = 2;
  const EssentialGraphStats b = OptimizeEssentialGraph(two.map, two.input, settings);
  EXPECT_EQ(a.nodes, 3u);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.final_cost, b.final_cost);
  const auto points_one = one.map.mapPoints(), points_two = two.map.mapPoints();
  ASSERT_EQ(points_one.size(), points_two.size());
  LoopMap before;
  const auto points_before = before.map.mapPoints();
  int moved = 0;
  for (std::size_t i = 0; i < points_one.size(); ++i) {
    ASSERT_EQ(points_one[i]->id, points_two[i]->id);
    EXPECT_EQ(points_one[i]->position(), points_two[i]->position());
    EXPECT_EQ(points_one[i]->normal(), points_two[i]->normal());
    moved += (points_one[i]->position() - points_before[i]->position()).norm() > 1e-3;
  }
  // The loop moved the keyframes the points hang on: the points followed.
  EXPECT_GT(moved, LoopMap::kPoints / 2);
}

}  // namespace
}  // namespace hgi::slam
