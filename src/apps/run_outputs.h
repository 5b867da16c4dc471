#pragma once
// What `hgi_slam run` writes into its output folder: trajectories (TUM, and KITTI for KITTI
// inputs), the per-frame tracking log, per-thread timing and a summary with the ATE.

#include <optional>
#include <string>
#include <vector>

#include "hgi/eval/ate.h"
#include "hgi/io/frame_source.h"
#include "hgi/slam/system.h"

namespace hgi::apps {

struct RunSummary {
  std::string sequence, layout, calibration, place_recognition;
  std::string loop_mode = "none";
  std::size_t frames = 0, frames_in_sequence = 0;
  bool interrupted = false, sequential = false;
  double wall_seconds = 0;
  double peak_memory_mb = 0;
};

struct AteReport {
  eval::ErrorStatistics statistics;
  std::size_t pairs = 0;
  double length_m = 0;  ///< ground-truth length over the paired frames
  double percent() const { return length_m > 0 ? 100.0 * statistics.rmse / length_m : 0.0; }
};

/// Writes every output file into `dir` (created); returns the ATE when ground truth exists.
std::optional<AteReport> WriteRunOutputs(const std::string& dir, const slam::System& system,
                                         const std::vector<slam::FrameRecord>& records,
                                         io::FrameSource& source, const RunSummary& summary);

/// Peak resident memory of this process so far, MB.
double PeakMemoryMb();

}  // namespace hgi::apps
