#pragma once
// Pictures of what the HGI features pick, for people: keypoints of each kind drawn on the
// image, and the saliency heatmap blended over it. Each picture carries a one-line legend.

#include <opencv2/core.hpp>

#include "hgi/feature/hgi_features.h"

namespace hgi::feature {

/// Geometric features of an HGI frame on the centre image: merged features from the centre
/// (green), merged features seen only in a neighbour frame (blue), centre keypoints the triple
/// merge dropped (yellow) and keypoints the diversity filter discarded (red).
cv::Mat DrawGeometricOverlay(const cv::Mat& gray, const HgiFrame& frame);

/// Salient keypoints with a descriptor (magenta) over the dimmed image.
cv::Mat DrawSalientOverlay(const cv::Mat& gray, const SalientFeatures& salient);

/// The saliency heatmap in a colour map, blended with the image.
cv::Mat DrawSaliencyOverlay(const cv::Mat& gray, const cv::Mat& saliency);

}  // namespace hgi::feature
