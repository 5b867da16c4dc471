// Bag-of-words benchmarks (docs/BENCHMARKS.md, "Bag of words"):
//  - loading a 1M-word ORB vocabulary (k 10, L 6, 1,111,111 nodes, random) from our binary
//    format and from the DBoW2 text format of ORBvoc.txt (with our parser, and with an
//    iostream parser that works the way DBoW2's does, for scale); both files are written to a
//    temp folder by the benchmark itself;
//  - the BoW transform (and feature vector) of 1000 ORB descriptors with that vocabulary;
//  - database queries (top 10) against 1k, 10k and 100k entries of 1000 words each, words drawn
//    uniformly or by a Zipf law (exponent 1, heavy stop-word-like overlap) from the 1M words.
// Run: build/bench/bow_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "hgi/bow/bow_test_util.h"
#include "hgi/bow/database.h"
#include "hgi/bow/vocabulary_io.h"

namespace hgi::bow {
namespace {

constexpr int kBranching = 10;  // ORBvoc.txt's k and L: 10^6 words
constexpr int kDepth = 6;
constexpr int kDescriptorsPerImage = 1000;
constexpr int kWordsPerEntry = 1000;
constexpr std::size_t kResults = 10;

// The 1M-word vocabulary and its two files, made once and removed at exit.
struct MillionWords {
  MillionWords() {
    dir = std::filesystem::temp_directory_path() / ("hgi_bow_bench_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    vocabulary = testing::RandomVocabulary<BinaryDescriptor256>(kBranching, kDepth, 42);
    binary = (dir / "million.hgivoc").string();
    text = (dir / "million.txt").string();
    SaveBinaryVocabulary(vocabulary, binary);
    ExportDbow2Text(vocabulary, text);
  }
  ~MillionWords() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::filesystem::path dir;
  OrbVocabulary vocabulary;
  std::string binary, text;
};

MillionWords& Million() {
  static MillionWords m;
  return m;
}

void FileCounters(benchmark::State& state, const std::string& path) {
  state.counters["MB"] = double(std::filesystem::file_size(path)) / 1e6;
  state.counters["words"] = double(Million().vocabulary.numWords());
}

void BM_LoadBinaryVocabulary(benchmark::State& state) {
  const std::string& path = Million().binary;
  for (auto _ : state) benchmark::DoNotOptimize(LoadBinaryVocabulary<BinaryDescriptor256>(path));
  FileCounters(state, path);
}
BENCHMARK(BM_LoadBinaryVocabulary)->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_ImportDbow2TextVocabulary(benchmark::State& state) {
  const std::string& path = Million().text;
  for (auto _ : state) benchmark::DoNotOptimize(ImportDbow2Text<BinaryDescriptor256>(path));
  FileCounters(state, path);
}
BENCHMARK(BM_ImportDbow2TextVocabulary)->Unit(benchmark::kMillisecond)->Iterations(3);

// For scale: the same text parsed the way DBoW2's loadFromTextFile does it (getline and a
// stringstream per line, a node object with its own child list and cv::Mat descriptor), in
// our own code. This is what loading ORBvoc.txt costs ORB-SLAM2 users.
struct IostreamNode {
  int parent = 0;
  std::vector<int> children;
  cv::Mat descriptor;
  double weight = 0;
  int word = -1;
};
std::vector<IostreamNode> ParseTextWithIostreams(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<IostreamNode> nodes(1);
  int words = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    IostreamNode node;
    int leaf = 0;
    ss >> node.parent >> leaf;
    node.descriptor.create(1, BinaryDescriptor256::kLength, CV_8U);
    for (int i = 0; i < BinaryDescriptor256::kLength; ++i) {
      int v = 0;
      ss >> v;
      node.descriptor.at<std::uint8_t>(i) = static_cast<std::uint8_t>(v);
    }
    ss >> node.weight;
    if (leaf) node.word = words++;
    nodes[static_cast<std::size_t>(node.parent)].children.push_back(static_cast<int>(nodes.size()));
    nodes.push_back(std::move(node));
  }
  return nodes;
}

void BM_ParseDbow2TextWithIostreams(benchmark::State& state) {
  const std::string& path = Million().text;
  for (auto _ : state) benchmark::DoNotOptimize(ParseTextWithIostreams(path));
  FileCounters(state, path);
}
BENCHMARK(BM_ParseDbow2TextWithIostreams)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Transform1000Orb(benchmark::State& state) {
  const OrbVocabulary& v = Million().vocabulary;
  const cv::Mat descriptors =
      testing::RandomDescriptors<BinaryDescriptor256>(kDescriptorsPerImage, 7);
  for (auto _ : state) benchmark::DoNotOptimize(v.transform(descriptors));
}
BENCHMARK(BM_Transform1000Orb)->Unit(benchmark::kMicrosecond);

void BM_Transform1000OrbWithFeatureVector(benchmark::State& state) {
  const OrbVocabulary& v = Million().vocabulary;
  const cv::Mat descriptors =
      testing::RandomDescriptors<BinaryDescriptor256>(kDescriptorsPerImage, 7);
  constexpr int kLevelsUp = 4;  // ORB-SLAM2's choice
  BowVector bow;
  FeatureVector features;
  for (auto _ : state) {
    v.transform(descriptors, kLevelsUp, &bow, &features);
    benchmark::DoNotOptimize(bow);
  }
}
BENCHMARK(BM_Transform1000OrbWithFeatureVector)->Unit(benchmark::kMicrosecond);

// A random L1-normalised vector of kWordsPerEntry distinct words of 10^6.
class WordSampler {
 public:
  WordSampler(bool zipf, std::uint64_t seed) : zipf_(zipf), rng_(seed) {
    if (zipf_) {
      std::vector<double> p(kWords);
      for (std::size_t r = 0; r < kWords; ++r) p[r] = 1.0 / double(r + 1);
      zipf_words_ = std::discrete_distribution<WordId>(p.begin(), p.end());
    }
  }
  BowVector next() {
    std::vector<WordWeight> words;
    std::uniform_real_distribution<double> weight(0.1, 1.0);
    std::uniform_int_distribution<WordId> uniform(0, WordId(kWords - 1));
    while (words.size() < std::size_t(kWordsPerEntry)) {
      for (std::size_t i = words.size(); i < std::size_t(kWordsPerEntry); ++i)
        words.push_back({zipf_ ? zipf_words_(rng_) : uniform(rng_), weight(rng_)});
      BowVector merged = BowVector::FromUnsorted(words, false);
      words = merged.entries();
    }
    BowVector v = BowVector::FromUnsorted(std::move(words), false);
    Normalize(v, Scoring::kL1);
    return v;
  }

 private:
  static constexpr std::size_t kWords = 1'000'000;
  bool zipf_;
  std::mt19937_64 rng_;
  std::discrete_distribution<WordId> zipf_words_;
};

void Query(benchmark::State& state, bool zipf) {
  const auto entries = static_cast<std::size_t>(state.range(0));
  WordSampler sampler(zipf, 1);
  Database db;
  for (std::size_t i = 0; i < entries; ++i) db.add(sampler.next());
  std::vector<BowVector> queries;
  for (int i = 0; i < 64; ++i) queries.push_back(sampler.next());
  double visited = 0;  // postings a query walks: what its time grows with
  for (const BowVector& query : queries)
    for (const WordWeight& w : query) visited += double(db.entriesWithWord(w.word));
  std::size_t q = 0;
  for (auto _ : state) benchmark::DoNotOptimize(db.query(queries[q++ % queries.size()], kResults));
  state.counters["entries"] = double(db.size());
  state.counters["postings_visited"] = visited / double(queries.size());
}
void BM_QueryUniformWords(benchmark::State& state) { Query(state, false); }
void BM_QueryZipfWords(benchmark::State& state) { Query(state, true); }
BENCHMARK(BM_QueryUniformWords)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryZipfWords)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace hgi::bow
