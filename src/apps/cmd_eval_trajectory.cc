// `hgi_slam eval ate` and `hgi_slam eval rpe`: evo_ape / evo_rpe numbers from our own code.

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "apps/eval_commands.h"
#include "hgi/eval/ate.h"
#include "hgi/eval/rpe.h"
#include "hgi/report/eval_plots.h"
#include "hgi/report/metrics_json.h"
#include "hgi/util/error.h"

namespace hgi::apps {

namespace {

// Options shared by ate and rpe: the two files, their formats and the pairing.
struct TrajectoryInputs {
  std::string estimate_path, reference_path;
  std::string format = "auto", reference_format;  // empty: same as format
  std::string estimate_times, reference_times;
  double max_diff = eval::AssociationOptions{}.max_diff;
  double offset = 0;
  std::string alignment;
  int n_to_align = -1;
  std::string relation = "trans";
  std::string json_path, plot_path;
};

void AddInputOptions(CLI::App* cmd, TrajectoryInputs* in, const std::string& default_alignment) {
  in->alignment = default_alignment;
  cmd->add_option("estimate", in->estimate_path, "Estimated trajectory (KITTI, TUM or EuRoC)")
      ->required();
  cmd->add_option("ground_truth", in->reference_path, "Reference trajectory")->required();
  cmd->add_option("--format", in->format, "auto, kitti, tum or euroc (both files)")
      ->capture_default_str();
  cmd->add_option("--gt-format", in->reference_format, "Format of the ground truth, if it differs");
  cmd->add_option("--est-times", in->estimate_times,
                  "times.txt for a KITTI estimate (one stamp a line)");
  cmd->add_option("--gt-times", in->reference_times, "times.txt for a KITTI ground truth");
  cmd->add_option("--max-diff", in->max_diff, "Largest timestamp difference of a pair, s")
      ->capture_default_str();
  cmd->add_option("--offset", in->offset, "Seconds added to the estimate's stamps")
      ->capture_default_str();
  cmd->add_option("--align", in->alignment, "Umeyama alignment: sim3, se3, scale or none")
      ->capture_default_str();
  cmd->add_option("--n-to-align", in->n_to_align, "Align on the first N pairs only (-1: all)")
      ->capture_default_str();
  cmd->add_option("--relation", in->relation, "Error of the pose: trans (m), rot (deg) or full")
      ->capture_default_str();
  cmd->add_option("--json", in->json_path, "Write statistics and per-pair errors as JSON");
  cmd->add_option("--plot", in->plot_path, "Write a PNG plot");
}

io::Trajectory Load(const std::string& path, const std::string& format, const std::string& times) {
  io::Trajectory t = io::ReadTrajectory(path, io::ParseTrajectoryFormat(format));
  if (!times.empty()) io::AttachTimes(&t, io::ReadTimes(times), times);
  return t;
}

// The pairs and a one-line summary, printed once the metric has been computed so that an error
// stays the only line of output.
eval::AssociatedTrajectories LoadPairs(const TrajectoryInputs& in, std::string* summary) {
  const io::Trajectory estimate = Load(in.estimate_path, in.format, in.estimate_times);
  const io::Trajectory reference =
      Load(in.reference_path, in.reference_format.empty() ? in.format : in.reference_format,
           in.reference_times);
  eval::AssociationOptions options;
  options.max_diff = in.max_diff;
  options.offset = in.offset;
  options.reference_name = in.reference_path;
  options.estimate_name = in.estimate_path;
  eval::AssociatedTrajectories pairs = eval::Associate(reference, estimate, options);
  *summary = "pairs: " + std::to_string(pairs.size()) + " (estimate " +
             std::to_string(estimate.size()) + " poses, reference " +
             std::to_string(reference.size()) + " poses, " +
             (pairs.by_timestamp ? "by timestamp" : "by index") + ")";
  return pairs;
}

std::string AlignmentTitle(eval::AlignmentMode mode) {
  switch (mode) {
    case eval::AlignmentMode::kNone:
      return "(not aligned)";
    case eval::AlignmentMode::kSe3:
      return "(with SE(3) Umeyama alignment)";
    case eval::AlignmentMode::kSim3:
      return "(with Sim(3) Umeyama alignment)";
    case eval::AlignmentMode::kScale:
      return "(scale corrected)";
  }
  return "";
}

std::string UnitSuffix(eval::PoseRelation relation) {
  const std::string unit = eval::UnitOf(relation);
  return unit.empty() ? "(unit-less)" : "(" + unit + ")";
}

// evo's Result.pretty_str layout: statistics in alphabetical order, right-aligned names.
void PrintStatistics(const eval::ErrorStatistics& s) {
  const std::pair<const char*, double> rows[] = {
      {"max", s.max},   {"mean", s.mean}, {"median", s.median}, {"min", s.min},
      {"rmse", s.rmse}, {"sse", s.sse},   {"std", s.std}};
  for (const auto& [name, value] : rows) std::printf("%10s\t%.6f\n", name, value);
}

void PrintAlignment(eval::AlignmentMode mode, const geometry::Sim3& S) {
  if (mode == eval::AlignmentMode::kSim3 || mode == eval::AlignmentMode::kScale)
    std::printf("scale correction: %.6f\n", S.scale());
}

std::string AteTitle(const eval::AteResult& result, const eval::AteOptions& options) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "ATE %s: rmse %.3f %s over %zu poses",
                eval::ToString(options.alignment).c_str(), result.statistics.rmse,
                eval::UnitOf(options.relation).c_str(), result.statistics.count);
  return buf;
}

void RunAte(const TrajectoryInputs& in) {
  eval::AteOptions options;
  options.alignment = eval::ParseAlignmentMode(in.alignment);
  options.relation = eval::ParsePoseRelation(in.relation);
  options.n_to_align = in.n_to_align;
  std::string summary;
  const eval::AssociatedTrajectories pairs = LoadPairs(in, &summary);
  const eval::AteResult result = eval::ComputeAte(pairs, options);
  if (!in.json_path.empty()) {
    nlohmann::json j = report::ToJson(result);
    j["metric"] = "ape";
    j["relation"] = in.relation;
    j["alignment_mode"] = in.alignment;
    report::WriteJson(in.json_path, j);
  }
  if (!in.plot_path.empty())
    report::SaveTrajectoryTopView(in.plot_path, result.reference, result.aligned_estimate,
                                  AteTitle(result, options));
  std::cout << summary << '\n';
  std::cout << "APE w.r.t. " << eval::ToString(options.relation) << ' '
            << UnitSuffix(options.relation) << '\n'
            << AlignmentTitle(options.alignment) << "\n";
  PrintAlignment(options.alignment, result.alignment);
  std::cout << '\n';
  PrintStatistics(result.statistics);
}

struct RpeInputs : TrajectoryInputs {
  double delta = 1;
  std::string unit = "frames";
  bool all_pairs = false;
  bool pairs_from_reference = false;
  double delta_tolerance = eval::RpeOptions{}.relative_tolerance;
};

void RunRpe(const RpeInputs& in) {
  eval::RpeOptions options;
  options.alignment = eval::ParseAlignmentMode(in.alignment);
  options.relation = eval::ParsePoseRelation(in.relation);
  options.n_to_align = in.n_to_align;
  options.delta = in.delta;
  options.unit = eval::ParseDeltaUnit(in.unit);
  options.all_pairs = in.all_pairs;
  options.pairs_from_reference = in.pairs_from_reference;
  options.relative_tolerance = in.delta_tolerance;
  std::string summary;
  const eval::AssociatedTrajectories pairs = LoadPairs(in, &summary);
  const eval::RpeResult result = eval::ComputeRpe(pairs, options);
  if (!in.json_path.empty()) {
    nlohmann::json j = report::ToJson(result);
    j["metric"] = "rpe";
    j["relation"] = in.relation;
    j["alignment_mode"] = in.alignment;
    j["delta"] = in.delta;
    j["delta_unit"] = eval::ToString(options.unit);
    report::WriteJson(in.json_path, j);
  }
  if (!in.plot_path.empty()) {
    std::vector<double> x;
    for (const auto& [i, j] : result.pairs) x.push_back(static_cast<double>(j));
    report::SaveErrorPlot(in.plot_path, x, result.errors, "RPE per pair",
                          "index of the pair's second pose",
                          "error " + UnitSuffix(options.relation));
  }
  std::cout << summary << '\n';
  std::cout << "RPE w.r.t. " << eval::ToString(options.relation) << ' '
            << UnitSuffix(options.relation) << "\nfor delta = " << in.delta << " ("
            << eval::ToString(options.unit) << ") using "
            << (in.all_pairs ? "all pairs" : "consecutive pairs") << '\n'
            << AlignmentTitle(options.alignment) << '\n';
  PrintAlignment(options.alignment, result.alignment);
  std::cout << '\n';
  PrintStatistics(result.statistics);
}

}  // namespace

void RegisterEvalAteCommand(CLI::App& eval) {
  auto in = std::make_shared<TrajectoryInputs>();
  CLI::App* cmd = eval.add_subcommand("ate", "Absolute trajectory error (evo_ape)");
  AddInputOptions(cmd, in.get(), "sim3");
  cmd->callback([in] { RunAte(*in); });
}

void RegisterEvalRpeCommand(CLI::App& eval) {
  auto in = std::make_shared<RpeInputs>();
  CLI::App* cmd = eval.add_subcommand("rpe", "Relative pose error (evo_rpe)");
  AddInputOptions(cmd, in.get(), "none");
  cmd->add_option("--delta", in->delta, "Distance between the poses of a pair")
      ->capture_default_str();
  cmd->add_option("--unit", in->unit, "Unit of delta: frames or m")->capture_default_str();
  cmd->add_flag("--all-pairs", in->all_pairs, "Every start pose instead of consecutive pairs");
  cmd->add_flag("--pairs-from-reference", in->pairs_from_reference,
                "Choose pairs on the reference (evo's default: on the estimate)");
  cmd->add_option("--delta-tol", in->delta_tolerance,
                  "Relative path tolerance with --all-pairs --unit m")
      ->capture_default_str();
  cmd->callback([in] { RunRpe(*in); });
}

}  // namespace hgi::apps
