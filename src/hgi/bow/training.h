#pragma once
// Vocabulary training as DBoW2 does it: hierarchical k-means++ (k clusters per node, down to
// depth L; a node with at most k descriptors gets one child per descriptor, a single
// descriptor ends the branch), then word weights from the training images (tf-idf / idf:
// idf = ln(N / N_i), N images, N_i of them with the word; tf / binary: 1).
//
// The first split runs its assignment steps on all threads; the k subtrees below it are then
// trained in parallel. Every node draws from its own seeded generator, so the result depends on
// the seed only, not on the thread count.

#include <cstdint>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/bow/vocabulary.h"

namespace hgi::bow {

struct TrainingSettings {
  int branching = 10;  ///< k (DBoW2 / ORB-SLAM2 ORBvoc.txt: 10)
  int depth = 6;       ///< L (ORBvoc.txt: 6)
  Weighting weighting = Weighting::kTfIdf;
  Scoring scoring = Scoring::kL1;
  /// Lloyd iterations per node. DBoW2 iterates until no assignment changes; almost every node
  /// converges well within this cap, which bounds the rare node that oscillates.
  int max_iterations = 20;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all hardware threads
};

/// The defaults per descriptor type: ORB as ORB-SLAM2 (k 10, L 6); salient (k 10, L 6),
/// SuperPoint and SIFT (k 10, L 5) chosen by measurement (docs/BENCHMARKS.md, "Bag of words").
TrainingSettings DefaultTrainingSettings(DescriptorType type);

/// Throws std::invalid_argument for k < 2, L < 1 or negative iterations (TrainVocabulary
/// checks too; tools call this before spending time on feature extraction).
void CheckTrainingSettings(const TrainingSettings& settings);

/// Called from the training threads (serialised) with the finished and total units of work.
using TrainingProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Trains on one cv::Mat of descriptors per training image (Traits::kCvType, kLength columns).
/// Throws std::invalid_argument for bad settings, wrong descriptor types or no descriptors.
template <class Traits>
Vocabulary<Traits> TrainVocabulary(const std::vector<cv::Mat>& images,
                                   const TrainingSettings& settings,
                                   const TrainingProgress& progress = {});

/// Word weights for `vocabulary` from training images (the last step of TrainVocabulary, also
/// usable to re-weight a vocabulary on another image set).
template <class Traits>
std::vector<double> ComputeWordWeights(const Vocabulary<Traits>& vocabulary,
                                       const std::vector<cv::Mat>& images, Weighting weighting,
                                       int threads);

}  // namespace hgi::bow
