#pragma once
// The two per-image outputs of a vocabulary: the bag-of-words vector (word id -> weight, used
// for scoring and retrieval) and the feature vector (node id at a chosen level -> the indices
// of the image's features under that node, used to restrict matching to features that share a
// node, as ORB-SLAM2's guided matching does).

#include <cstdint>
#include <limits>
#include <vector>

namespace hgi::bow {

using WordId = std::uint32_t;
using NodeId = std::uint32_t;
inline constexpr NodeId kNoNode = std::numeric_limits<NodeId>::max();
inline constexpr WordId kNoWord = std::numeric_limits<WordId>::max();

struct WordWeight {
  WordId word = 0;
  double weight = 0;
  bool operator==(const WordWeight& o) const { return word == o.word && weight == o.weight; }
};

/// Sparse vector of word weights, sorted by word id, one entry per word.
class BowVector {
 public:
  BowVector() = default;
  /// Sorts `items` by word and merges repeated words: summing their weights when `accumulate`
  /// (term frequency), keeping the first weight otherwise (presence only).
  static BowVector FromUnsorted(std::vector<WordWeight> items, bool accumulate);
  /// Takes entries already sorted by strictly increasing word id (checked).
  static BowVector FromSorted(std::vector<WordWeight> items);

  const std::vector<WordWeight>& entries() const { return entries_; }
  std::vector<WordWeight>::const_iterator begin() const { return entries_.begin(); }
  std::vector<WordWeight>::const_iterator end() const { return entries_.end(); }
  std::size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  /// Weight of `word`, 0 when absent.
  double weight(WordId word) const;

  double l1Norm() const;
  double l2Norm() const;
  /// Multiplies every weight by `factor`.
  void scale(double factor);

  bool operator==(const BowVector& o) const { return entries_ == o.entries_; }

 private:
  std::vector<WordWeight> entries_;
};

struct NodeFeatures {
  NodeId node = 0;
  std::vector<std::uint32_t> features;  ///< row indices into the image's descriptors, ascending
  bool operator==(const NodeFeatures& o) const { return node == o.node && features == o.features; }
};

/// Node id -> feature indices, sorted by node id.
class FeatureVector {
 public:
  FeatureVector() = default;
  /// `node_of_feature[i]` is the node of feature i (kNoNode to leave it out).
  static FeatureVector FromNodes(const std::vector<NodeId>& node_of_feature);

  const std::vector<NodeFeatures>& entries() const { return entries_; }
  std::vector<NodeFeatures>::const_iterator begin() const { return entries_.begin(); }
  std::vector<NodeFeatures>::const_iterator end() const { return entries_.end(); }
  std::size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  /// Features under `node`; nullptr when none.
  const std::vector<std::uint32_t>* find(NodeId node) const;

  bool operator==(const FeatureVector& o) const { return entries_ == o.entries_; }

 private:
  std::vector<NodeFeatures> entries_;
};

}  // namespace hgi::bow
