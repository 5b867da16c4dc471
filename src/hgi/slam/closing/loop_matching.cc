#include "hgi/slam/closing/loop_matching.h"

#include <climits>
#include <cmath>
#include <unordered_set>

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map_point.h"
#include "hgi/slam/match/rotation_histogram.h"

namespace hgi::slam {

namespace {

// Where a point lands in a keyframe through S_cw, if it is in front, inside the image and
// within the distance range the pyramid can detect it at.
struct Projection {
  float u = 0, v = 0;
  int level = 0;
};

bool Project(const MapPoint& point, const KeyFrame& keyframe, const geometry::Sim3& S_cw,
             bool check_view_angle, float min_view_cos, Projection* out) {
  const CameraGeometry& cam = *keyframe.camera;
  const Eigen::Vector3d p_w = point.position();
  const Eigen::Vector3d p_c = S_cw * p_w;
  if (p_c.z() <= 0) return false;
  const Eigen::Vector2d uv = cam.project(p_c);
  out->u = static_cast<float>(uv.x());
  out->v = static_cast<float>(uv.y());
  if (!cam.inImage(out->u, out->v)) return false;
  // The camera centre in the world frame of S_cw: -R^T t / s.
  const Eigen::Vector3d center = S_cw.inverse().translation();
  const Eigen::Vector3d ray = p_w - center;
  const auto distance = static_cast<float>(ray.norm());
  // ORB-SLAM2 allows 0.8 min .. 1.2 max here.
  if (distance < point.minDistance() || distance > point.maxDistance()) return false;
  if (check_view_angle && ray.dot(point.normal()) < min_view_cos * distance) return false;
  out->level = point.predictLevel(distance, cam);
  return true;
}

// Best descriptor distance of `point` among the keyframe's keypoints around a projection.
int BestInWindow(const MapPoint& point, const KeyFrame& keyframe, const Projection& p,
                 float radius, int* best_distance) {
  const CameraGeometry& cam = *keyframe.camera;
  const float r = radius * cam.scale_factors[static_cast<std::size_t>(p.level)];
  const auto candidates = keyframe.featuresInArea(p.u, p.v, r);
  const Descriptor d = point.descriptor();
  int best = INT_MAX, best_index = -1;
  for (std::size_t idx : candidates) {
    const int level = keyframe.keypoints[idx].octave;
    if (level < p.level - 1 || level > p.level) continue;
    const int dist = DescriptorDistance(d, keyframe.descriptor(idx));
    if (dist < best) {
      best = dist;
      best_index = static_cast<int>(idx);
    }
  }
  *best_distance = best;
  return best_index;
}

}  // namespace

PointMatches SearchKeyFrames(const KeyFrame& kf1, const KeyFrame& kf2,
                             const std::vector<FeatureGroup>& groups, float nn_ratio,
                             bool check_orientation, const MatcherSettings& settings) {
  const auto points1 = kf1.mapPoints();
  const auto points2 = kf2.mapPoints();
  PointMatches matches(points1.size());
  std::vector<bool> taken2(points2.size(), false);
  RotationHistogram histogram(settings.histogram_bins, settings.secondary_peak_ratio);
  const auto match_group = [&](const std::vector<std::uint32_t>* first,
                               const std::vector<std::uint32_t>* second) {
    const std::size_t n1 = first ? first->size() : points1.size();
    const std::size_t n2 = second ? second->size() : points2.size();
    for (std::size_t a = 0; a < n1; ++a) {
      const std::size_t i1 = first ? (*first)[a] : a;
      const auto& p1 = points1[i1];
      if (!p1 || p1->isBad()) continue;
      int best = INT_MAX, second_best = INT_MAX, best_index = -1;
      for (std::size_t b = 0; b < n2; ++b) {
        const std::size_t i2 = second ? (*second)[b] : b;
        const auto& p2 = points2[i2];
        if (taken2[i2] || !p2 || p2->isBad()) continue;
        const int d = feature::HammingDistance(kf1.descriptor(i1), kf2.descriptor(i2));
        if (d < best) {
          second_best = best;
          best = d;
          best_index = static_cast<int>(i2);
        } else if (d < second_best) {
          second_best = d;
        }
      }
      if (best > settings.th_low) continue;
      if (static_cast<float>(best) >= nn_ratio * static_cast<float>(second_best)) continue;
      const auto i2 = static_cast<std::size_t>(best_index);
      matches[i1] = points2[i2];
      taken2[i2] = true;
      histogram.add(i1, kf1.keypoints[i1].angle, kf2.keypoints[i2].angle);
    }
  };
  if (groups.empty()) {
    match_group(nullptr, nullptr);
  } else {
    for (const auto& g : groups) match_group(&g.first, &g.second);
  }
  if (check_orientation)
    for (std::size_t i1 : histogram.inconsistentMatches()) matches[i1].reset();
  return matches;
}

int SearchBySim3(const KeyFrame& kf1, const KeyFrame& kf2, PointMatches* matches12,
                 const geometry::Sim3& S12, float radius, const MatcherSettings& settings) {
  // Camera poses as similarities from the world: S1w = S12 S2w is what S12 means here, so
  // point j of kf2 lands in kf1 at S12 (T2w X) and point i of kf1 in kf2 at S21 (T1w X).
  const geometry::Sim3 S1w(kf1.pose()), S2w(kf2.pose());
  const geometry::Sim3 S21 = S12.inverse();
  const geometry::Sim3 S1w_via2 = S12 * S2w;  // world -> camera 1 through kf2's frame
  const geometry::Sim3 S2w_via1 = S21 * S1w;
  const auto points1 = kf1.mapPoints();
  const auto points2 = kf2.mapPoints();
  std::unordered_set<const MapPoint*> already1, already2;  // matched kf2 points / in kf1 slots
  for (std::size_t i = 0; i < points1.size(); ++i) {
    if (!(*matches12)[i]) continue;
    already2.insert((*matches12)[i].get());
    if (points1[i]) already1.insert(points1[i].get());
  }
  // kf1's points into kf2 (through S21 applied to kf1's camera frame).
  std::vector<int> match1(points1.size(), -1);
  for (std::size_t i = 0; i < points1.size(); ++i) {
    const auto& p = points1[i];
    if (!p || p->isBad() || (*matches12)[i]) continue;
    Projection proj;
    if (!Project(*p, kf2, S2w_via1, false, 0, &proj)) continue;
    int best = 0;
    const int idx = BestInWindow(*p, kf2, proj, radius, &best);
    if (idx >= 0 && best <= settings.th_high) match1[i] = idx;
  }
  // kf2's points into kf1.
  std::vector<int> match2(points2.size(), -1);
  for (std::size_t j = 0; j < points2.size(); ++j) {
    const auto& p = points2[j];
    if (!p || p->isBad() || already2.count(p.get())) continue;
    Projection proj;
    if (!Project(*p, kf1, S1w_via2, false, 0, &proj)) continue;
    int best = 0;
    const int idx = BestInWindow(*p, kf1, proj, radius, &best);
    if (idx >= 0 && best <= settings.th_high) match2[j] = idx;
  }
  int found = 0;
  for (std::size_t i = 0; i < points1.size(); ++i) {
    const int j = match1[i];
    if (j < 0) continue;
    const auto jj = static_cast<std::size_t>(j);
    if (match2[jj] == static_cast<int>(i) && points2[jj]) {
      (*matches12)[i] = points2[jj];
      ++found;
    }
  }
  return found;
}

int SearchByProjectionSim3(const KeyFrame& keyframe, const geometry::Sim3& S_cw,
                           const std::vector<std::shared_ptr<MapPoint>>& points,
                           PointMatches* matches, float radius, const MatcherSettings& settings) {
  std::unordered_set<const MapPoint*> found;
  for (const auto& p : *matches)
    if (p) found.insert(p.get());
  int added = 0;
  for (const auto& point : points) {
    if (!point || point->isBad() || found.count(point.get())) continue;
    Projection proj;
    if (!Project(*point, keyframe, S_cw, true, settings.fuse_min_view_cos, &proj)) continue;
    int best = 0;
    const int idx = BestInWindow(*point, keyframe, proj, radius, &best);
    if (idx < 0 || best > settings.th_low) continue;
    const auto i = static_cast<std::size_t>(idx);
    if ((*matches)[i]) continue;
    (*matches)[i] = point;
    found.insert(point.get());
    ++added;
  }
  return added;
}

PointMatches FindMatchesByProjection(const KeyFrame& keyframe, const geometry::Sim3& S_cw,
                                     const std::vector<std::shared_ptr<MapPoint>>& points,
                                     float radius, float hamming_ratio,
                                     const MatcherSettings& settings) {
  MatcherSettings loose = settings;
  loose.th_low = static_cast<int>(std::lround(settings.th_low * hamming_ratio));
  PointMatches matches(keyframe.keypoints.size());
  SearchByProjectionSim3(keyframe, S_cw, points, &matches, radius, loose);
  return matches;
}

std::vector<std::shared_ptr<MapPoint>> FuseSim3(const std::shared_ptr<KeyFrame>& keyframe,
                                                const geometry::Sim3& S_cw,
                                                const std::vector<std::shared_ptr<MapPoint>>& points,
                                                float radius, const MatcherSettings& settings) {
  std::vector<std::shared_ptr<MapPoint>> replace(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& point = points[k];
    if (!point || point->isBad() || point->isInKeyFrame(keyframe)) continue;
    Projection proj;
    if (!Project(*point, *keyframe, S_cw, true, settings.fuse_min_view_cos, &proj)) continue;
    int best = 0;
    const int idx = BestInWindow(*point, *keyframe, proj, radius, &best);
    if (idx < 0 || best > settings.th_low) continue;
    const auto i = static_cast<std::size_t>(idx);
    const auto existing = keyframe->mapPoint(i);
    if (existing && !existing->isBad()) {
      if (existing != point) replace[k] = existing;
    } else {
      point->addObservation(keyframe, i);
      keyframe->addMapPoint(point, i);
    }
  }
  return replace;
}

}  // namespace hgi::slam
