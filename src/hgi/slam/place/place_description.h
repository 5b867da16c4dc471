#pragma once
// What a place-recognition back end (bag of words) stores per frame and keyframe. The SLAM core
// treats it as opaque; each back end derives its own description (BoW vector, feature vector).

namespace hgi::slam {

struct PlaceDescription {
  virtual ~PlaceDescription() = default;
};

}  // namespace hgi::slam
