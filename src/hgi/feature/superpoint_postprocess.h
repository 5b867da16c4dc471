#pragma once
// SuperPoint post-processing on the network's raw outputs, independent of the inference
// backend (OpenCV dnn today, libtorch later): softmax over the 65 channels, dustbin dropped,
// depth-to-space to a full-resolution heatmap, confidence threshold, non-maximum suppression,
// border removal, top-K, then bilinear descriptor sampling with L2 normalisation.
// Reference: DeTone et al., "SuperPoint", CVPRW 2018, and Magic Leap's SuperPointFrontend.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/feature/geometric_features.h"

namespace hgi::feature {

/// Raw network outputs as 4-d float blobs: semi [1,65,H/8,W/8] (logits, channel 64 is the
/// dustbin) and desc [1,D,H/8,W/8] (not normalised).
struct SuperPointTensors {
  cv::Mat semi;
  cv::Mat desc;
};

struct SuperPointPostprocessSettings {
  double confidence_threshold = 0.015;  ///< HGI.SuperPoint.threshold (SuperPoint: 0.015)
  int nms_radius = 4;                   ///< HGI.SuperPoint.nmsRadius, px (SuperPoint: 4)
  int border = 4;                       ///< HGI.SuperPoint.border, px (SuperPoint: 4)
  int max_keypoints = 1000;             ///< HGI.SuperPoint.maxKeypoints, K (HGI paper: 1000)
};

/// Side of the square image cell behind one output position (the network downsamples by 8).
inline constexpr int kSuperPointCell = 8;
/// Channels of `semi`: 64 cell positions plus the "no keypoint" dustbin.
inline constexpr int kSuperPointSemiChannels = kSuperPointCell * kSuperPointCell + 1;

/// Side of the blank gray image a backend runs a model file on when it loads it (4 cells).
inline constexpr int kSuperPointProbeSide = 4 * kSuperPointCell;

/// The descriptor size D of a model's outputs on the probe image. Throws InputError naming
/// `path` unless semi is [1,65,4,4] and desc [1,D,4,4].
int SuperPointProbeDescriptorSize(const SuperPointTensors& probe, const std::string& path);

/// Softmax over the 65 channels, dustbin dropped, depth-to-space: an (8Hc)x(8Wc) CV_32F map
/// of keypoint probabilities.
cv::Mat SuperPointHeatmap(const cv::Mat& semi);

/// Keypoints of a heatmap: probability >= threshold, greedy NMS in descending confidence
/// (a kept point suppresses the (2r+1)x(2r+1) box around it), points within `border` of the
/// edge removed, the best max_keypoints kept (all when <= 0), sorted by confidence.
std::vector<cv::KeyPoint> SuperPointKeypoints(const cv::Mat& heatmap,
                                              const SuperPointPostprocessSettings& settings);

/// Descriptors at `keypoints` (network-input pixels): each cell's vector is L2-normalised,
/// sampled bilinearly with cell c centred on pixel 8c + 3.5, and L2-normalised again.
/// Returns CV_32F, one row per keypoint.
cv::Mat SampleSuperPointDescriptors(const cv::Mat& desc,
                                    const std::vector<cv::KeyPoint>& keypoints);

/// The whole chain; keypoints in network-input pixel coordinates.
GeometricFeatures PostprocessSuperPoint(const SuperPointTensors& tensors,
                                        const SuperPointPostprocessSettings& settings);

}  // namespace hgi::feature
