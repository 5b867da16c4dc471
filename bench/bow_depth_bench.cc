// Choosing the vocabulary depth L (k = 10) per descriptor type by place recognition on the
// rendered city (docs/BENCHMARKS.md, "Bag of words"; setup in src/hgi/bow/rendered_places.h).
// For each type and L: train on every 3rd frame of the three renders the default
// vocabularies are trained on (about 800 frames), store every 10th frame of the first lap of
// a two-lap loop through another world and query with the second lap 3 frames (2.4 m) past
// each; the second argument moves the camera that many metres to the right on the second lap.
// Counters:
//   top1:   share of queries whose best place lies within 6 m (chance: `chance`),
//   margin: mean of (best true score - best false score) / best true score,
//   words:  words in the trained vocabulary.
// SuperPoint runs when $HGI_MODELS holds superpoint_v1.onnx. Time is training plus queries.
// Run: HGI_MODELS=../shared/models build/bench/bow_depth_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "hgi/bow/rendered_places.h"
#include "hgi/bow/training.h"

namespace hgi::bow {
namespace {

constexpr int kFeatures = 1000;  // the HGI paper's keypoints per frame
constexpr int kTrainingStep = 3;
constexpr double kTrueRadiusM = 6.0;

const testing::RenderedPlaces& Places(int lateral_offset_m) {
  static std::map<int, testing::RenderedPlaces> cache;
  auto it = cache.find(lateral_offset_m);
  if (it != cache.end()) return it->second;
  testing::RenderedPlacesOptions o;
  o.training_step = kTrainingStep;
  o.lateral_offset = lateral_offset_m;
  return cache.emplace(lateral_offset_m, testing::RenderPlaces(o)).first->second;
}

std::string SuperPointModel() {
  const char* dir = std::getenv("HGI_MODELS");
  if (!dir) return "";
  const auto path = std::filesystem::path(dir) / "superpoint_v1.onnx";
  return std::filesystem::exists(path) ? path.string() : "";
}

// Descriptors per (type, offset), extracted once.
const testing::PlaceDescriptors* Descriptors(DescriptorType type, int lateral_offset_m) {
  static std::map<std::pair<DescriptorType, int>, testing::PlaceDescriptors> cache;
  const auto key = std::make_pair(type, lateral_offset_m);
  auto it = cache.find(key);
  if (it != cache.end()) return &it->second;
  feature::ModelOptions models;
  feature::HgiFeatureSettings hgi;
  hgi.saliency_backend = feature::SaliencyBackend::kSpectralResidual;  // the model-free default
  if (type == DescriptorType::kFloat256) {
    models.superpoint_model = SuperPointModel();
    if (models.superpoint_model.empty()) return nullptr;
  }
  TrainingExtractor extractor(type, kFeatures, models, hgi);
  return &cache.emplace(key, testing::ExtractPlaces(Places(lateral_offset_m), extractor))
              .first->second;
}

template <class Traits>
void BM_RetrievalByDepth(benchmark::State& state) {
  const int offset = static_cast<int>(state.range(1));
  const testing::PlaceDescriptors* d = Descriptors(Traits::kType, offset);
  if (!d) {
    state.SkipWithError("no SuperPoint model (set HGI_MODELS)");
    return;
  }
  TrainingSettings settings = DefaultTrainingSettings(Traits::kType);
  settings.depth = static_cast<int>(state.range(0));
  testing::RetrievalScore score;
  double words = 0;
  for (auto _ : state) {
    const Vocabulary<Traits> v = TrainVocabulary<Traits>(d->training, settings);
    score = testing::ScoreRetrieval(v, *d, Places(offset), kTrueRadiusM);
    words = double(v.numWords());
  }
  state.counters["top1"] = score.top1;
  state.counters["chance"] = score.chance;
  state.counters["margin"] = score.margin;
  state.counters["words"] = words;
}

#define HGI_DEPTH_BENCHMARK(Traits)               \
  BENCHMARK_TEMPLATE(BM_RetrievalByDepth, Traits) \
      ->ArgsProduct({{3, 4, 5, 6}, {0, 2}})       \
      ->Iterations(1)                             \
      ->Unit(benchmark::kSecond)
HGI_DEPTH_BENCHMARK(BinaryDescriptor256);
HGI_DEPTH_BENCHMARK(ByteDescriptor128);
HGI_DEPTH_BENCHMARK(FloatDescriptor128);
HGI_DEPTH_BENCHMARK(FloatDescriptor256);
#undef HGI_DEPTH_BENCHMARK

}  // namespace
}  // namespace hgi::bow
