#pragma once
// An image database over bag-of-words vectors (DBoW2's TemplatedDatabase, with removal):
// an inverted index (word -> entries holding it, with their weights) for queries, and a direct
// index (entry -> its words and feature vector) for removal and guided matching.
//
// A query visits only the postings of the query's words, so its time grows with the number of
// (query word, entry) pairs that share a word, not with the database size. Removal swaps the
// entry's postings out of their lists in O(words of the entry).
//
// Independent of the descriptor type: it holds vectors made by any Vocabulary. Not thread-safe:
// callers serialise add, remove and query (query reuses internal scratch space).

#include <cstdint>
#include <limits>
#include <vector>

#include "hgi/bow/bow_vector.h"
#include "hgi/bow/scoring.h"

namespace hgi::bow {

using EntryId = std::uint32_t;
inline constexpr EntryId kAnyEntry = std::numeric_limits<EntryId>::max();

struct QueryResult {
  EntryId entry = 0;
  double score = 0;
  /// Words the entry shares with the query (ORB-SLAM2's loop and relocalisation candidates
  /// are first filtered by this count).
  std::uint32_t shared_words = 0;
};

class Database {
 public:
  /// `scoring` must be the one the vectors were normalised for (the vocabulary's). `words`, the
  /// vocabulary's size when known, sizes the inverted index once: grown on demand it doubles
  /// its capacity, which for ORB-SLAM2's million-word vocabulary costs 41 MB more for good.
  explicit Database(Scoring scoring = Scoring::kL1, std::size_t words = 0);

  Scoring scoring() const { return scoring_; }
  /// Number of entries present (added and not removed).
  std::size_t size() const { return live_entries_; }
  bool empty() const { return live_entries_ == 0; }
  /// Ids are given in increasing order from 0 and never reused.
  EntryId nextId() const { return static_cast<EntryId>(entries_.size()); }

  EntryId add(const BowVector& bow, FeatureVector features = {});
  /// Removes an entry (keyframe culling); throws std::out_of_range for an unknown or removed id.
  void remove(EntryId id);
  bool contains(EntryId id) const { return id < entries_.size() && entries_[id].alive; }
  void clear();

  /// The stored vector of an entry (rebuilt from the inverted index).
  BowVector bowVector(EntryId id) const;
  const FeatureVector& featureVector(EntryId id) const;

  /// The best `max_results` entries by score, highest first (ties: lower id first), among the
  /// entries with id <= max_id that share at least one word with `query`.
  std::vector<QueryResult> query(const BowVector& query, std::size_t max_results,
                                 EntryId max_id = kAnyEntry) const;

  /// Number of postings in the inverted index (sum of entry sizes).
  std::size_t numPostings() const { return num_postings_; }
  /// Length of one word's posting list: the number of entries holding the word.
  std::size_t entriesWithWord(WordId word) const {
    return word < inverted_.size() ? inverted_[word].entries.size() : 0;
  }

 private:
  // The entries holding one word and their weights, as two arrays (12 bytes a posting).
  struct PostingList {
    std::vector<EntryId> entries;
    std::vector<double> weights;
  };
  struct Entry {
    bool alive = false;
    std::vector<WordId> words;         // sorted, as in the BowVector
    std::vector<std::uint32_t> slots;  // words[i]'s posting is inverted_[words[i]][slots[i]]
    FeatureVector features;
  };
  const Entry& liveEntry(EntryId id) const;

  Scoring scoring_;
  std::size_t words_hint_;
  std::vector<PostingList> inverted_;  // indexed by word id, grown on demand
  std::vector<Entry> entries_;
  std::size_t live_entries_ = 0;
  std::size_t num_postings_ = 0;
  // Query scratch: per-entry score sums and shared-word counts (0: not touched yet), and the
  // entries touched; reset entry by entry after each query.
  mutable std::vector<double> accumulated_;
  mutable std::vector<std::uint32_t> shared_words_;
  mutable std::vector<EntryId> touched_;
};

}  // namespace hgi::bow
