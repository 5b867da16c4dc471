#pragma once
// Place recognition with an ORB vocabulary (ORB-SLAM2's KeyFrameDatabase and SearchByBoW):
// frames and keyframes get a bag-of-words vector and a feature vector (features grouped by
// vocabulary node); keyframes sit in an inverted-index database; relocalisation candidates are
// the keyframes sharing most words, grouped with their covisible neighbours by accumulated
// score; keyframe-to-frame matching compares only features under the same node.

#include <map>
#include <memory>
#include <mutex>

#include "hgi/bow/database.h"
#include "hgi/bow/vocabulary.h"
#include "hgi/io/settings.h"
#include "hgi/slam/match/matcher_settings.h"
#include "hgi/slam/place/place_description.h"
#include "hgi/slam/place/place_recognizer.h"

namespace hgi::slam {

/// The bag of words of one frame or keyframe.
struct BowDescription : PlaceDescription {
  bow::BowVector words;
  bow::FeatureVector features;
};

struct BowPlaceSettings {
  int feature_levels_up = 4;            ///< feature vector 4 levels above the leaves (ORB-SLAM2)
  float min_common_words_ratio = 0.8f;  ///< candidates share 0.8 of the most shared words
  float min_accumulated_ratio = 0.75f;  ///< groups above 0.75 of the best accumulated score
  std::size_t group_covisibles = 10;    ///< GetBestCovisibilityKeyFrames(10) per candidate

  static BowPlaceSettings FromSettings(const io::Settings& s);
};

/// A keyframe of the database that shares words with a query.
struct ScoredKeyFrame {
  std::shared_ptr<KeyFrame> keyframe;
  double score = 0;
  std::uint32_t shared_words = 0;
};

class BowPlaceRecognizer : public PlaceRecognizer {
 public:
  BowPlaceRecognizer(std::shared_ptr<const bow::OrbVocabulary> vocabulary,
                     BowPlaceSettings settings = {}, MatcherSettings matcher = {});
  std::string name() const override;
  void describe(Frame& frame) const override;
  void describe(KeyFrame& keyframe) const override;
  void add(const std::shared_ptr<KeyFrame>& keyframe) override;
  void erase(const std::shared_ptr<KeyFrame>& keyframe) override;
  void clear() override;
  std::size_t size() const override;
  std::vector<std::shared_ptr<KeyFrame>> relocalizationCandidates(
      const Frame& frame) const override;
  int matchKeyFrame(const KeyFrame& keyframe, Frame& frame, float nn_ratio,
                    bool check_orientation) const override;
  std::vector<FeatureGroup> triangulationGroups(const KeyFrame& first,
                                                const KeyFrame& second) const override;

  /// Every keyframe in the database sharing a word with `query` (described), with its score
  /// (loop detection: ORB-SLAM2's DetectLoopCandidates).
  std::vector<ScoredKeyFrame> keyFramesSharingWords(const KeyFrame& query) const;
  /// Similarity of two described keyframes (0 when either has no description).
  double score(const KeyFrame& a, const KeyFrame& b) const;

 private:
  std::shared_ptr<const BowDescription> compute(const cv::Mat& descriptors) const;

  std::shared_ptr<const bow::OrbVocabulary> vocabulary_;
  BowPlaceSettings settings_;
  MatcherSettings matcher_;
  mutable std::mutex mutex_;
  bow::Database database_;
  std::map<std::uint64_t, bow::EntryId> entry_of_keyframe_;
  std::map<bow::EntryId, std::shared_ptr<KeyFrame>> keyframe_of_entry_;
};

}  // namespace hgi::slam
