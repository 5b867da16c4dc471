// scripts/low_texture_replay.py on a run folder written by hand: the count checks it replays
// follow LowTextureSettings::Threshold, worked out here by hand.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "test_data.h"

namespace hgi::apps {
namespace {

using testing::ReadText;

class LowTextureReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(dir_.file("run"));
    // A true candidate with 70 projected matches of its query's 150 points and a look-alike
    // with 85 of 500; the loop's confirmation on a keyframe of 150 points.
    std::ofstream(dir_.file("run/loop_candidates.csv"))
        << "query_frame,matched_frame,query_points,projected_matches,outcome,"
           "ground_truth_distance_m\n"
           "1060,14,150,70,few_projected,2.1\n"
           "990,190,500,85,accepted,100.6\n";
    std::ofstream(dir_.file("run/loop_confirmations.csv"))
        << "keyframe,frame,matched_frame,projected,optimised,reprojected,keyframe_points,fused,"
           "outcome,ground_truth_distance_m\n"
           "806,1061,14,69,30,60,150,65,missed,2.0\n";
  }

  /// The script's output on `runs` (default: the run folder) with `options`.
  std::string Replay(const std::string& options, const std::string& runs = "") {
    const std::string out = dir_.file("out.txt");
    const std::string command = "python3 " + std::string(HGI_SOURCE_DIR) +
                                "/scripts/low_texture_replay.py " + options + " " +
                                (runs.empty() ? dir_.file("run") : runs) + " > " + out + " 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << command << "\n" << ReadText(out);
    return ReadText(out);
  }

  testing::TempDir dir_;
};

TEST_F(LowTextureReplay, ListsTheChecksTheFractionsDecideOtherwise) {
  // Absolute counts against the defaults. The true candidate needs 80, or 0.4 of 150 = 60.
  // The look-alike needs 80 either way (0.4 of 500 is above it). The confirmation on 150 points
  // needs 23 optimised (0.15 of 150 is 22.5), 53 reprojected (0.35 of 150 is 52.5) and 60 fused
  // instead of 50, 100 and 80.
  const std::string text = Replay("--a 0,0,0,0.4 --b 0.4,0.15,0.35,0.4");
  EXPECT_NE(text.find("4 count checks decide differently"), std::string::npos) << text;
  EXPECT_NE(text.find("candidate 1060->14: projected 70, needs 80 under A, 60 under B"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("confirmation 1061->14: optimised 30, needs 50 under A, 23 under B"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("reprojected 60, needs 100 under A, 53 under B"), std::string::npos) << text;
  EXPECT_NE(text.find("fused 65, needs 80 under A, 60 under B"), std::string::npos) << text;
  EXPECT_EQ(text.find("990->190: projected"), std::string::npos) << text;
  // The fractions by ground-truth class: 85 / 500 and 30 / 150.
  EXPECT_NE(text.find("fraction 0.170-0.170"), std::string::npos) << text;
  EXPECT_NE(text.find("30/150 = 0.200"), std::string::npos) << text;
  // A floor of 0.5 raises the optimised need to 25 (0.5 of 50), which 30 still reaches; the
  // other needs are above their floors: the same four differences.
  EXPECT_NE(Replay("--a 0,0,0,0.4 --b 0.4,0.15,0.35,0.5").find("4 count checks decide differently"),
            std::string::npos);
  // With projected 0.5 the candidate needs 75 and the fused count 75: both fail as before.
  EXPECT_NE(Replay("--a 0,0,0,0.4 --b 0.5,0.15,0.35,0.4").find("2 count checks decide differently"),
            std::string::npos);
}

TEST_F(LowTextureReplay, HistogramCountsEachCandidateOnce) {
  std::filesystem::create_directories(dir_.file("again"));
  std::filesystem::copy_file(dir_.file("run/loop_candidates.csv"),
                             dir_.file("again/loop_candidates.csv"));
  const std::string text = Replay("--histogram", dir_.file("run") + " " + dir_.file("again"));
  // 70 / 150 = 0.467 is a true pair in 0.4-0.5; 85 / 500 = 0.17 a look-alike in 0.15-0.2.
  EXPECT_NE(text.find("| true (1) | 0 | 0 | 0 | 0 | 0 | 0 | 1 | 0 | 0 |"), std::string::npos)
      << text;
  EXPECT_NE(text.find("| look-alike (1) | 0 | 0 | 1 | 0 | 0 | 0 | 0 | 0 | 0 |"), std::string::npos)
      << text;
  EXPECT_NE(text.find("largest look-alike: 0.170"), std::string::npos) << text;
}

}  // namespace
}  // namespace hgi::apps
