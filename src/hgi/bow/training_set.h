#pragma once
// Gathers the descriptors a vocabulary is trained on from what a user points at: image files,
// sequence folders or videos (any layout io::OpenFrameSource reads), folders of descriptor
// files, or descriptor files (descriptor_files.h), plus optionally generated synthetic scenes
// (synthetic_scenes.h). Images go through the training extractor
// of the type (training_features.h); descriptor files are used as they are.
//
// Memory stays bounded: at most max_images images (evenly spaced over all inputs), at most
// features_per_image descriptors each, and when that could exceed max_descriptors, each image
// keeps a random subset of max_descriptors / images descriptors.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/bow/descriptor_traits.h"
#include "hgi/feature/hgi_features.h"

namespace hgi::bow {

/// Default descriptor budget per type (orb 4M = 128 MB, superpoint 500k = 512 MB, salient
/// 1M = 128 MB, sift 1M = 512 MB): what k-means on a 2-core machine clusters in minutes
/// (docs/BENCHMARKS.md, "Bag of words").
std::size_t DefaultMaxDescriptors(DescriptorType type);

struct TrainingSetOptions {
  DescriptorType type = DescriptorType::kBinary256;
  std::size_t max_images = 0;       ///< 0: every image found
  int features_per_image = 0;       ///< 0: DefaultFeaturesPerImage(type)
  std::size_t max_descriptors = 0;  ///< 0: DefaultMaxDescriptors(type)
  std::uint64_t seed = 1;           ///< for the descriptor subsampling
  /// Synthetic scenes added to the inputs, seeds kSyntheticTrainingSeed onwards.
  std::size_t synthetic_scenes = 0;
  feature::ModelOptions models;  ///< where the SuperPoint and saliency models are
  int superpoint_width = -1;     ///< SuperPoint working width; -1: the feature settings' default
};

struct TrainingSet {
  std::vector<cv::Mat> images;            ///< descriptors of each training image
  std::size_t images_found = 0;           ///< before max_images
  std::size_t descriptors_extracted = 0;  ///< before subsampling
  std::size_t descriptors_kept = 0;
  std::string source;  ///< the extractor, or "descriptor files"
};

/// Called after each image with (done, total).
using CollectProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Throws InputError for missing, unreadable or mistyped inputs (naming the file).
TrainingSet CollectTrainingSet(const std::vector<std::string>& inputs,
                               const TrainingSetOptions& options,
                               const CollectProgress& progress = {});

}  // namespace hgi::bow
