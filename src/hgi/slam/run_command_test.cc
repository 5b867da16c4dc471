#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "hgi/io/trajectory.h"
#include "hgi/slam/testing/box_world.h"
#include "test_data.h"

namespace hgi::slam {
namespace {

namespace fs = std::filesystem;

TEST(RunCommand, TracksARenderedKittiSequenceAndWritesEveryOutput) {
  hgi::testing::TempDir dir;
  const slam::testing::BoxWorld world;
  const std::string sequence = slam::testing::WriteKittiSequence(
      dir.file("kitti"), world, slam::testing::TestCamera(), slam::testing::ForwardTrajectory(60));
  const std::string out = dir.file("out");
  std::string log;
  ASSERT_EQ(hgi::testing::RunHgiSlam("run " + sequence + " --sequential --out " + out, &log), 0)
      << log;
  for (const char* name :
       {"trajectory.txt", "keyframes.txt", "trajectory_kitti.txt", "keyframes_kitti.txt",
        "ground_truth_kitti.txt", "tracking.csv", "keyframe_points.csv", "timing.json",
        "summary.json"})
    EXPECT_TRUE(fs::exists(fs::path(out) / name)) << name;
  const auto summary = nlohmann::json::parse(std::ifstream(fs::path(out) / "summary.json"));
  EXPECT_GT(summary["frames_tracked"].get<int>(), 50);
  ASSERT_TRUE(summary.contains("ate"));
  EXPECT_LT(summary["ate"]["rmse_percent_of_length"].get<double>(), 2.0);
  // TUM trajectory stamps are the input's; the KITTI file pairs line by line with the slice.
  const io::Trajectory tum = io::ReadTumTrajectory((fs::path(out) / "trajectory.txt").string());
  EXPECT_NEAR(tum.poses.back().timestamp, 5.9, 1e-6);
  EXPECT_EQ(io::ReadKittiPoses((fs::path(out) / "trajectory_kitti.txt").string()).size(),
            io::ReadKittiPoses((fs::path(out) / "ground_truth_kitti.txt").string()).size());
  EXPECT_NE(log.find("ATE"), std::string::npos) << log;
  // One line per keyframe of the final map: the first (the initial map's) holds points.
  std::ifstream points(fs::path(out) / "keyframe_points.csv");
  std::string line;
  ASSERT_TRUE(std::getline(points, line));
  EXPECT_EQ(line, "keyframe,frame,keypoints,map_points,map_points_3_observations");
  ASSERT_TRUE(std::getline(points, line));
  int keyframe = -1, frame = -1, keypoints = 0, map_points = 0, seen_by_3 = -1;
  ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%d,%d,%d", &keyframe, &frame, &keypoints,
                        &map_points, &seen_by_3),
            5)
      << line;
  EXPECT_GT(map_points, 0);
  EXPECT_LE(map_points, keypoints);
  EXPECT_LE(seen_by_3, map_points);
  const auto timing = nlohmann::json::parse(std::ifstream(fs::path(out) / "timing.json"));
  EXPECT_GT(timing["tracking_thread_cpu_per_frame"]["median_ms"].get<double>(), 0.0);
}

TEST(RunCommand, BadInputGivesOneLineAndExitCode2) {
  hgi::testing::TempDir dir;
  std::string log;
  EXPECT_EQ(hgi::testing::RunHgiSlam("run " + dir.file("missing"), &log), 2) << log;
  EXPECT_EQ(hgi::testing::RunHgiSlam("run " + dir.file("missing") + " --loop orb", &log), 2) << log;
  EXPECT_NE(log.find("--loop"), std::string::npos) << log;
  // Loop closing with the ORB detector needs a vocabulary; the HGI detectors come later.
  EXPECT_NE(log.find("vocabulary"), std::string::npos) << log;
  EXPECT_EQ(hgi::testing::RunHgiSlam("run " + dir.file("missing") + " --loop hgi", &log), 2) << log;
}

}  // namespace
}  // namespace hgi::slam
