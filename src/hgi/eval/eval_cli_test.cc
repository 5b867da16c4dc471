// `hgi_slam eval ...` end to end: numbers on stdout, JSON and PNG files, and exit code 2 with
// one line for each kind of bad input.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hgi/eval/alignment.h"
#include "hgi/eval/ate.h"
#include "hgi/eval/loop_ground_truth.h"
#include "hgi/io/trajectory.h"
#include "test_data.h"

namespace hgi::eval {
namespace {

io::Trajectory Circle(int n, double radius, double noise_amplitude) {
  io::Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Eigen::Vector3d p(radius * std::cos(a), 0.1 * std::sin(3 * a), radius * std::sin(a));
    const Eigen::Vector3d wobble(std::sin(7.0 * i), std::cos(5.0 * i), std::sin(3.0 * i));
    t.poses.push_back(
        {0.1 * i, geometry::SE3(Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY())),
                                p + noise_amplitude * wobble)});
  }
  return t;
}

int LineCount(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    gt_ = dir_.file("gt.txt");
    est_ = dir_.file("est.txt");
    io::WriteTumTrajectory(gt_, Circle(200, 30, 0));
    // A noisy copy in another frame and scale, as a monocular SLAM run would give.
    io::Trajectory est = Circle(200, 30, 0.2);
    const geometry::Sim3 S(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX())),
                           Eigen::Vector3d(3, 1, 2), 0.25);
    io::WriteTumTrajectory(est_, ApplyAlignment(S, est));
  }
  std::string Run(const std::string& args, int expected_code) {
    std::string out;
    EXPECT_EQ(testing::RunHgiSlam(args, &out), expected_code) << args << "\n" << out;
    return out;
  }
  void ExpectOneLineError(const std::string& args, const std::string& needle) {
    const std::string out = Run(args, 2);
    EXPECT_EQ(LineCount(out), 1) << out;
    EXPECT_NE(out.find(needle), std::string::npos) << out;
  }
  testing::TempDir dir_;
  std::string gt_, est_;
};

TEST_F(EvalCli, AtePrintsEvoStatisticsAndWritesJsonAndPlot) {
  const std::string json = dir_.file("ate.json"), png = dir_.file("ate.png");
  const std::string out =
      Run("eval ate " + est_ + " " + gt_ + " --align sim3 --json " + json + " --plot " + png, 0);
  EXPECT_NE(out.find("APE w.r.t. translation part (m)"), std::string::npos) << out;
  EXPECT_NE(out.find("(with Sim(3) Umeyama alignment)"), std::string::npos);
  const auto at = out.find("scale correction: ");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_NEAR(std::stod(out.substr(at + 18)), 4.0, 0.01) << out;  // undoes the 0.25
  for (const char* stat : {"max", "mean", "median", "min", "rmse", "sse", "std"})
    EXPECT_NE(out.find(std::string(stat) + "\t"), std::string::npos) << stat;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["statistics"]["count"], 200);
  EXPECT_EQ(j["errors"].size(), 200u);
  // The CLI's number is the library's number.
  AteOptions options;
  const AteResult lib =
      ComputeAte(Associate(io::ReadTrajectory(gt_), io::ReadTrajectory(est_)), options);
  EXPECT_NEAR(j["statistics"]["rmse"].get<double>(), lib.statistics.rmse, 1e-12);
  EXPECT_GT(lib.statistics.rmse, 0.05);
  EXPECT_LT(lib.statistics.rmse, 0.5);
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

TEST_F(EvalCli, RpeRunsWithFramesAndMetres) {
  std::string out =
      Run("eval rpe " + est_ + " " + gt_ + " --delta 5 --unit frames --align sim3", 0);
  EXPECT_NE(out.find("RPE w.r.t. translation part (m)"), std::string::npos) << out;
  EXPECT_NE(out.find("for delta = 5 (frames) using consecutive pairs"), std::string::npos) << out;
  out = Run("eval rpe " + est_ + " " + gt_ +
                " --delta 10 --unit m --all-pairs --align sim3 --relation rot",
            0);
  EXPECT_NE(out.find("rotation angle (deg)"), std::string::npos) << out;
  EXPECT_NE(out.find("using all pairs"), std::string::npos) << out;
}

TEST_F(EvalCli, BadInputGivesOneLineAndExitCode2) {
  ExpectOneLineError("eval ate " + dir_.file("none.txt") + " " + gt_, "file not found");
  const std::string bad = dir_.file("bad.txt");
  std::ofstream(bad) << "0 1 2 3 0 0 0 1\n0.1 1 2 x 0 0 0 1\n";
  ExpectOneLineError("eval ate " + bad + " " + gt_, "line 2");
  const std::string late = dir_.file("late.txt");
  io::Trajectory shifted = io::ReadTrajectory(est_);
  for (auto& p : shifted.poses) p.timestamp += 1000;
  io::WriteTumTrajectory(late, shifted);
  ExpectOneLineError("eval ate " + late + " " + gt_, "no overlapping timestamps");
  Run("eval ate " + late + " " + gt_ + " --offset -1000", 0);  // the offset brings them together

  const std::string k1 = dir_.file("k1.txt"), k2 = dir_.file("k2.txt");
  io::WriteKittiPoses(k1, Circle(20, 5, 0));
  io::WriteKittiPoses(k2, Circle(21, 5, 0));
  ExpectOneLineError("eval ate " + k1 + " " + k2, "mismatched trajectory lengths");
  ExpectOneLineError("eval ate " + est_ + " " + gt_ + " --align affine", "unknown alignment");
  ExpectOneLineError("eval rpe " + est_ + " " + gt_ + " --delta 5000", "gives no pose pair");
  ExpectOneLineError("eval ate " + est_ + " " + gt_ + " --relation speed", "unknown pose relation");
}

TEST_F(EvalCli, LoopsAndLoopGroundTruth) {
  // Two laps of the circle (400 frames, 0.94 m per frame): every second-lap frame revisits.
  io::Trajectory two_laps = Circle(200, 30, 0);
  for (int i = 0; i < 200; ++i) two_laps.poses.push_back({20.0 + 0.1 * i, two_laps.poses[i].pose});
  const std::string poses = dir_.file("laps.txt");
  io::WriteKittiPoses(poses, two_laps);

  // Frames 200..399 lie on frames 0..199; the last 6 frames of lap one are within 6 m of frame 0.
  const std::size_t positives = LoopGroundTruth(two_laps, LoopRule{}).CountLoopQueries();
  EXPECT_EQ(positives, 206u);
  std::string out = Run("eval loop-gt " + poses + " --count", 0);
  EXPECT_EQ(std::stoul(out), positives) << out;
  out = Run("eval loop-gt " + poses + " --min-travel 0 --radius 2 --queries stride:2", 0);
  EXPECT_NE(out.find("query frames with a loop: 101 of 200"), std::string::npos) << out;
  // The second lap faces the way the first did.
  EXPECT_NE(out.find("seen the same way (within 90 deg): 101"), std::string::npos) << out;

  const std::string det = dir_.file("det.csv");
  std::ofstream(det)
      << "query_frame,match_frame,score\n250,50,0.9\n300,100,0.8\n310,30,0.85\n320,,\n";
  const std::string json = dir_.file("loops.json"), png = dir_.file("pr.png");
  out = Run(
      "eval loops " + det + " " + poses + " --threshold 0.5 --json " + json + " --plot " + png, 0);
  EXPECT_NE(out.find("precision 0.6667  recall 0.0097"), std::string::npos) << out;
  EXPECT_NE(out.find("frame-gap-only rule"), std::string::npos) << out;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["travel_rule"]["at_threshold"]["true_positives"], 2);
  EXPECT_DOUBLE_EQ(j["travel_rule"]["max_recall_at_100_precision"].get<double>(), 1.0 / positives);
  EXPECT_EQ(j["travel_rule"]["same_direction"]["positives"], positives);
  EXPECT_EQ(j["travel_rule"]["same_direction"]["true_positives"], 2);
  EXPECT_DOUBLE_EQ(j["travel_rule"]["same_direction"]["reachable_recall"].get<double>(), 1.0);
  EXPECT_GT(std::filesystem::file_size(png), 1000u);

  out = Run("eval loops " + det + " " + poses + " --queries listed", 0);
  EXPECT_NE(out.find("4 evaluated queries"), std::string::npos) << out;

  const std::string bad = dir_.file("bad.csv");
  std::ofstream(bad) << "query_frame,match_frame,score\n250,50,high\n";
  ExpectOneLineError("eval loops " + bad + " " + poses, "line 2: 'high' is not a number");
  const std::string far = dir_.file("far.csv");
  std::ofstream(far) << "query_frame,match_frame,score\n5000,50,0.5\n";
  ExpectOneLineError("eval loops " + far + " " + poses, "names frame 5000");
  ExpectOneLineError("eval loops " + det + " " + poses + " --queries stride:x", "bad --queries");
  ExpectOneLineError("eval loop-gt " + dir_.file("nope.txt"), "file not found");
}

}  // namespace
}  // namespace hgi::eval
