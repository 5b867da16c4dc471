// Choosing the vocabulary depth L (k = 10) per descriptor type by retrieval quality
// (docs/BENCHMARKS.md, "Bag of words"). For each type: train on kTrainingScenes synthetic
// scenes, store kPlaces other scenes, query with a revisit of each (homography, brightness
// change, noise; second argument 0: the mild RevisitChange defaults, 1: RevisitChange::Hard)
// and report
//   top1:   fraction of revisits whose true place ranks first,
//   margin: mean of (true place score - best other score) / true place score,
//   words:  words in the trained vocabulary.
// Descriptors come from the training extractors (stand_in_features.h): cv::ORB, SIFT bytes for
// salient, two-scale SIFT for superpoint. Time is training plus queries.
// Run: build/bench/bow_depth_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <map>

#include "hgi/bow/bow_test_util.h"
#include "hgi/bow/database.h"
#include "hgi/bow/stand_in_features.h"
#include "hgi/bow/training.h"

namespace hgi::bow {
namespace {

constexpr int kPlaces = 100;
constexpr int kTrainingScenes = 300;
constexpr int kFeatures = 1000;
constexpr std::uint64_t kTrainingSeedBase = 100000;  // training scenes differ from the places
constexpr std::uint64_t kRevisitSeedBase = 50000;

struct Descriptors {
  std::vector<cv::Mat> training, places, revisits;
};

const Descriptors& Extracted(DescriptorType type, bool hard) {
  static std::map<std::pair<DescriptorType, bool>, Descriptors> cache;
  const auto key = std::make_pair(type, hard);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const RevisitChange change = hard ? RevisitChange::Hard() : RevisitChange();
  Descriptors d;
  for (int i = 0; i < kTrainingScenes; ++i)
    d.training.push_back(ExtractTrainingDescriptors(
        type, testing::TexturedScene(kTrainingSeedBase + std::uint64_t(i)), kFeatures));
  for (int p = 0; p < kPlaces; ++p) {
    const cv::Mat scene = testing::TexturedScene(std::uint64_t(p));
    d.places.push_back(ExtractTrainingDescriptors(type, scene, kFeatures));
    d.revisits.push_back(ExtractTrainingDescriptors(
        type, SyntheticRevisit(scene, kRevisitSeedBase + std::uint64_t(p), change), kFeatures));
  }
  return cache.emplace(key, std::move(d)).first->second;
}

template <class Traits>
void BM_RetrievalByDepth(benchmark::State& state) {
  const Descriptors& d = Extracted(Traits::kType, state.range(1) != 0);
  TrainingSettings settings = DefaultTrainingSettings(Traits::kType);
  settings.branching = 10;
  settings.depth = static_cast<int>(state.range(0));
  double top1 = 0, margin = 0, words = 0;
  for (auto _ : state) {
    const Vocabulary<Traits> v = TrainVocabulary<Traits>(d.training, settings);
    Database db(v.scoring());
    for (const cv::Mat& p : d.places) db.add(v.transform(p));
    int first = 0;
    double margins = 0;
    for (int p = 0; p < kPlaces; ++p) {
      const auto results = db.query(v.transform(d.revisits[std::size_t(p)]), kPlaces);
      double true_score = 0, best_other = 0;
      for (const QueryResult& r : results) {
        if (r.entry == EntryId(p))
          true_score = r.score;
        else
          best_other = std::max(best_other, r.score);
      }
      first += !results.empty() && results[0].entry == EntryId(p) ? 1 : 0;
      margins += true_score > 0 ? (true_score - best_other) / true_score : -1.0;
    }
    top1 = double(first) / kPlaces;
    margin = margins / kPlaces;
    words = double(v.numWords());
  }
  state.counters["top1"] = top1;
  state.counters["margin"] = margin;
  state.counters["words"] = words;
}

BENCHMARK_TEMPLATE(BM_RetrievalByDepth, BinaryDescriptor256)
    ->ArgsProduct({{3, 4, 5, 6}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_TEMPLATE(BM_RetrievalByDepth, ByteDescriptor128)
    ->ArgsProduct({{3, 4, 5, 6}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_TEMPLATE(BM_RetrievalByDepth, FloatDescriptor256)
    ->ArgsProduct({{3, 4, 5, 6}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace hgi::bow
