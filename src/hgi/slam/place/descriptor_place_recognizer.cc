#include "hgi/slam/place/descriptor_place_recognizer.h"

#include <algorithm>
#include <climits>

#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/match/orb_matcher.h"

namespace hgi::slam {

DescriptorPlaceSettings DescriptorPlaceSettings::FromSettings(const io::Settings& s) {
  DescriptorPlaceSettings o;
  o.sample_size = s.getInt("Place.sampleSize", o.sample_size);
  o.max_candidates = s.getInt("Place.maxCandidates", o.max_candidates);
  return o;
}

DescriptorPlaceRecognizer::DescriptorPlaceRecognizer(DescriptorPlaceSettings settings,
                                                     MatcherSettings matcher)
    : settings_(settings), matcher_(matcher) {}

void DescriptorPlaceRecognizer::add(const std::shared_ptr<KeyFrame>& keyframe) {
  std::lock_guard lock(mutex_);
  keyframes_[keyframe->id] = keyframe;
}

void DescriptorPlaceRecognizer::erase(const std::shared_ptr<KeyFrame>& keyframe) {
  std::lock_guard lock(mutex_);
  keyframes_.erase(keyframe->id);
}

void DescriptorPlaceRecognizer::clear() {
  std::lock_guard lock(mutex_);
  keyframes_.clear();
}

std::size_t DescriptorPlaceRecognizer::size() const {
  std::lock_guard lock(mutex_);
  return keyframes_.size();
}

std::vector<std::shared_ptr<KeyFrame>> DescriptorPlaceRecognizer::relocalizationCandidates(
    const Frame& frame) const {
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, kf] : keyframes_) keyframes.push_back(kf);
  }
  if (frame.size() == 0) return {};
  // An evenly strided sample of the frame's features.
  const std::size_t stride =
      std::max<std::size_t>(1, frame.size() / static_cast<std::size_t>(settings_.sample_size));
  std::vector<std::size_t> sample;
  for (std::size_t i = 0; i < frame.size(); i += stride) sample.push_back(i);

  std::vector<std::pair<int, std::shared_ptr<KeyFrame>>> votes;
  std::vector<const std::uint8_t*> descriptors;
  for (const auto& kf : keyframes) {
    if (kf->isBad()) continue;
    descriptors.clear();
    const auto points = kf->mapPoints();
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i]) descriptors.push_back(kf->descriptor(i));
    int count = 0;
    for (std::size_t i : sample) {
      int best = INT_MAX, second = INT_MAX;
      for (const std::uint8_t* d : descriptors) {
        const int dist = feature::HammingDistance(frame.descriptor(i), d);
        if (dist < best) {
          second = best;
          best = dist;
        } else if (dist < second) {
          second = dist;
        }
      }
      if (best <= matcher_.th_low &&
          static_cast<float>(best) < settings_.nn_ratio * static_cast<float>(second))
        ++count;
    }
    if (count >= settings_.min_votes) votes.emplace_back(count, kf);
  }
  std::sort(votes.begin(), votes.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second->id < b.second->id;
  });
  std::vector<std::shared_ptr<KeyFrame>> out;
  for (const auto& [count, kf] : votes) {
    if (static_cast<int>(out.size()) >= settings_.max_candidates) break;
    if (static_cast<float>(count) <
        settings_.min_relative_votes * static_cast<float>(votes.front().first))
      break;
    out.push_back(kf);
  }
  return out;
}

int DescriptorPlaceRecognizer::matchKeyFrame(const KeyFrame& keyframe, Frame& frame, float nn_ratio,
                                             bool check_orientation) const {
  return OrbMatcher(nn_ratio, check_orientation, matcher_).searchByDescriptor(keyframe, frame);
}

}  // namespace hgi::slam
