#include "hgi/bow/training.h"

#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include "hgi/bow/kmeans.h"
#include "hgi/bow/parallel_for.h"

namespace hgi::bow {

TrainingSettings DefaultTrainingSettings(DescriptorType type) {
  TrainingSettings s;  // k 10 for every type
  switch (type) {
    case DescriptorType::kBinary256:  // ORB-SLAM2's ORBvoc.txt
      s.depth = 6;
      break;
    case DescriptorType::kUint8x128:  // measured (docs/BENCHMARKS.md): best margin, ORB's cost
      s.depth = 6;
      break;
    case DescriptorType::kFloat256:  // measured: L 6 gains little and costs 1 KB a node
    case DescriptorType::kFloat128:  // as SuperPoint: floats cost 4 bytes a value
      s.depth = 5;
      break;
  }
  return s;
}

void CheckTrainingSettings(const TrainingSettings& s) {
  if (s.branching < 2) throw std::invalid_argument("vocabulary branching k must be at least 2");
  if (s.depth < 1) throw std::invalid_argument("vocabulary depth L must be at least 1");
  if (s.max_iterations < 0) throw std::invalid_argument("k-means iterations must be >= 0");
}

namespace {

// SplitMix64 (Steele et al. 2014): a well-mixed child seed from a parent seed and an index.
std::uint64_t ChildSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + (index + 1) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A subtree under construction; node 0 is its root.
template <class Traits>
struct LocalTree {
  using Value = typename Traits::Value;
  std::vector<Value> centroids;
  std::vector<std::vector<std::uint32_t>> children;

  std::uint32_t addNode(const Value* centroid) {
    centroids.insert(centroids.end(), centroid, centroid + Traits::kLength);
    children.emplace_back();
    return static_cast<std::uint32_t>(children.size() - 1);
  }
  const Value* centroid(std::uint32_t node) const {
    return centroids.data() + std::size_t(node) * Traits::kLength;
  }
};

// Splits `node` (at depth `level`) over members[0, count), reordered cluster by cluster, and
// recurses below the clusters when `recurse`; returns the cluster sizes.
template <class Traits>
std::vector<std::size_t> Split(LocalTree<Traits>& tree, std::uint32_t node,
                               const typename Traits::Value** members, std::size_t count, int level,
                               const TrainingSettings& settings, std::uint64_t seed, int threads,
                               bool recurse) {
  std::mt19937_64 rng(seed);
  KMeansOptions options;
  options.k = settings.branching;
  options.max_iterations = settings.max_iterations;
  options.threads = threads;
  const Clusters<Traits> clusters = KMeansPlusPlus<Traits>(members, count, options, rng);
  std::size_t offset = 0;
  for (std::size_t c = 0; c < clusters.count(); ++c) {
    const std::uint32_t child = tree.addNode(clusters.centroid(c));
    tree.children[node].push_back(child);
    if (recurse && level + 1 < settings.depth && clusters.sizes[c] > 1)
      Split(tree, child, members + offset, clusters.sizes[c], level + 1, settings,
            ChildSeed(seed, c), 1, true);
    offset += clusters.sizes[c];
  }
  return clusters.sizes;
}

template <class Traits>
void CheckDescriptors(const cv::Mat& m, std::size_t image) {
  if (m.empty()) return;
  if (m.type() != Traits::kCvType || m.cols != Traits::kLength)
    throw std::invalid_argument("training image " + std::to_string(image) +
                                ": descriptors of type " + cv::typeToString(m.type()) + " with " +
                                std::to_string(m.cols) + " columns; a " + ToString(Traits::kType) +
                                " vocabulary needs " + cv::typeToString(Traits::kCvType) +
                                " with " + std::to_string(Traits::kLength));
}

}  // namespace

template <class Traits>
std::vector<double> ComputeWordWeights(const Vocabulary<Traits>& vocabulary,
                                       const std::vector<cv::Mat>& images, Weighting weighting,
                                       int threads) {
  const std::size_t words = vocabulary.numWords();
  if (weighting == Weighting::kTf || weighting == Weighting::kBinary)
    return std::vector<double>(words, 1.0);
  for (std::size_t i = 0; i < images.size(); ++i) CheckDescriptors<Traits>(images[i], i);

  std::vector<std::uint32_t> images_with_word(words, 0);
  std::mutex merge;
  ParallelFor(images.size(), ResolveThreads(threads), 1, [&](std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t> counts(words, 0);
    std::vector<std::size_t> last_image(words, images.size());
    for (std::size_t i = begin; i < end; ++i)
      for (int r = 0; r < images[i].rows; ++r) {
        const WordId w = vocabulary.wordOf(images[i].ptr<typename Traits::Value>(r));
        if (last_image[w] != i) {
          last_image[w] = i;
          ++counts[w];
        }
      }
    std::lock_guard<std::mutex> lock(merge);
    for (std::size_t w = 0; w < words; ++w) images_with_word[w] += counts[w];
  });
  // A word no training image reaches keeps weight 0, as in DBoW2 (its features are ignored).
  std::vector<double> weights(words, 0.0);
  const double n = static_cast<double>(images.size());
  for (std::size_t w = 0; w < words; ++w)
    if (images_with_word[w] > 0) weights[w] = std::log(n / images_with_word[w]);
  return weights;
}

template <class Traits>
Vocabulary<Traits> TrainVocabulary(const std::vector<cv::Mat>& images,
                                   const TrainingSettings& settings,
                                   const TrainingProgress& progress) {
  using Value = typename Traits::Value;
  CheckTrainingSettings(settings);
  std::vector<const Value*> members;
  for (std::size_t i = 0; i < images.size(); ++i) {
    CheckDescriptors<Traits>(images[i], i);
    for (int r = 0; r < images[i].rows; ++r) members.push_back(images[i].ptr<Value>(r));
  }
  if (members.empty()) throw std::invalid_argument("no descriptors to train a vocabulary on");
  const int threads = ResolveThreads(settings.threads);

  std::mutex progress_mutex;
  std::size_t done = 0, total = 2;
  const auto report = [&] {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(++done, total);
  };

  // First split on all threads, then the first-level subtrees in parallel, one per job.
  LocalTree<Traits> top;
  const std::vector<Value> zero(Traits::kLength, Value{0});
  top.addNode(zero.data());
  const std::vector<std::size_t> sizes =
      Split(top, 0, members.data(), members.size(), 0, settings, settings.seed, threads, false);
  const std::size_t first_level = sizes.size();
  total += first_level;
  report();

  std::vector<std::size_t> offsets(first_level + 1, 0);
  for (std::size_t c = 0; c < first_level; ++c) offsets[c + 1] = offsets[c] + sizes[c];
  std::vector<LocalTree<Traits>> subtrees(first_level);
  std::atomic<std::size_t> next_job{0};
  const auto work = [&](std::size_t, std::size_t) {
    for (std::size_t c = next_job++; c < first_level; c = next_job++) {
      LocalTree<Traits>& sub = subtrees[c];
      sub.addNode(top.centroid(top.children[0][c]));
      if (settings.depth > 1 && sizes[c] > 1)
        Split(sub, 0, members.data() + offsets[c], sizes[c], 1, settings,
              ChildSeed(settings.seed, c), 1, true);
      report();
    }
  };
  ParallelFor(static_cast<std::size_t>(threads), threads, 1, work);

  // Number the nodes breadth first: children stay contiguous and words follow node order.
  struct Handle {
    const LocalTree<Traits>* tree;
    std::uint32_t node;
  };
  std::vector<Handle> order{{&top, 0}};
  std::vector<NodeId> parents{kNoNode};
  std::vector<Value> descriptors(zero);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Handle h = order[i];
    const auto& kids = h.tree->children[h.node];
    for (std::size_t c = 0; c < kids.size(); ++c) {
      const Handle child = i == 0 ? Handle{&subtrees[c], 0} : Handle{h.tree, kids[c]};
      order.push_back(child);
      parents.push_back(static_cast<NodeId>(i));
      const Value* centroid = child.tree->centroid(child.node);
      descriptors.insert(descriptors.end(), centroid, centroid + Traits::kLength);
    }
  }
  order = {};

  VocabularyParams params;
  params.branching = settings.branching;
  params.depth = settings.depth;
  params.weighting = settings.weighting;
  params.scoring = settings.scoring;
  std::size_t leaves = 0;
  {
    std::vector<std::uint8_t> has_children(parents.size(), 0);
    for (std::size_t i = 1; i < parents.size(); ++i) has_children[parents[i]] = 1;
    for (std::size_t i = 1; i < parents.size(); ++i) leaves += has_children[i] ? 0 : 1;
  }
  Vocabulary<Traits> vocabulary(params, std::move(parents), std::move(descriptors),
                                std::vector<double>(leaves, 1.0));
  vocabulary.setWordWeights(ComputeWordWeights(vocabulary, images, settings.weighting, threads));
  report();
  return vocabulary;
}

#define HGI_BOW_INSTANTIATE_TRAINING(T)                                                           \
  template Vocabulary<T> TrainVocabulary<T>(const std::vector<cv::Mat>&, const TrainingSettings&, \
                                            const TrainingProgress&);                             \
  template std::vector<double> ComputeWordWeights<T>(const Vocabulary<T>&,                        \
                                                     const std::vector<cv::Mat>&, Weighting, int);
HGI_BOW_INSTANTIATE_TRAINING(BinaryDescriptor256)
HGI_BOW_INSTANTIATE_TRAINING(FloatDescriptor256)
HGI_BOW_INSTANTIATE_TRAINING(ByteDescriptor128)
HGI_BOW_INSTANTIATE_TRAINING(FloatDescriptor128)
#undef HGI_BOW_INSTANTIATE_TRAINING

}  // namespace hgi::bow
