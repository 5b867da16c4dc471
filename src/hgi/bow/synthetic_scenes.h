#pragma once
// Textured synthetic scenes, so that a vocabulary can be trained without any image at all
// (`vocab train --synthetic N`): random filled shapes (corners and blobs for the extractors)
// over blurred noise. The rendered city (`hgi_slam sim`) gives more realistic training images.

#include <cstdint>

#include <opencv2/core.hpp>

namespace hgi::bow {

/// Seeds of scenes for training default vocabularies start here, far from the small seeds
/// tests and evaluations use for places.
inline constexpr std::uint64_t kSyntheticTrainingSeed = 1'000'000;

/// An 8-bit gray scene; the same seed gives the same image.
cv::Mat SyntheticScene(std::uint64_t seed, cv::Size size = {640, 480});

}  // namespace hgi::bow
