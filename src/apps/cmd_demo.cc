// `hgi_slam demo`: the README's first command. Renders a short looping city sequence with the
// simulator (data the project makes itself), checks it, and evaluates what this build can
// run on it; each stage writes its results into the output folder and a summary JSON.
// Stages grow as the issues land: render + checks + loop ground truth now; SLAM with HGI loop
// closing when the backbone and the HGI thread exist.

#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "hgi/eval/loop_ground_truth.h"
#include "hgi/io/frame_source.h"
#include "hgi/report/metrics_json.h"
#include "hgi/report/plot.h"
#include "hgi/sim/feature_check.h"
#include "hgi/sim/sequence_writer.h"
#include "hgi/sim/shapes.h"
#include "hgi/sim/simulator.h"
#include "hgi/sim/source.h"

namespace fs = std::filesystem;

namespace hgi::apps {

namespace {

struct DemoOptions {
  std::string out = "demo_out";
  std::uint64_t seed = 7;  ///< render seed (the evaluation renders use other seeds)
  int laps = 2;
};

/// Renders the built-in loop into out/sequence in the KITTI layout.
sim::SequenceWriteResult RenderSequence(const DemoOptions& o, io::Trajectory* truth) {
  sim::ShapeSettings shape;
  shape.shape = sim::Shape::kLoop;
  shape.laps = o.laps;
  sim::SimSettings settings;
  settings.seed = o.seed;
  const sim::Simulator simulator(sim::MakeShapeTrajectory(shape), sim::KittiDefaultCamera().scaled(0.5), settings);
  sim::SequenceWriteOptions write;
  write.root = (fs::path(o.out) / "sequence").string();
  write.sequence = "00";
  const auto result = sim::WriteKittiSequence(simulator, write);
  *truth = simulator.groundTruth();
  return result;
}

/// Top view of the ground truth with the frames that have a true revisit marked.
void PlotGroundTruthLoops(const std::string& path, const io::Trajectory& truth, const eval::LoopGroundTruth& gt) {
  report::FigureOptions fo;
  fo.title = "Demo sequence: ground truth and the frames that revisit a place";
  fo.x_label = "x [m]";
  fo.y_label = "z [m]";
  fo.equal_aspect = true;
  report::Figure fig(fo);
  report::LineSeries line;
  line.label = "ground truth";
  report::ScatterSeries loops;
  loops.label = "revisit (6 m, 50 frames, 30 m travelled)";
  loops.color = report::PaletteColor(1);
  loops.radius = 3;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& p = truth.poses[i].pose.translation();
    line.x.push_back(p.x());
    line.y.push_back(p.z());
    if (gt.HasLoop(i)) {
      loops.x.push_back(p.x());
      loops.y.push_back(p.z());
    }
  }
  fig.AddLine(line);
  fig.AddScatter(loops);
  fig.Save(path);
}

void RunDemo(const DemoOptions& o) {
  fs::create_directories(o.out);
  nlohmann::json summary;

  spdlog::info("[1/3] rendering a {}-lap loop through the synthetic city (seed {})", o.laps, o.seed);
  io::Trajectory truth;
  const auto render = RenderSequence(o, &truth);
  summary["render"] = {{"frames", render.frames}, {"seconds", render.seconds},
                       {"fps", render.seconds > 0 ? render.frames / render.seconds : 0.0},
                       {"sequence", render.paths.sequence_dir}};
  auto source = io::OpenFrameSource(render.paths.sequence_dir);
  std::cout << "sequence: " << source->size() << " frames, " << source->imageSize().width << "x"
            << source->imageSize().height << ", " << truth.length() << " m, " << render.frames / render.seconds
            << " frames/s rendered\n";

  spdlog::info("[2/3] checking the render: ORB matches surviving a fundamental-matrix RANSAC");
  sim::FeatureCheckSettings check;
  nlohmann::json inliers;
  for (const auto& [kind, pairs] : {std::pair{"consecutive", sim::ConsecutivePairs(truth, check)},
                                    std::pair{"revisit", sim::RevisitPairs(truth, check)},
                                    std::pair{"unrelated", sim::UnrelatedPairs(truth, check)}}) {
    std::vector<int> counts;
    for (const auto& p : pairs) counts.push_back(sim::CountOrbInliers(source->read(p.a).image, source->read(p.b).image, check));
    const auto stats = sim::Summarise(counts);
    inliers[kind] = {{"pairs", stats.pairs}, {"median", stats.median}, {"min", stats.min}, {"max", stats.max}};
    std::cout << "ORB inliers, " << kind << " pairs: " << sim::Describe(stats) << "\n";
  }
  summary["orb_inliers"] = inliers;

  spdlog::info("[3/3] loop ground truth from the poses");
  const eval::LoopRule rule;
  const eval::LoopGroundTruth gt(truth, rule);
  std::cout << "query frames with a true revisit (" << rule.Describe() << "): " << gt.CountLoopQueries() << " of "
            << gt.size() << "\n";
  summary["loop_ground_truth"] = {{"rule", report::ToJson(rule)}, {"queries_with_loop", gt.CountLoopQueries()}};
  const std::string plot = (fs::path(o.out) / "ground_truth_loops.png").string();
  PlotGroundTruthLoops(plot, truth, gt);

  summary["not_yet_in_this_build"] = "SLAM run and HGI loop detection (issues 6-9)";
  const std::string json = (fs::path(o.out) / "demo.json").string();
  report::WriteJson(json, summary);
  std::cout << "wrote " << json << " and " << plot << "\n";
}

}  // namespace

void RegisterDemoCommand(CLI::App& app) {
  auto opts = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand("demo", "Render a short looping sequence and run the system on it");
  cmd->add_option("--out", opts->out, "Output folder")->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Render seed")->capture_default_str();
  cmd->add_option("--laps", opts->laps, "Laps around the block")->capture_default_str()->check(CLI::Range(1, 10));
  cmd->callback([opts] { RunDemo(*opts); });
}

}  // namespace hgi::apps
