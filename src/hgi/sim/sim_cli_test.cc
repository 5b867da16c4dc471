// The `hgi_slam sim` command end to end: arguments, written files, one-line errors.

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "test_data.h"

namespace hgi::sim {
namespace {

namespace fs = std::filesystem;

TEST(SimCommand, RendersABuiltInShape) {
  testing::TempDir dir;
  std::string out;
  const int rc = testing::RunHgiSlam(
      "sim --shape eight --frames 3 --scale 0.25 --out " + dir.path().string(), &out);
  ASSERT_EQ(rc, 0) << out;
  const fs::path seq = dir.path() / "sequences" / "00";
  EXPECT_TRUE(fs::exists(seq / "image_0" / "000002.png"));
  EXPECT_TRUE(fs::exists(seq / "times.txt"));
  EXPECT_TRUE(fs::exists(seq / "calib.txt"));
  EXPECT_TRUE(fs::exists(dir.path() / "poses" / "00.txt"));
  const cv::Mat img = cv::imread((seq / "image_0" / "000000.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(img.cols, 310);
  EXPECT_EQ(img.rows, 94);
}

TEST(SimCommand, ChecksClearanceWithoutRendering) {
  testing::TempDir dir;
  std::string out;
  const int rc = testing::RunHgiSlam(
      "sim --shape loop --laps 1 --check-clearance --out " + dir.path().string(), &out);
  ASSERT_EQ(rc, 0) << out;
  // One line for the trajectory (frames, bad frames, the extremes), then one per bad range
  // (here the lap's last frames, over the gap at the tip of the road's start extension).
  EXPECT_NE(out.find("clearance check: 450 frames, "), std::string::npos) << out;
  EXPECT_NE(out.find("lowest camera 1.65 m"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir.path() / "sequences"));
}

TEST(SimCommand, BadInputGivesOneLineAndExitCode2) {
  testing::TempDir dir;
  std::string out;
  EXPECT_EQ(
      testing::RunHgiSlam("sim --poses /nonexistent/00.txt --out " + dir.path().string(), &out), 2);
  EXPECT_NE(out.find("/nonexistent/00.txt"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_EQ(testing::RunHgiSlam("sim --shape circle --out " + dir.path().string(), &out), 2);
  EXPECT_EQ(testing::RunHgiSlam("sim --out " + dir.path().string(), &out), 2);
  EXPECT_EQ(testing::RunHgiSlam("sim --shape loop --scale 0 --out " + dir.path().string(), &out),
            2);
}

TEST(SimCommand, RendersAKittiTrajectoryWithItsCalibration) {
  HGI_REQUIRE_DATA(root, "kitti");
  testing::TempDir dir;
  std::string out;
  const int rc = testing::RunHgiSlam("sim --poses " + root + "/poses/05.txt --times " + root +
                                         "/times/05.txt --calib " + root +
                                         "/calib/05.txt --frames 2 --out " + dir.path().string(),
                                     &out);
  ASSERT_EQ(rc, 0) << out;
  const cv::Mat img =
      cv::imread((dir.path() / "sequences/05/image_0/000001.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(img.cols, 613);  // KITTI 05 is 1226x370, rendered at half resolution
  EXPECT_EQ(img.rows, 185);
  EXPECT_TRUE(fs::exists(dir.path() / "poses/05.txt"));
}

}  // namespace
}  // namespace hgi::sim
