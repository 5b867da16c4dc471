#pragma once
// Renders a Simulator's frames on all threads and writes them in the KITTI layout.

#include <cstddef>
#include <string>
#include <vector>

#include "hgi/sim/kitti_layout.h"
#include "hgi/sim/simulator.h"

namespace hgi::sim {

struct SequenceWriteOptions {
  std::string root;             ///< output folder holding sequences/ and poses/
  std::string sequence = "00";  ///< two-digit sequence name
  std::size_t frames = 0;       ///< render only the first N frames (0: all)
  int threads = 2;              ///< rendering threads, each with its own buffers
  int png_compression = 1;      ///< zlib level 0-9; 1 is fast and still compact
  bool progress = true;         ///< progress bar on stderr (when it is a terminal)
  /// Render only these frame indices (previews); poses and times still cover all frames.
  std::vector<std::size_t> only;
};

struct SequenceWriteResult {
  std::size_t frames = 0;  ///< frames in the written poses and times
  std::size_t images = 0;  ///< images rendered and written
  double seconds = 0;      ///< wall time of rendering and writing
  KittiPaths paths;
};

SequenceWriteResult WriteKittiSequence(const Simulator& sim, const SequenceWriteOptions& options);

}  // namespace hgi::sim
