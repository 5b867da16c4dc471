#include "hgi/feature/matching.h"

#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>

namespace hgi::feature {

namespace {

// RANSAC confidence for the fundamental matrix (OpenCV's default is 0.99).
constexpr double kRansacConfidence = 0.999;
// Fewest matches the 8-point RANSAC accepts.
constexpr int kMinFundamentalMatches = 8;

cv::Mat AsFloat(const cv::Mat& m) {
  cv::Mat f;
  m.convertTo(f, CV_32F);
  return f;
}

// Index of the nearest row of `to` for each row of `from` (brute force, squared L2).
std::vector<int> Nearest(const cv::Mat& from, const cv::Mat& to) {
  // |x - y|^2 = |x|^2 + |y|^2 - 2 x.y; the |x|^2 term does not change the arg-min.
  cv::Mat dot;
  cv::gemm(from, to, 1.0, cv::noArray(), 0.0, dot, cv::GEMM_2_T);
  std::vector<float> to_norm(static_cast<std::size_t>(to.rows));
  for (int j = 0; j < to.rows; ++j) to_norm[j] = static_cast<float>(to.row(j).dot(to.row(j)));
  std::vector<int> nearest(static_cast<std::size_t>(from.rows), -1);
  for (int i = 0; i < from.rows; ++i) {
    const float* row = dot.ptr<float>(i);
    float best = std::numeric_limits<float>::max();
    for (int j = 0; j < to.rows; ++j) {
      const float d = to_norm[j] - 2 * row[j];
      if (d < best) {
        best = d;
        nearest[i] = j;
      }
    }
  }
  return nearest;
}

}  // namespace

std::vector<cv::DMatch> MutualNearestNeighbours(const cv::Mat& a, const cv::Mat& b) {
  std::vector<cv::DMatch> matches;
  if (a.empty() || b.empty()) return matches;
  const cv::Mat fa = AsFloat(a), fb = AsFloat(b);
  const std::vector<int> ab = Nearest(fa, fb), ba = Nearest(fb, fa);
  for (int i = 0; i < fa.rows; ++i) {
    const int j = ab[i];
    if (j >= 0 && ba[j] == i)
      matches.emplace_back(i, j, static_cast<float>(cv::norm(fa.row(i), fb.row(j), cv::NORM_L2)));
  }
  return matches;
}

EpipolarCheck FundamentalInliers(const std::vector<cv::KeyPoint>& a,
                                 const std::vector<cv::KeyPoint>& b,
                                 const std::vector<cv::DMatch>& matches, double threshold_px) {
  EpipolarCheck check;
  check.matches = static_cast<int>(matches.size());
  if (check.matches < kMinFundamentalMatches) return check;
  std::vector<cv::Point2f> pa, pb;
  for (const auto& m : matches) {
    pa.push_back(a[m.queryIdx].pt);
    pb.push_back(b[m.trainIdx].pt);
  }
  std::vector<uchar> mask;
  cv::findFundamentalMat(pa, pb, cv::FM_RANSAC, threshold_px, kRansacConfidence, mask);
  check.inliers = mask.empty() ? 0 : cv::countNonZero(mask);
  return check;
}

EpipolarCheck EpipolarConsistent(const std::vector<cv::KeyPoint>& a,
                                 const std::vector<cv::KeyPoint>& b,
                                 const std::vector<cv::DMatch>& matches, const cv::Matx33d& F,
                                 double threshold_px) {
  const auto line_distance = [](const cv::Vec3d& line, const cv::Point2f& p) {
    return std::abs(line[0] * p.x + line[1] * p.y + line[2]) / std::hypot(line[0], line[1]);
  };
  EpipolarCheck check;
  check.matches = static_cast<int>(matches.size());
  for (const auto& m : matches) {
    const cv::Point2f p = a[m.queryIdx].pt, q = b[m.trainIdx].pt;
    const cv::Vec3d line_in_b = F * cv::Vec3d(p.x, p.y, 1.0),
                    line_in_a = F.t() * cv::Vec3d(q.x, q.y, 1.0);
    if (line_distance(line_in_b, q) < threshold_px && line_distance(line_in_a, p) < threshold_px)
      ++check.inliers;
  }
  return check;
}

EpipolarCheck HomographyConsistent(const std::vector<cv::KeyPoint>& a,
                                   const std::vector<cv::KeyPoint>& b,
                                   const std::vector<cv::DMatch>& matches, const cv::Matx33d& H,
                                   double threshold_px) {
  EpipolarCheck check;
  check.matches = static_cast<int>(matches.size());
  for (const auto& m : matches) {
    const cv::Point2f p = a[m.queryIdx].pt, q = b[m.trainIdx].pt;
    const cv::Vec3d mapped = H * cv::Vec3d(p.x, p.y, 1.0);
    const double dx = mapped[0] / mapped[2] - q.x, dy = mapped[1] / mapped[2] - q.y;
    if (dx * dx + dy * dy < threshold_px * threshold_px) ++check.inliers;
  }
  return check;
}

}  // namespace hgi::feature
