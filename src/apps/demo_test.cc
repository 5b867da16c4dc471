#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "test_data.h"

namespace hgi::apps {
namespace {

TEST(DemoCommand, RendersChecksAndWritesSummary) {
  testing::TempDir dir;
  std::string out;
  ASSERT_EQ(testing::RunHgiSlam("demo --laps 1 --out " + dir.file("demo"), &out), 0) << out;
  std::ifstream in(dir.file("demo/demo.json"));
  ASSERT_TRUE(in) << out;
  const auto j = nlohmann::json::parse(in);
  EXPECT_GT(j["render"]["frames"].get<int>(), 300);
  // Consecutive rendered frames match far better than unrelated ones.
  EXPECT_GT(j["orb_inliers"]["consecutive"]["median"].get<double>(), 150);
  EXPECT_LT(j["orb_inliers"]["unrelated"]["median"].get<double>(), 40);
  EXPECT_TRUE(std::filesystem::exists(dir.file("demo/ground_truth_loops.png")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("demo/sequence/sequences/00/image_0/000000.png")));
}

TEST(Cli, BadInputExitsWithTwoAndOneLine) {
  std::string out;
  EXPECT_EQ(testing::RunHgiSlam("info /nonexistent/sequence", &out), 2);
  EXPECT_EQ(out, "error: /nonexistent/sequence: no such file or folder\n");
  testing::TempDir dir;
  EXPECT_EQ(testing::RunHgiSlam("info " + dir.path().string(), &out), 2);
  EXPECT_NE(out.find("folder is empty"), std::string::npos);
  EXPECT_EQ(testing::RunHgiSlam("info " + dir.path().string() + " --settings /nonexistent.yaml", &out), 2);
}

}  // namespace
}  // namespace hgi::apps
