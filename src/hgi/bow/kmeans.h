#pragma once
// k-means++ over descriptors given by pointer, the clustering DBoW2 runs at every node of the
// vocabulary tree. Two refinements over DBoW2's version, both standard:
//  - greedy seeding (Arthur and Vassilvitskii 2007, sec. 6; scikit-learn's default): each seed
//    is the best of a few candidates drawn with probability proportional to the squared
//    distance to the nearest seed so far, the one that lowers the total squared distance most;
//  - a cluster left empty by a Lloyd step is re-seeded with the member farthest from its
//    centroid instead of being dropped.
// Together they keep k well-separated clusters apart; plain k-means++ merged two of them in
// half of ten draws on 10 clean binary clusters (training_test.cc's data). Lloyd iterations run
// until no assignment changes or the cap is reached. Sums run over fixed blocks, so results do not
// depend on the thread count.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "hgi/bow/parallel_for.h"

namespace hgi::bow {

template <class Traits>
struct Clusters {
  std::vector<typename Traits::Value> centroids;  ///< kLength values per cluster
  std::vector<std::size_t> sizes;                 ///< members per cluster, in array order
  std::size_t count() const { return sizes.size(); }
  const typename Traits::Value* centroid(std::size_t c) const {
    return centroids.data() + c * Traits::kLength;
  }
};

struct KMeansOptions {
  int k = 10;
  int max_iterations = 20;
  int threads = 1;
  /// Below this many members per thread the work runs on one thread.
  std::size_t min_members_per_thread = 20000;
};

namespace kmeans_detail {

// Members per block of a deterministic parallel sum.
constexpr std::size_t kSumBlock = 4096;

template <class Traits>
double SquaredDistance(const typename Traits::Value* a, const typename Traits::Value* b) {
  const double d = static_cast<double>(Traits::distance(a, b));
  return Traits::kDistanceIsSquared ? d : d * d;
}

// Sum of term(i) over [0, count), in fixed blocks summed in order.
template <class Term>
double BlockSum(std::size_t count, const KMeansOptions& o, Term&& term) {
  std::vector<double> partial((count + kSumBlock - 1) / kSumBlock, 0.0);
  ParallelFor(partial.size(), o.threads, o.min_members_per_thread / kSumBlock + 1,
              [&](std::size_t b, std::size_t e) {
                for (std::size_t block = b; block < e; ++block) {
                  double sum = 0;
                  const std::size_t last = std::min(count, (block + 1) * kSumBlock);
                  for (std::size_t i = block * kSumBlock; i < last; ++i) sum += term(i);
                  partial[block] = sum;
                }
              });
  double total = 0;
  for (double p : partial) total += p;
  return total;
}

template <class Traits>
std::size_t Nearest(const typename Traits::Value* d,
                    const std::vector<typename Traits::Value>& centroids, std::size_t count) {
  std::size_t best = 0;
  auto best_distance = Traits::distance(d, centroids.data());
  for (std::size_t c = 1; c < count; ++c) {
    const auto dist = Traits::distance(d, centroids.data() + c * Traits::kLength);
    if (dist < best_distance) {
      best_distance = dist;
      best = c;
    }
  }
  return best;
}

// Greedy k-means++ seeds: up to k; fewer when the members hold fewer distinct descriptors.
template <class Traits>
std::vector<typename Traits::Value> GreedySeeds(const typename Traits::Value* const* members,
                                                std::size_t count, const KMeansOptions& o,
                                                std::mt19937_64& rng) {
  constexpr int kLength = Traits::kLength;
  // Candidates per seed: 2 + ln k, the number Arthur and Vassilvitskii suggest.
  const int candidates = 2 + static_cast<int>(std::log(static_cast<double>(o.k)));
  std::vector<typename Traits::Value> seeds;
  const auto add_seed = [&](std::size_t i) {
    seeds.insert(seeds.end(), members[i], members[i] + kLength);
  };
  add_seed(std::uniform_int_distribution<std::size_t>(0, count - 1)(rng));
  std::vector<double> nearest(count), cumulative(count);
  ParallelFor(count, o.threads, o.min_members_per_thread, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      nearest[i] = SquaredDistance<Traits>(members[i], seeds.data());
  });
  while (seeds.size() < std::size_t(o.k) * kLength) {
    double total = 0;
    for (std::size_t i = 0; i < count; ++i) cumulative[i] = total += nearest[i];
    if (total <= 0) break;  // every member coincides with a seed
    std::size_t best = 0;
    double best_potential = -1;
    for (int c = 0; c < candidates; ++c) {
      const double target = std::uniform_real_distribution<double>(0.0, total)(rng);
      const std::size_t pick = static_cast<std::size_t>(
          std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin());
      const std::size_t candidate = std::min(pick, count - 1);
      const double potential = BlockSum(count, o, [&](std::size_t i) {
        return std::min(nearest[i], SquaredDistance<Traits>(members[i], members[candidate]));
      });
      if (best_potential < 0 || potential < best_potential) {
        best_potential = potential;
        best = candidate;
      }
    }
    add_seed(best);
    ParallelFor(count, o.threads, o.min_members_per_thread, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
        nearest[i] = std::min(nearest[i], SquaredDistance<Traits>(members[i], members[best]));
    });
  }
  return seeds;
}

}  // namespace kmeans_detail

/// Clusters members[0, count) into at most options.k clusters and reorders `members` so that
/// each cluster's members are contiguous. With count <= k every member is its own cluster (as
/// DBoW2 does). Clusters that stay empty are dropped.
template <class Traits>
Clusters<Traits> KMeansPlusPlus(const typename Traits::Value** members, std::size_t count,
                                const KMeansOptions& options, std::mt19937_64& rng) {
  using Value = typename Traits::Value;
  constexpr int kLength = Traits::kLength;
  Clusters<Traits> result;
  if (count == 0) return result;
  if (count <= std::size_t(options.k)) {
    for (std::size_t i = 0; i < count; ++i) {
      result.centroids.insert(result.centroids.end(), members[i], members[i] + kLength);
      result.sizes.push_back(1);
    }
    return result;
  }

  std::vector<Value> centroids = kmeans_detail::GreedySeeds<Traits>(members, count, options, rng);
  const std::size_t k = centroids.size() / kLength;
  Value* const centroid_data = centroids.data();
  std::vector<std::uint32_t> assignment(count, 0);
  std::vector<const Value*> grouped(count);
  std::vector<std::size_t> sizes(k);

  // Groups member pointers by cluster (counting sort) and recomputes each non-empty centroid.
  const auto regroup = [&] {
    std::fill(sizes.begin(), sizes.end(), 0);
    for (std::uint32_t a : assignment) ++sizes[a];
    std::vector<std::size_t> start(k + 1, 0);
    for (std::size_t c = 0; c < k; ++c) start[c + 1] = start[c] + sizes[c];
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < count; ++i) grouped[fill[assignment[i]]++] = members[i];
    const int centroid_threads = count >= options.min_members_per_thread ? options.threads : 1;
    ParallelFor(k, centroid_threads, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c)
        if (sizes[c] > 0)
          Traits::centroid(grouped.data() + start[c], sizes[c], centroid_data + c * kLength);
    });
  };
  // Moves each empty cluster's centroid onto the member farthest from its own centroid;
  // returns whether any moved.
  const auto reseed_empty = [&] {
    bool moved = false;
    if (std::find(sizes.begin(), sizes.end(), 0) == sizes.end()) return moved;
    std::vector<std::uint8_t> taken(count, 0);
    for (std::size_t c = 0; c < k; ++c) {
      if (sizes[c] > 0) continue;
      std::size_t farthest = count;
      double farthest_distance = 0;
      for (std::size_t i = 0; i < count; ++i) {
        if (taken[i]) continue;
        const double d = kmeans_detail::SquaredDistance<Traits>(
            members[i], centroid_data + assignment[i] * kLength);
        if (d > farthest_distance) farthest_distance = d, farthest = i;
      }
      if (farthest == count) break;  // every member sits on its centroid
      taken[farthest] = 1;
      std::copy(members[farthest], members[farthest] + kLength, centroid_data + c * kLength);
      moved = true;
    }
    return moved;
  };
  // Assigns every member to its nearest centroid; returns whether any assignment changed.
  const auto assign = [&] {
    std::atomic<bool> changed{false};
    ParallelFor(count, options.threads, options.min_members_per_thread,
                [&](std::size_t b, std::size_t e) {
                  bool any = false;
                  for (std::size_t i = b; i < e; ++i) {
                    const auto c = static_cast<std::uint32_t>(
                        kmeans_detail::Nearest<Traits>(members[i], centroids, k));
                    any |= c != assignment[i];
                    assignment[i] = c;
                  }
                  if (any) changed.store(true, std::memory_order_relaxed);
                });
    return changed.load();
  };

  assign();
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    regroup();
    const bool reseeded = reseed_empty();
    if (!assign() && !reseeded) break;
  }
  regroup();  // centroids of the final assignment

  for (std::size_t c = 0; c < k; ++c) {
    if (sizes[c] == 0) continue;
    result.centroids.insert(result.centroids.end(), centroids.data() + c * kLength,
                            centroids.data() + (c + 1) * kLength);
    result.sizes.push_back(sizes[c]);
  }
  std::copy(grouped.begin(), grouped.end(), members);
  return result;
}

}  // namespace hgi::bow
