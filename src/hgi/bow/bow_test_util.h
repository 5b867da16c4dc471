#pragma once
// Test helpers for the bow module (header only, so the library does not carry them): synthetic
// scenes, random vocabularies and descriptors, and descriptor sets with known clusters.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/bow/descriptor_traits.h"
#include "hgi/bow/synthetic_scenes.h"
#include "hgi/bow/vocabulary.h"

namespace hgi::bow::testing {

inline cv::Mat TexturedScene(std::uint64_t seed, cv::Size size = {640, 480}) {
  return SyntheticScene(seed, size);
}

/// `clusters` random centres and `per_cluster` members each, perturbed by `noise` (bits flipped
/// for binary descriptors, uniform +-noise on the values otherwise). Row i belongs to cluster
/// i / per_cluster.
template <class Traits>
cv::Mat ClusteredDescriptors(int clusters, int per_cluster, int noise, std::uint64_t seed,
                             cv::Mat* centres = nullptr) {
  std::mt19937_64 rng(seed);
  cv::Mat c(clusters, Traits::kLength, Traits::kCvType);
  cv::Mat out(clusters * per_cluster, Traits::kLength, Traits::kCvType);
  std::uniform_int_distribution<int> byte(0, 255), flip(0, Traits::kLength * 8 - 1),
      delta(-noise, noise);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  for (int i = 0; i < clusters; ++i) {
    auto* centre = c.ptr<typename Traits::Value>(i);
    for (int j = 0; j < Traits::kLength; ++j)
      centre[j] = Traits::kCvType == CV_32F ? static_cast<typename Traits::Value>(unit(rng))
                                            : static_cast<typename Traits::Value>(byte(rng));
    for (int m = 0; m < per_cluster; ++m) {
      auto* d = out.ptr<typename Traits::Value>(i * per_cluster + m);
      std::copy(centre, centre + Traits::kLength, d);
      if constexpr (Traits::kType == DescriptorType::kBinary256) {
        for (int f = 0; f < noise; ++f) {
          const int bit = flip(rng);
          d[bit / 8] = static_cast<typename Traits::Value>(d[bit / 8] ^ (1u << (bit % 8)));
        }
      } else if constexpr (Traits::kCvType == CV_32F) {
        for (int j = 0; j < Traits::kLength; ++j) d[j] += static_cast<float>(delta(rng)) * 1e-3f;
      } else {
        for (int j = 0; j < Traits::kLength; ++j)
          d[j] = static_cast<typename Traits::Value>(std::clamp(int(d[j]) + delta(rng), 0, 255));
      }
    }
  }
  if (centres) *centres = c;
  return out;
}

/// A random tree of depth L with random descriptors and word weights in (0, 5]. Complete (k^L
/// words, node i's parent (i - 1) / k) unless `irregular`, where a node above the last level
/// becomes a leaf with probability 1/4 and otherwise has 1 to k children.
template <class Traits>
Vocabulary<Traits> RandomVocabulary(int k, int depth, std::uint64_t seed, bool irregular = false,
                                    Scoring scoring = Scoring::kL1,
                                    Weighting weighting = Weighting::kTfIdf) {
  using Value = typename Traits::Value;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255), children(1, k), quarter(0, 3);
  std::uniform_real_distribution<float> unit(-1.f, 1.f);
  std::uniform_real_distribution<double> weight(1e-3, 5.0);
  std::vector<NodeId> parents{kNoNode};
  std::vector<int> depth_of{0};
  std::vector<Value> descriptors(Traits::kLength, Value{0});
  std::size_t leaves = 0;
  for (std::size_t i = 0; i < parents.size(); ++i) {
    int n = 0;
    if (depth_of[i] < depth) n = !irregular ? k : (i > 0 && quarter(rng) == 0 ? 0 : children(rng));
    if (n == 0 && i > 0) ++leaves;
    for (int c = 0; c < n; ++c) {
      parents.push_back(static_cast<NodeId>(i));
      depth_of.push_back(depth_of[i] + 1);
      for (int j = 0; j < Traits::kLength; ++j)
        descriptors.push_back(Traits::kCvType == CV_32F ? static_cast<Value>(unit(rng))
                                                        : static_cast<Value>(byte(rng)));
    }
  }
  std::vector<double> weights(leaves);
  for (double& w : weights) w = weight(rng);
  VocabularyParams params;
  params.branching = k;
  params.depth = depth;
  params.scoring = scoring;
  params.weighting = weighting;
  return Vocabulary<Traits>(params, std::move(parents), std::move(descriptors), std::move(weights));
}

/// `rows` random descriptors.
template <class Traits>
cv::Mat RandomDescriptors(int rows, std::uint64_t seed) {
  cv::Mat d(rows, Traits::kLength, Traits::kCvType);
  cv::RNG rng(seed);
  if (Traits::kCvType == CV_32F)
    rng.fill(d, cv::RNG::UNIFORM, -1.0, 1.0);
  else
    rng.fill(d, cv::RNG::UNIFORM, 0, 256);
  return d;
}

}  // namespace hgi::bow::testing
