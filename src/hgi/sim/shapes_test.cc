#include "hgi/sim/shapes.h"

#include <cmath>

#include <gtest/gtest.h>

#include "hgi/util/error.h"

namespace hgi::sim {
namespace {

double Heading(const geometry::SE3& pose) {
  const Eigen::Vector3d z = pose.rotationMatrix().col(2);
  return std::atan2(z.x(), z.z());
}

TEST(Shapes, LoopClosesAndKeepsSpeed) {
  ShapeSettings s;
  s.laps = 1;
  const io::Trajectory t = MakeShapeTrajectory(s);
  const double step = s.speed / s.fps;
  ASSERT_GT(t.size(), 100u);
  EXPECT_NEAR(t.length(), ShapeLapLength(s), step);
  EXPECT_LT((t.poses.back().pose.translation() - t.poses.front().pose.translation()).norm(), step);
  for (std::size_t i = 1; i < t.size(); ++i) {
    EXPECT_NEAR((t.poses[i].pose.translation() - t.poses[i - 1].pose.translation()).norm(), step,
                0.01);
    EXPECT_DOUBLE_EQ(t.poses[i].timestamp, static_cast<double>(i) / s.fps);
  }
  // KITTI conventions: level camera (y down), path in the x-z plane, first pose identity.
  EXPECT_LT(t.poses.front().pose.rotationAngle(), 1e-12);
  for (const auto& p : t.poses) {
    EXPECT_NEAR(p.pose.translation().y(), 0, 1e-12);
    EXPECT_NEAR(p.pose.rotationMatrix().col(1).y(), 1, 1e-12);
  }
}

TEST(Shapes, LoopDrivenTwiceRevisitsEveryPlace) {
  ShapeSettings s;
  s.laps = 2;
  const io::Trajectory t = MakeShapeTrajectory(s);
  const auto lap = static_cast<std::size_t>(ShapeLapLength(s) / (s.speed / s.fps));
  for (std::size_t i = 0; i + lap + 1 < t.size(); i += 37) {
    double best = 1e9;
    for (std::size_t j = i + lap - 1; j <= i + lap + 1; ++j)
      best = std::min(best, (t.poses[j].pose.translation() - t.poses[i].pose.translation()).norm());
    EXPECT_LT(best, s.speed / s.fps);
  }
}

TEST(Shapes, EightCrossesItselfAtRightAngles) {
  ShapeSettings s;
  s.shape = Shape::kEight;
  s.laps = 1;
  const io::Trajectory t = MakeShapeTrajectory(s);
  // The origin is passed at the start (heading +z) and in the middle (heading -x).
  std::size_t middle = 0;
  double best = 1e9;
  for (std::size_t i = t.size() / 4; i < 3 * t.size() / 4; ++i) {
    const double d = t.poses[i].pose.translation().norm();
    if (d < best) best = d, middle = i;
  }
  EXPECT_LT(best, s.speed / s.fps);
  EXPECT_NEAR(std::abs(Heading(t.poses[middle].pose)), M_PI / 2, 0.05);
  EXPECT_LT(t.poses.back().pose.translation().norm(), s.speed / s.fps);
}

TEST(Shapes, ReverseComesBackOnTheOtherLane) {
  ShapeSettings s;
  s.shape = Shape::kReverse;
  const io::Trajectory t = MakeShapeTrajectory(s);
  const geometry::SE3& first = t.poses.front().pose;
  const geometry::SE3& last = t.poses.back().pose;
  // Back near the start, lane_offset to the left (camera -x), looking the other way.
  EXPECT_NEAR(last.translation().x(), -s.lane_offset, 0.05);
  EXPECT_LT(std::abs(last.translation().z()), s.speed / s.fps + 0.01);
  EXPECT_NEAR(std::abs(Heading(last) - Heading(first)), M_PI, 0.05);
}

TEST(Shapes, BadInputIsAnInputError) {
  EXPECT_THROW(ParseShape("circle"), InputError);
  ShapeSettings s;
  s.speed = 0;
  EXPECT_THROW(MakeShapeTrajectory(s), InputError);
  s = ShapeSettings{};
  s.block_width = 10;
  EXPECT_THROW(MakeShapeTrajectory(s), InputError);
}

}  // namespace
}  // namespace hgi::sim
