#include "hgi/slam/place/bow_place_recognizer.h"

#include <algorithm>
#include <climits>
#include <unordered_map>

#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/match/rotation_histogram.h"
#include "hgi/slam/place/covisibility_groups.h"

namespace hgi::slam {

namespace {

const BowDescription* AsBow(const std::shared_ptr<const PlaceDescription>& place) {
  return dynamic_cast<const BowDescription*>(place.get());
}

}  // namespace

BowPlaceSettings BowPlaceSettings::FromSettings(const io::Settings& s) {
  BowPlaceSettings o;
  o.feature_levels_up = s.getInt("Vocabulary.featureLevelsUp", o.feature_levels_up);
  return o;
}

BowPlaceRecognizer::BowPlaceRecognizer(std::shared_ptr<const bow::OrbVocabulary> vocabulary,
                                       BowPlaceSettings settings, MatcherSettings matcher)
    : vocabulary_(std::move(vocabulary)),
      settings_(settings),
      matcher_(matcher),
      database_(vocabulary_->scoring(), vocabulary_->numWords()) {}

std::string BowPlaceRecognizer::name() const {
  return "bag of words (" + std::to_string(vocabulary_->numWords()) + " words, k " +
         std::to_string(vocabulary_->branching()) + ", L " + std::to_string(vocabulary_->depth()) +
         ")";
}

std::shared_ptr<const BowDescription> BowPlaceRecognizer::compute(
    const cv::Mat& descriptors) const {
  auto d = std::make_shared<BowDescription>();
  if (!descriptors.empty())
    vocabulary_->transform(descriptors, settings_.feature_levels_up, &d->words, &d->features);
  return d;
}

void BowPlaceRecognizer::describe(Frame& frame) const {
  if (!AsBow(frame.place)) frame.place = compute(frame.descriptors);
}

void BowPlaceRecognizer::describe(KeyFrame& keyframe) const {
  if (!AsBow(keyframe.place())) keyframe.setPlace(compute(keyframe.descriptors));
}

void BowPlaceRecognizer::add(const std::shared_ptr<KeyFrame>& keyframe) {
  describe(*keyframe);
  const BowDescription* d = AsBow(keyframe->place());
  std::lock_guard lock(mutex_);
  if (entry_of_keyframe_.count(keyframe->id)) return;
  const bow::EntryId entry = database_.add(d->words, d->features);
  entry_of_keyframe_[keyframe->id] = entry;
  keyframe_of_entry_[entry] = keyframe;
}

void BowPlaceRecognizer::erase(const std::shared_ptr<KeyFrame>& keyframe) {
  std::lock_guard lock(mutex_);
  const auto it = entry_of_keyframe_.find(keyframe->id);
  if (it == entry_of_keyframe_.end()) return;
  database_.remove(it->second);
  keyframe_of_entry_.erase(it->second);
  entry_of_keyframe_.erase(it);
}

void BowPlaceRecognizer::clear() {
  std::lock_guard lock(mutex_);
  database_.clear();
  entry_of_keyframe_.clear();
  keyframe_of_entry_.clear();
}

std::size_t BowPlaceRecognizer::size() const {
  std::lock_guard lock(mutex_);
  return database_.size();
}

std::vector<std::shared_ptr<KeyFrame>> BowPlaceRecognizer::relocalizationCandidates(
    const Frame& frame) const {
  const BowDescription* d = AsBow(frame.place);
  if (!d || d->words.empty()) return {};
  // Keyframes sharing words with the frame, with their scores (ORB-SLAM2's
  // DetectRelocalizationCandidates).
  std::vector<std::pair<std::shared_ptr<KeyFrame>, bow::QueryResult>> sharing;
  {
    std::lock_guard lock(mutex_);
    for (const auto& r : database_.query(d->words, database_.size()))
      sharing.emplace_back(keyframe_of_entry_.at(r.entry), r);
  }
  if (sharing.empty()) return {};
  std::uint32_t most_shared = 0;
  for (const auto& [kf, r] : sharing) most_shared = std::max(most_shared, r.shared_words);
  const auto min_shared = static_cast<std::uint32_t>(settings_.min_common_words_ratio *
                                                     static_cast<float>(most_shared));
  std::unordered_map<std::uint64_t, double> score_of;
  std::vector<std::shared_ptr<KeyFrame>> kept;
  for (const auto& [kf, r] : sharing) {
    if (r.shared_words < min_shared || kf->isBad()) continue;
    score_of[kf->id] = r.score;
    kept.push_back(kf);
  }
  // Each candidate's score accumulated over its covisible neighbours that are candidates too;
  // the group is represented by its best-scoring member.
  std::vector<std::shared_ptr<KeyFrame>> out;
  for (const auto& g : RankCovisibilityGroups(kept, score_of, settings_.group_covisibles,
                                              settings_.min_accumulated_ratio))
    out.push_back(g.best);
  return out;
}

int BowPlaceRecognizer::matchKeyFrame(const KeyFrame& keyframe, Frame& frame, float nn_ratio,
                                      bool check_orientation) const {
  describe(frame);
  const BowDescription* dk = AsBow(keyframe.place());
  const BowDescription* df = AsBow(frame.place);
  if (!dk || !df) return 0;
  const auto points = keyframe.mapPoints();
  RotationHistogram histogram(matcher_.histogram_bins, matcher_.secondary_peak_ratio);
  int matches = 0;
  // Walk both feature vectors (sorted by node) and compare features under the same node.
  auto k = dk->features.begin(), f = df->features.begin();
  while (k != dk->features.end() && f != df->features.end()) {
    if (k->node < f->node) {
      ++k;
      continue;
    }
    if (f->node < k->node) {
      ++f;
      continue;
    }
    for (std::uint32_t i1 : k->features) {
      const auto& point = points[i1];
      if (!point || point->isBad()) continue;
      int best = INT_MAX, second = INT_MAX, best_index = -1;
      for (std::uint32_t i2 : f->features) {
        if (frame.map_points[i2]) continue;
        const int d = feature::HammingDistance(keyframe.descriptor(i1), frame.descriptor(i2));
        if (d < best) {
          second = best;
          best = d;
          best_index = static_cast<int>(i2);
        } else if (d < second) {
          second = d;
        }
      }
      if (best > matcher_.th_low) continue;
      if (static_cast<float>(best) >= nn_ratio * static_cast<float>(second)) continue;
      const auto b = static_cast<std::size_t>(best_index);
      frame.map_points[b] = point;
      histogram.add(b, keyframe.keypoints[i1].angle, frame.keypoints[b].angle);
      ++matches;
    }
    ++k;
    ++f;
  }
  if (check_orientation) matches -= ClearInconsistentMatches(histogram, frame.map_points);
  return matches;
}

std::vector<ScoredKeyFrame> BowPlaceRecognizer::keyFramesSharingWords(
    const KeyFrame& query) const {
  const BowDescription* d = AsBow(query.place());
  if (!d || d->words.empty()) return {};
  std::vector<ScoredKeyFrame> out;
  std::lock_guard lock(mutex_);
  for (const auto& r : database_.query(d->words, database_.size()))
    out.push_back({keyframe_of_entry_.at(r.entry), r.score, r.shared_words});
  return out;
}

double BowPlaceRecognizer::score(const KeyFrame& a, const KeyFrame& b) const {
  const BowDescription* da = AsBow(a.place());
  const BowDescription* db = AsBow(b.place());
  if (!da || !db) return 0;
  return vocabulary_->score(da->words, db->words);
}

std::vector<FeatureGroup> BowPlaceRecognizer::triangulationGroups(const KeyFrame& first,
                                                                  const KeyFrame& second) const {
  const BowDescription* a = AsBow(first.place());
  const BowDescription* b = AsBow(second.place());
  if (!a || !b) return {};
  std::vector<FeatureGroup> groups;
  auto i = a->features.begin(), j = b->features.begin();
  while (i != a->features.end() && j != b->features.end()) {
    if (i->node < j->node) {
      ++i;
    } else if (j->node < i->node) {
      ++j;
    } else {
      groups.push_back({i->features, j->features});
      ++i;
      ++j;
    }
  }
  // No shared node would read as "compare everything": keep one empty group instead.
  if (groups.empty()) groups.emplace_back();
  return groups;
}

}  // namespace hgi::slam
