#include "hgi/sim/feature_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "hgi/sim/random.h"

namespace hgi::sim {

namespace {
constexpr int kMinMatchesForF = 8;
constexpr std::uint64_t kUnrelatedStream = 401;
constexpr int kUnrelatedTriesPerPair = 50;

std::vector<std::size_t> Spread(std::size_t count, std::size_t wanted) {
  std::vector<std::size_t> out;
  if (count == 0 || wanted == 0) return out;
  const std::size_t n = std::min(count, wanted);
  for (std::size_t k = 0; k < n; ++k) out.push_back(k * count / n);
  return out;
}

double Heading(const geometry::SE3& pose) {
  const Eigen::Vector3d z = pose.rotationMatrix().col(2);
  return std::atan2(z.x(), z.z());
}
double AngleBetween(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2 * M_PI);
  return d > M_PI ? 2 * M_PI - d : d;
}
}  // namespace

int CountOrbInliers(const cv::Mat& a, const cv::Mat& b, const FeatureCheckSettings& s) {
  const auto orb = cv::ORB::create(s.orb_features);
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  orb->detectAndCompute(a, cv::noArray(), ka, da);
  orb->detectAndCompute(b, cv::noArray(), kb, db);
  if (da.empty() || db.empty()) return 0;
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(da, db, knn, 2);
  std::vector<cv::Point2f> pa, pb;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= s.ratio * m[1].distance) continue;
    pa.push_back(ka[static_cast<std::size_t>(m[0].queryIdx)].pt);
    pb.push_back(kb[static_cast<std::size_t>(m[0].trainIdx)].pt);
  }
  if (pa.size() < kMinMatchesForF) return 0;
  cv::Mat mask;
  cv::setRNGSeed(static_cast<int>(s.seed));  // RANSAC draws from OpenCV's global generator
  const cv::Mat F =
      cv::findFundamentalMat(pa, pb, cv::FM_RANSAC, s.ransac_threshold, s.ransac_confidence, mask);
  if (F.empty()) return 0;
  return cv::countNonZero(mask);
}

std::vector<FramePair> ConsecutivePairs(const io::Trajectory& t, const FeatureCheckSettings& s) {
  std::vector<FramePair> out;
  if (t.size() < 2) return out;
  for (std::size_t i : Spread(t.size() - 1, s.pairs)) out.push_back({i, i + 1});
  return out;
}

std::vector<FramePair> RevisitPairs(const io::Trajectory& t, const FeatureCheckSettings& s) {
  // For every frame, the nearest earlier frame beyond the gap that looks the same way.
  std::vector<FramePair> all;
  const auto gap = static_cast<std::size_t>(s.revisit_min_gap);
  for (std::size_t i = gap + 1; i < t.size(); ++i) {
    double best = s.revisit_distance;
    std::size_t best_j = i;
    for (std::size_t j = 0; j + gap < i; ++j) {
      const double d = (t.poses[i].pose.translation() - t.poses[j].pose.translation()).norm();
      if (d < best &&
          AngleBetween(Heading(t.poses[i].pose), Heading(t.poses[j].pose)) < s.max_heading_change) {
        best = d;
        best_j = j;
      }
    }
    if (best_j != i) all.push_back({best_j, i});
  }
  std::vector<FramePair> out;
  for (std::size_t k : Spread(all.size(), s.pairs)) out.push_back(all[k]);
  return out;
}

std::vector<FramePair> UnrelatedPairs(const io::Trajectory& t, const FeatureCheckSettings& s) {
  std::vector<FramePair> out;
  if (t.size() < 2) return out;
  Rng rng(DeriveSeed(s.seed, kUnrelatedStream));
  const int last = static_cast<int>(t.size()) - 1;
  for (std::size_t k = 0; k < s.pairs; ++k) {
    for (int attempt = 0; attempt < kUnrelatedTriesPerPair; ++attempt) {
      const auto a = static_cast<std::size_t>(rng.integer(0, last));
      const auto b = static_cast<std::size_t>(rng.integer(0, last));
      const double d = (t.poses[a].pose.translation() - t.poses[b].pose.translation()).norm();
      if (d > s.unrelated_distance) {
        out.push_back({std::min(a, b), std::max(a, b)});
        break;
      }
    }
  }
  return out;
}

InlierStats Summarise(std::vector<int> counts) {
  InlierStats s;
  s.pairs = counts.size();
  if (counts.empty()) return s;
  std::sort(counts.begin(), counts.end());
  const std::size_t n = counts.size();
  s.median = n % 2 ? counts[n / 2] : 0.5 * (counts[n / 2 - 1] + counts[n / 2]);
  s.mean = std::accumulate(counts.begin(), counts.end(), 0.0) / static_cast<double>(n);
  s.min = counts.front();
  s.max = counts.back();
  return s;
}

std::string Describe(const InlierStats& s) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "%zu pairs, median %.0f, mean %.1f, min %.0f, max %.0f", s.pairs,
                s.median, s.mean, s.min, s.max);
  return buf;
}

}  // namespace hgi::sim
