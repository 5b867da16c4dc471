#pragma once
// Textured synthetic scenes, so that vocabularies can be trained and retrieval tested without
// any downloaded image: random filled shapes (corners and blobs for ORB and SIFT) over blurred
// noise, and revisits of a scene under a small homography, a brightness change and noise.
// Stand-ins until the rendered city (`hgi_slam sim`) supplies training sequences.

#include <cstdint>

#include <opencv2/core.hpp>

namespace hgi::bow {

/// Seeds of scenes for training default vocabularies start here, far from the small seeds
/// tests and evaluations use for places.
inline constexpr std::uint64_t kSyntheticTrainingSeed = 1'000'000;

/// An 8-bit gray scene; the same seed gives the same image.
cv::Mat SyntheticScene(std::uint64_t seed, cv::Size size = {640, 480});

/// How much a revisit may differ from the scene; each value is drawn uniformly within +-max
/// (scale within [1/max_scale, max_scale], gain within [1 - max_gain_change, 1 + ...]).
struct RevisitChange {
  double max_rotation_deg = 4.0;
  double max_scale = 1.06;
  double max_shift_px = 20.0;
  double max_perspective = 2e-5;  ///< per px: a few px of keystone across the image
  double max_gain_change = 0.15;
  double max_offset = 15.0;  ///< gray levels
  double noise_sigma = 4.0;  ///< gray levels
  double blur_sigma = 0.0;   ///< px; 0: no blur
  /// A harder preset: larger viewpoint change, blur and noise.
  static RevisitChange Hard();
};

/// The scene seen again under a random homography, brightness change, blur and noise.
cv::Mat SyntheticRevisit(const cv::Mat& scene, std::uint64_t seed,
                         const RevisitChange& change = {});

}  // namespace hgi::bow
