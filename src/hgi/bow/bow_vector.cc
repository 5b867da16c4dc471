#include "hgi/bow/bow_vector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hgi::bow {

BowVector BowVector::FromUnsorted(std::vector<WordWeight> items, bool accumulate) {
  std::stable_sort(items.begin(), items.end(),
                   [](const WordWeight& a, const WordWeight& b) { return a.word < b.word; });
  BowVector v;
  v.entries_.reserve(items.size());
  for (const WordWeight& item : items) {
    if (!v.entries_.empty() && v.entries_.back().word == item.word) {
      if (accumulate) v.entries_.back().weight += item.weight;
    } else {
      v.entries_.push_back(item);
    }
  }
  return v;
}

BowVector BowVector::FromSorted(std::vector<WordWeight> items) {
  for (std::size_t i = 1; i < items.size(); ++i)
    if (items[i - 1].word >= items[i].word)
      throw std::invalid_argument("BowVector::FromSorted: word ids are not strictly increasing");
  BowVector v;
  v.entries_ = std::move(items);
  return v;
}

double BowVector::weight(WordId word) const {
  const auto it = std::lower_bound(entries_.begin(), entries_.end(), word,
                                   [](const WordWeight& e, WordId w) { return e.word < w; });
  return it != entries_.end() && it->word == word ? it->weight : 0.0;
}

double BowVector::l1Norm() const {
  double sum = 0;
  for (const WordWeight& e : entries_) sum += std::abs(e.weight);
  return sum;
}

double BowVector::l2Norm() const {
  double sum = 0;
  for (const WordWeight& e : entries_) sum += e.weight * e.weight;
  return std::sqrt(sum);
}

void BowVector::scale(double factor) {
  for (WordWeight& e : entries_) e.weight *= factor;
}

FeatureVector FeatureVector::FromNodes(const std::vector<NodeId>& node_of_feature) {
  std::vector<std::pair<NodeId, std::uint32_t>> pairs;
  pairs.reserve(node_of_feature.size());
  for (std::size_t i = 0; i < node_of_feature.size(); ++i)
    if (node_of_feature[i] != kNoNode)
      pairs.emplace_back(node_of_feature[i], static_cast<std::uint32_t>(i));
  std::sort(pairs.begin(), pairs.end());
  FeatureVector fv;
  for (const auto& [node, feature] : pairs) {
    if (fv.entries_.empty() || fv.entries_.back().node != node) fv.entries_.push_back({node, {}});
    fv.entries_.back().features.push_back(feature);
  }
  return fv;
}

const std::vector<std::uint32_t>* FeatureVector::find(NodeId node) const {
  const auto it = std::lower_bound(entries_.begin(), entries_.end(), node,
                                   [](const NodeFeatures& e, NodeId n) { return e.node < n; });
  return it != entries_.end() && it->node == node ? &it->features : nullptr;
}

}  // namespace hgi::bow
