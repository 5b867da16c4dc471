#include <gtest/gtest.h>

#include <fstream>

#include "hgi/io/trajectory.h"
#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::io {
namespace {

Trajectory MakeTrajectory(std::size_t n) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.1 * static_cast<double>(i);
    t.poses.push_back({1403715273.262142976 + 0.05 * static_cast<double>(i),
                       geometry::SE3(Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
                                     Eigen::Vector3d(std::cos(a), 0.1 * a, std::sin(a)))});
  }
  return t;
}

void ExpectSamePoses(const Trajectory& a, const Trajectory& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_LT((a.poses[i].pose.matrix() - b.poses[i].pose.matrix()).norm(), tol) << i;
}

TEST(Trajectory, RoundTripsEachFormat) {
  testing::TempDir dir;
  const Trajectory t = MakeTrajectory(20);
  for (const auto format : {TrajectoryFormat::kTum, TrajectoryFormat::kKitti, TrajectoryFormat::kEuroc}) {
    const std::string path = dir.file("traj_" + ToString(format) + ".txt");
    WriteTrajectory(path, t, format);
    EXPECT_EQ(DetectTrajectoryFormat(path), format);
    const Trajectory r = ReadTrajectory(path);
    ExpectSamePoses(t, r, 1e-7);
    if (format != TrajectoryFormat::kKitti) {
      for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(r.poses[i].timestamp, t.poses[i].timestamp, 1e-6);
    } else {
      EXPECT_FALSE(r.has_timestamps);
    }
  }
}

TEST(Trajectory, LengthOfStraightLine) {
  Trajectory t;
  for (int i = 0; i < 11; ++i) t.poses.push_back({double(i), geometry::SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(i, 0, 0))});
  EXPECT_DOUBLE_EQ(t.length(), 10.0);
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(Trajectory, MalformedFilesGiveErrorsNamingFileAndLine) {
  testing::TempDir dir;
  const std::string p = dir.file("bad.txt");
  WriteText(p, "1 2 3 4 5 6 7 8\n1 2 3 x 5 6 7 8\n");
  try {
    ReadTrajectory(p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt: line 2"), std::string::npos) << e.what();
  }
  WriteText(p, "1 2 3 4 5\n");
  EXPECT_THROW(ReadTrajectory(p), InputError);
  WriteText(p, "");
  EXPECT_THROW(ReadTrajectory(p), InputError);
  WriteText(p, "0 0 0 0 0 0 0 0\n");  // zero quaternion
  EXPECT_THROW(ReadTrajectory(p, TrajectoryFormat::kTum), InputError);
  EXPECT_THROW(ReadTrajectory(dir.file("missing.txt")), InputError);
  // Mixed column counts within a KITTI file.
  WriteText(p, "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_THROW(ReadTrajectory(p), InputError);
}

TEST(Trajectory, AttachTimesChecksLength) {
  Trajectory t = MakeTrajectory(3);
  EXPECT_THROW(AttachTimes(&t, {0.0, 0.1}, "times.txt"), InputError);
  AttachTimes(&t, {0.0, 0.1, 0.2}, "times.txt");
  EXPECT_DOUBLE_EQ(t.poses[2].timestamp, 0.2);
}

TEST(Trajectory, ReadsRealKittiGroundTruth) {
  HGI_REQUIRE_DATA(poses, "kitti/poses/00.txt");
  HGI_REQUIRE_DATA(times, "kitti/times/00.txt");
  Trajectory t = ReadTrajectory(poses);
  EXPECT_EQ(DetectTrajectoryFormat(poses), TrajectoryFormat::kKitti);
  EXPECT_EQ(t.size(), 4541u);
  AttachTimes(&t, ReadTimes(times), times);
  EXPECT_NEAR(t.poses.back().timestamp, 470.9, 0.5);
  // KITTI 00 is about 3.7 km long.
  EXPECT_NEAR(t.length(), 3724, 30);
}

TEST(Trajectory, ReadsRealEurocGroundTruthCsv) {
  HGI_REQUIRE_DATA(csv, "euroc_gt/V1_02_data.csv");
  EXPECT_EQ(DetectTrajectoryFormat(csv), TrajectoryFormat::kEuroc);
  const Trajectory t = ReadTrajectory(csv);
  ASSERT_GT(t.size(), 1000u);
  EXPECT_NEAR(t.poses[0].timestamp, 1403715524.907143168, 1e-3);
  EXPECT_NEAR(t.poses[0].pose.translation().x(), 0.515356, 1e-9);
  // Quaternion stored w x y z in the file.
  EXPECT_NEAR(t.poses[0].pose.rotation().w(), 0.161996, 1e-5);
  // Sampled at 200 Hz.
  EXPECT_NEAR(t.poses[1].timestamp - t.poses[0].timestamp, 0.005, 1e-4);
}

TEST(Trajectory, ReadsRealTumGroundTruth) {
  HGI_REQUIRE_DATA(tum, "euroc_v101_micro/groundtruth_tum.txt");
  EXPECT_EQ(DetectTrajectoryFormat(tum), TrajectoryFormat::kTum);
  const Trajectory t = ReadTrajectory(tum);
  ASSERT_GT(t.size(), 10u);
  EXPECT_NEAR(t.poses[0].pose.translation().x(), 0.878895, 1e-9);
  EXPECT_NEAR(t.poses[0].pose.rotation().w(), 0.069433, 1e-5);
}

}  // namespace
}  // namespace hgi::io
