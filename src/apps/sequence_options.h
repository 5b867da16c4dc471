#pragma once
// Command-line options shared by every subcommand that reads a sequence.

#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "hgi/io/frame_source.h"
#include "hgi/io/settings.h"

namespace hgi::apps {

struct SequenceOptions {
  std::string layout = "auto";
  std::string ground_truth;
  std::string times;
  std::string settings;
  double fps = 0;
};

void AddSequenceOptions(CLI::App* cmd, SequenceOptions* options);
std::unique_ptr<io::FrameSource> OpenSequence(const std::string& path, const SequenceOptions& options);

struct ResolvedCamera {
  geometry::PinholeCamera camera;
  std::string origin;  ///< which file the calibration came from
};
/// The settings file's camera when given, else the sequence's own calibration.
std::optional<ResolvedCamera> ResolveCamera(io::FrameSource& source, const SequenceOptions& options);

}  // namespace hgi::apps
