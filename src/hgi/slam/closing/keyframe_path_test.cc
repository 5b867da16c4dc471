#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "hgi/slam/closing/keyframe_path.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/testing/synthetic_keyframes.h"

namespace hgi::slam {
namespace {

// A lap round a 10 x 10 block, one keyframe per unit of its perimeter s (keyframes 0..39),
// then on past the start for kLapOn more keyframes, `gap` above the first lap: where a
// corrected loop leaves the second pass of the start.
constexpr int kLap = 40;
constexpr int kLapOn = 6;

Eigen::Vector3d OnBlock(int s) {
  s %= kLap;
  if (s < 10) return {double(s), 0, 0};
  if (s < 20) return {10, 0, double(s - 10)};
  if (s < 30) return {double(30 - s), 0, 10};
  return {0, 0, double(40 - s)};
}

class KeyFramePathTest : public ::testing::Test {
 protected:
  static constexpr double kGap = 0.1;

  void SetUp() override {
    for (int s = 0; s < kLap + kLapOn; ++s) {
      const Eigen::Vector3d centre = OnBlock(s) + Eigen::Vector3d(0, s >= kLap ? kGap : 0, 0);
      const geometry::SE3 T_wc(Eigen::Matrix3d::Identity(), centre);
      kfs.push_back(testing::Observe(map, {}, {}, T_wc.inverse()));
    }
  }
  void TearDown() override {
    for (const auto& kf : kfs) kf->releaseLinks();
  }

  std::uint64_t id(int s) const { return kfs[static_cast<std::size_t>(s)]->id; }

  Map map;
  std::vector<std::shared_ptr<KeyFrame>> kfs;
};

// The look-alike one street back of k06s2001, in small: the query, past the start on the
// second pass, matched with a keyframe just after the start of the first.
constexpr int kMatched = 3;
constexpr int kQuery = kLap + kLapOn - 1;

TEST_F(KeyFramePathTest, WithoutALoopEdgeThePathIsTheWholeLap) {
  // 3 -> 39 along the block, the step back onto the start (1 unit along, kGap up), 40 -> 45.
  const double lap = (kLap - 1 - kMatched) + std::hypot(1.0, kGap) + (kLapOn - 1);
  EXPECT_NEAR(ShortestKeyFramePath(kfs, id(kMatched), id(kQuery)), lap, 1e-9);
}

TEST_F(KeyFramePathTest, ALoopEdgeBetweenTheLapsEndsGivesTheShortPathThroughIt) {
  // The loop closed when the second pass reached the start: keyframe 40 with keyframe 0.
  kfs[kLap]->addLoopEdge(kfs[0]);
  kfs[0]->addLoopEdge(kfs[kLap]);
  // 3 -> 0 back along the block, the loop edge, 40 -> 45.
  const double through_loop = kMatched + kGap + (kLapOn - 1);
  EXPECT_NEAR(ShortestKeyFramePath(kfs, id(kMatched), id(kQuery)), through_loop, 1e-9);
  // The same from the map's own keyframes, and either way round.
  EXPECT_NEAR(ShortestKeyFramePath(map.keyFrames(), id(kMatched), id(kQuery)), through_loop,
              1e-9);
  EXPECT_NEAR(ShortestKeyFramePath(kfs, id(kQuery), id(kMatched)), through_loop, 1e-9);
  // Halfway round the lap the chain is still the shorter way.
  EXPECT_NEAR(ShortestKeyFramePath(kfs, id(kMatched), id(15)), 15 - kMatched, 1e-9);
}

TEST_F(KeyFramePathTest, ALoopEdgeHeldByOneEndOnlyCounts) {
  kfs[kLap]->addLoopEdge(kfs[0]);
  EXPECT_NEAR(ShortestKeyFramePath(kfs, id(kMatched), id(kQuery)), kMatched + kGap + kLapOn - 1,
              1e-9);
}

TEST_F(KeyFramePathTest, SkipsCulledKeyFrames) {
  // Without the corner keyframe 20 the path cuts the corner from 19 to 21.
  kfs[20]->setBad(map);
  EXPECT_NEAR(ShortestKeyFramePath(kfs, id(15), id(25)), 8 + std::sqrt(2.0), 1e-9);
  // A culled end has no path.
  EXPECT_EQ(ShortestKeyFramePath(kfs, id(20), id(25)), 0.0);
}

}  // namespace
}  // namespace hgi::slam
