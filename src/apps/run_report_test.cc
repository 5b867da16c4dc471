#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hgi/slam/testing/box_world.h"
#include "test_data.h"

namespace hgi::apps {
namespace {

namespace fs = std::filesystem;

using testing::ReadText;

TEST(RunReport, WritesTheTopViewAndOneHtmlPageWithMetricsSettingsAndCommand) {
  testing::TempDir dir;
  const slam::testing::BoxWorld world;
  const std::string sequence = slam::testing::WriteKittiSequence(
      dir.file("kitti"), world, slam::testing::TestCamera(), slam::testing::ForwardTrajectory(60));
  const std::string out = dir.file("out");
  fs::create_directories(out);
  std::ofstream(fs::path(out) / "loops.csv") << "left by an earlier run with loop closing\n";
  std::string log;
  ASSERT_EQ(testing::RunHgiSlam("run " + sequence + " --sequential --out " + out, &log), 0) << log;
  EXPECT_FALSE(fs::exists(fs::path(out) / "loops.csv"));  // this run had no loop closing
  const cv::Mat top = cv::imread((fs::path(out) / "trajectory_top_view.png").string());
  ASSERT_FALSE(top.empty()) << log;
  EXPECT_EQ(top.cols, 900);

  const auto summary = nlohmann::json::parse(std::ifstream(fs::path(out) / "summary.json"));
  ASSERT_TRUE(summary.contains("ate"));
  const std::string html = ReadText((fs::path(out) / "report.html").string());
  char rmse[32];
  std::snprintf(rmse, sizeof(rmse), "%.4f m", summary["ate"]["rmse_m"].get<double>());
  EXPECT_NE(html.find(rmse), std::string::npos) << rmse;
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("no loop closing in this run"), std::string::npos);
  // Every setting with its value: ORB-SLAM2's default feature count among them.
  EXPECT_NE(html.find("<td>ORBextractor.nFeatures</td><td>2000</td><td>default</td>"),
            std::string::npos);
  EXPECT_NE(html.find("run " + sequence + " --sequential --out " + out), std::string::npos);
  EXPECT_NE(html.find("tracking_ms_per_frame"), std::string::npos);
  const auto timing = nlohmann::json::parse(std::ifstream(fs::path(out) / "timing.json"));
  EXPECT_GT(timing["per_thread_mean_ms"]["tracking_ms_per_frame"].get<double>(), 0.0);
  EXPECT_NE(summary["command_line"].get<std::string>().find("run " + sequence),
            std::string::npos);
}

TEST(SlamTables, WritesTheAteLoopAndThreadTablesAndMarksWhatIsMissing) {
  testing::TempDir dir;
  const auto write = [&](const std::string& rel, const nlohmann::json& j) {
    fs::create_directories(fs::path(dir.file(rel)).parent_path());
    std::ofstream(dir.file(rel)) << j.dump();
  };
  write("runs/render-06/orb/summary.json",
        {{"ate", {{"rmse_m", 0.5123}, {"rmse_percent_of_length", 0.2345}}},
         {"frames_tracked", 1100},
         {"frames_in_sequence", 1101},
         {"loops", {{"accepted", 3}, {"false_by_ground_truth", 1}}}});
  write("runs/render-06/orb/timing.json",
        {{"per_thread_mean_ms",
          {{"tracking_ms_per_frame", 30.0},
           {"local_mapping_ms_per_keyframe", 150.0},
           {"loop_closing_ms_per_keyframe", 4.0}}}});
  write("runs/render-06/none/summary.json",
        {{"ate", {{"rmse_m", 6.0}, {"rmse_percent_of_length", 2.7}}},
         {"frames_tracked", 500},
         {"frames_in_sequence", 1101}});
  write("runs/render-06/none/timing.json",
        {{"per_thread_mean_ms", {{"tracking_ms_per_frame", 20.0}}}});
  write("runs/render-06/salient/summary.json",
        {{"ate", {{"rmse_m", 0.25}, {"rmse_percent_of_length", 0.11}}},
         {"loops", {{"accepted", 2}, {"false_by_ground_truth", 0}}}});
  write("runs/render-06/salient/timing.json",
        {{"per_thread_mean_ms", {{"tracking_ms_per_frame", 31.0}}},
         {"hgi_thread_cpu_per_triple", {{"count", 300}, {"mean_ms", 120.5}}}});
  std::ofstream(dir.file("runs/render-06/label.txt")) << "06 (render)\n";
  fs::create_directories(dir.file("runs/render-06/hgi"));
  std::ofstream(dir.file("runs/render-06/hgi/failed.txt")) << "error: --loop hgi is not available\n";

  const std::string md = dir.file("tables.md");
  const std::string command = "python3 " + std::string(HGI_SOURCE_DIR) +
                              "/scripts/slam_tables.py " + dir.file("runs") +
                              " --modes 'none orb salient hgi' --out " + md;
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string text = ReadText(md);
  EXPECT_NE(text.find("| 06 (render) | 6.000 (2.70%) [500/1101 tracked] | 0.512 (0.23%) | "
                      "0.250 (0.11%) | – [1] |"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("| 06 (render) | – | 3 / 1 | 2 / 0 | – [1] |"), std::string::npos) << text;
  EXPECT_NE(text.find("| salient | 31.0 | – [3] | – [4] | 120.5 | 1 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| orb | 30.0 | 150.0 | 4.0 | – | 1 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| none | 20.0 | – [2] | – | – | 1 |"), std::string::npos) << text;
  EXPECT_NE(text.find("[1] 06 (render) hgi: failed: error: --loop hgi is not available"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace hgi::apps
