#include "hgi/slam/match/orb_matcher.h"

#include <climits>
#include <cmath>

#include "hgi/slam/data/frame.h"
#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/match/rotation_histogram.h"

namespace hgi::slam {

namespace {

// Best and second-best descriptor distance over candidate keypoints.
struct BestTwo {
  int best = INT_MAX, second = INT_MAX;
  int best_index = -1;
  int best_level = -1, second_level = -1;
  void offer(int distance, int index, int level) {
    if (distance < best) {
      second = best;
      second_level = best_level;
      best = distance;
      best_index = index;
      best_level = level;
    } else if (distance < second) {
      second = distance;
      second_level = level;
    }
  }
};

bool HasObservedPoint(const Frame& frame, std::size_t i) {
  return frame.map_points[i] && frame.map_points[i]->numObservations() > 0;
}

}  // namespace

OrbMatcher::OrbMatcher(float nn_ratio, bool check_orientation, MatcherSettings settings)
    : nn_ratio_(nn_ratio), check_orientation_(check_orientation), settings_(settings) {}

int OrbMatcher::searchLocalPoints(Frame& frame, const std::vector<ProjectedPoint>& points,
                                  float radius_factor) const {
  const CameraGeometry& camera = *frame.camera;
  int matches = 0;
  std::vector<std::size_t> candidates;
  for (const ProjectedPoint& pp : points) {
    if (pp.point->isBad()) continue;
    float r = pp.view_cos > settings_.narrow_view_cos ? settings_.narrow_view_radius
                                                      : settings_.wide_view_radius;
    r *= radius_factor * camera.scale_factors[static_cast<std::size_t>(pp.level)];
    frame.grid.featuresInArea(frame.keypoints, pp.u, pp.v, r, camera, pp.level - 1, pp.level,
                              &candidates);
    if (candidates.empty()) continue;
    const Descriptor d = pp.point->descriptor();
    BestTwo best;
    for (std::size_t idx : candidates) {
      if (HasObservedPoint(frame, idx)) continue;
      best.offer(DescriptorDistance(d, frame.descriptor(idx)), static_cast<int>(idx),
                 frame.keypoints[idx].octave);
    }
    if (best.best > settings_.th_high) continue;
    // An ambiguous match at the same scale is dropped.
    if (best.best_level == best.second_level &&
        static_cast<float>(best.best) > nn_ratio_ * static_cast<float>(best.second))
      continue;
    frame.map_points[static_cast<std::size_t>(best.best_index)] = pp.point;
    ++matches;
  }
  return matches;
}

int OrbMatcher::searchLastFrame(Frame& current, const Frame& last, float radius) const {
  const CameraGeometry& camera = *current.camera;
  const Eigen::Matrix3d R_cw = current.T_cw->rotationMatrix();
  const Eigen::Vector3d t_cw = current.T_cw->translation();
  RotationHistogram histogram(settings_.histogram_bins, settings_.secondary_peak_ratio);
  std::vector<std::size_t> candidates;
  std::vector<std::size_t> matched_index;
  int matches = 0;
  for (std::size_t i = 0; i < last.map_points.size(); ++i) {
    const auto& point = last.map_points[i];
    if (!point || last.outliers[i]) continue;
    const Eigen::Vector3d p_c = R_cw * point->position() + t_cw;
    if (p_c.z() <= 0) continue;
    const Eigen::Vector2d uv = camera.project(p_c);
    const auto u = static_cast<float>(uv.x()), v = static_cast<float>(uv.y());
    if (!camera.inImage(u, v)) continue;
    const int level = last.keypoints[i].octave;
    const float r = radius * camera.scale_factors[static_cast<std::size_t>(level)];
    current.grid.featuresInArea(current.keypoints, u, v, r, camera, level - 1, level + 1,
                                &candidates);
    if (candidates.empty()) continue;
    const Descriptor d = point->descriptor();
    BestTwo best;
    for (std::size_t idx : candidates) {
      if (HasObservedPoint(current, idx)) continue;
      best.offer(DescriptorDistance(d, current.descriptor(idx)), static_cast<int>(idx), 0);
    }
    if (best.best > settings_.th_high) continue;
    const auto b = static_cast<std::size_t>(best.best_index);
    current.map_points[b] = point;
    histogram.add(b, last.keypoints[i].angle, current.keypoints[b].angle);
    ++matches;
  }
  if (check_orientation_) matches -= ClearInconsistentMatches(histogram, current.map_points);
  return matches;
}

int OrbMatcher::searchKeyFrame(Frame& frame, const KeyFrame& keyframe,
                               const std::unordered_set<const MapPoint*>& already_found,
                               float radius, int max_distance) const {
  const CameraGeometry& camera = *frame.camera;
  const Eigen::Matrix3d R_cw = frame.T_cw->rotationMatrix();
  const Eigen::Vector3d t_cw = frame.T_cw->translation();
  const Eigen::Vector3d center = frame.cameraCenter();
  RotationHistogram histogram(settings_.histogram_bins, settings_.secondary_peak_ratio);
  std::vector<std::size_t> candidates;
  int matches = 0;
  const auto points = keyframe.mapPoints();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& point = points[i];
    if (!point || point->isBad() || already_found.count(point.get())) continue;
    const Eigen::Vector3d p_w = point->position();
    const Eigen::Vector3d p_c = R_cw * p_w + t_cw;
    if (p_c.z() <= 0) continue;
    const Eigen::Vector2d uv = camera.project(p_c);
    const auto u = static_cast<float>(uv.x()), v = static_cast<float>(uv.y());
    if (!camera.inImage(u, v)) continue;
    const auto distance = static_cast<float>((p_w - center).norm());
    if (distance < point->minDistance() || distance > point->maxDistance()) continue;
    const int level = point->predictLevel(distance, camera);
    const float r = radius * camera.scale_factors[static_cast<std::size_t>(level)];
    frame.grid.featuresInArea(frame.keypoints, u, v, r, camera, level - 1, level + 1, &candidates);
    if (candidates.empty()) continue;
    const Descriptor d = point->descriptor();
    BestTwo best;
    for (std::size_t idx : candidates) {
      if (frame.map_points[idx]) continue;
      best.offer(DescriptorDistance(d, frame.descriptor(idx)), static_cast<int>(idx), 0);
    }
    if (best.best > max_distance) continue;
    const auto b = static_cast<std::size_t>(best.best_index);
    frame.map_points[b] = point;
    histogram.add(b, keyframe.keypoints[i].angle, frame.keypoints[b].angle);
    ++matches;
  }
  if (check_orientation_) matches -= ClearInconsistentMatches(histogram, frame.map_points);
  return matches;
}

int OrbMatcher::searchForInitialization(const Frame& f1, const Frame& f2,
                                        std::vector<cv::Point2f>* prev_matched,
                                        std::vector<int>* matches12, float window) const {
  matches12->assign(f1.size(), -1);
  std::vector<int> matched_distance(f2.size(), INT_MAX);
  std::vector<int> matches21(f2.size(), -1);
  RotationHistogram histogram(settings_.histogram_bins, settings_.secondary_peak_ratio);
  std::vector<std::size_t> candidates;
  int matches = 0;
  for (std::size_t i1 = 0; i1 < f1.size(); ++i1) {
    const int level = f1.keypoints[i1].octave;
    if (level > 0) continue;
    const cv::Point2f& p = (*prev_matched)[i1];
    f2.grid.featuresInArea(f2.keypoints, p.x, p.y, window, *f2.camera, level, level, &candidates);
    if (candidates.empty()) continue;
    BestTwo best;
    for (std::size_t i2 : candidates) {
      const int d = feature::HammingDistance(f1.descriptor(i1), f2.descriptor(i2));
      if (matched_distance[i2] <= d) continue;
      best.offer(d, static_cast<int>(i2), 0);
    }
    if (best.best > settings_.th_low) continue;
    if (static_cast<float>(best.best) >= nn_ratio_ * static_cast<float>(best.second)) continue;
    const auto b = static_cast<std::size_t>(best.best_index);
    if (matches21[b] >= 0) {
      (*matches12)[static_cast<std::size_t>(matches21[b])] = -1;
      --matches;
    }
    (*matches12)[i1] = best.best_index;
    matches21[b] = static_cast<int>(i1);
    matched_distance[b] = best.best;
    ++matches;
    histogram.add(i1, f1.keypoints[i1].angle, f2.keypoints[b].angle);
  }
  if (check_orientation_) {
    for (std::size_t i1 : histogram.inconsistentMatches()) {
      if ((*matches12)[i1] >= 0) {
        (*matches12)[i1] = -1;
        --matches;
      }
    }
  }
  for (std::size_t i1 = 0; i1 < matches12->size(); ++i1)
    if ((*matches12)[i1] >= 0)
      (*prev_matched)[i1] = f2.keypoints[static_cast<std::size_t>((*matches12)[i1])].pt;
  return matches;
}

int OrbMatcher::searchExhaustive(const Frame& f1, const Frame& f2,
                                 std::vector<int>* matches12) const {
  matches12->assign(f1.size(), -1);
  std::vector<int> matched_distance(f2.size(), INT_MAX);
  std::vector<int> matches21(f2.size(), -1);
  RotationHistogram histogram(settings_.histogram_bins, settings_.secondary_peak_ratio);
  int matches = 0;
  for (std::size_t i1 = 0; i1 < f1.size(); ++i1) {
    BestTwo best;
    for (std::size_t i2 = 0; i2 < f2.size(); ++i2)
      best.offer(feature::HammingDistance(f1.descriptor(i1), f2.descriptor(i2)),
                 static_cast<int>(i2), 0);
    if (best.best > settings_.th_low) continue;
    if (static_cast<float>(best.best) >= nn_ratio_ * static_cast<float>(best.second)) continue;
    const auto b = static_cast<std::size_t>(best.best_index);
    if (matched_distance[b] <= best.best) continue;
    if (matches21[b] >= 0) {
      (*matches12)[static_cast<std::size_t>(matches21[b])] = -1;
      --matches;
    }
    (*matches12)[i1] = best.best_index;
    matches21[b] = static_cast<int>(i1);
    matched_distance[b] = best.best;
    ++matches;
  }
  for (std::size_t i1 = 0; i1 < f1.size(); ++i1) {
    const int i2 = (*matches12)[i1];
    if (i2 >= 0)
      histogram.add(i1, f1.keypoints[i1].angle, f2.keypoints[static_cast<std::size_t>(i2)].angle);
  }
  if (check_orientation_) {
    for (std::size_t i1 : histogram.inconsistentMatches()) {
      (*matches12)[i1] = -1;
      --matches;
    }
  }
  return matches;
}

std::vector<std::pair<std::size_t, std::size_t>> OrbMatcher::searchForTriangulation(
    const KeyFrame& kf1, const KeyFrame& kf2, const Eigen::Matrix3d& F12,
    const std::vector<FeatureGroup>& groups) const {
  const CameraGeometry& camera = *kf2.camera;
  // Epipole: camera 1's centre seen from camera 2.
  const Eigen::Vector3d c1_in_2 = kf2.pose() * kf1.cameraCenter();
  const Eigen::Vector2d epipole = camera.project(c1_in_2);
  const bool epipole_in_front = c1_in_2.z() > 0;

  const auto points1 = kf1.mapPoints();
  const auto points2 = kf2.mapPoints();
  std::vector<FeatureGroup> all;
  if (groups.empty()) {
    all.emplace_back();
    for (std::size_t i = 0; i < points1.size(); ++i)
      all[0].first.push_back(static_cast<std::uint32_t>(i));
    for (std::size_t i = 0; i < points2.size(); ++i)
      all[0].second.push_back(static_cast<std::uint32_t>(i));
  }
  std::vector<bool> taken2(kf2.size(), false);
  std::vector<int> match_of1(kf1.size(), -1);
  RotationHistogram histogram(settings_.histogram_bins, settings_.secondary_peak_ratio);

  for (const FeatureGroup& group : groups.empty() ? all : groups) {
    for (std::uint32_t i1 : group.first) {
      if (points1[i1] || match_of1[i1] >= 0) continue;
      const cv::KeyPoint& k1 = kf1.keypoints[i1];
      // Epipolar line in image 2: l = F12^T x1.
      const double a = k1.pt.x * F12(0, 0) + k1.pt.y * F12(1, 0) + F12(2, 0);
      const double b = k1.pt.x * F12(0, 1) + k1.pt.y * F12(1, 1) + F12(2, 1);
      const double c = k1.pt.x * F12(0, 2) + k1.pt.y * F12(1, 2) + F12(2, 2);
      const double norm2 = a * a + b * b;
      if (norm2 <= 0) continue;
      BestTwo best;
      for (std::uint32_t i2 : group.second) {
        if (points2[i2] || taken2[i2]) continue;
        const cv::KeyPoint& k2 = kf2.keypoints[i2];
        const double num = a * k2.pt.x + b * k2.pt.y + c;
        const double level_sigma2 = camera.level_sigma2[static_cast<std::size_t>(k2.octave)];
        if (num * num / norm2 >= settings_.epipolar_chi2 * level_sigma2) continue;
        if (epipole_in_front) {
          const double ex = epipole.x() - k2.pt.x, ey = epipole.y() - k2.pt.y;
          if (ex * ex + ey * ey < settings_.epipole_min_distance2 *
                                      camera.scale_factors[static_cast<std::size_t>(k2.octave)])
            continue;
        }
        best.offer(feature::HammingDistance(kf1.descriptor(i1), kf2.descriptor(i2)),
                   static_cast<int>(i2), 0);
      }
      if (best.best > settings_.th_low) continue;
      // A ratio below 1 asks for a distinctive best match along the band.
      if (nn_ratio_ < 1.0f && best.second != INT_MAX &&
          static_cast<float>(best.best) >= nn_ratio_ * static_cast<float>(best.second))
        continue;
      taken2[static_cast<std::size_t>(best.best_index)] = true;
      match_of1[i1] = best.best_index;
      histogram.add(i1, k1.angle, kf2.keypoints[static_cast<std::size_t>(best.best_index)].angle);
    }
  }
  if (check_orientation_)
    for (std::size_t i1 : histogram.inconsistentMatches()) match_of1[i1] = -1;
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i1 = 0; i1 < match_of1.size(); ++i1)
    if (match_of1[i1] >= 0) out.emplace_back(i1, static_cast<std::size_t>(match_of1[i1]));
  return out;
}

int OrbMatcher::fuse(const std::shared_ptr<KeyFrame>& keyframe,
                     const std::vector<std::shared_ptr<MapPoint>>& points, Map& map,
                     float radius) const {
  const CameraGeometry& camera = *keyframe->camera;
  const geometry::SE3 T_cw = keyframe->pose();
  const Eigen::Matrix3d R_cw = T_cw.rotationMatrix();
  const Eigen::Vector3d t_cw = T_cw.translation();
  const Eigen::Vector3d center = keyframe->cameraCenter();
  int fused = 0;
  std::vector<std::size_t> candidates;
  for (const auto& point : points) {
    if (!point || point->isBad() || point->isInKeyFrame(keyframe)) continue;
    const Eigen::Vector3d p_w = point->position();
    const Eigen::Vector3d p_c = R_cw * p_w + t_cw;
    if (p_c.z() <= 0) continue;
    const Eigen::Vector2d uv = camera.project(p_c);
    const auto u = static_cast<float>(uv.x()), v = static_cast<float>(uv.y());
    if (!camera.inImage(u, v)) continue;
    const Eigen::Vector3d ray = p_w - center;
    const auto distance = static_cast<float>(ray.norm());
    if (distance < point->minDistance() || distance > point->maxDistance()) continue;
    if (ray.dot(point->normal()) < settings_.fuse_min_view_cos * distance) continue;
    const int level = point->predictLevel(distance, camera);
    const float r = radius * camera.scale_factors[static_cast<std::size_t>(level)];
    keyframe->grid.featuresInArea(keyframe->keypoints, u, v, r, camera, level - 1, level,
                                  &candidates);
    if (candidates.empty()) continue;
    const Descriptor d = point->descriptor();
    int best = INT_MAX, best_index = -1;
    for (std::size_t idx : candidates) {
      const cv::KeyPoint& kp = keyframe->keypoints[idx];
      const float ex = u - kp.pt.x, ey = v - kp.pt.y;
      if ((ex * ex + ey * ey) * camera.inv_level_sigma2[static_cast<std::size_t>(kp.octave)] >
          settings_.fuse_chi2)
        continue;
      const int dist = DescriptorDistance(d, keyframe->descriptor(idx));
      if (dist < best) {
        best = dist;
        best_index = static_cast<int>(idx);
      }
    }
    if (best > settings_.th_low) continue;
    const auto b = static_cast<std::size_t>(best_index);
    const auto existing = keyframe->mapPoint(b);
    if (existing && !existing->isBad()) {
      if (existing->numObservations() > point->numObservations())
        point->replace(existing, map);
      else
        existing->replace(point, map);
    } else {
      point->addObservation(keyframe, b);
      keyframe->addMapPoint(point, b);
    }
    ++fused;
  }
  return fused;
}

int OrbMatcher::searchByDescriptor(const KeyFrame& keyframe, Frame& frame) const {
  RotationHistogram histogram(settings_.histogram_bins, settings_.secondary_peak_ratio);
  const auto points = keyframe.mapPoints();
  int matches = 0;
  for (std::size_t i1 = 0; i1 < points.size(); ++i1) {
    const auto& point = points[i1];
    if (!point || point->isBad()) continue;
    const std::uint8_t* d1 = keyframe.descriptor(i1);
    BestTwo best;
    for (std::size_t i2 = 0; i2 < frame.size(); ++i2) {
      if (frame.map_points[i2]) continue;
      best.offer(feature::HammingDistance(d1, frame.descriptor(i2)), static_cast<int>(i2), 0);
    }
    if (best.best > settings_.th_low) continue;
    if (static_cast<float>(best.best) >= nn_ratio_ * static_cast<float>(best.second)) continue;
    const auto b = static_cast<std::size_t>(best.best_index);
    frame.map_points[b] = point;
    histogram.add(b, keyframe.keypoints[i1].angle, frame.keypoints[b].angle);
    ++matches;
  }
  if (check_orientation_) matches -= ClearInconsistentMatches(histogram, frame.map_points);
  return matches;
}

}  // namespace hgi::slam
