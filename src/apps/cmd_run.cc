// `hgi_slam run SEQUENCE`: monocular SLAM over a sequence; writes trajectories, the tracking
// log, timing and the ATE against ground truth when the sequence has it. Ctrl-C stops the run
// and still writes what was tracked.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <sstream>
#include <thread>

#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "apps/run_outputs.h"
#include "apps/sequence_options.h"
#include "hgi/bow/vocabulary_io.h"
#include "hgi/slam/closing/loop_closing.h"
#include "hgi/slam/closing/orb_loop_source.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/hgi/hgi_loop_source.h"
#include "hgi/slam/hgi/hgi_thread_factory.h"
#include "hgi/slam/place/bow_place_recognizer.h"
#include "hgi/slam/place/place_recognizer.h"
#include "hgi/slam/system.h"
#include "hgi/util/error.h"
#include "hgi/util/progress.h"

namespace hgi::apps {

namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void OnInterrupt(int) { g_interrupted = true; }

struct RunOptions {
  std::string path;
  SequenceOptions sequence;
  std::string loop = "none";
  std::string out = "slam_output";
  bool sequential = false;
  bool live = false;
  std::string vocabulary;
  long max_frames = -1;
  // The HGI thread (--loop geometric, salient, hgi).
  std::string vocab_dir = "build/vocabularies", geometric_vocab, salient_vocab;
  feature::ModelOptions models;
  int width = -1;
};

// The loop modes of --loop: none, orb, or a detector of the HGI thread.
bool UsesHgiThread(const std::string& loop) { return loop != "none" && loop != "orb"; }

void CheckLoopOption(const RunOptions& o) {
  if (o.loop != "none") {
    try {
      loop::ParseLoopMode(o.loop);
    } catch (const InputError&) {
      throw InputError("--loop", "unknown loop mode '" + o.loop +
                                     "': use none, orb, geometric, salient or hgi");
    }
  }
  if (o.loop != "none" && o.vocabulary.empty())
    throw InputError("--loop", "--loop " + o.loop +
                                   " needs an ORB vocabulary (place database, verification, "
                                   "fallback): give one with --vocabulary FILE (bash "
                                   "scripts/train_vocabularies.sh trains build/vocabularies/orb.hgivoc)");
}

// From the file, or from an empty Settings (the defaults), so that the report lists every key.
slam::SlamSettings LoadSettings(const io::Settings& file, io::FrameSource& source) {
  slam::SlamSettings settings = slam::SlamSettings::FromSettings(file);
  if (settings.fps <= 0) settings.fps = source.fps();
  return settings;
}

std::unique_ptr<slam::HgiLoopThread> MakeHgiThread(const RunOptions& o, const io::Settings& file,
                                                   const slam::SlamSettings& settings,
                                                   std::shared_ptr<const bow::OrbVocabulary> orb) {
  if (!UsesHgiThread(o.loop)) return nullptr;
  slam::HgiThreadOptions h;
  h.mode = loop::ParseLoopMode(o.loop);
  h.vocab_dir = o.vocab_dir;
  h.geometric_vocab = o.geometric_vocab;
  h.salient_vocab = o.salient_vocab;
  h.models = o.models;
  h.width = o.width;
  return slam::CreateHgiLoopThread(h, file, settings.hgi.thread, std::move(orb));
}

void PrintHgiReport(const slam::System& system) {
  const slam::HgiLoopThread* hgi = system.hgiThread();
  if (!hgi) return;
  const slam::HgiThreadReport r = hgi->report();
  std::printf(
      "HGI thread (%s): %zu triples processed, %zu skipped, backlog max %zu of %zu triples; "
      "%zu stored, %zu accepted; %.1f KB per stored frame\n",
      r.mode.c_str(), r.triples, r.skipped_triples, r.max_queued_triples, r.queue_capacity,
      r.stored_frames, r.accepted, r.bytesPerStoredFrame() / 1024.0);
  std::printf("HGI per triple: wall median %.1f ms, mean %.1f ms, p90 %.1f ms, max %.1f ms; "
              "latency median %.1f ms, max %.1f ms; thread CPU mean %.1f ms\n",
              r.per_triple.median_ms, r.per_triple.mean_ms, r.per_triple.p90_ms,
              r.per_triple.max_ms, r.latency.median_ms, r.latency.max_ms, r.cpu.mean_ms);
  std::string stages;
  for (const auto& [name, s] : r.stages) {
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "%s%s %.1f", stages.empty() ? "" : ", ", name.c_str(),
                  s.median_ms);
    stages += buffer;
  }
  std::printf("HGI stages, wall median ms: %s\n", stages.c_str());
  if (const auto* source = system.hgiSource()) {
    const auto c = source->counts();
    std::printf("HGI source: %d keyframe queries answered by HGI (%d matches handed on, %d "
                "without a keyframe near), %d by the ORB fallback\n",
                c.hgi_queries, c.hgi_matches, c.unmapped_matches, c.fallback_queries);
  }
}

void Run(const RunOptions& o) {
  CheckLoopOption(o);
  auto source = OpenSequence(o.path, o.sequence);
  const auto camera = ResolveCamera(*source, o.sequence);
  if (!camera)
    throw InputError(o.path, "no calibration found with the sequence; give one with --settings");
  const io::Settings file =
      o.sequence.settings.empty() ? io::Settings() : io::Settings::Load(o.sequence.settings);
  const slam::SlamSettings settings = LoadSettings(file, *source);

  std::unique_ptr<slam::PlaceRecognizer> place;
  std::unique_ptr<slam::LoopCandidateSource> loop_source;
  std::unique_ptr<slam::HgiLoopThread> hgi;
  if (!o.vocabulary.empty()) {
    auto vocabulary = std::make_shared<const bow::OrbVocabulary>(
        bow::LoadVocabulary<bow::BinaryDescriptor256>(o.vocabulary));
    hgi = MakeHgiThread(o, file, settings, vocabulary);
    auto bow_place =
        std::make_unique<slam::BowPlaceRecognizer>(vocabulary, settings.bow, settings.matcher);
    if (o.loop != "none")
      loop_source = std::make_unique<slam::OrbLoopSource>(*bow_place, settings.loop_closing.orb);
    place = std::move(bow_place);
  }
  if (!o.sequence.settings.empty()) {
    io::CameraFromSettings(file);  // camera keys are read by ResolveCamera; mark them as known
    file.warnUnknownKeys();
  }
  // Every key read so far (SLAM, loop closing, the HGI thread) with the value used.
  std::vector<io::SettingValue> used_settings = file.usedValues();
  slam::System system(camera->camera, settings, slam::SystemOptions{o.sequential, o.live},
                      std::move(place), std::move(loop_source), std::move(hgi));
  spdlog::info("{}: {} frames, {} ({}), place recognition: {}, {}", o.path, source->size(),
               camera->camera.describe(), camera->origin, system.place().name(),
               o.sequential ? "sequential" : "local mapping in its own thread");
  if (system.upsample() > 1)
    spdlog::info("frames enlarged {:.2f}x before extraction (System.imageUpsample {}, "
                 "System.minFocalLength {} px)",
                 system.upsample(), settings.image_upsample, settings.min_focal_length);

  const std::size_t n =
      o.max_frames >= 0
          ? std::min<std::size_t>(source->size(), static_cast<std::size_t>(o.max_frames))
          : source->size();
  g_interrupted = false;
  const auto previous_handler = std::signal(SIGINT, OnInterrupt);
  std::vector<slam::FrameRecord> records;
  records.reserve(n);
  ProgressBar progress("run", n);
  const auto start = std::chrono::steady_clock::now();
  std::size_t done = 0;
  double first_timestamp = 0;
  for (; done < n && !g_interrupted; ++done) {
    const io::Frame frame = source->read(done);
    if (done == 0) first_timestamp = frame.timestamp;
    // Live input comes at the camera's rate: the frame is handed in no earlier than its
    // timestamp says (this paces a simulated camera; no thread waits on another here).
    if (o.live)
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(frame.timestamp - first_timestamp)));
    records.push_back(system.track(frame.image, frame.timestamp));
    const auto& r = records.back();
    spdlog::debug("frame {}: {} {} inliers {}{} {}", r.frame_id, slam::ToString(r.state), r.method,
                  r.inliers, r.keyframe ? " keyframe" : "", r.status);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ostringstream status;
    status.precision(1);
    status << std::fixed << "fps " << (elapsed > 0 ? static_cast<double>(done + 1) / elapsed : 0.0)
           << " " << slam::ToString(r.state) << " kf " << system.map().numKeyFrames() << " reloc "
           << system.tracking().relocalizations();
    progress.update(done + 1, status.str());
  }
  std::signal(SIGINT, previous_handler);
  system.shutdown();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.finish(g_interrupted ? "interrupted" : "done");

  RunSummary summary;
  summary.sequence = o.path;
  summary.layout = io::ToString(source->layout());
  summary.calibration = camera->origin;
  summary.place_recognition = system.place().name();
  summary.frames = done;
  summary.frames_in_sequence = source->size();
  summary.interrupted = g_interrupted;
  summary.sequential = o.sequential;
  summary.loop_mode = o.loop;
  summary.wall_seconds = wall;
  summary.peak_memory_mb = PeakMemoryMb();
  summary.settings_file = o.sequence.settings;
  summary.settings = std::move(used_settings);
  summary.command_line = CommandLine();
  const auto ate = WriteRunOutputs(o.out, system, records, *source, summary);

  std::size_t tracked = 0;
  for (const auto& r : records) tracked += r.state == slam::TrackingState::kOk;
  tracked -= std::min(tracked, system.tracking().withdrawnFrames().size());  // lost after all
  const auto t = system.tracking().trackTiming().summary();
  const auto orb = system.tracking().orbTiming().summary();
  std::printf(
      "frames: %zu processed, %zu tracked, %d relocalisations, %d map resets, %zu keyframes\n",
      done, tracked, system.tracking().relocalizations(), system.tracking().resets(),
      system.map().numKeyFrames());
  std::printf(
      "tracking thread CPU per frame: median %.2f ms, mean %.2f ms (ORB extraction median %.2f "
      "ms); %.1f fps\n",
      t.median_ms, t.mean_ms, orb.median_ms, wall > 0 ? static_cast<double>(done) / wall : 0.0);
  if (ate)
    std::printf("ATE (Sim(3)-aligned, %zu frames): rmse %.4f m = %.3f%% of %.1f m\n", ate->pairs,
                ate->statistics.rmse, ate->percent(), ate->length_m);
  if (const auto* closing = system.loopClosing()) {
    const auto loops = closing->loops();
    const auto c = closing->counts();
    std::printf(
        "loops (%s): %zu accepted of %d queries with candidates (%d candidates: %d few BoW "
        "matches, %d RANSAC failed, %d few Sim(3) inliers, %d few projected matches, %d "
        "corrections moving too far, %d turning too far, %d not seen from the covisible "
        "keyframes); %d global BA finished, %d interrupted\n",
        closing->sourceName().c_str(), loops.size(), c.with_candidates, c.candidates,
        c.few_bow_matches, c.ransac_failed, c.few_inliers, c.few_projected, c.implausible,
        c.implausible_rotation, c.not_in_covisibles, closing->globalBAsFinished(), closing->globalBAsInterrupted());
  }
  PrintHgiReport(system);
  std::printf("peak memory %.0f MB; outputs in %s (report: %s/report.html)\n",
              summary.peak_memory_mb, o.out.c_str(), o.out.c_str());
  if (g_interrupted) std::printf("interrupted: wrote the %zu frames processed so far\n", done);
}

}  // namespace

void RegisterRunCommand(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Monocular SLAM over a sequence: trajectories, tracking log, timing, ATE");
  cmd->add_option("sequence", opts->path,
                  "Sequence folder (KITTI, EuRoC, TUM, images) or video file")
      ->required();
  AddSequenceOptions(cmd, &opts->sequence);
  cmd->add_option("--loop", opts->loop,
                  "Loop closing: none; orb (ORB bag of words); geometric, salient or hgi (the HGI "
                  "thread's detector, ORB as fallback). All but none need --vocabulary")
      ->capture_default_str();
  cmd->add_option("--vocab", opts->vocab_dir,
                  "HGI modes: folder with superpoint (or sift) and salient .hgivoc")
      ->capture_default_str();
  cmd->add_option("--geometric-vocab", opts->geometric_vocab, "HGI modes: SuperPoint (or SIFT) vocabulary file");
  cmd->add_option("--salient-vocab", opts->salient_vocab, "HGI modes: salient vocabulary file");
  cmd->add_option("--models", opts->models.models_dir, "HGI modes: folder with the models");
  cmd->add_option("--superpoint", opts->models.superpoint_model, "HGI modes: SuperPoint model file");
  cmd->add_option("--saliency", opts->models.saliency_model, "HGI modes: saliency ONNX file");
  cmd->add_option("--width", opts->width,
                  "HGI modes: SuperPoint working width (multiple of 8, 0: native; default 320)");
  cmd->add_option("--out", opts->out, "Output folder")->capture_default_str();
  cmd->add_option("--vocabulary", opts->vocabulary,
                  "ORB vocabulary (ours or DBoW2 text, e.g. ORBvoc.txt) for relocalisation and "
                  "reference-keyframe matching; without it an exhaustive stand-in is used");
  cmd->add_flag("--sequential", opts->sequential,
                "Run every stage in lockstep in one thread (reproducible)");
  cmd->add_flag("--live", opts->live,
                "Treat input as a live camera: frames at the sequence's rate, tracking never "
                "waits for local mapping (ORB-SLAM2)");
  cmd->add_option("--max-frames", opts->max_frames, "Stop after this many frames (-1: all)")
      ->capture_default_str();
  cmd->callback([opts] { Run(*opts); });
}

}  // namespace hgi::apps
