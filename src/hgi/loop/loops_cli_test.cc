// `hgi_slam loops` end to end on a short built-in loop: a block driven twice (rendered small),
// vocabularies trained in the test on another world, the model-free features (SIFT and
// spectral-residual saliency) so that it runs anywhere. Checks the files, the CSV layout,
// the evaluation against the render's ground truth, the feature cache and bad input.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hgi/eval/loop_detections.h"
#include "hgi/eval/loop_ground_truth.h"
#include "hgi/io/trajectory.h"
#include "hgi/loop/loop_settings.h"
#include "test_data.h"

namespace hgi::loop {
namespace {

namespace fs = std::filesystem;

std::string FirstLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The `eligible` column of a queries.csv, one flag per query.
std::vector<bool> EligibleColumn(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::size_t column = 0;
  {
    std::stringstream header(line);
    std::string name;
    while (std::getline(header, name, ',') && name != "eligible") ++column;
  }
  std::vector<bool> flags;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string field;
    for (std::size_t c = 0; c <= column; ++c) std::getline(row, field, ',');
    flags.push_back(field == "1");
  }
  return flags;
}

class LoopsCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    const fs::path root = dir_->path();
    std::string out;
    // The evaluated loop: two laps of a block, 1.6 m a frame, quarter of the KITTI camera.
    ASSERT_EQ(testing::RunHgiSlam("sim --shape loop --laps 2 --speed 16 --scale 0.25 --seed 1 --out " +
                                      (root / "loop").string(), &out), 0) << out;
    // The vocabularies' training world: another shape and seed.
    ASSERT_EQ(testing::RunHgiSlam("sim --shape eight --laps 1 --speed 16 --scale 0.25 --seed 1001 --out " +
                                      (root / "train").string(), &out), 0) << out;
    const std::string train = (root / "train" / "sequences" / "00").string();
    fs::create_directories(root / "vocab");
    for (const char* type : {"orb", "sift", "salient"}) {
      ASSERT_EQ(testing::RunHgiSlam(std::string("vocab train --type ") + type + " " + train +
                                        " -k 8 -L 4 --max-images 80 --out " +
                                        (root / "vocab" / (std::string(type) + ".hgivoc")).string(),
                                    &out), 0) << out;
    }
    std::ofstream(root / "fallback.yaml") << "%YAML:1.0\nHGI.SuperPoint.backend: sift\n"
                                             "HGI.Saliency.backend: spectral\n";
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  // The thresholds are raw-score thresholds of the default vocabularies; the test's small
  // vocabularies score higher, so the first run accepts nothing (threshold 1) and measures
  // the ranking, and the second uses the threshold that ranking gives.
  static std::string Run(const std::string& out_dir, double hgi_threshold, std::string* output) {
    const fs::path root = dir_->path();
    return std::to_string(testing::RunHgiSlam(
        "loops " + (root / "loop" / "sequences" / "00").string() + " --mode all --settings " +
            (root / "fallback.yaml").string() + " --vocab " + (root / "vocab").string() +
            " --hgi-threshold " + std::to_string(hgi_threshold) + " --out " + out_dir, output));
  }
  static testing::TempDir* dir_;
};
testing::TempDir* LoopsCommand::dir_ = nullptr;

// Counts a CSV's rows (header excluded) per value of its first column.
std::map<std::string, int> RowsPerFirstField(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::map<std::string, int> rows;
  while (std::getline(in, line)) ++rows[line.substr(0, line.find(','))];
  return rows;
}

// A larger verification set (the centre frame's own set, here SIFT's, unfiltered) is made once
// beside the words' cache and read back; every verified candidate is in candidates.csv.
// Called from the fixture's test: each test runs in its own process under ctest, and a second
// test of the fixture would render and train everything again.
void CheckWiderVerificationSet(const fs::path& root) {
  const fs::path out = root / "wide";
  const std::string command = "loops " + (root / "loop" / "sequences" / "00").string() +
                              " --mode hgi --settings " + (root / "fallback.yaml").string() +
                              " --vocab " + (root / "vocab").string() +
                              " --verify-geometric-width 160 --max-frames 150 --out " + out.string();
  std::string output;
  ASSERT_EQ(testing::RunHgiSlam(command, &output), 0) << output;
  EXPECT_TRUE(fs::file_size(out / "verification_set_w160.bin") > 1000);
  const auto summary = nlohmann::json::parse(ReadAll(out / "evaluation.json"));
  EXPECT_EQ(summary["settings"]["verification"]["geometric_width"].get<int>(), 160);
  EXPECT_NE(summary["backends"].get<std::string>().find("verification set: centre frame"),
            std::string::npos);
  EXPECT_GT(summary["timing"]["stages"]["verification_set"]["mean_ms"].get<double>(), 0);
  EXPECT_EQ(FirstLine(out / "hgi" / "candidates.csv"),
            "query_frame,rank,match_frame,score,geometric_inliers,matches,inliers,passed");
  // As many rows per query as the query verified.
  const std::map<std::string, int> rows = RowsPerFirstField(out / "hgi" / "candidates.csv");
  std::ifstream queries(out / "hgi" / "queries.csv");
  std::string line;
  std::getline(queries, line);
  int verified_total = 0;
  while (std::getline(queries, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) f.push_back(field);
    ASSERT_GE(f.size(), 13u);
    const int verified = std::stoi(f[12]);  // verified_candidates
    verified_total += verified;
    const auto it = rows.find(f[0]);
    EXPECT_EQ(it == rows.end() ? 0 : it->second, verified) << "query " << f[0];
  }
  EXPECT_GT(verified_total, 0);
  ASSERT_EQ(testing::RunHgiSlam(command, &output), 0) << output;
  EXPECT_NE(output.find("verification sets of"), std::string::npos) << output;
  EXPECT_NE(output.find("verification_set_w160.bin"), std::string::npos) << output;
}

TEST_F(LoopsCommand, WritesDetectionsAndEvaluatesThemAgainstGroundTruth) {
  const fs::path out = dir_->path() / "out";
  std::string output;
  ASSERT_EQ(Run(out.string(), 1.0, &output), "0") << output;
  for (const char* mode : {"orb", "geometric", "salient", "hgi"}) {
    EXPECT_EQ(FirstLine(out / mode / "loops.csv"), "query_frame,match_frame,score") << mode;
    const std::string header = FirstLine(out / mode / "queries.csv");
    EXPECT_EQ(header.rfind("query_frame,match_frame,score,", 0), 0u);
    EXPECT_EQ(header.substr(header.rfind(',') + 1), "geometric_points") << header;
  }
  // Verification is on by default, so every query keeps its merged geometric set: its size is
  // written, and the built-in textured loop never has a set too small to judge.
  {
    std::ifstream queries(out / "hgi" / "queries.csv");
    std::string line;
    std::getline(queries, line);
    int rows = 0;
    while (std::getline(queries, line)) {
      const long points = std::stol(line.substr(line.rfind(',') + 1));
      EXPECT_GE(points, loop::LoopSettings::kVerificationMinGeometricPoints) << line;
      ++rows;
    }
    EXPECT_GT(rows, 0);
  }
  EXPECT_EQ(FirstLine(out / "timing.csv").rfind("frame,", 0), 0u);
  EXPECT_TRUE(fs::file_size(out / "pr_curves.png") > 1000);
  EXPECT_NE(ReadAll(out / "table.md").find("| hgi P | hgi R |"), std::string::npos);
  // The built-in loop drives its second lap the way the first went: every loop query is seen
  // the same way.
  EXPECT_NE(ReadAll(out / "table.md").find("loop queries seen the same way | hgi R over them |"),
            std::string::npos);
  EXPECT_NE(ReadAll(out / "table.md").find("(100.0%)"), std::string::npos);

  // Every HGI frame is a query (frames 1, 4, 7, ...).
  const io::Trajectory poses = io::ReadTrajectory((dir_->path() / "loop" / "poses" / "00.txt").string());
  const auto queries = eval::ReadLoopDetections((out / "hgi" / "queries.csv").string());
  ASSERT_EQ(queries.size(), poses.size() / 3);  // complete triples
  for (std::size_t i = 0; i < queries.size(); ++i) EXPECT_EQ(queries[i].query, long(3 * i + 1));

  // Checked here against the ground truth independently of the command's own evaluation:
  // walking the HGI candidates from the highest score down, the true revisits come first: at
  // 100% precision most of the second lap is found.
  // Only candidates that passed the verification (the `eligible` column) are on the curve.
  const std::vector<bool> eligible = EligibleColumn(out / "hgi" / "queries.csv");
  ASSERT_EQ(eligible.size(), queries.size());
  const eval::LoopGroundTruth gt(poses, eval::LoopRule{});
  std::size_t loop_queries = 0;
  std::vector<eval::LoopDetection> candidates;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto& q = queries[i];
    loop_queries += gt.HasLoop(static_cast<std::size_t>(q.query));
    if (q.has_candidate() && eligible[i]) candidates.push_back(q);
  }
  ASSERT_GT(loop_queries, 40u);
  std::sort(candidates.begin(), candidates.end(),
            [](const auto& a, const auto& b) { return a.score > b.score; });
  std::size_t true_before_first_false = 0;
  while (true_before_first_false < candidates.size() &&
         gt.IsLoopPair(candidates[true_before_first_false].query,
                       candidates[true_before_first_false].match))
    ++true_before_first_false;
  EXPECT_GE(true_before_first_false, loop_queries * 8 / 10)
      << true_before_first_false << " of " << loop_queries;
  // The command's evaluation agrees.
  const auto summary = nlohmann::json::parse(ReadAll(out / "evaluation.json"));
  const auto& hgi = summary["evaluation"]["hgi"]["travel_rule"];
  EXPECT_EQ(hgi["at_threshold"]["true_positives"].get<std::size_t>(), 0u);
  EXPECT_EQ(hgi["at_threshold"]["positives"].get<std::size_t>(), loop_queries);
  EXPECT_NEAR(hgi["max_recall_at_100_precision"].get<double>(),
              double(true_before_first_false) / double(loop_queries), 1e-9);
  EXPECT_GT(summary["timing"]["hgi_total_per_triple"]["mean_ms"].get<double>(), 0);

  // A second run at the threshold of 100% precision reads the bags of words back; its
  // accepted loops are above the threshold and true revisits, and most of the lap is found
  // (the curve is read from one run, so not all of it).
  const double threshold = hgi["threshold_at_max_recall"].get<double>() - 1e-6;
  std::string again;
  ASSERT_EQ(Run(out.string(), threshold, &again), "0") << again;
  EXPECT_NE(again.find("loop_words.bin"), std::string::npos) << again;
  const auto loops = eval::ReadLoopDetections((out / "hgi" / "loops.csv").string());
  std::size_t true_loops = 0;
  for (const auto& l : loops) {
    EXPECT_GT(l.score, threshold);
    true_loops += gt.IsLoopPair(l.query, l.match);
  }
  EXPECT_EQ(true_loops, loops.size());
  EXPECT_GE(true_loops, loop_queries / 2) << true_loops << " of " << loop_queries;
  const auto second = nlohmann::json::parse(ReadAll(out / "evaluation.json"));
  EXPECT_EQ(second["evaluation"]["hgi"]["travel_rule"]["at_threshold"]["true_positives"].get<std::size_t>(),
            true_loops);

  CheckWiderVerificationSet(dir_->path());
}

TEST(LoopsCommandInput, BadInputGivesOneLineAndExitCode2) {
  testing::TempDir dir;
  std::string out;
  ASSERT_EQ(testing::RunHgiSlam("sim --shape loop --frames 6 --scale 0.25 --out " + dir.file("seq"), &out), 0)
      << out;
  EXPECT_EQ(testing::RunHgiSlam("loops /nonexistent/seq --out " + dir.file("bad"), &out), 2);
  EXPECT_NE(out.find("/nonexistent/seq"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  const std::string seq = (dir.path() / "seq" / "sequences" / "00").string();
  EXPECT_EQ(testing::RunHgiSlam("loops " + seq + " --mode fancy --out " + dir.file("bad"), &out), 2);
  EXPECT_NE(out.find("fancy"), std::string::npos) << out;
  std::ofstream(dir.file("fallback.yaml")) << "%YAML:1.0\nHGI.SuperPoint.backend: sift\n"
                                              "HGI.Saliency.backend: spectral\n";
  EXPECT_EQ(testing::RunHgiSlam("loops " + seq + " --vocab /nonexistent --settings " +
                                    dir.file("fallback.yaml") + " --out " + dir.file("bad"), &out), 2);
  EXPECT_NE(out.find("/nonexistent/orb.hgivoc"), std::string::npos) << out;
}

}  // namespace
}  // namespace hgi::loop
