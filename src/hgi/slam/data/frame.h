#pragma once
// One image's features as tracking sees them: undistorted keypoints binned into a grid,
// descriptors, the map point matched to each keypoint, and the pose once estimated.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/feature/orb_extractor.h"
#include "hgi/geometry/se3.h"
#include "hgi/slam/data/camera_geometry.h"
#include "hgi/slam/data/feature_grid.h"
#include "hgi/slam/place/place_description.h"

namespace hgi::slam {

class KeyFrame;
class MapPoint;

class Frame {
 public:
  Frame() = default;
  /// Undistorts the keypoints of `features` (extracted from the distorted image) and bins them.
  Frame(std::uint64_t id, double timestamp, feature::OrbFeatures features,
        std::shared_ptr<const CameraGeometry> camera);

  std::size_t size() const { return keypoints.size(); }
  const std::uint8_t* descriptor(std::size_t i) const {
    return descriptors.ptr<std::uint8_t>(static_cast<int>(i));
  }
  std::vector<std::size_t> featuresInArea(float x, float y, float radius, int min_level = -1,
                                          int max_level = -1) const {
    return grid.featuresInArea(keypoints, x, y, radius, *camera, min_level, max_level);
  }
  bool hasPose() const { return T_cw.has_value(); }
  Eigen::Vector3d cameraCenter() const { return T_cw->inverse().translation(); }
  /// Number of keypoints matched to a map point that is not flagged as an outlier.
  int trackedCount() const;
  /// Forgets every map point match.
  void clearMatches();

  std::uint64_t id = 0;
  double timestamp = 0;
  std::shared_ptr<const CameraGeometry> camera;
  std::vector<cv::KeyPoint> keypoints;  ///< undistorted pixels; octave = pyramid level
  cv::Mat descriptors;                  ///< CV_8U, 32 bytes a row
  FeatureGrid grid;
  std::shared_ptr<const PlaceDescription> place;  ///< bag of words, computed when first needed
  std::vector<std::shared_ptr<MapPoint>> map_points;
  std::vector<bool> outliers;
  std::optional<geometry::SE3> T_cw;  ///< world-to-camera, once tracked
  std::shared_ptr<KeyFrame> reference_keyframe;
};

}  // namespace hgi::slam
