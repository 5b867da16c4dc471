#pragma once
// A vocabulary tree (Nister and Stewenius 2006, as DBoW2 builds and uses it): a tree whose
// nodes hold descriptor centroids, built by hierarchical k-means with branching k and depth L.
// Its leaves are the words. A descriptor's word is found by descending from the root to the
// closest child at every level; an image becomes a weighted, normalised bag of words.
//
// Storage is a handful of contiguous arrays (parents, descriptors, children in CSR form, word
// weights), so loading is a single read and a copy, and descending touches few cache lines.
// Node 0 is the root; every other node's parent has a smaller id (true of DBoW2 files too).
// Word ids number the leaves in node order, as DBoW2 numbers them.
//
// Defined for the four traits in descriptor_traits.h (explicitly instantiated in the .cc).

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/bow/bow_vector.h"
#include "hgi/bow/descriptor_traits.h"
#include "hgi/bow/scoring.h"

namespace hgi::bow {

struct VocabularyParams {
  int branching = 10;                       ///< k (ORB-SLAM2's ORBvoc.txt: 10)
  int depth = 6;                            ///< L, levels below the root (ORBvoc.txt: 6)
  Weighting weighting = Weighting::kTfIdf;  ///< DBoW2 / ORB-SLAM2 default
  Scoring scoring = Scoring::kL1;           ///< DBoW2 / ORB-SLAM2 default
  bool operator==(const VocabularyParams& o) const {
    return branching == o.branching && depth == o.depth && weighting == o.weighting &&
           scoring == o.scoring;
  }
};

/// A contiguous run of node ids (a node's children).
struct NodeRange {
  const NodeId* first = nullptr;
  const NodeId* last = nullptr;
  const NodeId* begin() const { return first; }
  const NodeId* end() const { return last; }
  std::size_t size() const { return static_cast<std::size_t>(last - first); }
};

template <class Traits>
class Vocabulary {
 public:
  using DescriptorTraits = Traits;
  using Value = typename Traits::Value;
  using Distance = typename Traits::Distance;
  static constexpr int kLength = Traits::kLength;

  /// An empty vocabulary: no words; transforms give empty vectors.
  Vocabulary() = default;
  /// Builds from the tree arrays: parents[0] == kNoNode (root), parents[i] < i otherwise;
  /// descriptors holds kLength values per node (the root's are unused); word_weights one weight
  /// per leaf, in node order. Throws std::invalid_argument when the arrays do not form a tree.
  Vocabulary(VocabularyParams params, std::vector<NodeId> parents, std::vector<Value> descriptors,
             std::vector<double> word_weights);

  const VocabularyParams& params() const { return params_; }
  int branching() const { return params_.branching; }
  int depth() const { return params_.depth; }
  Weighting weighting() const { return params_.weighting; }
  Scoring scoring() const { return params_.scoring; }
  /// Changes how vectors from transform() are normalised and scored.
  void setScoring(Scoring scoring) { params_.scoring = scoring; }

  /// Free text saying how the vocabulary was made (training set, extractor); stored in files.
  const std::string& description() const { return description_; }
  void setDescription(std::string text) { description_ = std::move(text); }

  bool empty() const { return node_of_word_.empty(); }
  std::size_t numNodes() const { return parents_.size(); }
  std::size_t numWords() const { return node_of_word_.size(); }

  NodeId parent(NodeId node) const { return parents_[node]; }
  NodeRange children(NodeId node) const {
    return {children_.data() + child_begin_[node], children_.data() + child_begin_[node + 1]};
  }
  bool isLeaf(NodeId node) const { return child_begin_[node] == child_begin_[node + 1]; }
  WordId wordOfNode(NodeId node) const { return word_of_node_[node]; }
  NodeId nodeOfWord(WordId word) const { return node_of_word_[word]; }
  double wordWeight(WordId word) const { return word_weights_[word]; }
  const Value* descriptor(NodeId node) const {
    return descriptors_.data() + std::size_t(node) * kLength;
  }

  /// Replaces the word weights (one per word); throws std::invalid_argument on a size mismatch.
  void setWordWeights(std::vector<double> weights);

  const std::vector<NodeId>& parents() const { return parents_; }
  const std::vector<Value>& descriptors() const { return descriptors_; }
  const std::vector<double>& wordWeights() const { return word_weights_; }

  /// The word of one descriptor. When `node` is given it receives the node at depth
  /// `node_depth` on the way down (the root for depth <= 0; the leaf if it lies higher).
  WordId wordOf(const Value* descriptor, int node_depth = 0, NodeId* node = nullptr) const;

  /// Bag of words of an image's descriptors (one cv::Mat row each, Traits::kCvType,
  /// kLength columns); normalised for scoring(). Throws std::invalid_argument on a wrong type.
  BowVector transform(const cv::Mat& descriptors) const;
  /// Also fills the feature vector, grouping features by their node `levels_up` levels above
  /// the leaves (at depth L - levels_up, as DBoW2; ORB-SLAM2 uses 4).
  void transform(const cv::Mat& descriptors, int levels_up, BowVector* bow,
                 FeatureVector* features) const;

  /// Similarity in [0, 1] of two vectors from transform(), by scoring().
  double score(const BowVector& a, const BowVector& b) const {
    return Score(a, b, params_.scoring);
  }

  /// Same tree, descriptors, weights and parameters (the description is not compared).
  bool operator==(const Vocabulary& o) const;
  bool operator!=(const Vocabulary& o) const { return !(*this == o); }

 private:
  void transformRows(const cv::Mat& descriptors, int node_depth, BowVector* bow,
                     FeatureVector* features) const;

  VocabularyParams params_;
  std::string description_;
  std::vector<NodeId> parents_;
  std::vector<Value> descriptors_;
  std::vector<double> word_weights_;
  // Derived from parents_: children in CSR form, and the leaf <-> word maps.
  std::vector<NodeId> child_begin_;
  std::vector<NodeId> children_;
  std::vector<WordId> word_of_node_;
  std::vector<NodeId> node_of_word_;
};

using OrbVocabulary = Vocabulary<BinaryDescriptor256>;
using SuperPointVocabulary = Vocabulary<FloatDescriptor256>;
using SalientVocabulary = Vocabulary<ByteDescriptor128>;
using SiftVocabulary = Vocabulary<FloatDescriptor128>;

extern template class Vocabulary<BinaryDescriptor256>;
extern template class Vocabulary<FloatDescriptor256>;
extern template class Vocabulary<ByteDescriptor128>;
extern template class Vocabulary<FloatDescriptor128>;

}  // namespace hgi::bow
