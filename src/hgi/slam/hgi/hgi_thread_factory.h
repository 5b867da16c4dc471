#pragma once
// Builds the HGI loop thread for a loop mode from a settings file and command-line choices,
// as `hgi_slam loops` builds its detectors: the HGI.* feature keys, the Loop.* detector keys,
// the SuperPoint width of loop detection, and the vocabularies of the mode.

#include <memory>
#include <string>

#include "hgi/bow/vocabulary.h"
#include "hgi/feature/hgi_features.h"
#include "hgi/io/settings.h"
#include "hgi/loop/loop_detector.h"
#include "hgi/loop/loop_settings.h"
#include "hgi/slam/hgi/hgi_loop_thread.h"

namespace hgi::slam {

struct HgiThreadOptions {
  loop::LoopMode mode = loop::LoopMode::kHgi;
  std::string vocab_dir;  ///< folder with superpoint (or sift) and salient .hgivoc
  std::string geometric_vocab, salient_vocab;  ///< files (empty: from the folder)
  feature::ModelOptions models;
  int width = -1;  ///< SuperPoint working width (-1: settings, else loop detection's default)
};

/// The thread's detector settings: loop detection's defaults (with HGI.thread.verify 0, those
/// chosen without verification), then the file's Loop.* keys over them. Throws InputError for
/// invalid values.
loop::LoopSettings ThreadDetectorSettings(const io::Settings& settings,
                                          const HgiThreadSettings& thread);

/// `orb` is SLAM's ORB vocabulary (shared, not loaded twice; the HGI modes compute no ORB
/// words). Throws InputError for a missing vocabulary or model, or invalid settings.
std::unique_ptr<HgiLoopThread> CreateHgiLoopThread(const HgiThreadOptions& options,
                                                   const io::Settings& settings,
                                                   const HgiThreadSettings& thread,
                                                   std::shared_ptr<const bow::OrbVocabulary> orb);

}  // namespace hgi::slam
