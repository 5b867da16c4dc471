#pragma once
// One bag-of-words model of a frame-level loop detector: the database of stored frames, their
// vectors (to score any candidate against the query, not only the database's top ones) and
// the score normaliser that turns a raw score into a distance (fusion.h).

#include <optional>
#include <vector>

#include "hgi/bow/database.h"
#include "hgi/loop/fusion.h"

namespace hgi::loop {

class ModelDatabase {
 public:
  ModelDatabase(bow::Scoring scoring, const NormaliserSettings& normaliser);

  /// Fixes the normaliser for the query (the previous-frame normaliser scores `query` against
  /// the previous HGI frame). Call once per query, before distance().
  void beginQuery(const bow::BowVector& query);
  /// Records the query's best raw score (running quantile) and remembers it as the previous frame.
  void endQuery(const bow::BowVector& query, double best_score);

  /// The best `count` stored entries with id <= max_entry sharing a word with `query`.
  std::vector<bow::QueryResult> candidates(const bow::BowVector& query, std::size_t count,
                                           bow::EntryId max_entry) const;
  double score(const bow::BowVector& query, bow::EntryId entry) const;
  double score(const bow::BowVector& a, const bow::BowVector& b) const;
  /// 1 - clamp(score / s_hat, 0, 1) with this query's s_hat.
  double distance(double score) const { return ScoreToDistance(score, normaliser_value_); }
  double normaliserValue() const { return normaliser_value_; }
  /// 1 - clamp(score / constant, 0, 1) with the constant normaliser, whatever the kind: the
  /// storage policy compares a query with the last stored frame, which is usually the previous
  /// frame itself, so a previous-frame normaliser would make every pair look identical.
  double constantDistance(double score) const { return ScoreToDistance(score, constant_); }

  bow::EntryId add(const bow::BowVector& words);
  const bow::BowVector& stored(bow::EntryId entry) const { return stored_.at(entry); }
  std::size_t size() const { return stored_.size(); }
  bow::Scoring scoring() const { return database_.scoring(); }

 private:
  bow::Database database_;
  std::vector<bow::BowVector> stored_;
  ScoreNormaliser normaliser_;
  std::optional<bow::BowVector> previous_;
  double normaliser_value_ = 1;
  double constant_ = 1;
};

}  // namespace hgi::loop
