// `hgi_slam eval loops` (precision/recall of loop detections) and `hgi_slam eval loop-gt`
// (how many query frames have a ground-truth loop), both under the rule of DESIGN.md section 5
// and its frame-gap-only variant.

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "apps/eval_commands.h"
#include "hgi/eval/loop_evaluation.h"
#include "hgi/report/eval_plots.h"
#include "hgi/report/metrics_json.h"
#include "hgi/util/error.h"

namespace hgi::apps {

namespace {

struct LoopInputs {
  std::string detections_path, poses_path;
  eval::LoopRule rule;
  std::string queries = "all";
  std::optional<double> threshold;
  std::string json_path, plot_path;
  bool count_only = false;
};

void AddRuleOptions(CLI::App* cmd, LoopInputs* in) {
  cmd->add_option("--radius", in->rule.radius, "Largest distance of a revisit, m")
      ->capture_default_str();
  cmd->add_option("--min-gap", in->rule.min_gap, "A loop needs more than this many frames between")
      ->capture_default_str();
  cmd->add_option("--min-travel", in->rule.min_travel,
                  "A loop needs at least this path length, m (0: off)")
      ->capture_default_str();
  cmd->add_option("--queries", in->queries, "Query frames: all, listed or stride:N[:OFFSET]")
      ->capture_default_str();
}

void PrintEvaluation(const std::string& name, const eval::LoopEvaluation& ev) {
  const eval::PrecisionRecall& p = ev.at_threshold;
  std::cout << name << " (" << ev.rule.Describe() << ")\n";
  std::printf("  ground-truth loop queries %zu\n", p.positives);
  std::printf("  threshold %.6g: precision %.4f  recall %.4f  F1 %.4f  (TP %zu, FP %zu)\n",
              p.threshold, p.precision, p.recall, p.f1, p.true_positives, p.false_positives);
  std::printf("  max recall at 100%% precision %.4f", ev.max_recall_at_full_precision);
  if (ev.max_recall_at_full_precision > 0)
    std::printf(" (threshold %.6g)", ev.threshold_at_max_recall);
  std::printf("\n");
  if (const auto& same = ev.same_direction)
    std::printf(
        "  loop queries seen the same way (within %g deg) %zu of %zu: recall over them %.4f\n",
        same->max_angle_deg, same->positives, p.positives, same->recall);
}

std::string TravelLabel(const eval::LoopRule& rule) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "travel rule (>= %g m)", rule.min_travel);
  return buf;
}

// The threshold of the best F1 on the curve (0 when there is no candidate).
double BestF1Threshold(const eval::LoopEvaluation& ev) {
  double best_f1 = -1, threshold = 0;
  for (const auto& p : ev.curve)
    if (p.f1 > best_f1) best_f1 = p.f1, threshold = p.threshold;
  return threshold;
}

void RunLoops(const LoopInputs& in) {
  const std::vector<eval::LoopDetection> detections = eval::ReadLoopDetections(in.detections_path);
  const io::Trajectory poses = io::ReadTrajectory(in.poses_path);
  const eval::QuerySelection selection = eval::ParseQuerySelection(in.queries);
  const eval::LoopGroundTruth strict(poses, in.rule);
  const eval::LoopGroundTruth gap_only(poses, in.rule.FrameGapOnly());
  const auto evaluate = [&](const eval::LoopGroundTruth& gt, double threshold) {
    try {
      return eval::EvaluateLoops(detections, gt, selection, threshold);
    } catch (const InputError& e) {
      throw InputError(in.detections_path, e.what());
    }
  };

  double threshold = in.threshold.value_or(0.0);
  if (!in.threshold) threshold = BestF1Threshold(evaluate(strict, 0.0));
  const eval::LoopEvaluation ev_strict = evaluate(strict, threshold);
  const eval::LoopEvaluation ev_gap = evaluate(gap_only, threshold);

  if (!in.json_path.empty()) {
    report::WriteJson(in.json_path, {{"queries", in.queries},
                                     {"threshold", threshold},
                                     {"travel_rule", report::ToJson(ev_strict)},
                                     {"frame_gap_only_rule", report::ToJson(ev_gap)}});
  }
  if (!in.plot_path.empty())
    report::SavePrCurves(in.plot_path,
                         {{TravelLabel(in.rule), &ev_strict}, {"frame-gap only", &ev_gap}},
                         "Loop detection PR (" + std::to_string(ev_strict.queries) + " queries)");
  std::printf("detections: %zu rows, %zu evaluated queries (%s), %zu with a candidate\n",
              detections.size(), ev_strict.queries, selection.Describe().c_str(),
              ev_strict.queries_with_candidate);
  if (ev_strict.ignored_detections)
    std::printf("ignored: %zu rows (frames not evaluated, or a query's lower-scoring extras)\n",
                ev_strict.ignored_detections);
  if (!in.threshold) std::printf("threshold: %.6g (best F1 under the travel rule)\n", threshold);
  PrintEvaluation("travel rule", ev_strict);
  PrintEvaluation("frame-gap-only rule", ev_gap);
}

void RunLoopGt(const LoopInputs& in) {
  const io::Trajectory poses = io::ReadTrajectory(in.poses_path);
  const eval::QuerySelection selection = eval::ParseQuerySelection(in.queries);
  const eval::LoopGroundTruth gt(poses, in.rule);
  const std::vector<std::size_t> queries = eval::SelectQueries(selection, gt.size(), {});
  std::size_t with_loop = 0, same_way = 0;
  for (std::size_t q : queries) {
    with_loop += gt.HasLoop(q);
    same_way += gt.HasSameDirectionLoop(q);
  }
  if (!in.json_path.empty())
    report::WriteJson(in.json_path, {{"frames", gt.size()},
                                     {"rule", report::ToJson(in.rule)},
                                     {"queries", in.queries},
                                     {"evaluated_queries", queries.size()},
                                     {"queries_with_loop", with_loop},
                                     {"queries_with_same_direction_loop", same_way}});
  if (in.count_only) {
    std::cout << with_loop << '\n';
    return;
  }
  std::printf("frames: %zu, path length %.1f m\n", gt.size(),
              gt.size() ? gt.PathLength(gt.size() - 1) : 0.0);
  std::printf("rule: %s\n", in.rule.Describe().c_str());
  std::printf("query frames with a loop: %zu of %zu (%s)\n", with_loop, queries.size(),
              selection.Describe().c_str());
  std::printf("  of them with a revisit seen the same way (within %g deg): %zu\n",
              in.rule.same_direction_deg, same_way);
}

}  // namespace

void RegisterEvalLoopsCommand(CLI::App& eval) {
  auto in = std::make_shared<LoopInputs>();
  CLI::App* cmd = eval.add_subcommand("loops", "Precision/recall of loop detections against poses");
  cmd->add_option("detections", in->detections_path, "CSV: query_frame,match_frame,score")
      ->required();
  cmd->add_option("ground_truth", in->poses_path, "Ground-truth poses, one per frame")->required();
  AddRuleOptions(cmd, in.get());
  cmd->add_option("--threshold", in->threshold,
                  "Accept candidates with score >= T (default: best F1)");
  cmd->add_option("--json", in->json_path, "Write the results and PR curves as JSON");
  cmd->add_option("--plot", in->plot_path, "Write the PR curves as PNG");
  cmd->callback([in] { RunLoops(*in); });
}

void RegisterEvalLoopGtCommand(CLI::App& eval) {
  auto in = std::make_shared<LoopInputs>();
  CLI::App* cmd = eval.add_subcommand("loop-gt", "Count query frames with a ground-truth loop");
  cmd->add_option("ground_truth", in->poses_path, "Ground-truth poses, one per frame")->required();
  AddRuleOptions(cmd, in.get());
  cmd->add_flag("--count", in->count_only, "Print only the number of query frames with a loop");
  cmd->add_option("--json", in->json_path, "Write the counts as JSON");
  cmd->callback([in] { RunLoopGt(*in); });
}

}  // namespace hgi::apps
