// `hgi_slam loops SEQUENCE --mode orb|geometric|salient|hgi|all --out DIR`: runs the loop
// detectors online over the HGI frames of a sequence (every third frame, the centre of a
// triple) and, when the sequence has ground-truth poses, evaluates them (DESIGN.md section 5).
// Features are computed once and shared by every mode; their bags of words are kept in
// DIR/loop_words.bin so that re-running other thresholds or modes costs no feature extraction.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "apps/loops_outputs.h"
#include "apps/sequence_options.h"
#include "hgi/eval/loop_evaluation.h"
#include "hgi/loop/loop_settings.h"
#include "hgi/loop/verification_set.h"
#include "hgi/report/eval_plots.h"
#include "hgi/report/metrics_json.h"
#include "hgi/util/error.h"
#include "hgi/util/progress.h"

namespace fs = std::filesystem;

namespace hgi::apps {

namespace {

struct LoopsOptions {
  std::string input, out, mode = "hgi", name;
  std::string vocab_dir = "build/vocabularies", orb_vocab, geometric_vocab, salient_vocab;
  SequenceOptions sequence;
  feature::ModelOptions models;
  int width = -1;
  std::size_t max_frames = 0;
  bool no_cache = false;
  eval::LoopRule rule;
  // Detector overrides (negative / empty: the settings' value).
  double hgi_threshold = -1, geometric_threshold = -1, salient_threshold = -1, orb_threshold = -1;
  double storage_threshold = -1, orb_storage_threshold = -1, quantile = -1;
  double geometric_normaliser = -1, salient_normaliser = -1;
  int window = -1, orb_consistency = -1, skip_closed = -1, most_inliers = -1;
  bool verify = false, no_verify = false;
  int min_inliers = -1, verify_candidates = -1, max_hamming = -1, verify_max_features = -1;
  double verify_ratio = -1, ransac_threshold = -1, max_planar_ratio = -1;
  int min_geometric_inliers = -1, consistency = -1, consistency_frames = -1, consistency_misses = -1;
  int min_orb_only_inliers = -1, verify_geometric_width = -1, min_geometric_points = -1;
  double min_inlier_ratio = -1, geometric_ratio = -1;
  std::string normaliser, verify_features;
};

std::vector<loop::LoopMode> ModesOf(const std::string& mode) {
  if (mode == "all")
    return {loop::LoopMode::kOrb, loop::LoopMode::kGeometric, loop::LoopMode::kSalient,
            loop::LoopMode::kHgi};
  try {
    return {loop::ParseLoopMode(mode)};
  } catch (const InputError& e) {
    throw InputError("--mode", std::string(e.what()) + " or all");
  }
}

loop::LoopSettings DetectorSettings(const LoopsOptions& o, const io::Settings& settings) {
  loop::LoopSettings s = loop::LoopSettings::FromSettings(settings);
  if (o.window >= 0) s.setTemporalWindow(static_cast<std::size_t>(o.window));
  if (o.skip_closed >= 0) s.setSkipClosed(o.skip_closed != 0);
  if (o.storage_threshold >= 0) s.setStorageThreshold(o.storage_threshold);
  if (!o.normaliser.empty()) s.setNormaliserKind(loop::ParseNormaliserKind(o.normaliser));
  if (o.geometric_normaliser >= 0) s.setGeometricNormaliser(o.geometric_normaliser);
  if (o.salient_normaliser >= 0) s.setSalientNormaliser(o.salient_normaliser);
  if (o.quantile >= 0) s.setQuantile(o.quantile);
  if (o.no_verify) {  // the thresholds chosen without verification, unless given below
    s.hgi.fusion.threshold = loop::LoopSettings::kUnverifiedHgiThreshold;
    s.geometric.threshold = s.salient.threshold = loop::LoopSettings::kUnverifiedSingleModelThreshold;
  }
  if (o.hgi_threshold >= 0) s.hgi.fusion.threshold = o.hgi_threshold;
  if (o.geometric_threshold >= 0) s.geometric.threshold = o.geometric_threshold;
  if (o.salient_threshold >= 0) s.salient.threshold = o.salient_threshold;
  if (o.orb_threshold >= 0) s.orb.threshold = o.orb_threshold;
  if (o.orb_storage_threshold >= 0) s.orb.storage_threshold = o.orb_storage_threshold;
  if (o.orb_consistency >= 0) s.orb.consistency = o.orb_consistency;
  loop::VerificationSettings v = s.verification();
  if (o.verify) v.enabled = true;
  if (o.no_verify) v.enabled = false;
  if (o.min_inliers >= 0) v.min_inliers = o.min_inliers;
  if (o.verify_candidates >= 0) v.candidates = static_cast<std::size_t>(o.verify_candidates);
  if (!o.verify_features.empty()) {
    try {
      v.features = loop::ParseVerificationFeatureKind(o.verify_features);
    } catch (const InputError& e) {
      throw InputError("--verify-features", e.what());
    }
  }
  if (o.max_hamming >= 0) v.max_hamming = o.max_hamming;
  if (o.verify_max_features >= 0) v.max_features = static_cast<std::size_t>(o.verify_max_features);
  if (o.verify_ratio >= 0) v.ratio = o.verify_ratio;
  if (o.max_planar_ratio >= 0) v.max_planar_ratio = o.max_planar_ratio;
  if (o.most_inliers >= 0) v.most_inliers = o.most_inliers != 0;
  if (o.ransac_threshold >= 0) v.ransac_threshold_px = o.ransac_threshold;
  if (o.min_geometric_inliers >= 0) v.min_geometric_inliers = o.min_geometric_inliers;
  if (o.min_inlier_ratio >= 0) v.min_inlier_ratio = o.min_inlier_ratio;
  if (o.min_orb_only_inliers >= 0) v.min_orb_only_inliers = o.min_orb_only_inliers;
  if (o.geometric_ratio >= 0) v.geometric_ratio = o.geometric_ratio;
  if (o.verify_geometric_width >= 0) v.geometric_width = o.verify_geometric_width;
  if (o.min_geometric_points >= 0) v.min_geometric_points = o.min_geometric_points;
  s.setVerification(v);
  loop::ConsistencySettings c = s.consistency();
  if (o.consistency >= 0) c.queries = static_cast<std::size_t>(o.consistency);
  if (o.consistency_frames >= 0) c.max_frame_gap = o.consistency_frames;
  if (o.consistency_misses >= 0) c.max_misses = static_cast<std::size_t>(o.consistency_misses);
  s.setConsistency(c);
  s.validate("loops options");
  return s;
}

nlohmann::json SettingsJson(const loop::LoopSettings& s) {
  const auto normaliser = [](const loop::NormaliserSettings& n) {
    return nlohmann::json{{"kind", loop::ToString(n.kind)},
                          {"constant", n.constant},
                          {"quantile", n.quantile},
                          {"window", n.window}};
  };
  return {
      {"temporal_window", s.hgi.gating.temporal_window},
      {"skip_closed", s.hgi.gating.skip_closed},
      {"storage_threshold", s.hgi.gating.storage_threshold},
      {"hgi",
       {{"threshold", s.hgi.fusion.threshold},
        {"salient_weight", s.hgi.fusion.salient_weight},
        {"geometric_weight", s.hgi.fusion.geometric_weight},
        {"geometric_normaliser", normaliser(s.hgi.geometric_normaliser)},
        {"salient_normaliser", normaliser(s.hgi.salient_normaliser)},
        {"candidates_per_model", s.hgi.candidates_per_model}}},
      {"geometric",
       {{"threshold", s.geometric.threshold}, {"normaliser", normaliser(s.geometric.normaliser)}}},
      {"salient",
       {{"threshold", s.salient.threshold}, {"normaliser", normaliser(s.salient.normaliser)}}},
      {"orb",
       {{"threshold", s.orb.threshold},
        {"storage_threshold", s.orb.storage_threshold},
        {"consistency", s.orb.consistency},
        {"min_common_words_ratio", s.orb.min_common_words_ratio},
        {"min_accumulated_ratio", s.orb.min_accumulated_ratio},
        {"group_neighbours", s.orb.group_neighbours}}},
      {"verification",
       {{"enabled", s.verification().enabled},
        {"modes", "orb, geometric, salient, hgi"},
        {"features", loop::ToString(s.verification().features)},
        {"candidates", s.verification().candidates},
        {"min_inliers", s.verification().min_inliers},
        {"ratio", s.verification().ratio},
        {"ransac_threshold_px", s.verification().ransac_threshold_px},
        {"max_features", s.verification().max_features},
        {"max_planar_ratio", s.verification().max_planar_ratio},
        {"most_inliers", s.verification().most_inliers},
        {"max_hamming", s.verification().max_hamming},
        {"min_geometric_inliers", s.verification().min_geometric_inliers},
        {"min_inlier_ratio", s.verification().min_inlier_ratio},
        {"min_orb_only_inliers", s.verification().min_orb_only_inliers},
        {"geometric_ratio", s.verification().geometric_ratio},
        {"geometric_width", s.verification().geometric_width},
        {"min_geometric_points", s.verification().min_geometric_points}}},
      {"consistency",
       {{"queries", s.consistency().queries},
        {"max_frame_gap", s.consistency().max_frame_gap},
        {"max_misses", s.consistency().max_misses},
        {"modes", "geometric, salient, hgi (orb: its own)"}}}};
}

std::uint64_t FileSize(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  return ec ? 0 : size;
}

// The HGI frames' bags of words: from the cache when it was made the same way, else computed.
std::vector<loop::LoopWordsRecord> ComputeWords(const LoopsOptions& o, io::FrameSource& source,
                                                const io::Settings& settings, bool keep_features,
                                                std::string* backends,
                                                loop::LoopVocabularies* vocabularies_out) {
  const feature::HgiFeatureSettings hs = loop::LoopFeatureSettings(settings, o.width);
  auto geometric = feature::CreateGeometricExtractor(hs, o.models);
  auto saliency = feature::CreateSaliencyModel(hs, o.models);
  // The saliency model for this image size now, so that the cache key names what runs.
  if (source.size() > 0) saliency.backend->prepare(source.read(0).image.size());
  if (saliency.description.rfind(saliency.backend->name(), 0) != 0)
    saliency.description += "; running " + saliency.backend->name();
  const std::string geometric_name = geometric.backend->name();
  loop::LoopVocabularies vocabularies = loop::LoadLoopVocabularies(
      o.vocab_dir, geometric_name, o.orb_vocab, o.geometric_vocab, o.salient_vocab);
  *vocabularies_out = vocabularies;
  *backends = "geometric: " + geometric.description + "; saliency: " + saliency.description +
              "; vocabularies: " + vocabularies.description;
  const std::size_t frames =
      o.max_frames ? std::min(o.max_frames, source.size()) : source.size();
  // What made the cached words (a file made otherwise is not used): sequence, frames,
  // backends, width and the vocabulary files.
  const std::string key = "frames " + std::to_string(frames) + " of " + source.path() + "; " +
                          geometric_name + " width " + std::to_string(hs.superpoint.width) +
                          "; " + saliency.backend->name() + "; orb " +
                          std::to_string(FileSize(vocabularies.files.front())) + "; " +
                          vocabularies.description;
  // Words kept with the verification features serve runs with and without verification.
  const std::string key_with_features = key + "; verification features";
  const std::string cache = (fs::path(o.out) / "loop_words.bin").string();
  if (!o.no_cache) {
    for (const std::string& k : {key_with_features, key}) {
      if (keep_features && k == key) break;
      if (auto records = loop::ReadLoopWordsFile(cache, k)) {
        spdlog::info("bags of words of {} HGI frames from {}", records->size(), cache);
        return std::move(*records);
      }
    }
  }
  spdlog::info("geometric features: {}", geometric.description);
  spdlog::info("saliency: {}", saliency.description);
  feature::HgiFeatureExtractor features(hs, std::move(geometric.backend), std::move(saliency.backend));
  loop::LoopWordsExtractor extractor(std::move(features),
                                     feature::OrbSettings::FromSettings(settings),
                                     std::move(vocabularies), keep_features);
  std::vector<loop::LoopWordsRecord> records;
  ProgressBar progress("features", frames);
  for (std::size_t i = 0; i < frames; ++i) {
    const io::Frame frame = source.read(i);
    if (auto r = extractor.addFrame(i, frame.image)) records.push_back(std::move(*r));
    progress.update(i + 1);
  }
  progress.finish();
  loop::WriteLoopWordsFile(cache, keep_features ? key_with_features : key, records);
  return records;
}

// With Loop.verify.geometricWidth W > 0: each HGI frame's verification set, the centre
// frame's SuperPoint keypoints at width W (verification_set.h), from DIR/verification_set_wW.bin
// when it was made the same way, else computed (one network pass per HGI frame, the words'
// cache untouched), replacing the merged sets the records verify with.
void UseWiderVerificationSets(const LoopsOptions& o, io::FrameSource& source,
                              const io::Settings& settings, int width,
                              std::vector<loop::LoopWordsRecord>* records, std::string* backends) {
  feature::HgiFeatureSettings hs = feature::HgiFeatureSettings::FromSettings(settings);
  hs.superpoint.width = width;
  hs.validate("Loop.verify.geometricWidth");
  auto geometric = feature::CreateGeometricExtractor(hs, o.models);
  const std::size_t frames =
      o.max_frames ? std::min(o.max_frames, source.size()) : source.size();
  const std::string key = "verification set of frames " + std::to_string(frames) + " of " +
                          source.path() + "; " + geometric.description + "; width " +
                          std::to_string(width) + "; max keypoints " +
                          std::to_string(hs.superpoint.postprocess.max_keypoints);
  *backends += "; verification set: centre frame, " + geometric.description + ", width " +
               std::to_string(width);
  const std::string cache =
      (fs::path(o.out) / ("verification_set_w" + std::to_string(width) + ".bin")).string();
  std::optional<std::vector<loop::LoopWordsRecord>> sets;
  if (!o.no_cache) sets = loop::ReadLoopWordsFile(cache, key);
  if (sets) {
    spdlog::info("verification sets of {} HGI frames from {}", sets->size(), cache);
  } else {
    loop::VerificationSetExtractor extractor(std::move(geometric.backend));
    sets.emplace();
    ProgressBar progress("verification sets", records->size());
    for (const auto& r : *records) {
      loop::LoopWordsRecord set;
      set.words.frame = r.words.frame;
      set.words.features = extractor.extract(source.read(r.words.frame).image, &set.times);
      sets->push_back(std::move(set));
      progress.update(sets->size());
    }
    progress.finish();
    loop::WriteLoopWordsFile(cache, key, *sets);
  }
  loop::UseVerificationSets(records, *sets);
}

ModeRun RunMode(loop::LoopMode mode, const loop::LoopSettings& settings,
                const loop::LoopVocabularies& vocabularies,
                const std::vector<loop::LoopWordsRecord>& records) {
  auto detector = loop::CreateLoopDetector(mode, settings, vocabularies);
  ModeRun run{mode, detector->threshold(), {}, {}, 0};
  for (const auto& r : records) {
    const auto start = std::chrono::steady_clock::now();
    run.queries.push_back(detector->process(r.words));
    run.query_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  run.stored = detector->size();
  return run;
}

// Ground-truth index of each frame (-1 without one).
std::vector<long> GroundTruthIndex(io::FrameSource& source) {
  std::vector<long> index(source.size(), -1);
  const auto& frames = source.groundTruthFrames();
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i] < index.size()) index[frames[i]] = static_cast<long>(i);
  return index;
}

void RunLoopsCommand(const LoopsOptions& o) {
  const io::Settings settings =
      o.sequence.settings.empty() ? io::Settings() : io::Settings::Load(o.sequence.settings);
  const std::vector<loop::LoopMode> modes = ModesOf(o.mode);
  const loop::LoopSettings detector_settings = DetectorSettings(o, settings);
  std::unique_ptr<io::FrameSource> source = OpenSequence(o.input, o.sequence);
  if (source->size() < feature::kTripleFrames)
    throw InputError(o.input, "fewer than 3 frames: no HGI frame");
  fs::create_directories(o.out);

  std::string backends;
  loop::LoopVocabularies vocabularies;
  std::vector<loop::LoopWordsRecord> records =
      ComputeWords(o, *source, settings, detector_settings.verification().enabled, &backends,
                   &vocabularies);
  const loop::VerificationSettings& verification = detector_settings.verification();
  if (verification.enabled && loop::UsesGeometricFeatures(verification.features) &&
      verification.geometric_width > 0)
    UseWiderVerificationSets(o, *source, settings, verification.geometric_width, &records,
                             &backends);
  settings.warnUnknownKeys();

  std::vector<ModeRun> runs;
  for (loop::LoopMode mode : modes) {
    runs.push_back(RunMode(mode, detector_settings, vocabularies, records));
    const fs::path dir = fs::path(o.out) / loop::ToString(mode);
    fs::create_directories(dir);
    WriteQueriesCsv((dir / "queries.csv").string(), runs.back().queries, records);
    WriteLoopsCsv((dir / "loops.csv").string(), runs.back().queries);
    WriteCandidatesCsv((dir / "candidates.csv").string(), runs.back().queries);
  }
  WriteTimingCsv((fs::path(o.out) / "timing.csv").string(), records, runs);
  const nlohmann::json timing = TimingJson(records, runs);

  const std::string name = o.name.empty() ? fs::path(o.input).filename().string() : o.name;
  nlohmann::json summary = {{"sequence", o.input},
                            {"name", name},
                            {"frames", source->size()},
                            {"hgi_frames", records.size()},
                            {"backends", backends},
                            {"settings", SettingsJson(detector_settings)},
                            {"timing", timing}};
  std::printf("%s: %zu HGI frames (%s)\n", name.c_str(), records.size(), backends.c_str());

  const io::Trajectory& poses = source->groundTruth();
  const std::vector<long> gt_index = GroundTruthIndex(*source);
  if (!poses.empty()) {
    const eval::LoopGroundTruth travel(poses, o.rule);
    const eval::LoopGroundTruth gap_only(poses, o.rule.FrameGapOnly());
    eval::QuerySelection listed;
    listed.mode = eval::QuerySelection::Mode::kListed;
    std::vector<ModeEvaluation> evaluations;
    for (const auto& run : runs) {
      std::vector<eval::LoopDetection> detections;
      for (auto d : DetectionsOf(run.queries)) {
        if (d.query >= static_cast<long>(gt_index.size()) || gt_index[d.query] < 0) continue;
        d.query = gt_index[d.query];
        if (d.match >= 0) d.match = gt_index[d.match];
        detections.push_back(d);
      }
      evaluations.push_back({run.mode, eval::EvaluateLoops(detections, travel, listed, run.threshold),
                             eval::EvaluateLoops(detections, gap_only, listed, run.threshold)});
      const auto& p = evaluations.back().travel.at_threshold;
      std::printf("  %-9s threshold %.4g: precision %.4f recall %.4f (TP %zu FP %zu of %zu loop "
                  "queries), max recall at 100%% precision %.4f, stored %zu\n",
                  loop::ToString(run.mode).c_str(), run.threshold, p.precision, p.recall,
                  p.true_positives, p.false_positives, p.positives,
                  evaluations.back().travel.max_recall_at_full_precision, run.stored);
    }
    nlohmann::json modes_json = nlohmann::json::object();
    std::vector<report::NamedLoopEvaluation> curves;
    for (const auto& e : evaluations) {
      modes_json[loop::ToString(e.mode)] = {{"travel_rule", report::ToJson(e.travel)},
                                            {"frame_gap_only_rule", report::ToJson(e.gap_only)}};
      curves.push_back({loop::ToString(e.mode), &e.travel});
    }
    summary["rule"] = report::ToJson(o.rule);
    summary["evaluation"] = modes_json;
    report::SavePrCurves((fs::path(o.out) / "pr_curves.png").string(), curves,
                         name + ": loop detection PR");
    std::ofstream(fs::path(o.out) / "table.md") << MarkdownTable(name, evaluations);
    std::ofstream(fs::path(o.out) / "table_frame_gap_only.md")
        << MarkdownTable(name, evaluations, true);
  } else {
    std::printf("  no ground truth: detections written, nothing evaluated\n");
  }
  report::WriteJson((fs::path(o.out) / "evaluation.json").string(), summary);
  const auto& t = timing["hgi_total_per_triple"];
  std::printf("  HGI time per triple: mean %.1f ms, median %.1f ms\n", t["mean_ms"].get<double>(),
              t["median_ms"].get<double>());
}

}  // namespace

void RegisterLoopsCommand(CLI::App& app) {
  auto o = std::make_shared<LoopsOptions>();
  CLI::App* cmd = app.add_subcommand("loops", "Loop detection over the HGI frames, and its evaluation");
  cmd->add_option("sequence", o->input, "Sequence (any layout `info` reads)")->required();
  cmd->add_option("--mode", o->mode, "orb, geometric, salient, hgi or all")->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder")->required();
  cmd->add_option("--name", o->name, "Sequence name in the table (default: the folder's)");
  cmd->add_option("--vocab", o->vocab_dir, "Folder with orb, superpoint or sift, and salient .hgivoc")
      ->capture_default_str();
  cmd->add_option("--orb-vocab", o->orb_vocab, "ORB vocabulary file");
  cmd->add_option("--geometric-vocab", o->geometric_vocab, "SuperPoint (or SIFT) vocabulary file");
  cmd->add_option("--salient-vocab", o->salient_vocab, "Salient vocabulary file");
  cmd->add_option("--models", o->models.models_dir, "Folder with the ONNX models");
  cmd->add_option("--superpoint", o->models.superpoint_model, "SuperPoint ONNX file");
  cmd->add_option("--saliency", o->models.saliency_model, "Saliency ONNX file");
  cmd->add_option("--width", o->width,
                  "SuperPoint working width (multiple of 8, 0: native; default 320)");
  cmd->add_option("--max-frames", o->max_frames, "Only the first N frames (0: all)");
  cmd->add_flag("--no-cache", o->no_cache, "Recompute features even if DIR/loop_words.bin fits");
  cmd->add_option("--radius", o->rule.radius, "Ground truth: largest revisit distance, m")
      ->capture_default_str();
  cmd->add_option("--min-gap", o->rule.min_gap, "Ground truth: more than this many frames apart")
      ->capture_default_str();
  cmd->add_option("--min-travel", o->rule.min_travel, "Ground truth: at least this path, m")
      ->capture_default_str();
  cmd->add_option("--hgi-threshold", o->hgi_threshold, "Fused score s_th");
  cmd->add_option("--geometric-threshold", o->geometric_threshold, "Geometric-only F(d) threshold");
  cmd->add_option("--salient-threshold", o->salient_threshold, "Salient-only F(d) threshold");
  cmd->add_option("--orb-threshold", o->orb_threshold, "ORB raw score threshold");
  cmd->add_option("--storage-threshold", o->storage_threshold,
                  "Store a frame when its similarity to the last stored is below this");
  cmd->add_option("--orb-storage-threshold", o->orb_storage_threshold,
                  "ORB: store when the raw score to the last stored is below this");
  cmd->add_option("--window", o->window, "Temporal window, stored frames");
  cmd->add_option("--skip-closed", o->skip_closed,
                  "1: a stored frame an accepted loop matched is not reported again; 0: it is")
      ->check(CLI::Range(0, 1));
  cmd->add_option("--normaliser", o->normaliser, "Score normaliser: constant, previous, quantile");
  cmd->add_option("--geometric-normaliser", o->geometric_normaliser, "Constant s_hat, geometric");
  cmd->add_option("--salient-normaliser", o->salient_normaliser, "Constant s_hat, salient");
  cmd->add_option("--quantile", o->quantile, "Running-quantile normaliser's quantile");
  cmd->add_option("--orb-consistency", o->orb_consistency, "ORB consistent queries in a row");
  cmd->add_flag("--verify", o->verify,
                "Geometric verification of the top candidates (every mode)");
  cmd->add_flag("--no-verify", o->no_verify, "No geometric verification, whatever the settings say (with the thresholds chosen without it)");
  cmd->add_option("--min-inliers", o->min_inliers, "Verification: fundamental-matrix inliers");
  cmd->add_option("--verify-candidates", o->verify_candidates, "Verification: top candidates");
  cmd->add_option("--verify-features", o->verify_features,
                  "Verification features: orb (centre frame, input resolution), geometric "
                  "(merged SuperPoint/SIFT set) or both (each must pass)");
  cmd->add_option("--min-geometric-inliers", o->min_geometric_inliers,
                  "Verification with both feature sets: inliers of the geometric set");
  cmd->add_option("--min-orb-only-inliers", o->min_orb_only_inliers,
                  "Verification with both feature sets: ORB inliers that pass alone when the "
                  "geometric set fails (0: off)");
  cmd->add_option("--min-geometric-points", o->min_geometric_points,
                  "Verification with both feature sets: fewest merged geometric points in each "
                  "frame for that set to be judged; below, the ORB set alone decides (0: always)");
  cmd->add_option("--verify-geometric-width", o->verify_geometric_width,
                  "Verification: the geometric set is the centre frame's SuperPoint set at this "
                  "width, unfiltered (0: the merged set of the triple; multiple of 8)");
  cmd->add_option("--verify-geometric-ratio", o->geometric_ratio,
                  "Verification with both feature sets: Lowe's ratio of the geometric set");
  cmd->add_option("--min-inlier-ratio", o->min_inlier_ratio,
                  "Verification: smallest fraction of the matches that are inliers (0: no test)");
  cmd->add_option("--consistency", o->consistency,
                  "Consecutive queries whose verified candidates must chain (1: no test; "
                  "geometric, salient, hgi)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--consistency-frames", o->consistency_frames,
                  "Consistency: largest frame gap between the matches of consecutive queries");
  cmd->add_option("--consistency-misses", o->consistency_misses,
                  "Consistency: queries in a row without a verified candidate a chain survives");
  cmd->add_option("--verify-ratio", o->verify_ratio, "Verification: Lowe's ratio test");
  cmd->add_option("--ransac-threshold", o->ransac_threshold,
                  "Verification: RANSAC epipolar distance, px");
  cmd->add_option("--verify-max-features", o->verify_max_features,
                  "Verification: the first N features of each frame (ORB: strongest; 0: all)");
  cmd->add_option("--most-inliers", o->most_inliers,
                  "Verification: 1: report the verified candidate with the most inliers; 0: the "
                  "first that passes")
      ->check(CLI::Range(0, 1));
  cmd->add_option("--max-planar-ratio", o->max_planar_ratio,
                  "Verification: reject when homography inliers exceed this fraction of the F "
                  "inliers (1: no planar test)");
  cmd->add_option("--max-hamming", o->max_hamming,
                  "Verification, ORB features: largest Hamming distance of a match");
  AddSequenceOptions(cmd, &o->sequence);
  cmd->callback([o] { RunLoopsCommand(*o); });
}

}  // namespace hgi::apps
