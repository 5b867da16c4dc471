#include "hgi/eval/loop_evaluation.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "hgi/util/error.h"
#include "test_data.h"

namespace hgi::eval {
namespace {

// 1 m per frame along x for frames 0..99, parked for frames 100..159 at x = 99, then straight
// back along x for frames 160..259 (x = 98 down to -1). Return frames f >= 160 lie at
// x = 258 - f, on top of outbound frame 258 - f.
std::vector<Eigen::Vector3d> OutParkBack() {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 100; ++i) p.emplace_back(i, 0, 0);
  for (int i = 100; i < 160; ++i) p.emplace_back(99, 0, 0);
  for (int i = 160; i < 260; ++i) p.emplace_back(258 - i, 0, 0);
  return p;
}

TEST(LoopEvaluation, CountsTruePositivesFalsePositivesAndRecall) {
  const LoopGroundTruth gt(OutParkBack(), LoopRule{});
  const std::size_t positives = gt.CountLoopQueries();
  ASSERT_GT(positives, 50u);
  const std::vector<LoopDetection> detections = {
      {250, 8, 0.9, 2},     // correct revisit
      {240, 18, 0.8, 3},    // correct
      {230, 20, 0.7, 4},    // 8 m off: false positive
      {150, 40, 0.6, 5},    // parked vehicle's own past (frame 100..): a far frame, false
      {155, 101, 0.95, 6},  // parked vehicle matched with its own past: false positive
      {200, -1, 0.0, 7},    // no candidate
      {220, 38, 0.3, 8},    // correct but low score
  };
  const LoopEvaluation ev = EvaluateLoops(detections, gt, QuerySelection{}, 0.5);
  EXPECT_EQ(ev.queries, gt.size());
  EXPECT_EQ(ev.queries_with_candidate, 6u);
  EXPECT_EQ(ev.at_threshold.true_positives, 2u);
  EXPECT_EQ(ev.at_threshold.false_positives, 3u);
  EXPECT_EQ(ev.at_threshold.positives, positives);
  EXPECT_DOUBLE_EQ(ev.at_threshold.precision, 2.0 / 5.0);
  EXPECT_DOUBLE_EQ(ev.at_threshold.recall, 2.0 / positives);
  const double p = 0.4, r = 2.0 / positives;
  EXPECT_DOUBLE_EQ(ev.at_threshold.f1, 2 * p * r / (p + r));

  // Highest score first: 0.95 is the parked false positive, so precision is never 1 after it;
  // nothing before it is accepted, so the maximum recall at 100% precision is 0.
  ASSERT_EQ(ev.curve.size(), 6u);
  EXPECT_DOUBLE_EQ(ev.curve.front().threshold, 0.95);
  EXPECT_EQ(ev.curve.front().false_positives, 1u);
  EXPECT_DOUBLE_EQ(ev.max_recall_at_full_precision, 0.0);
  EXPECT_EQ(ev.curve.back().true_positives, 3u);
}

// Out along +x (frames 0..99), back along -x (100..199), out along +x again (200..299), the
// camera facing the way it drives.
io::Trajectory OutBackOut() {
  io::Trajectory t;
  const auto add = [&](double x, double yaw) {
    t.poses.push_back(
        {static_cast<double>(t.poses.size()),
         geometry::SE3(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                       Eigen::Vector3d(x, 0, 0))});
  };
  const double plus_x = M_PI / 2, minus_x = -M_PI / 2;  // optical axis z turned onto +x / -x
  for (int i = 0; i < 100; ++i) add(i, plus_x);
  for (int i = 100; i < 200; ++i) add(199 - i, minus_x);
  for (int i = 200; i < 300; ++i) add(i - 200, plus_x);
  return t;
}

TEST(LoopEvaluation, RecallOverRevisitsSeenTheSameWay) {
  const LoopGroundTruth gt(OutBackOut(), LoopRule{});
  const std::size_t positives = gt.CountLoopQueries();
  // Every frame of the third leg revisits the first leg the same way; part of the second leg
  // revisits the first from the other side.
  ASSERT_GT(positives, 100u);
  const std::vector<LoopDetection> detections = {
      {150, 49, 0.9, 2},  // true, but driven the other way
      {250, 50, 0.8, 3},  // true, the same way
      {260, 60, 0.7, 4},  // true, the same way
      {270, 10, 0.9, 5},  // false
      {280, 80, 0.1, 6},  // true, the same way, below the threshold
  };
  const LoopEvaluation ev = EvaluateLoops(detections, gt, QuerySelection{}, 0.5);
  EXPECT_EQ(ev.at_threshold.true_positives, 3u);
  ASSERT_TRUE(ev.same_direction.has_value());
  EXPECT_EQ(ev.same_direction->positives, 100u);
  EXPECT_EQ(ev.same_direction->true_positives, 2u);
  EXPECT_DOUBLE_EQ(ev.same_direction->recall, 2.0 / 100.0);
  EXPECT_DOUBLE_EQ(ev.same_direction->reachable, 100.0 / static_cast<double>(positives));
  // Bare positions: the same loops, no split.
  const LoopEvaluation bare = EvaluateLoops(
      detections, LoopGroundTruth(OutBackOut().positions(), LoopRule{}), QuerySelection{}, 0.5);
  EXPECT_EQ(bare.at_threshold.true_positives, 3u);
  EXPECT_FALSE(bare.same_direction.has_value());
}

TEST(LoopEvaluation, MaxRecallAtFullPrecisionAndGapOnlyRule) {
  const std::vector<Eigen::Vector3d> p = OutParkBack();
  const std::vector<LoopDetection> detections = {
      {250, 8, 0.9, 2}, {240, 18, 0.8, 3}, {155, 101, 0.7, 4}, {230, 20, 0.6, 5}};
  const LoopRule rule;
  const LoopEvaluation strict = EvaluateLoops(detections, LoopGroundTruth(p, rule), {}, 0.0);
  const LoopEvaluation gap =
      EvaluateLoops(detections, LoopGroundTruth(p, rule.FrameGapOnly()), {}, 0.0);
  const std::size_t strict_positives = LoopGroundTruth(p, rule).CountLoopQueries();
  EXPECT_DOUBLE_EQ(strict.max_recall_at_full_precision, 2.0 / strict_positives);
  EXPECT_DOUBLE_EQ(strict.threshold_at_max_recall, 0.8);
  // Without the travel condition the parked pair (155, 101) is a "loop", and parked frames
  // count as positives too.
  EXPECT_EQ(gap.at_threshold.true_positives, 3u);
  EXPECT_GT(gap.at_threshold.positives, strict.at_threshold.positives);
}

TEST(LoopEvaluation, QuerySelectionsChangeTheDenominator) {
  const LoopGroundTruth gt(OutParkBack(), LoopRule{});
  const std::vector<LoopDetection> detections = {
      {250, 8, 0.9, 2}, {242, 16, 0.8, 3}, {200, -1, 0, 4}};
  QuerySelection listed;
  listed.mode = QuerySelection::Mode::kListed;
  const LoopEvaluation l = EvaluateLoops(detections, gt, listed, 0.0);
  EXPECT_EQ(l.queries, 3u);
  EXPECT_EQ(l.at_threshold.positives, 3u);  // 200, 242 and 250 all have a true revisit
  EXPECT_DOUBLE_EQ(l.at_threshold.recall, 2.0 / 3.0);

  const QuerySelection triple = ParseQuerySelection("stride:3:1");  // 1, 4, ..., 250, ...
  const LoopEvaluation s = EvaluateLoops(detections, gt, triple, 0.0);
  EXPECT_EQ(s.queries, 87u);            // frames 1, 4, ..., 259
  EXPECT_EQ(s.ignored_detections, 1u);  // 242 is not a centre frame
  EXPECT_EQ(s.at_threshold.true_positives, 1u);
}

TEST(LoopEvaluation, KeepsTheBestCandidatePerQuery) {
  const LoopGroundTruth gt(OutParkBack(), LoopRule{});
  const std::vector<LoopDetection> detections = {{250, 60, 0.4, 2}, {250, 8, 0.9, 3}};
  const LoopEvaluation ev = EvaluateLoops(detections, gt, {}, 0.0);
  EXPECT_EQ(ev.at_threshold.true_positives, 1u);
  EXPECT_EQ(ev.at_threshold.false_positives, 0u);
  EXPECT_EQ(ev.ignored_detections, 1u);
}

TEST(LoopEvaluation, FramesOutsideTheGroundTruthAreAnError) {
  const LoopGroundTruth gt(OutParkBack(), LoopRule{});
  EXPECT_THROW(EvaluateLoops({{900, 3, 1.0, 2}}, gt, {}, 0.0), InputError);
}

TEST(QuerySelection, ParsesAndRejects) {
  EXPECT_EQ(ParseQuerySelection("all").mode, QuerySelection::Mode::kAll);
  EXPECT_EQ(ParseQuerySelection("listed").mode, QuerySelection::Mode::kListed);
  const QuerySelection s = ParseQuerySelection("stride:3");
  EXPECT_EQ(s.stride, 3);
  EXPECT_EQ(s.offset, 0);
  EXPECT_THROW(ParseQuerySelection("stride:0"), InputError);
  EXPECT_THROW(ParseQuerySelection("stride:3:3"), InputError);
  EXPECT_THROW(ParseQuerySelection("stride:3x"), InputError);
  EXPECT_THROW(ParseQuerySelection("every"), InputError);
}

TEST(LoopDetections, ReadsTheCsvWithHeaderAndEmptyMatches) {
  testing::TempDir dir;
  const std::string path = dir.file("det.csv");
  std::ofstream(path) << "# loops\nquery_frame,match_frame,score\n10,,\n11,-1,0\n300,12,0.75\n";
  const auto d = ReadLoopDetections(path);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_FALSE(d[0].has_candidate());
  EXPECT_FALSE(d[1].has_candidate());
  EXPECT_EQ(d[2].query, 300);
  EXPECT_EQ(d[2].match, 12);
  EXPECT_DOUBLE_EQ(d[2].score, 0.75);
  EXPECT_EQ(d[2].line, 5);

  const std::string round_trip = dir.file("out.csv");
  WriteLoopDetections(round_trip, d);
  const auto again = ReadLoopDetections(round_trip);
  ASSERT_EQ(again.size(), 3u);
  EXPECT_EQ(again[2].match, 12);
}

TEST(LoopDetections, MalformedFilesNameTheLine) {
  testing::TempDir dir;
  const auto expect_error = [&](const std::string& content, const std::string& needle) {
    const std::string path = dir.file("bad.csv");
    std::ofstream(path) << content;
    try {
      ReadLoopDetections(path);
      ADD_FAILURE() << "no error for: " << content;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("query,match,score\n1,2,3\n", "header lacks column 'query_frame'");
  expect_error("query_frame,match_frame,score\n1,2\n", "line 2 has 2 fields");
  expect_error("query_frame,match_frame,score\n1,x,0.5\n", "line 2: 'x' is not a number");
  expect_error("query_frame,match_frame,score\n1,2.5,0.5\n", "not a frame index");
  expect_error("query_frame,match_frame,score\n1,2,\n", "line 2: '' is not a number");
  expect_error("", "empty file");
  EXPECT_THROW(ReadLoopDetections(dir.file("missing.csv")), InputError);
}

}  // namespace
}  // namespace hgi::eval
