#include "hgi/loop/model_database.h"

namespace hgi::loop {

ModelDatabase::ModelDatabase(bow::Scoring scoring, const NormaliserSettings& normaliser)
    : database_(scoring), normaliser_(normaliser), constant_(normaliser.constant) {}

void ModelDatabase::beginQuery(const bow::BowVector& query) {
  const double previous = previous_ ? score(query, *previous_) : -1.0;
  normaliser_value_ = normaliser_.normaliser(previous);
}

void ModelDatabase::endQuery(const bow::BowVector& query, double best_score) {
  normaliser_.observeBestScore(best_score);
  previous_ = query;
}

std::vector<bow::QueryResult> ModelDatabase::candidates(const bow::BowVector& query,
                                                        std::size_t count,
                                                        bow::EntryId max_entry) const {
  if (database_.empty() || query.empty()) return {};
  return database_.query(query, count, max_entry);
}

double ModelDatabase::score(const bow::BowVector& query, bow::EntryId entry) const {
  return score(query, stored_.at(entry));
}

double ModelDatabase::score(const bow::BowVector& a, const bow::BowVector& b) const {
  return bow::Score(a, b, database_.scoring());
}

bow::EntryId ModelDatabase::add(const bow::BowVector& words) {
  stored_.push_back(words);
  return database_.add(words);
}

}  // namespace hgi::loop
