#include "hgi/eval/loop_ground_truth.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::eval {
namespace {

// A square of side `side` metres driven at `speed` metres per frame, starting at the origin.
std::vector<Eigen::Vector3d> Square(double side, double speed) {
  std::vector<Eigen::Vector3d> p;
  const int per_side = static_cast<int>(std::lround(side / speed));
  const Eigen::Vector3d dirs[4] = {{1, 0, 0}, {0, 0, 1}, {-1, 0, 0}, {0, 0, -1}};
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  for (const auto& d : dirs)
    for (int k = 0; k < per_side; ++k) {
      p.push_back(at);
      at += speed * d;
    }
  p.push_back(at);  // back at the origin
  return p;
}

TEST(LoopGroundTruth, ClosingASquareIsALoop) {
  const LoopGroundTruth gt(Square(100, 1.0), LoopRule{});
  const std::size_t last = gt.size() - 1;  // frame 400, at the origin again
  EXPECT_TRUE(gt.IsLoopPair(static_cast<long>(last), 0));
  EXPECT_TRUE(gt.HasLoop(last));
  // Only the last side comes back near the start: frames 394..400 lie within 6 m of frame 0.
  // Near the corners the frames within 6 m are fewer than 50 apart.
  EXPECT_EQ(gt.CountLoopQueries(), 7u);
  EXPECT_FALSE(gt.HasLoop(393));
}

TEST(LoopGroundTruth, StoppedVehicleIsNotALoopButCountsForTheGapOnlyVariant) {
  std::vector<Eigen::Vector3d> p(120, Eigen::Vector3d(5, 0, 5));  // parked for 120 frames
  for (int k = 1; k <= 20; ++k) p.emplace_back(5 + k, 0, 5);      // then drives off
  const LoopRule rule;
  const LoopGroundTruth strict(p, rule);
  const LoopGroundTruth gap_only(p, rule.FrameGapOnly());
  EXPECT_FALSE(strict.IsLoopPair(100, 0));
  EXPECT_TRUE(gap_only.IsLoopPair(100, 0));
  EXPECT_EQ(strict.CountLoopQueries(), 0u);
  // Gap-only: every parked frame from 51 on meets frame 0, and the first 1..6 m of the drive
  // still lie within 6 m of the parking spot.
  EXPECT_EQ(gap_only.CountLoopQueries(), (120u - 51u) + 6u);
}

TEST(LoopGroundTruth, OutAndBackNeedsEnoughTravel) {
  // Drive 12 m out at 0.2 m/frame and back: at the start again after 24 m (< 30 m) -> no loop.
  // Drive 20 m out and back: 40 m -> loop.
  for (const auto& [out, expect_loop] : {std::pair{12.0, false}, std::pair{20.0, true}}) {
    std::vector<Eigen::Vector3d> p;
    const int n = static_cast<int>(std::lround(out / 0.2));
    for (int k = 0; k <= n; ++k) p.emplace_back(0.2 * k, 0, 0);
    for (int k = n - 1; k >= 0; --k) p.emplace_back(0.2 * k, 0, 0);
    const LoopGroundTruth gt(p, LoopRule{});
    EXPECT_EQ(gt.IsLoopPair(static_cast<long>(p.size()) - 1, 0), expect_loop) << out;
    EXPECT_EQ(gt.HasLoop(p.size() - 1), expect_loop) << out;
  }
}

TEST(LoopGroundTruth, BoundariesAreGapStrictRadiusAndTravelInclusive) {
  // 1 m per frame along x, so frame i is at x = i (path = frame difference).
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 200; ++i) p.emplace_back(i, 0, 0);
  p.emplace_back(6, 0, 0);  // frame 200 jumps back to 6 m from the origin
  LoopRule rule;
  rule.min_travel = 0;
  const LoopGroundTruth gt(p, rule);
  EXPECT_TRUE(gt.IsLoopPair(200, 0));  // exactly 6 m: inside
  EXPECT_FALSE(gt.IsLoopPair(50, 0));  // gap exactly 50: not more than 50
  LoopRule wide = rule;
  wide.radius = 60;
  const LoopGroundTruth gw(p, wide);
  EXPECT_FALSE(gw.IsLoopPair(50, 0));
  EXPECT_TRUE(gw.IsLoopPair(51, 0));  // 51 m away, 51 frames apart
  LoopRule travel = wide;
  travel.min_travel = 52;
  const LoopGroundTruth gt2(p, travel);
  EXPECT_FALSE(gt2.IsLoopPair(51, 0));  // 51 m travelled: too little
  EXPECT_TRUE(gt2.IsLoopPair(52, 0));   // exactly 52 m: enough
  EXPECT_FALSE(gt.IsLoopPair(10, 20));  // a match in the future is never a loop
  EXPECT_FALSE(gt.IsLoopPair(500, 0));  // outside the trajectory
}

TEST(LoopGroundTruth, GridSearchAgreesWithBruteForce) {
  std::mt19937 rng(11);
  std::normal_distribution<double> step(0, 1.5);
  std::vector<Eigen::Vector3d> p = {Eigen::Vector3d::Zero()};
  for (int i = 1; i < 1500; ++i) {
    Eigen::Vector3d next = p.back() + Eigen::Vector3d(step(rng), 0.05 * step(rng), step(rng));
    if (i % 97 < 20) next = p.back();  // stops now and then
    p.push_back(next);
  }
  for (const LoopRule& rule : {LoopRule{}, LoopRule{}.FrameGapOnly(), LoopRule{3.0, 20, 10.0}}) {
    const LoopGroundTruth gt(p, rule);
    std::size_t loops = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      bool any = false;
      for (std::size_t j = 0; j < i && !any; ++j)
        any = gt.IsLoopPair(static_cast<long>(i), static_cast<long>(j));
      EXPECT_EQ(gt.HasLoop(i), any) << "frame " << i;
      loops += any;
    }
    EXPECT_EQ(gt.CountLoopQueries(), loops);
    EXPECT_GT(loops, 0u);
  }
}

// Poses along `positions` with the camera's optical axis (z) along the direction of travel in
// the x-z plane, as a forward car camera.
io::Trajectory ForwardCamera(const std::vector<Eigen::Vector3d>& positions) {
  io::Trajectory t;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Eigen::Vector3d d = positions[std::min(i + 1, positions.size() - 1)] -
                              positions[i == positions.size() - 1 ? i - 1 : i];
    const double yaw = std::atan2(d.x(), d.z());
    t.poses.push_back(
        {static_cast<double>(i),
         geometry::SE3(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                       positions[i])});
  }
  return t;
}

TEST(LoopGroundTruth, RevisitsDrivenBackAreSeenTheOtherWay) {
  // Out 40 m along x and back at 0.2 m/frame: the way back revisits the way out, facing it.
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k <= 200; ++k) p.emplace_back(0.2 * k, 0, 0);
  for (int k = 199; k >= 0; --k) p.emplace_back(0.2 * k, 0, 0);
  const LoopGroundTruth back(ForwardCamera(p), LoopRule{});
  const std::size_t last = p.size() - 1;
  ASSERT_TRUE(back.HasDirections());
  ASSERT_TRUE(back.HasLoop(last));
  EXPECT_NEAR(*back.RevisitAngleDeg(last), 180.0, 1e-6);
  EXPECT_FALSE(back.HasSameDirectionLoop(last));
  EXPECT_FALSE(back.RevisitAngleDeg(10).has_value());  // no loop there
  // Bare positions know no directions: no split.
  const LoopGroundTruth bare(p, LoopRule{});
  EXPECT_FALSE(bare.HasDirections());
  EXPECT_FALSE(bare.RevisitAngleDeg(last).has_value());
  EXPECT_EQ(bare.CountLoopQueries(), back.CountLoopQueries());

  // Twice around a square: the second lap drives every side the way the first did.
  std::vector<Eigen::Vector3d> laps = Square(100, 1.0);
  const std::vector<Eigen::Vector3d> lap = Square(100, 1.0);
  laps.insert(laps.end(), lap.begin() + 1, lap.end());
  const LoopGroundTruth twice(ForwardCamera(laps), LoopRule{});
  const std::size_t mid_first_side = 400 + 50;  // frame 50 of the second lap
  ASSERT_TRUE(twice.HasLoop(mid_first_side));
  EXPECT_NEAR(*twice.RevisitAngleDeg(mid_first_side), 0.0, 1e-6);
  EXPECT_TRUE(twice.HasSameDirectionLoop(mid_first_side));
  LoopRule bad;
  bad.same_direction_deg = 181;
  EXPECT_THROW(LoopGroundTruth(ForwardCamera(laps), bad), InputError);
}

// The published KITTI ground-truth matrices (6 m, more than 50 frames, 30 m travelled).
void ExpectKittiCount(const std::string& sequence, std::size_t expected) {
  const auto path = testing::SharedData("kitti/poses/" + sequence + ".txt");
  if (!path) GTEST_SKIP() << "shared data 'kitti/poses' not found (set HGI_DATA)";
  const LoopGroundTruth gt(io::ReadKittiPoses(*path), LoopRule{});
  EXPECT_EQ(gt.CountLoopQueries(), expected) << "KITTI " << sequence;
}

TEST(LoopGroundTruthKitti, Sequence00Has819LoopQueries) { ExpectKittiCount("00", 819); }
TEST(LoopGroundTruthKitti, Sequence05Has459LoopQueries) { ExpectKittiCount("05", 459); }
TEST(LoopGroundTruthKitti, Sequence06Has271LoopQueries) { ExpectKittiCount("06", 271); }

// KITTI 08 revisits its streets driving the other way; 06 drives its loop the same way twice.
TEST(LoopGroundTruthKitti, Sequence08IsRevisitedTheOtherWayAnd06TheSameWay) {
  const auto p08 = testing::SharedData("kitti/poses/08.txt");
  const auto p06 = testing::SharedData("kitti/poses/06.txt");
  if (!p08 || !p06) GTEST_SKIP() << "shared data 'kitti/poses' not found (set HGI_DATA)";
  const auto same_share = [](const LoopGroundTruth& gt) {
    std::size_t same = 0;
    for (std::size_t i = 0; i < gt.size(); ++i) same += gt.HasSameDirectionLoop(i);
    return static_cast<double>(same) / static_cast<double>(gt.CountLoopQueries());
  };
  EXPECT_LT(same_share(LoopGroundTruth(io::ReadKittiPoses(*p08), LoopRule{})), 0.1);
  EXPECT_EQ(same_share(LoopGroundTruth(io::ReadKittiPoses(*p06), LoopRule{})), 1.0);
}

}  // namespace
}  // namespace hgi::eval
