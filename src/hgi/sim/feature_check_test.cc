#include "hgi/sim/feature_check.h"

#include <gtest/gtest.h>

#include "hgi/sim/shapes.h"
#include "hgi/sim/simulator.h"
#include "hgi/sim/source.h"
#include "test_data.h"

namespace hgi::sim {
namespace {

// Rendered at the default half KITTI resolution: the test measures what users get.
struct Rendered {
  explicit Rendered(const io::Trajectory& t, SimSettings s = SimSettings{})
      : sim(t, KittiDefaultCamera().scaled(0.5), s), ctx(sim.makeContext()) {}
  int inliers(const FramePair& p) {
    const cv::Mat a = sim.render(p.a, ctx.get());
    const cv::Mat b = sim.render(p.b, ctx.get());
    return CountOrbInliers(a, b, FeatureCheckSettings{});
  }
  Simulator sim;
  std::unique_ptr<RenderContext> ctx;
};

TEST(FeatureCheck, ShortLoopGivesManyInliersAndRevisitsMatch) {
  ShapeSettings shape;
  shape.block_length = 90;
  shape.block_width = 60;
  shape.laps = 2;
  Rendered r(MakeShapeTrajectory(shape));
  const io::Trajectory& gt = r.sim.groundTruth();
  FeatureCheckSettings pick;
  pick.pairs = 3;
  const auto revisits = RevisitPairs(gt, pick);
  const auto unrelated = UnrelatedPairs(gt, pick);
  ASSERT_EQ(revisits.size(), 3u);
  ASSERT_EQ(unrelated.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const FramePair consecutive{revisits[k].a, revisits[k].a + 1};
    const int c = r.inliers(consecutive);
    const int v = r.inliers(revisits[k]);
    const int u = r.inliers(unrelated[k]);
    EXPECT_GE(c, 150) << "consecutive " << consecutive.a;
    EXPECT_GE(v, 100) << "revisit " << revisits[k].a << "-" << revisits[k].b;
    EXPECT_GT(v, 3 * u) << "revisit " << v << " vs unrelated " << u;
  }
}

TEST(FeatureCheck, RevisitWithLateralOffsetStillMatches) {
  ShapeSettings shape;
  shape.block_length = 90;
  shape.block_width = 60;
  shape.laps = 2;
  SimSettings s;
  s.lateral_offset = 1.5;
  Rendered r(MakeShapeTrajectory(shape), s);
  FeatureCheckSettings pick;
  pick.pairs = 2;
  pick.revisit_distance = 3.0;
  for (const auto& p : RevisitPairs(r.sim.groundTruth(), pick)) EXPECT_GE(r.inliers(p), 60);
}

TEST(FeatureCheck, KittiTrajectoryRendersMatchableStreets) {
  HGI_REQUIRE_DATA(poses, "kitti/poses/00.txt");
  io::Trajectory t = io::ReadKittiPoses(poses);
  for (std::size_t i = 0; i < t.size(); ++i) t.poses[i].timestamp = 0.1 * static_cast<double>(i);
  Rendered r(t);
  EXPECT_GE(r.inliers({100, 101}), 150);
  // KITTI 00 drives several streets again: revisits match, unrelated places do not.
  FeatureCheckSettings pick;
  pick.pairs = 5;
  std::vector<int> revisit, unrelated;
  for (const auto& p : RevisitPairs(r.sim.groundTruth(), pick)) revisit.push_back(r.inliers(p));
  for (const auto& p : UnrelatedPairs(r.sim.groundTruth(), pick)) unrelated.push_back(r.inliers(p));
  ASSERT_EQ(revisit.size(), 5u);
  const InlierStats rs = Summarise(revisit), us = Summarise(unrelated);
  EXPECT_GE(rs.median, 50) << Describe(rs);
  EXPECT_GT(rs.median, 4 * us.median) << Describe(rs) << " vs " << Describe(us);
}

TEST(FeatureCheck, StatisticsAreOrderFree) {
  const InlierStats s = Summarise({5, 1, 9, 3});
  EXPECT_EQ(s.pairs, 4u);
  EXPECT_DOUBLE_EQ(s.median, 4);
  EXPECT_DOUBLE_EQ(s.mean, 4.5);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 9);
}

}  // namespace
}  // namespace hgi::sim
