#pragma once
// Monocular map initialisation (ORB-SLAM2's MonocularInitialization and
// CreateInitialMapMonocular): keeps a reference frame, matches each new frame to it, and once
// the two-view reconstruction succeeds builds a two-keyframe map, refines it by full bundle
// adjustment and scales it to a median scene depth of 1. Until then it reports why not.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include "hgi/slam/data/frame.h"
#include "hgi/slam/init/initializer_settings.h"
#include "hgi/slam/match/matcher_settings.h"
#include "hgi/slam/optimize/optimizer_settings.h"

namespace hgi::slam {

class KeyFrame;
class Map;
class PlaceRecognizer;

struct InitializationOutcome {
  bool initialized = false;
  std::string status;  ///< one line: what the initializer is waiting for
  std::shared_ptr<KeyFrame> first, second;
};

class MapInitializer {
 public:
  MapInitializer(InitializerSettings settings, MatcherSettings matcher,
                 BundleAdjustmentSettings ba);

  /// Feeds the next frame. On success the map holds the two keyframes and their points and
  /// `frame` has its pose and matches; the caller hands the keyframes to local mapping.
  InitializationOutcome process(Frame& frame, Map& map, const PlaceRecognizer& place);
  void reset();
  bool hasReference() const { return reference_.has_value(); }

 private:
  bool createMap(Frame& frame, const std::vector<Eigen::Vector3d>& points, Map& map,
                 const PlaceRecognizer& place, InitializationOutcome* outcome);

  InitializerSettings settings_;
  MatcherSettings matcher_;
  BundleAdjustmentSettings ba_;
  std::optional<Frame> reference_;
  std::vector<cv::Point2f> prev_matched_;
  std::vector<int> matches_;
};

}  // namespace hgi::slam
