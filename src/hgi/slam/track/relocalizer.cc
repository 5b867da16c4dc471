#include "hgi/slam/track/relocalizer.h"

#include <unordered_set>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/match/orb_matcher.h"
#include "hgi/slam/optimize/pose_optimizer.h"
#include "hgi/slam/place/place_recognizer.h"

namespace hgi::slam {

namespace {

// Drops outlier matches; returns the points left.
std::unordered_set<const MapPoint*> KeepInliers(Frame& frame) {
  std::unordered_set<const MapPoint*> found;
  for (std::size_t i = 0; i < frame.map_points.size(); ++i) {
    if (!frame.map_points[i]) continue;
    if (frame.outliers[i]) {
      frame.map_points[i].reset();
      frame.outliers[i] = false;
    } else {
      found.insert(frame.map_points[i].get());
    }
  }
  return found;
}

}  // namespace

Relocalizer::Relocalizer(RelocalizationSettings settings, MatcherSettings matcher,
                         PoseOptimizerSettings pose)
    : settings_(settings), matcher_(matcher), pose_(pose) {}

RelocalizationOutcome Relocalizer::relocalize(Frame& frame, const PlaceRecognizer& place) const {
  RelocalizationOutcome out;
  place.describe(frame);
  const auto candidates = place.relocalizationCandidates(frame);
  out.candidates = static_cast<int>(candidates.size());
  const cv::Mat K = frame.camera->pinhole.cvK();
  const OrbMatcher projection_matcher(settings_.projection_nn_ratio, true, matcher_);
  int rank = 0;
  for (const auto& keyframe : candidates) {
    if (keyframe->isBad()) continue;
    RelocalizationAttempt& a = out.attempts.emplace_back();
    a.frame_id = frame.id;
    a.keyframe_id = keyframe->id;
    a.keyframe_frame = keyframe->frame_id;
    a.rank = rank++;
    a.candidates = out.candidates;
    frame.clearMatches();
    frame.T_cw.reset();
    a.bow_matches = place.matchKeyFrame(*keyframe, frame, settings_.nn_ratio, true);
    a.outcome = "few_bow_matches";
    if (a.bow_matches < settings_.min_matches) continue;

    std::vector<cv::Point3f> object;
    std::vector<cv::Point2f> image;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < frame.map_points.size(); ++i) {
      const auto& p = frame.map_points[i];
      if (!p || p->isBad()) continue;
      const Eigen::Vector3d X = p->position();
      object.emplace_back(static_cast<float>(X.x()), static_cast<float>(X.y()),
                          static_cast<float>(X.z()));
      image.push_back(frame.keypoints[i].pt);
      index.push_back(i);
    }
    if (static_cast<int>(object.size()) < settings_.min_matches) continue;
    cv::Mat rvec, tvec;
    std::vector<int> inliers;
    const bool solved = cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, false,
                                           settings_.pnp_iterations,
                                           static_cast<float>(settings_.pnp_reprojection_error),
                                           settings_.pnp_confidence, inliers, cv::SOLVEPNP_EPNP);
    a.pnp_inliers = solved ? static_cast<int>(inliers.size()) : 0;
    a.outcome = solved ? "few_pnp_inliers" : "pnp_failed";
    if (!solved || a.pnp_inliers < settings_.pnp_min_inliers) continue;
    a.outcome = "low_pnp_inlier_ratio";
    if (static_cast<float>(a.pnp_inliers) <
        settings_.pnp_min_inlier_ratio * static_cast<float>(object.size()))
      continue;

    cv::Mat R_cv;
    cv::Rodrigues(rvec, R_cv);
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    cv::cv2eigen(R_cv, R);
    cv::cv2eigen(tvec, t);
    frame.T_cw = geometry::SE3(R, t);
    // Keep only the PnP inliers as matches.
    std::vector<bool> keep(frame.map_points.size(), false);
    for (int k : inliers) keep[index[static_cast<std::size_t>(k)]] = true;
    for (std::size_t i = 0; i < frame.map_points.size(); ++i)
      if (!keep[i]) frame.map_points[i].reset();

    int good = OptimizePose(frame, pose_);
    a.optimised_inliers = good;
    a.final_inliers = good;
    a.outcome = "few_optimised_inliers";
    if (good < settings_.min_pose_inliers) continue;
    auto found = KeepInliers(frame);
    // Too few inliers: look for more in the candidate with the estimated pose.
    if (good < settings_.target_inliers) {
      const int added = projection_matcher.searchKeyFrame(
          frame, *keyframe, found, settings_.wide_radius, settings_.wide_max_distance);
      if (added + good >= settings_.target_inliers) {
        good = OptimizePose(frame, pose_);
        if (good > settings_.narrow_search_min_inliers && good < settings_.target_inliers) {
          found = KeepInliers(frame);
          const int more = projection_matcher.searchKeyFrame(
              frame, *keyframe, found, settings_.narrow_radius, settings_.narrow_max_distance);
          if (good + more >= settings_.target_inliers) good = OptimizePose(frame, pose_);
        }
        KeepInliers(frame);
      }
    }
    a.final_inliers = good;
    a.outcome = "few_final_inliers";
    if (good >= settings_.target_inliers) {
      KeepInliers(frame);
      a.outcome = "accepted";
      out.success = true;
      out.inliers = good;
      out.keyframe_id = keyframe->id;
      return out;
    }
  }
  frame.clearMatches();
  frame.T_cw.reset();
  return out;
}

}  // namespace hgi::slam
