#include "hgi/slam/hgi/hgi_thread_factory.h"

#include <filesystem>

#include <spdlog/spdlog.h>

#include "hgi/bow/vocabulary_io.h"
#include "hgi/loop/loop_settings.h"
#include "hgi/loop/loop_words.h"
#include "hgi/util/error.h"

namespace hgi::slam {

namespace {

// The file itself, else `name` in `folder` (as LoadLoopVocabularies picks them).
std::string VocabularyFile(const std::string& folder, const std::string& file, const std::string& name) {
  if (!file.empty()) return file;
  const std::string path = (std::filesystem::path(folder) / name).string();
  if (!std::filesystem::exists(path))
    throw InputError(path, "vocabulary not found (train the defaults with "
                           "scripts/train_vocabularies.sh, or name the file with --vocab)");
  return path;
}

}  // namespace

loop::LoopSettings ThreadDetectorSettings(const io::Settings& settings,
                                          const HgiThreadSettings& thread) {
  loop::LoopSettings o = loop::LoopSettings::FromSettings(
      settings, thread.verify ? loop::LoopSettings() : loop::LoopSettings::Unverified());
  o.validate("settings");
  return o;
}

std::unique_ptr<HgiLoopThread> CreateHgiLoopThread(const HgiThreadOptions& o,
                                                   const io::Settings& settings,
                                                   const HgiThreadSettings& thread,
                                                   std::shared_ptr<const bow::OrbVocabulary> orb) {
  const feature::HgiFeatureSettings hs = loop::LoopFeatureSettings(settings, o.width);
  const loop::LoopSettings detector_settings = ThreadDetectorSettings(settings, thread);
  auto geometric = feature::CreateGeometricExtractor(hs, o.models);
  auto saliency = feature::CreateSaliencyModel(hs, o.models);
  const bool sift = geometric.backend->name() == "sift";
  const std::string geometric_file =
      VocabularyFile(o.vocab_dir, o.geometric_vocab, sift ? "sift.hgivoc" : "superpoint.hgivoc");
  const std::string salient_file = VocabularyFile(o.vocab_dir, o.salient_vocab, "salient.hgivoc");
  loop::LoopVocabularies vocabularies;
  vocabularies.orb = std::move(orb);
  if (sift)
    vocabularies.geometric = std::make_shared<const loop::GeometricVocabulary>(
        bow::LoadVocabulary<bow::FloatDescriptor128>(geometric_file));
  else
    vocabularies.geometric = std::make_shared<const loop::GeometricVocabulary>(
        bow::LoadVocabulary<bow::FloatDescriptor256>(geometric_file));
  vocabularies.salient = std::make_shared<const bow::SalientVocabulary>(
      bow::LoadVocabulary<bow::ByteDescriptor128>(salient_file));
  vocabularies.description = "geometric " + geometric_file + ", salient " + salient_file;
  vocabularies.files = {"", geometric_file, salient_file};
  const std::string backends = "geometric: " + geometric.description + "; saliency: " +
                               saliency.description + "; vocabularies: " + vocabularies.description;
  spdlog::info("HGI thread ({}): {}", loop::ToString(o.mode), backends);
  auto detector = loop::CreateLoopDetector(o.mode, detector_settings, vocabularies);
  feature::HgiFeatureExtractor features(hs, std::move(geometric.backend), std::move(saliency.backend));
  auto words = std::make_unique<loop::LoopWordsExtractor>(
      std::move(features), feature::OrbSettings::FromSettings(settings), std::move(vocabularies),
      detector_settings.verification().enabled, o.mode == loop::LoopMode::kOrb,
      loop::UsesOrbFeatures(detector_settings.verification().features));
  return std::make_unique<HgiLoopThread>(std::move(words), std::move(detector), thread, backends);
}

}  // namespace hgi::slam
