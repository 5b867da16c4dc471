#include "hgi/slam/data/frame.h"

#include <utility>

#include "hgi/slam/data/map_point.h"

namespace hgi::slam {

Frame::Frame(std::uint64_t frame_id, double time, feature::OrbFeatures features,
             std::shared_ptr<const CameraGeometry> geometry)
    : id(frame_id), timestamp(time), camera(std::move(geometry)) {
  keypoints = std::move(features.keypoints);
  descriptors = features.descriptors;
  if (camera->calibrated.hasDistortion() && !keypoints.empty()) {
    std::vector<cv::Point2f> pixels;
    pixels.reserve(keypoints.size());
    for (const auto& k : keypoints) pixels.push_back(k.pt);
    const auto undistorted = camera->calibrated.undistortPoints(pixels);
    for (std::size_t i = 0; i < keypoints.size(); ++i) keypoints[i].pt = undistorted[i];
  }
  grid = FeatureGrid(keypoints, *camera);
  map_points.assign(keypoints.size(), nullptr);
  outliers.assign(keypoints.size(), false);
}

int Frame::trackedCount() const {
  int n = 0;
  for (std::size_t i = 0; i < map_points.size(); ++i)
    if (map_points[i] && !outliers[i]) ++n;
  return n;
}

void Frame::clearMatches() {
  std::fill(map_points.begin(), map_points.end(), nullptr);
  std::fill(outliers.begin(), outliers.end(), false);
}

}  // namespace hgi::slam
