#include "hgi/slam/closing/sim3_correspondences.h"

#include "hgi/slam/data/keyframe.h"
#include "hgi/slam/data/map_point.h"

namespace hgi::slam {

PinholeProjection ProjectionOf(const KeyFrame& kf) {
  return {kf.camera->fx, kf.camera->fy, kf.camera->cx, kf.camera->cy};
}

std::vector<Sim3Match> Sim3Correspondences(const KeyFrame& kf1, const KeyFrame& kf2,
                                           const PointMatches& matches, double chi2,
                                           std::vector<std::size_t>* slots,
                                           bool observed_elsewhere) {
  std::vector<Sim3Match> out;
  slots->clear();
  const std::shared_ptr<const KeyFrame> kf2_ptr = kf2.shared_from_this();
  const geometry::SE3 T1w = kf1.pose(), T2w = kf2.pose();
  const auto points1 = kf1.mapPoints();
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const auto& p2 = matches[i];
    const auto& p1 = points1[i];
    if (!p1 || !p2 || p1->isBad() || p2->isBad()) continue;
    const int j = p2->indexIn(std::const_pointer_cast<KeyFrame>(kf2_ptr));
    const cv::KeyPoint& k1 = kf1.keypoints[i];
    const auto l1 = static_cast<std::size_t>(k1.octave);
    Sim3Match m;
    m.p1 = T1w * p1->position();
    m.p2 = T2w * p2->position();
    m.uv1 = {k1.pt.x, k1.pt.y};
    std::size_t l2 = 0;
    if (j >= 0) {
      const cv::KeyPoint& k2 = kf2.keypoints[static_cast<std::size_t>(j)];
      l2 = static_cast<std::size_t>(k2.octave);
      m.uv2 = {k2.pt.x, k2.pt.y};
    } else {
      // Matched in one of kf2's covisible keyframes (ORB-SLAM3's DetectCommonRegionsFromBoW):
      // kf2 has no keypoint of it, so its side is the point's own projection (at the level the
      // pyramid would see it at): there the similarity is measured against the point itself.
      if (!observed_elsewhere || m.p2.z() <= 0) continue;
      m.uv2 = kf2.camera->project(m.p2);
      l2 = static_cast<std::size_t>(p2->predictLevel(static_cast<float>(m.p2.norm()), *kf2.camera));
    }
    m.max_error1 = chi2 * kf1.camera->level_sigma2[l1];
    m.max_error2 = chi2 * kf2.camera->level_sigma2[l2];
    m.information1 = kf1.camera->inv_level_sigma2[l1];
    m.information2 = kf2.camera->inv_level_sigma2[l2];
    out.push_back(m);
    slots->push_back(i);
  }
  return out;
}

}  // namespace hgi::slam
