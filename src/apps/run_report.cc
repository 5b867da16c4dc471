#include "apps/run_report.h"

#include <filesystem>
#include <sstream>

#include "hgi/report/html_report.h"

namespace hgi::apps {

namespace {

std::string Fixed(double v, int decimals) {
  std::ostringstream s;
  s.precision(decimals);
  s << std::fixed << v;
  return s.str();
}

std::string Get(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* node = &j;
  std::stringstream path(dotted);
  for (std::string key; std::getline(path, key, '.');) {
    if (!node->is_object() || !node->contains(key)) return "–";
    node = &(*node)[key];
  }
  if (node->is_number_float()) return Fixed(node->get<double>(), 4);
  return node->is_string() ? node->get<std::string>() : node->dump();
}

// The headline numbers a reader looks for first.
std::vector<std::pair<std::string, std::string>> Headline(const nlohmann::json& s) {
  std::vector<std::pair<std::string, std::string>> rows = {
      {"sequence", Get(s, "sequence")},
      {"loop mode", Get(s, "loop_mode")},
      {"place recognition", Get(s, "place_recognition")},
      {"frames tracked / processed / in sequence",
       Get(s, "frames_tracked") + " / " + Get(s, "frames_processed") + " / " +
           Get(s, "frames_in_sequence")},
      {"relocalisations", Get(s, "relocalizations")},
      {"map resets", Get(s, "map_resets")},
      {"keyframes", Get(s, "keyframes")}};
  if (s.contains("ate")) {
    const auto& a = s["ate"];
    rows.push_back({"ATE rmse (Sim(3)-aligned)",
                    Fixed(a["rmse_m"].get<double>(), 4) + " m = " +
                        Fixed(a["rmse_percent_of_length"].get<double>(), 3) + " % of " +
                        Fixed(a["length_m"].get<double>(), 1) + " m"});
    rows.push_back({"ATE mean / median / max",
                    Fixed(a["mean_m"].get<double>(), 4) + " / " +
                        Fixed(a["median_m"].get<double>(), 4) + " / " +
                        Fixed(a["max_m"].get<double>(), 4) + " m"});
  } else {
    rows.push_back({"ATE", "no ground truth"});
  }
  if (s.contains("loops")) {
    std::string loops = Get(s, "loops.accepted") + " accepted";
    if (s["loops"].contains("false_by_ground_truth"))
      loops += ", " + Get(s, "loops.false_by_ground_truth") + " false by ground truth";
    rows.push_back({"loops", loops});
  }
  if (s.contains("hgi"))  // the HGI thread's section, when the run had one
    rows.push_back({"HGI triples processed / skipped",
                    Get(s, "hgi.triples_processed") + " / " + Get(s, "hgi.skipped_triples")});
  if (s.contains("interrupted") && s["interrupted"].get<bool>())
    rows.push_back({"interrupted", "yes: the outputs hold the frames processed so far"});
  return rows;
}

std::vector<std::vector<std::string>> LoopRows(
    const std::vector<slam::LoopRecord>& loops,
    const std::vector<std::optional<double>>& distances) {
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const auto& l = loops[i];
    rows.push_back({std::to_string(l.query_frame), std::to_string(l.matched_frame),
                    std::to_string(l.query_keyframe) + " / " + std::to_string(l.matched_keyframe),
                    std::to_string(l.bow_matches), std::to_string(l.sim3_inliers),
                    std::to_string(l.projected_matches), Fixed(l.scale, 3), l.source,
                    distances[i] ? Fixed(*distances[i], 2) : "–"});
  }
  return rows;
}

// One row per timed stage: the entries of timing.json that hold a count and a mean.
std::vector<std::vector<std::string>> TimingRows(const nlohmann::json& timing) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& [name, t] : timing.items()) {
    if (!t.is_object() || !t.contains("mean_ms")) continue;
    rows.push_back({name, Get(t, "count"), Fixed(t["mean_ms"].get<double>(), 2),
                    Fixed(t["median_ms"].get<double>(), 2), Fixed(t["p90_ms"].get<double>(), 2),
                    Fixed(t["max_ms"].get<double>(), 2)});
  }
  return rows;
}

}  // namespace

void WriteRunReport(const std::string& dir, const RunSummary& summary,
                    const nlohmann::json& summary_json, const nlohmann::json& timing_json,
                    const std::vector<slam::LoopRecord>& loops,
                    const std::vector<std::optional<double>>& ground_truth_distances) {
  namespace fs = std::filesystem;
  report::HtmlReport page("hgi_slam run: " + summary.sequence + " (--loop " + summary.loop_mode +
                          ")");
  page.AddKeyValues(Headline(summary_json));
  page.AddImage((fs::path(dir) / "trajectory_top_view.png").string(),
                "Top view (the paper's Fig. 3): ground truth, the Sim(3)-aligned estimate and the "
                "accepted loops (green; red when the two frames are more than 10 m apart by "
                "ground truth)");

  page.AddHeading("Loops");
  if (summary_json.contains("loops")) {
    page.AddTable({"query frame", "matched frame", "keyframes", "BoW matches", "Sim(3) inliers",
                   "projected matches", "scale", "source", "ground-truth distance [m]"},
                  LoopRows(loops, ground_truth_distances));
  } else {
    page.AddParagraph("no loop closing in this run (--loop none)");
  }

  page.AddHeading("Per-thread timing");
  if (timing_json.contains("per_thread_mean_ms"))
    page.AddKeyValues(report::FlattenJson(timing_json["per_thread_mean_ms"], "mean"));
  page.AddTable({"stage", "count", "mean ms", "median ms", "p90 ms", "max ms"},
                TimingRows(timing_json));
  page.AddKeyValues({{"wall seconds", Get(timing_json, "wall_seconds")},
                     {"frames per second", Get(timing_json, "fps")}});

  // Sections other stages add to summary.json (the HGI thread's skipped triples, ...) and
  // every other field, so that nothing written there is missing from the page.
  page.AddHeading("All metrics (summary.json)");
  page.AddKeyValues(report::FlattenJson(summary_json));

  page.AddHeading("Settings");
  page.AddParagraph(summary.settings_file.empty()
                        ? "no settings file: every value below is the built-in default"
                        : "settings file " + summary.settings_file +
                              "; values marked 'file' come from it, the others are defaults");
  std::vector<std::vector<std::string>> settings;
  for (const auto& v : summary.settings)
    settings.push_back({v.key, v.value, v.from_file ? "file" : "default"});
  page.AddTable({"key", "value", "from"}, settings);

  page.AddHeading("Command line");
  page.AddPreformatted(summary.command_line.empty() ? "(not recorded)" : summary.command_line);

  page.AddHeading("Files");
  for (const char* name : {"summary.json", "timing.json", "tracking.csv", "loops.csv", "loop_candidates.csv",
                           "loop_confirmations.csv", "trajectory.txt", "keyframes.txt", "trajectory_kitti.txt",
                           "ground_truth_kitti.txt", "trajectory_top_view.png"})
    if (fs::exists(fs::path(dir) / name)) page.AddLink(name, name);
  page.Write((fs::path(dir) / "report.html").string());
}

}  // namespace hgi::apps
