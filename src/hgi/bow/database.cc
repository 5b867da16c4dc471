#include "hgi/bow/database.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace hgi::bow {

Database::Database(Scoring scoring, std::size_t words)
    : scoring_(scoring), words_hint_(words), inverted_(words) {}

EntryId Database::add(const BowVector& bow, FeatureVector features) {
  if (entries_.size() >= kAnyEntry) throw std::length_error("bow::Database: entry ids exhausted");
  const EntryId id = static_cast<EntryId>(entries_.size());
  Entry entry;
  entry.alive = true;
  entry.words.reserve(bow.size());
  entry.slots.reserve(bow.size());
  if (!bow.empty() && bow.entries().back().word >= inverted_.size())
    inverted_.resize(bow.entries().back().word + 1);
  for (const WordWeight& w : bow) {
    PostingList& list = inverted_[w.word];
    entry.words.push_back(w.word);
    entry.slots.push_back(static_cast<std::uint32_t>(list.entries.size()));
    list.entries.push_back(id);
    list.weights.push_back(w.weight);
  }
  entry.features = std::move(features);
  num_postings_ += bow.size();
  entries_.push_back(std::move(entry));
  ++live_entries_;
  return id;
}

const Database::Entry& Database::liveEntry(EntryId id) const {
  if (!contains(id)) throw std::out_of_range("bow::Database: no entry " + std::to_string(id));
  return entries_[id];
}

void Database::remove(EntryId id) {
  if (!contains(id)) throw std::out_of_range("bow::Database: no entry " + std::to_string(id));
  Entry& entry = entries_[id];
  for (std::size_t i = 0; i < entry.words.size(); ++i) {
    PostingList& list = inverted_[entry.words[i]];
    const std::uint32_t slot = entry.slots[i];
    const EntryId moved = list.entries.back();
    list.entries[slot] = moved;
    list.weights[slot] = list.weights.back();
    list.entries.pop_back();
    list.weights.pop_back();
    if (moved == id) continue;  // it was the last posting itself
    // Tell the moved posting's entry where its posting for this word now lives.
    Entry& other = entries_[moved];
    const auto it = std::lower_bound(other.words.begin(), other.words.end(), entry.words[i]);
    other.slots[static_cast<std::size_t>(it - other.words.begin())] = slot;
  }
  num_postings_ -= entry.words.size();
  entry = Entry();
  --live_entries_;
}

void Database::clear() {
  inverted_.clear();
  inverted_.resize(words_hint_);
  entries_.clear();
  live_entries_ = 0;
  num_postings_ = 0;
  accumulated_.clear();
  shared_words_.clear();
  touched_.clear();
}

BowVector Database::bowVector(EntryId id) const {
  const Entry& entry = liveEntry(id);
  std::vector<WordWeight> words;
  words.reserve(entry.words.size());
  for (std::size_t i = 0; i < entry.words.size(); ++i)
    words.push_back({entry.words[i], inverted_[entry.words[i]].weights[entry.slots[i]]});
  return BowVector::FromSorted(std::move(words));
}

const FeatureVector& Database::featureVector(EntryId id) const { return liveEntry(id).features; }

std::vector<QueryResult> Database::query(const BowVector& query, std::size_t max_results,
                                         EntryId max_id) const {
  if (accumulated_.size() < entries_.size()) {
    accumulated_.resize(entries_.size(), 0.0);
    shared_words_.resize(entries_.size(), 0);
  }
  for (const WordWeight& q : query) {
    if (q.word >= inverted_.size()) continue;
    const PostingList& list = inverted_[q.word];
    for (std::size_t p = 0; p < list.entries.size(); ++p) {
      const EntryId e = list.entries[p];
      if (e > max_id) continue;
      if (shared_words_[e] == 0) touched_.push_back(e);
      accumulated_[e] += ScoreTerm(q.weight, list.weights[p], scoring_);
      ++shared_words_[e];
    }
  }
  std::vector<QueryResult> results;
  results.reserve(touched_.size());
  for (EntryId e : touched_) {
    results.push_back({e, FinishScore(accumulated_[e], scoring_), shared_words_[e]});
    accumulated_[e] = 0.0;
    shared_words_[e] = 0;
  }
  touched_.clear();
  const auto better = [](const QueryResult& a, const QueryResult& b) {
    return a.score > b.score || (a.score == b.score && a.entry < b.entry);
  };
  if (results.size() > max_results) {
    std::nth_element(results.begin(), results.begin() + static_cast<std::ptrdiff_t>(max_results),
                     results.end(), better);
    results.resize(max_results);
  }
  std::sort(results.begin(), results.end(), better);
  return results;
}

}  // namespace hgi::bow
