#pragma once
// Place recognition without a vocabulary: keyframes are ranked by how many of a spread-out
// sample of the frame's descriptors find a distinctive match among the keyframe's map points,
// and keyframe-to-frame matching is exhaustive. Correct but linear in the map size: the
// stand-in until the bag-of-words engine is used.

#include <map>
#include <mutex>

#include "hgi/io/settings.h"
#include "hgi/slam/match/matcher_settings.h"
#include "hgi/slam/place/place_recognizer.h"

namespace hgi::slam {

struct DescriptorPlaceSettings {
  int sample_size = 300;    ///< frame descriptors compared with each keyframe
  int max_candidates = 10;  ///< candidates returned
  int min_votes = 15;       ///< a candidate needs this many distinctive matches
  /// Candidates keep at least this fraction of the best vote (ORB-SLAM2's 0.75 of the best
  /// accumulated score in DetectRelocalizationCandidates).
  float min_relative_votes = 0.75f;
  float nn_ratio = 0.8f;  ///< distinctiveness of a vote

  static DescriptorPlaceSettings FromSettings(const io::Settings& s);
};

class DescriptorPlaceRecognizer : public PlaceRecognizer {
 public:
  explicit DescriptorPlaceRecognizer(DescriptorPlaceSettings settings = {},
                                     MatcherSettings matcher = {});
  std::string name() const override { return "descriptor (exhaustive, no vocabulary)"; }
  void describe(Frame&) const override {}
  void describe(KeyFrame&) const override {}
  void add(const std::shared_ptr<KeyFrame>& keyframe) override;
  void erase(const std::shared_ptr<KeyFrame>& keyframe) override;
  void clear() override;
  std::size_t size() const override;
  std::vector<std::shared_ptr<KeyFrame>> relocalizationCandidates(
      const Frame& frame) const override;
  int matchKeyFrame(const KeyFrame& keyframe, Frame& frame, float nn_ratio,
                    bool check_orientation) const override;

 private:
  DescriptorPlaceSettings settings_;
  MatcherSettings matcher_;
  mutable std::mutex mutex_;
  std::map<std::uint64_t, std::shared_ptr<KeyFrame>> keyframes_;
};

}  // namespace hgi::slam
