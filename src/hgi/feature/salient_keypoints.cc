#include "hgi/feature/salient_keypoints.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

namespace hgi::feature {

namespace {

// Sobel's 3x3 kernels sum to 8 times the derivative.
constexpr double kSobelScale = 1.0 / 8.0;

bool Allowed(int x, int y, cv::Size image, int border) {
  return x >= border && y >= border && x + border <= image.width && y + border <= image.height;
}

// Median of a CV_32F region.
float Median(const cv::Mat& region) {
  std::vector<float> values;
  values.reserve(region.total());
  for (int y = 0; y < region.rows; ++y) {
    const float* row = region.ptr<float>(y);
    values.insert(values.end(), row, row + region.cols);
  }
  auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

cv::Mat PatchMeans(const cv::Mat& magnitude, int patch_size) {
  CV_Assert(magnitude.type() == CV_32F && patch_size > 0);
  const int rows = magnitude.rows / patch_size, cols = magnitude.cols / patch_size;
  cv::Mat means(rows, cols, CV_64F);
  const double area = static_cast<double>(patch_size) * patch_size;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      means.at<double>(r, c) =
          cv::sum(magnitude(cv::Rect(c * patch_size, r * patch_size, patch_size, patch_size)))[0] /
          area;
  return means;
}

std::vector<int> WeightedDrawOrder(const std::vector<double>& weights, std::mt19937_64& rng) {
  // The i-th key is Exp(w_i)-distributed; the smallest key is index i with probability
  // w_i / sum(w), and sorting all keys gives successive draws without replacement.
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::pair<double, int>> keys;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const double u =
        uniform(rng);  // drawn for every index, so one weight's change moves no other key
    if (weights[i] > 0) keys.emplace_back(-std::log1p(-u) / weights[i], static_cast<int>(i));
  }
  std::sort(keys.begin(), keys.end());
  std::vector<int> order;
  order.reserve(keys.size());
  for (const auto& key : keys) order.push_back(key.second);
  return order;
}

cv::Mat SelectionGradient(const cv::Mat& gray) {
  CV_Assert(gray.type() == CV_8U);
  const cv::Mat kernel = (cv::Mat_<float>(1, 3) << -0.5f, 0.f, 0.5f);
  cv::Mat dx, dy, magnitude;
  cv::filter2D(gray, dx, CV_32F, kernel, {-1, -1}, 0, cv::BORDER_REPLICATE);
  cv::filter2D(gray, dy, CV_32F, kernel.t(), {-1, -1}, 0, cv::BORDER_REPLICATE);
  cv::magnitude(dx, dy, magnitude);
  return magnitude;
}

cv::Mat SelectionThresholds(const cv::Mat& gradient, const SalientKeypointSettings& s) {
  const int block = s.threshold_block;
  const int rows = (gradient.rows + block - 1) / block, cols = (gradient.cols + block - 1) / block;
  cv::Mat raw(rows, cols, CV_32F);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const cv::Rect cell =
          cv::Rect(c * block, r * block, block, block) & cv::Rect({}, gradient.size());
      raw.at<float>(r, c) = Median(gradient(cell)) + static_cast<float>(s.threshold_offset);
    }
  cv::Mat smoothed(rows, cols, CV_32F);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const cv::Rect neighbours = cv::Rect(c - 1, r - 1, 3, 3) & cv::Rect(0, 0, cols, rows);
      smoothed.at<float>(r, c) = static_cast<float>(cv::mean(raw(neighbours))[0]);
    }
  return smoothed;
}

std::optional<PixelChoice> SelectPixelInPatch(const cv::Mat& gradient, cv::Rect patch,
                                              double threshold, const SalientKeypointSettings& s) {
  const cv::Size image = gradient.size();
  double level_threshold = threshold;
  for (int level = 0; level <= s.subdivisions; ++level, level_threshold *= s.level_factor) {
    const int cell = 1 << level;
    double best_mean = level_threshold;
    std::optional<cv::Point> best_pixel;
    for (int cy = patch.y; cy < patch.y + patch.height; cy += cell) {
      for (int cx = patch.x; cx < patch.x + patch.width; cx += cell) {
        double sum = 0;
        int count = 0;
        float top = -1;
        cv::Point top_pixel;
        for (int y = cy; y < std::min(cy + cell, patch.y + patch.height); ++y) {
          for (int x = cx; x < std::min(cx + cell, patch.x + patch.width); ++x) {
            if (!Allowed(x, y, image, s.border)) continue;
            const float g = gradient.at<float>(y, x);
            sum += g;
            ++count;
            if (g > top) {
              top = g;
              top_pixel = {x, y};
            }
          }
        }
        if (count == 0) continue;
        const double mean = sum / count;
        if (mean > best_mean) {
          best_mean = mean;
          best_pixel = top_pixel;
        }
      }
    }
    if (best_pixel) return PixelChoice{*best_pixel, level};
  }
  return std::nullopt;
}

SalientKeypoints DetectSalientKeypoints(const cv::Mat& gray, const cv::Mat& saliency,
                                        const SalientKeypointSettings& s) {
  CV_Assert(gray.type() == CV_8U && saliency.type() == CV_32F && saliency.size() == gray.size());
  SalientKeypoints out;
  cv::Mat sx, sy, saliency_gradient;
  cv::Sobel(saliency, sx, CV_32F, 1, 0, 3, kSobelScale, 0, cv::BORDER_REPLICATE);
  cv::Sobel(saliency, sy, CV_32F, 0, 1, 3, kSobelScale, 0, cv::BORDER_REPLICATE);
  cv::magnitude(sx, sy, saliency_gradient);
  out.patch_weights = PatchMeans(saliency_gradient, s.patch_size);

  // Patches with no pixel a descriptor fits around can never give a keypoint.
  std::vector<double> weights(out.patch_weights.total(), 0.0);
  for (int r = 0; r < out.patch_weights.rows; ++r)
    for (int c = 0; c < out.patch_weights.cols; ++c) {
      const cv::Point last((c + 1) * s.patch_size - 1, (r + 1) * s.patch_size - 1);
      const cv::Point first(c * s.patch_size, r * s.patch_size);
      const bool reachable = last.x >= s.border && last.y >= s.border &&
                             first.x + s.border <= gray.cols && first.y + s.border <= gray.rows;
      if (!reachable) out.patch_weights.at<double>(r, c) = 0;
      weights[static_cast<std::size_t>(r * out.patch_weights.cols + c)] =
          out.patch_weights.at<double>(r, c);
    }

  const cv::Mat gradient = SelectionGradient(gray);
  const cv::Mat thresholds = SelectionThresholds(gradient, s);
  std::mt19937_64 rng(s.seed);
  for (int index : WeightedDrawOrder(weights, rng)) {
    if (static_cast<int>(out.keypoints.size()) >= s.max_keypoints) break;
    const int r = index / out.patch_weights.cols, c = index % out.patch_weights.cols;
    const cv::Rect patch(c * s.patch_size, r * s.patch_size, s.patch_size, s.patch_size);
    const cv::Point centre = (patch.tl() + patch.br()) / 2;
    const double threshold =
        thresholds.at<float>(centre.y / s.threshold_block, centre.x / s.threshold_block);
    ++out.patches_drawn;
    const auto choice = SelectPixelInPatch(gradient, patch, threshold, s);
    if (!choice) {
      ++out.patches_without_keypoint;
      continue;
    }
    cv::KeyPoint kp(cv::Point2f(choice->pixel), static_cast<float>(s.patch_size));
    kp.response = gradient.at<float>(choice->pixel);
    kp.octave = choice->level;
    out.keypoints.push_back(kp);
  }
  return out;
}

}  // namespace hgi::feature
