// `hgi_slam run SEQUENCE`: monocular SLAM over a sequence; writes trajectories, the tracking
// log, timing and the ATE against ground truth when the sequence has it. Ctrl-C stops the run
// and still writes what was tracked.

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <sstream>

#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "apps/run_outputs.h"
#include "apps/sequence_options.h"
#include "hgi/slam/data/map.h"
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
  long max_frames = -1;
};

slam::SlamSettings LoadSettings(const RunOptions& o, io::FrameSource& source) {
  slam::SlamSettings settings;
  if (!o.sequence.settings.empty()) {
    const io::Settings file = io::Settings::Load(o.sequence.settings);
    settings = slam::SlamSettings::FromSettings(file);
    io::CameraFromSettings(file);  // camera keys are read by ResolveCamera; mark them as known
    file.warnUnknownKeys();
  }
  if (settings.fps <= 0) settings.fps = source.fps();
  return settings;
}

void Run(const RunOptions& o) {
  if (o.loop != "none")
    throw InputError(
        "", "--loop " + o.loop +
                " is not available yet (loop closing comes with the next stage); use --loop none");
  auto source = OpenSequence(o.path, o.sequence);
  const auto camera = ResolveCamera(*source, o.sequence);
  if (!camera)
    throw InputError(o.path, "no calibration found with the sequence; give one with --settings");
  const slam::SlamSettings settings = LoadSettings(o, *source);

  slam::System system(camera->camera, settings, slam::SystemOptions{o.sequential});
  spdlog::info("{}: {} frames, {} ({}), place recognition: {}, {}", o.path, source->size(),
               camera->camera.describe(), camera->origin, system.place().name(),
               o.sequential ? "sequential" : "local mapping in its own thread");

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
  for (; done < n && !g_interrupted; ++done) {
    const io::Frame frame = source->read(done);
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
  summary.wall_seconds = wall;
  summary.peak_memory_mb = PeakMemoryMb();
  const auto ate = WriteRunOutputs(o.out, system, records, *source, summary);

  std::size_t tracked = 0;
  for (const auto& r : records) tracked += r.state == slam::TrackingState::kOk;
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
  std::printf("peak memory %.0f MB; outputs in %s\n", summary.peak_memory_mb, o.out.c_str());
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
                  "Loop closing: none (orb, geometric, salient, hgi come later)")
      ->capture_default_str();
  cmd->add_option("--out", opts->out, "Output folder")->capture_default_str();
  cmd->add_flag("--sequential", opts->sequential,
                "Run every stage in lockstep in one thread (reproducible)");
  cmd->add_option("--max-frames", opts->max_frames, "Stop after this many frames (-1: all)")
      ->capture_default_str();
  cmd->callback([opts] { Run(*opts); });
}

}  // namespace hgi::apps
