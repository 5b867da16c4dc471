#pragma once
// What tracking and local mapping need from place recognition: a description per frame, a
// database of keyframes with candidates for relocalisation, and keyframe-to-frame matching.
// The bag-of-words engine implements it with vocabulary words (ORB-SLAM's KeyFrameDatabase and
// SearchByBoW); DescriptorPlaceRecognizer is the exhaustive stand-in used without a vocabulary.

#include <memory>
#include <string>
#include <vector>

namespace hgi::slam {

class Frame;
class KeyFrame;

class PlaceRecognizer {
 public:
  virtual ~PlaceRecognizer() = default;
  virtual std::string name() const = 0;

  /// Gives the frame (keyframe) its description when it has none yet.
  virtual void describe(Frame& frame) const = 0;
  virtual void describe(KeyFrame& keyframe) const = 0;

  virtual void add(const std::shared_ptr<KeyFrame>& keyframe) = 0;
  virtual void erase(const std::shared_ptr<KeyFrame>& keyframe) = 0;
  virtual void clear() = 0;
  virtual std::size_t size() const = 0;

  /// Keyframes that may show the place `frame` shows, most similar first.
  virtual std::vector<std::shared_ptr<KeyFrame>> relocalizationCandidates(
      const Frame& frame) const = 0;
  /// Matches the keyframe's map points to the frame's features; sets frame.map_points for the
  /// matched features and returns how many.
  virtual int matchKeyFrame(const KeyFrame& keyframe, Frame& frame, float nn_ratio,
                            bool check_orientation) const = 0;
};

}  // namespace hgi::slam
