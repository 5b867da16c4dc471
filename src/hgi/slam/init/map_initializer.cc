#include "hgi/slam/init/map_initializer.h"

#include <sstream>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/init/two_view_reconstruction.h"
#include "hgi/slam/match/orb_matcher.h"
#include "hgi/slam/optimize/bundle_adjustment.h"
#include "hgi/slam/place/place_recognizer.h"

namespace hgi::slam {

MapInitializer::MapInitializer(InitializerSettings settings, MatcherSettings matcher,
                               BundleAdjustmentSettings ba)
    : settings_(std::move(settings)), matcher_(matcher), ba_(ba) {}

void MapInitializer::reset() {
  reference_.reset();
  prev_matched_.clear();
  matches_.clear();
}

InitializationOutcome MapInitializer::process(Frame& frame, Map& map,
                                              const PlaceRecognizer& place) {
  InitializationOutcome out;
  std::ostringstream status;
  status << "initialising: ";
  const auto keypoints = static_cast<int>(frame.size());
  if (!reference_) {
    if (keypoints > settings_.min_keypoints) {
      reference_ = frame;
      prev_matched_.clear();
      for (const auto& k : frame.keypoints) prev_matched_.push_back(k.pt);
      status << "reference frame " << frame.id << " set (" << keypoints << " keypoints)";
    } else {
      status << "too few keypoints (" << keypoints << ", needs " << settings_.min_keypoints + 1
             << ")";
    }
    out.status = status.str();
    return out;
  }
  if (keypoints <= settings_.min_keypoints) {
    reset();
    status << "too few keypoints (" << keypoints << "), reference dropped";
    out.status = status.str();
    return out;
  }
  const int matches = settings_.exhaustive_matching
                          ? OrbMatcher(settings_.exhaustive_nn_ratio, true, matcher_)
                                .searchExhaustive(*reference_, frame, &matches_)
                          : OrbMatcher(settings_.match_nn_ratio, true, matcher_)
                                .searchForInitialization(*reference_, frame, &prev_matched_,
                                                         &matches_, settings_.match_window);
  if (matches < settings_.min_matches) {
    status << matches << " matches with frame " << reference_->id << " (needs "
           << settings_.min_matches << "), new reference";
    reset();
    out.status = status.str();
    return out;
  }
  // Every attempt draws new RANSAC sets, as ORB-SLAM2's once-seeded generator does.
  InitializerSettings attempt_settings = settings_;
  attempt_settings.ransac_seed = settings_.ransac_seed + attempts_++;
  const TwoViewReconstruction reconstruction(frame.camera->pinhole.K(), attempt_settings);
  const TwoViewResult result =
      reconstruction.reconstruct(reference_->keypoints, frame.keypoints, matches_);
  status.setf(std::ios::fixed);
  status.precision(2);
  status << matches << " matches with frame " << reference_->id << ", " << result.model
         << " (H ratio " << result.score_ratio << ", H/F inliers " << result.homography_inliers
         << "/" << result.fundamental_inliers << "), parallax " << result.parallax_deg << " deg, "
         << result.good_points << " points";
  if (!result.success) {
    status << ": " << result.reason;
    out.status = status.str();
    return out;
  }
  for (std::size_t i = 0; i < matches_.size(); ++i)
    if (matches_[i] >= 0 && !result.triangulated[i]) matches_[i] = -1;
  reference_->T_cw = geometry::SE3();
  frame.T_cw = geometry::SE3(result.R21, result.t21);
  if (!createMap(frame, result.points, map, place, &out)) {
    status << ": " << out.status;
    out.status = status.str();
    reset();
    return out;
  }
  status << ": map created";
  out.status = status.str();
  out.initialized = true;
  reset();
  return out;
}

bool MapInitializer::createMap(Frame& frame, const std::vector<Eigen::Vector3d>& points, Map& map,
                               const PlaceRecognizer& place, InitializationOutcome* outcome) {
  auto first = std::make_shared<KeyFrame>(map.newKeyFrameId(), *reference_);
  auto second = std::make_shared<KeyFrame>(map.newKeyFrameId(), frame);
  place.describe(*first);
  place.describe(*second);
  map.addKeyFrame(first);
  map.addKeyFrame(second);
  frame.clearMatches();
  for (std::size_t i = 0; i < matches_.size(); ++i) {
    if (matches_[i] < 0) continue;
    const auto j = static_cast<std::size_t>(matches_[i]);
    // The reference camera is the world frame, so camera-1 coordinates are world coordinates.
    auto point = std::make_shared<MapPoint>(map.newMapPointId(), points[i], second);
    first->addMapPoint(point, i);
    second->addMapPoint(point, j);
    point->addObservation(first, i);
    point->addObservation(second, j);
    point->computeDistinctiveDescriptor();
    point->updateNormalAndDepth();
    frame.map_points[j] = point;
    map.addMapPoint(point);
  }
  first->updateConnections();
  second->updateConnections();
  GlobalBundleAdjustment(map, settings_.ba_iterations, ba_);

  const float median_depth = first->sceneMedianDepth(2);
  const int tracked = second->trackedMapPoints(1);
  if (median_depth <= 0 || tracked < settings_.min_tracked_after_ba) {
    std::ostringstream why;
    why << "rejected after bundle adjustment (median depth " << median_depth << ", " << tracked
        << " points tracked, needs " << settings_.min_tracked_after_ba << ")";
    outcome->status = why.str();
    map.clear();
    frame.clearMatches();
    frame.T_cw.reset();
    return false;
  }
  // Scale to a median depth of one.
  const double scale = 1.0 / median_depth;
  geometry::SE3 T2 = second->pose();
  T2.translation() *= scale;
  second->setPose(T2);
  for (const auto& point : first->mapPoints()) {
    if (!point) continue;
    point->setPosition(point->position() * scale);
    point->updateNormalAndDepth();
  }
  frame.T_cw = T2;
  frame.reference_keyframe = second;
  for (std::size_t i = 0; i < frame.map_points.size(); ++i) {
    const auto& p = frame.map_points[i];
    if (p && p->isBad()) frame.map_points[i].reset();
  }
  outcome->first = first;
  outcome->second = second;
  return true;
}

}  // namespace hgi::slam
