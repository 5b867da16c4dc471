#include "hgi/bow/vocabulary.h"

#include <stdexcept>

namespace hgi::bow {

template <class Traits>
Vocabulary<Traits>::Vocabulary(VocabularyParams params, std::vector<NodeId> parents,
                               std::vector<Value> descriptors, std::vector<double> word_weights)
    : params_(params),
      parents_(std::move(parents)),
      descriptors_(std::move(descriptors)),
      word_weights_(std::move(word_weights)) {
  const std::size_t n = parents_.size();
  if (n == 0 || parents_[0] != kNoNode) throw std::invalid_argument("vocabulary tree has no root");
  if (n >= kNoNode) throw std::invalid_argument("vocabulary tree has too many nodes");
  if (descriptors_.size() != n * kLength)
    throw std::invalid_argument("vocabulary has " + std::to_string(descriptors_.size()) +
                                " descriptor values for " + std::to_string(n) + " nodes");
  if (params_.branching < 1 || params_.depth < 1)
    throw std::invalid_argument("vocabulary k and L must be positive");

  child_begin_.assign(n + 1, 0);
  for (std::size_t i = 1; i < n; ++i) {
    if (parents_[i] >= i)
      throw std::invalid_argument("node " + std::to_string(i) + " has parent " +
                                  std::to_string(parents_[i]) + ", which is not an earlier node");
    ++child_begin_[parents_[i] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) child_begin_[i + 1] += child_begin_[i];
  // Place children using each node's begin as a cursor (it ends on the next node's begin), then
  // shift the begins back into place: no second index array to allocate.
  children_.resize(n - 1);
  for (std::size_t i = 1; i < n; ++i)
    children_[child_begin_[parents_[i]]++] = static_cast<NodeId>(i);
  for (std::size_t i = n; i > 0; --i) child_begin_[i] = child_begin_[i - 1];
  child_begin_[0] = 0;

  word_of_node_.assign(n, kNoWord);
  if (n > 1) {
    for (std::size_t i = 1; i < n; ++i) {
      if (!isLeaf(static_cast<NodeId>(i))) continue;
      word_of_node_[i] = static_cast<WordId>(node_of_word_.size());
      node_of_word_.push_back(static_cast<NodeId>(i));
    }
  }
  if (word_weights_.size() != node_of_word_.size())
    throw std::invalid_argument("vocabulary has " + std::to_string(word_weights_.size()) +
                                " word weights for " + std::to_string(node_of_word_.size()) +
                                " leaves");
}

template <class Traits>
void Vocabulary<Traits>::setWordWeights(std::vector<double> weights) {
  if (weights.size() != node_of_word_.size())
    throw std::invalid_argument(std::to_string(weights.size()) + " word weights for " +
                                std::to_string(node_of_word_.size()) + " words");
  word_weights_ = std::move(weights);
}

template <class Traits>
WordId Vocabulary<Traits>::wordOf(const Value* d, int node_depth, NodeId* node) const {
  NodeId current = 0;
  int level = 0;
  if (node) *node = 0;
  while (!isLeaf(current)) {
    const NodeRange kids = children(current);
    NodeId best = *kids.first;
    Distance best_distance = Traits::distance(d, descriptor(best));
    // Strictly closer only: ties go to the first child, as in DBoW2, so words agree with it.
    for (const NodeId* c = kids.first + 1; c != kids.last; ++c) {
      const Distance dist = Traits::distance(d, descriptor(*c));
      if (dist < best_distance) {
        best_distance = dist;
        best = *c;
      }
    }
    current = best;
    ++level;
    if (node && level <= node_depth) *node = current;
  }
  return word_of_node_[current];
}

template <class Traits>
void Vocabulary<Traits>::transformRows(const cv::Mat& descriptors, int node_depth, BowVector* bow,
                                       FeatureVector* features) const {
  if (bow) *bow = BowVector();
  if (features) *features = FeatureVector();
  if (descriptors.empty() || empty()) return;
  if (descriptors.type() != Traits::kCvType || descriptors.cols != kLength)
    throw std::invalid_argument("descriptors of type " + cv::typeToString(descriptors.type()) +
                                " with " + std::to_string(descriptors.cols) +
                                " columns given to a " + ToString(Traits::kType) +
                                " vocabulary, which needs " + cv::typeToString(Traits::kCvType) +
                                " with " + std::to_string(kLength) + " columns");
  std::vector<WordWeight> words;
  words.reserve(static_cast<std::size_t>(descriptors.rows));
  std::vector<NodeId> node_of_feature(features ? static_cast<std::size_t>(descriptors.rows) : 0,
                                      kNoNode);
  for (int r = 0; r < descriptors.rows; ++r) {
    NodeId node = kNoNode;
    const WordId word = wordOf(descriptors.ptr<Value>(r), node_depth, features ? &node : nullptr);
    const double weight = word_weights_[word];
    if (weight <= 0) continue;  // a stop word (idf 0: seen in every training image), as DBoW2
    words.push_back({word, weight});
    if (features) node_of_feature[static_cast<std::size_t>(r)] = node;
  }
  if (bow) {
    *bow = BowVector::FromUnsorted(std::move(words), AccumulatesTermFrequency(params_.weighting));
    Normalize(*bow, params_.scoring);
  }
  if (features) *features = FeatureVector::FromNodes(node_of_feature);
}

template <class Traits>
BowVector Vocabulary<Traits>::transform(const cv::Mat& descriptors) const {
  BowVector bow;
  transformRows(descriptors, 0, &bow, nullptr);
  return bow;
}

template <class Traits>
void Vocabulary<Traits>::transform(const cv::Mat& descriptors, int levels_up, BowVector* bow,
                                   FeatureVector* features) const {
  transformRows(descriptors, params_.depth - levels_up, bow, features);
}

template <class Traits>
bool Vocabulary<Traits>::operator==(const Vocabulary& o) const {
  return params_ == o.params_ && parents_ == o.parents_ && descriptors_ == o.descriptors_ &&
         word_weights_ == o.word_weights_;
}

template class Vocabulary<BinaryDescriptor256>;
template class Vocabulary<FloatDescriptor256>;
template class Vocabulary<ByteDescriptor128>;
template class Vocabulary<FloatDescriptor128>;

}  // namespace hgi::bow
