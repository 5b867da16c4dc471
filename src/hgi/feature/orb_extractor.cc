#include "hgi/feature/orb_extractor.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <list>

#include <opencv2/imgproc.hpp>

#include "hgi/feature/orb_subpixel.h"

namespace hgi::feature {

namespace {

// A quadtree node: its bounds and the corners inside.
struct QuadNode {
  cv::Point2f tl, br;
  std::vector<cv::KeyPoint> keys;
  bool splittable() const {
    return keys.size() > 1 && (br.x - tl.x) > 1.0f && (br.y - tl.y) > 1.0f;
  }
  void split(QuadNode children[4]) const {
    const float mx = 0.5f * (tl.x + br.x), my = 0.5f * (tl.y + br.y);
    children[0] = {tl, {mx, my}, {}};
    children[1] = {{mx, tl.y}, {br.x, my}, {}};
    children[2] = {{tl.x, my}, {mx, br.y}, {}};
    children[3] = {{mx, my}, br, {}};
    for (const auto& k : keys) {
      const int i = (k.pt.x < mx ? 0 : 1) + (k.pt.y < my ? 0 : 2);
      children[i].keys.push_back(k);
    }
  }
};

}  // namespace

std::vector<cv::KeyPoint> DistributeQuadtree(const std::vector<cv::KeyPoint>& corners,
                                             const cv::Rect2f& region, int count) {
  if (corners.empty() || count <= 0) return {};
  // Start with square-ish root nodes along the wider side, as ORB-SLAM does.
  const int roots =
      std::max(1, static_cast<int>(std::lround(region.width / std::max(1.0f, region.height))));
  const float root_w = region.width / static_cast<float>(roots);
  std::list<QuadNode> nodes;
  for (int i = 0; i < roots; ++i)
    nodes.push_back({{region.x + root_w * static_cast<float>(i), region.y},
                     {region.x + root_w * static_cast<float>(i + 1), region.y + region.height},
                     {}});
  for (const auto& k : corners) {
    const int i = std::clamp(static_cast<int>((k.pt.x - region.x) / root_w), 0, roots - 1);
    std::next(nodes.begin(), i)->keys.push_back(k);
  }
  nodes.remove_if([](const QuadNode& n) { return n.keys.empty(); });

  const auto target = static_cast<std::size_t>(count);
  bool changed = true;
  while (nodes.size() < target && changed) {
    changed = false;
    // Split the most populated nodes first so that the last round stops closest to the target.
    std::vector<std::list<QuadNode>::iterator> order;
    for (auto it = nodes.begin(); it != nodes.end(); ++it)
      if (it->splittable()) order.push_back(it);
    std::stable_sort(order.begin(), order.end(),
                     [](auto a, auto b) { return a->keys.size() > b->keys.size(); });
    for (auto it : order) {
      if (nodes.size() >= target) break;
      QuadNode children[4];
      it->split(children);
      for (auto& c : children)
        if (!c.keys.empty()) nodes.push_back(std::move(c));
      nodes.erase(it);
      changed = true;
    }
  }
  std::vector<cv::KeyPoint> kept;
  kept.reserve(nodes.size());
  for (const auto& n : nodes)
    kept.push_back(*std::max_element(
        n.keys.begin(), n.keys.end(),
        [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response < b.response; }));
  if (kept.size() > target) {
    std::nth_element(
        kept.begin(), kept.begin() + static_cast<long>(target), kept.end(),
        [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
    kept.resize(target);
  }
  return kept;
}

float IntensityCentroidAngle(const cv::Mat& image, cv::Point2f pt, const std::vector<int>& umax) {
  const int half = static_cast<int>(umax.size()) - 1;
  const int cx = cvRound(pt.x), cy = cvRound(pt.y);
  const uchar* center = image.ptr<uchar>(cy) + cx;
  const auto step = static_cast<int>(image.step1());
  int m01 = 0, m10 = 0;
  for (int u = -half; u <= half; ++u) m10 += u * center[u];
  for (int v = 1; v <= half; ++v) {
    int v_sum = 0;
    const int d = umax[static_cast<std::size_t>(v)];
    for (int u = -d; u <= d; ++u) {
      const int below = center[u + v * step], above = center[u - v * step];
      v_sum += below - above;
      m10 += u * (below + above);
    }
    m01 += v * v_sum;
  }
  float angle = cv::fastAtan2(static_cast<float>(m01), static_cast<float>(m10));
  if (angle >= 360.f) angle -= 360.f;
  return angle;
}

cv::Point2f LevelToImage(cv::Point2f p, cv::Size image, cv::Size level) {
  const float sx = static_cast<float>(image.width) / static_cast<float>(level.width);
  const float sy = static_cast<float>(image.height) / static_cast<float>(level.height);
  return {(p.x + 0.5f) * sx - 0.5f, (p.y + 0.5f) * sy - 0.5f};
}

int HammingDistance(const uchar* a, const uchar* b) {
  int d = 0;
  for (int i = 0; i < 32; i += 8) {
    uint64_t x, y;
    std::memcpy(&x, a + i, 8);
    std::memcpy(&y, b + i, 8);
    d += __builtin_popcountll(x ^ y);
  }
  return d;
}

OrbExtractor::OrbExtractor(const OrbSettings& settings) : settings_(settings) {
  const int levels = settings_.num_levels;
  scale_factors_.resize(static_cast<std::size_t>(levels));
  level_sigma2_.resize(static_cast<std::size_t>(levels));
  for (int i = 0; i < levels; ++i) {
    scale_factors_[static_cast<std::size_t>(i)] = std::pow(settings_.scale_factor, i);
    level_sigma2_[static_cast<std::size_t>(i)] =
        scale_factors_[static_cast<std::size_t>(i)] * scale_factors_[static_cast<std::size_t>(i)];
  }
  // Features per level as a geometric series with ratio 1/scale, the remainder to the top.
  const double r = 1.0 / settings_.scale_factor;
  double per_level = settings_.num_features * (1 - r) / (1 - std::pow(r, levels));
  int assigned = 0;
  features_per_level_.resize(static_cast<std::size_t>(levels));
  for (int i = 0; i < levels - 1; ++i) {
    features_per_level_[static_cast<std::size_t>(i)] = static_cast<int>(std::lround(per_level));
    assigned += features_per_level_[static_cast<std::size_t>(i)];
    per_level *= r;
  }
  features_per_level_.back() = std::max(settings_.num_features - assigned, 0);

  // Circular patch: for each row v the half-width umax[v], symmetric in u and v.
  umax_.resize(kHalfPatchSize + 1);
  const int vmax = static_cast<int>(std::floor(kHalfPatchSize * std::sqrt(2.0) / 2 + 1));
  const int vmin = static_cast<int>(std::ceil(kHalfPatchSize * std::sqrt(2.0) / 2));
  const double hp2 = kHalfPatchSize * kHalfPatchSize;
  for (int v = 0; v <= vmax; ++v)
    umax_[static_cast<std::size_t>(v)] = static_cast<int>(std::lround(std::sqrt(hp2 - v * v)));
  for (int v = kHalfPatchSize, v0 = 0; v >= vmin; --v) {
    while (umax_[static_cast<std::size_t>(v0)] == umax_[static_cast<std::size_t>(v0 + 1)]) ++v0;
    umax_[static_cast<std::size_t>(v)] = v0;
    ++v0;
  }
  descriptor_ = cv::ORB::create(settings_.num_features, static_cast<float>(settings_.scale_factor),
                                levels, kEdgeThreshold, 0, 2, cv::ORB::HARRIS_SCORE, kPatchSize,
                                settings_.initial_fast_threshold);
}

std::vector<cv::Mat> OrbExtractor::buildPyramid(const cv::Mat& gray) const {
  std::vector<cv::Mat> pyramid(static_cast<std::size_t>(settings_.num_levels));
  pyramid[0] = gray;
  for (std::size_t i = 1; i < pyramid.size(); ++i) {
    const cv::Size sz(static_cast<int>(std::lround(gray.cols / scale_factors_[i])),
                      static_cast<int>(std::lround(gray.rows / scale_factors_[i])));
    cv::resize(pyramid[i - 1], pyramid[i], sz, 0, 0, cv::INTER_LINEAR);
  }
  return pyramid;
}

std::vector<cv::KeyPoint> OrbExtractor::detectLevel(const cv::Mat& img, int level) const {
  const int min_x = kEdgeThreshold, min_y = kEdgeThreshold;
  const int max_x = img.cols - kEdgeThreshold, max_y = img.rows - kEdgeThreshold;
  const int width = max_x - min_x, height = max_y - min_y;
  if (width <= 0 || height <= 0) return {};
  const int cols = std::max(1, width / kCellSize), rows = std::max(1, height / kCellSize);
  const int cell_w = static_cast<int>(std::ceil(static_cast<double>(width) / cols));
  const int cell_h = static_cast<int>(std::ceil(static_cast<double>(height) / rows));
  // FAST needs a 3-pixel ring around each tested pixel, so the searched areas reach that far
  // beyond the detection area.
  constexpr int kFastRadius = 3;
  // One pass over the whole level at the initial threshold: cv::FAST's vectorised loop works
  // on rows far wider than a cell, and a corner's score and its non-maximum suppression at a
  // threshold do not depend on where the search area ends, so this finds ORB-SLAM's per-cell
  // corners (up to the suppression across cell borders) at a third of the cost on enlarged
  // frames. Cells left empty are searched again at the minimum threshold, as ORB-SLAM does.
  std::vector<cv::KeyPoint> corners;
  cv::FAST(img(cv::Range(min_y - kFastRadius, max_y + kFastRadius),
               cv::Range(min_x - kFastRadius, max_x + kFastRadius)),
           corners, settings_.initial_fast_threshold, true);
  std::vector<char> cell_has_corner(static_cast<std::size_t>(rows * cols), 0);
  for (auto& k : corners) {
    k.pt.x += static_cast<float>(min_x - kFastRadius);
    k.pt.y += static_cast<float>(min_y - kFastRadius);
    const int c = std::min(static_cast<int>(k.pt.x - static_cast<float>(min_x)) / cell_w, cols - 1);
    const int r = std::min(static_cast<int>(k.pt.y - static_cast<float>(min_y)) / cell_h, rows - 1);
    cell_has_corner[static_cast<std::size_t>(r * cols + c)] = 1;
  }
  std::vector<cv::KeyPoint> cell_corners;
  for (int r = 0; r < rows; ++r) {
    const int y0 = min_y + r * cell_h - kFastRadius;
    if (y0 >= max_y - kFastRadius) continue;
    const int y1 = std::min(min_y + (r + 1) * cell_h + kFastRadius, max_y + kFastRadius);
    for (int c = 0; c < cols; ++c) {
      if (cell_has_corner[static_cast<std::size_t>(r * cols + c)]) continue;
      const int x0 = min_x + c * cell_w - kFastRadius;
      if (x0 >= max_x - kFastRadius) continue;
      const int x1 = std::min(min_x + (c + 1) * cell_w + kFastRadius, max_x + kFastRadius);
      cell_corners.clear();
      cv::FAST(img(cv::Range(y0, y1), cv::Range(x0, x1)), cell_corners,
               settings_.min_fast_threshold, true);
      for (auto& k : cell_corners) {
        k.pt.x += static_cast<float>(x0);
        k.pt.y += static_cast<float>(y0);
        if (k.pt.x >= min_x && k.pt.x < max_x && k.pt.y >= min_y && k.pt.y < max_y)
          corners.push_back(k);
      }
    }
  }
  auto kept = DistributeQuadtree(corners,
                                 cv::Rect2f(static_cast<float>(min_x), static_cast<float>(min_y),
                                            static_cast<float>(width), static_cast<float>(height)),
                                 features_per_level_[static_cast<std::size_t>(level)]);
  const float scaled_patch =
      static_cast<float>(kPatchSize * scale_factors_[static_cast<std::size_t>(level)]);
  for (auto& k : kept) {
    k.octave = level;
    k.size = scaled_patch;
    k.angle = IntensityCentroidAngle(img, k.pt, umax_);
  }
  return kept;
}

OrbFeatures OrbExtractor::extract(const cv::Mat& gray) const {
  CV_Assert(gray.type() == CV_8U);
  const auto pyramid = buildPyramid(gray);
  OrbFeatures out;
  for (int level = 0; level < settings_.num_levels; ++level) {
    auto keys = detectLevel(pyramid[static_cast<std::size_t>(level)], level);
    const float s = static_cast<float>(scale_factors_[static_cast<std::size_t>(level)]);
    for (auto& k : keys) {
      k.pt *= s;
      out.keypoints.push_back(k);
    }
  }
  if (out.keypoints.empty()) {
    out.descriptors = cv::Mat(0, 32, CV_8U);
    return out;
  }
  // OpenCV's ORB computes the rotated BRIEF bits on its own smoothed pyramid; it drops
  // keypoints closer than kEdgeThreshold to the level-0 border, which detectLevel never makes.
  const std::size_t before = out.keypoints.size();
  descriptor_->compute(gray, out.keypoints, out.descriptors);
  CV_Assert(out.keypoints.size() == before);
  // Level-0 positions: cv::resize maps pixel x of a level of width W_l to (x + 0.5) W_0 / W_l - 0.5
  // at level 0 (pixel centres, and the rounded level size rather than the nominal scale).
  // Scaling by the nominal factor alone, as the descriptor computation above needs, misplaces
  // keypoints of higher levels by up to a pixel, which biases depths of points seen at several
  // levels (a camera moving forward sees them at rising levels).
  // The sub-pixel refinement moves only the position used by tracking and BA; orientation and
  // descriptor stay those of the whole-pixel corner.
  for (auto& k : out.keypoints) {
    const auto level = static_cast<std::size_t>(k.octave);
    const auto nominal = static_cast<float>(scale_factors_[level]);
    cv::Point2f at_level = k.pt / nominal;
    if (settings_.sub_pixel.score != SubPixelScore::kNone)
      at_level = RefineCorner(pyramid[level], cvRound(at_level.x), cvRound(at_level.y),
                              settings_.sub_pixel);
    k.pt = LevelToImage(at_level, gray.size(), pyramid[level].size());
  }
  if (settings_.position_noise > 0) {
    // Diagnostic: zero-mean noise of the given level-0 sigma, scaled with the level.
    std::lock_guard lock(noise_.mutex);
    for (auto& k : out.keypoints) {
      const double sigma =
          settings_.position_noise * scale_factors_[static_cast<std::size_t>(k.octave)];
      // Kept inside the image: the frame's feature grid needs it.
      k.pt.x = std::clamp(k.pt.x + static_cast<float>(noise_.rng.gaussian(sigma)), 0.f,
                          static_cast<float>(gray.cols - 1));
      k.pt.y = std::clamp(k.pt.y + static_cast<float>(noise_.rng.gaussian(sigma)), 0.f,
                          static_cast<float>(gray.rows - 1));
    }
  }
  return out;
}

}  // namespace hgi::feature
