#pragma once
// Salient keypoints of the HGI paper: 8x8 patches are drawn with probability proportional to
// the mean gradient magnitude of the saliency heatmap inside them (patches where saliency
// changes, i.e. the outlines of salient things), and inside a drawn patch one pixel is picked
// by SDSO's (DSO's) gradient-based selection over three subdivisions (8 -> 4 -> 2 -> 1).

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

namespace hgi::feature {

struct SalientKeypointSettings {
  int max_keypoints = 1000;  ///< HGI.Salient.maxKeypoints (HGI paper: 1000)
  int patch_size = 8;        ///< HGI.Salient.patchSize, px (HGI paper: 8x8 patches)
  int subdivisions = 3;      ///< HGI.Salient.subdivisions (HGI paper: 8 -> 4 -> 2 -> 1)
  /// HGI.Salient.thresholdBlock, px: the pixel-level gradient threshold is the median gradient
  /// of this block plus an offset (DSO: 32x32 blocks, smoothed over their 3x3 neighbours).
  int threshold_block = 32;
  double threshold_offset = 7;  ///< HGI.Salient.thresholdOffset (DSO: setting_minGradHistAdd 7)
  double level_factor = 0.75;   ///< HGI.Salient.levelFactor per coarser level (DSO: 0.75)
  /// HGI.Salient.border, px: keypoints keep this far from the edge so that every one gets a
  /// descriptor (Algorithm 1 skips regions that leave the image: half its 16 px region).
  int border = 8;
  std::uint64_t seed = 1;  ///< HGI.Salient.seed: patch draws are reproducible per frame
};

struct SalientKeypoints {
  std::vector<cv::KeyPoint> keypoints;  ///< octave = subdivision level the pixel passed at
  cv::Mat patch_weights;                ///< CV_64F grid, mean |grad S| per patch
  int patches_drawn = 0;
  int patches_without_keypoint = 0;  ///< drawn patches where no level passed its threshold
};

/// Mean of `magnitude` (CV_32F) over each patch_size x patch_size tile (partial tiles at the
/// right and bottom edges are dropped): a CV_64F grid.
cv::Mat PatchMeans(const cv::Mat& magnitude, int patch_size);

/// Indices of the positive weights in the order of successive draws without replacement with
/// probability w_i / (sum of the weights not yet drawn) (Efraimidis-Spirakis exponential keys).
std::vector<int> WeightedDrawOrder(const std::vector<double>& weights, std::mt19937_64& rng);

/// Gradient magnitude used for pixel selection: central differences / 2, as DSO computes it.
cv::Mat SelectionGradient(const cv::Mat& gray);

/// Pixel-level thresholds, one per threshold block: median gradient + offset, averaged over
/// the 3x3 neighbouring blocks (DSO's makeHists). CV_32F grid.
cv::Mat SelectionThresholds(const cv::Mat& gradient, const SalientKeypointSettings& settings);

/// The pixel picked inside `patch`, or nullopt. Level l uses cells of 2^l px whose mean
/// gradient must exceed threshold * level_factor^l; from level 0 up, the best passing cell
/// wins and its highest-gradient pixel is returned. Pixels within the border are ignored.
struct PixelChoice {
  cv::Point pixel;
  int level = 0;
};
std::optional<PixelChoice> SelectPixelInPatch(const cv::Mat& gradient, cv::Rect patch,
                                              double threshold,
                                              const SalientKeypointSettings& settings);

/// Salient keypoints of a gray image given its saliency heatmap (CV_32F, same size, [0,1]).
SalientKeypoints DetectSalientKeypoints(const cv::Mat& gray, const cv::Mat& saliency,
                                        const SalientKeypointSettings& settings);

}  // namespace hgi::feature
