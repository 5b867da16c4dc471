#pragma once
// Descriptors for vocabulary training, from OpenCV until the project's extractors are wired
// in (src/hgi/feature/ is being written): one function per descriptor type, so swapping in
// the real extractor changes this file only.
//   orb:        cv::ORB with ORB-SLAM2's extractor settings (feature::OrbSettings defaults);
//               to become feature::OrbExtractor (issue 7).
//   salient:    SIFT descriptors as bytes (CV_8U x 128). A stand-in: like the salient
//               descriptor it is 16 blocks x 8 magnitude-weighted orientation bins, but SIFT
//               keypoints are not saliency-driven. To become the salient extractor.
//   superpoint: SIFT at the keypoint's scale and at twice it, concatenated and L2-normalised
//               (CV_32F x 256). Only shape-compatible: a vocabulary trained on it must not be
//               used with real SuperPoint descriptors. To become the SuperPoint runner; until
//               then train SuperPoint vocabularies from descriptor files.

#include <string>

#include <opencv2/core.hpp>

#include "hgi/bow/descriptor_traits.h"

namespace hgi::bow {

/// At most `max_features` descriptors of an 8-bit gray image, one row each.
cv::Mat ExtractTrainingDescriptors(DescriptorType type, const cv::Mat& gray, int max_features);

/// What ExtractTrainingDescriptors uses for `type`, for logs and vocabulary descriptions.
std::string TrainingExtractorName(DescriptorType type);

}  // namespace hgi::bow
