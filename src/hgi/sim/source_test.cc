#include "hgi/sim/source.h"

#include <gtest/gtest.h>

#include "hgi/sim/shapes.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::sim {
namespace {

TEST(Source, TumTrajectoryIsReexpressedInItsFirstCameraFrame) {
  // A shape written as TUM in some other world frame comes back as the shape.
  const io::Trajectory shape = MakeShapeTrajectory(ShapeSettings{});
  const geometry::SE3 elsewhere(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(10, -4, 2));
  io::Trajectory moved = shape;
  for (auto& p : moved.poses) p.pose = elsewhere * p.pose;
  testing::TempDir dir;
  io::WriteTumTrajectory(dir.file("gt.txt"), moved);
  const io::Trajectory back =
      LoadRenderTrajectory(dir.file("gt.txt"), "", io::TrajectoryFormat::kAuto, 10);
  ASSERT_EQ(back.size(), shape.size());
  for (std::size_t i = 0; i < shape.size(); i += 50)
    EXPECT_LT((back.poses[i].pose.translation() - shape.poses[i].pose.translation()).norm(), 1e-5);
  EXPECT_NEAR(back.poses[7].timestamp, shape.poses[7].timestamp, 1e-6);
}

TEST(Source, KittiPosesWithoutTimesAreTimedByTheFrameRate) {
  testing::TempDir dir;
  io::WriteKittiPoses(dir.file("03.txt"), MakeShapeTrajectory(ShapeSettings{}));
  const io::Trajectory t =
      LoadRenderTrajectory(dir.file("03.txt"), "", io::TrajectoryFormat::kAuto, 20);
  EXPECT_DOUBLE_EQ(t.poses[10].timestamp, 0.5);
  EXPECT_EQ(SequenceNameFor(dir.file("03.txt")), "03");
  EXPECT_EQ(SequenceNameFor(dir.file("gt.txt")), "00");
  EXPECT_THROW(LoadRenderTrajectory(dir.file("missing.txt"), "", io::TrajectoryFormat::kAuto, 10),
               InputError);
}

TEST(Source, KittiTimesMustMatchThePoses) {
  HGI_REQUIRE_DATA(root, "kitti");
  EXPECT_THROW(LoadRenderTrajectory(root + "/poses/00.txt", root + "/times/05.txt",
                                    io::TrajectoryFormat::kKitti, 10),
               InputError);
  const io::Trajectory t = LoadRenderTrajectory(root + "/poses/06.txt", root + "/times/06.txt",
                                                io::TrajectoryFormat::kKitti, 10);
  EXPECT_EQ(t.size(), 1101u);
}

}  // namespace
}  // namespace hgi::sim
