#pragma once
// Procedural textures drawn by the project itself, deterministic from a seed: facades with
// windows, bricks, shop signs with text and posters; side walls; asphalt with markings;
// paving; vehicles; sign plates. Every facade is unique so that different streets do not
// look alike, and all of them carry the corners and fine texture keypoint detectors need.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/sim/random.h"

namespace hgi::sim {

struct TextureSettings {
  double facade_texels_per_metre = 24.0;  ///< facade texture density before rounding to 2^n
  int facade_min_size = 128;              ///< smallest facade texture side, texels
  int facade_max_size = 1024;             ///< largest facade texture side, texels
  double floor_height_min = 2.8;          ///< upper floors, metres
  double floor_height_max = 3.6;
  double ground_floor_min = 3.6;  ///< shop floor, metres
  double ground_floor_max = 4.6;
  double plinth_height = 0.5;        ///< dark stone band at the foot of every facade, m
  double shop_probability = 0.6;     ///< ground floor is a row of shops with signs
  double poster_probability = 0.35;  ///< a poster panel between ground-floor openings
  double grain_amplitude = 14.0;     ///< fine texel noise on walls, gray levels peak
  int road_width_texels = 256;       ///< across the road band
  int road_length_texels = 2048;     ///< along the road, one texture period
  int sidewalk_texels = 256;         ///< sidewalk texture side
  int car_texels = 256;              ///< car texture atlas side
  int sign_texels = 128;             ///< street sign plate texture side
  std::vector<cv::Mat> photos;       ///< optional extra posters (gray), from --photos
};

/// Size of the facade in metres and what lies below road level.
struct FacadeSpec {
  double width_m = 12;
  double height_m = 15;  ///< from the plinth's foot to the roof line
};

/// A facade texture (CV_8UC1, power-of-two sides) covering the whole facade quad.
cv::Mat MakeFacadeTexture(const FacadeSpec& spec, const TextureSettings& settings,
                          std::uint64_t seed);
/// A side wall: plaster or brick with a few small windows, tiled every `period_m` metres.
cv::Mat MakeSideWallTexture(const TextureSettings& settings, std::uint64_t seed);
/// Asphalt over the full road band: edge lines, parking lane lines, dashed centre line,
/// patches and cracks. u runs across the band, v along it.
cv::Mat MakeRoadTexture(const TextureSettings& settings, double band_width_m, double period_m,
                        double parking_lane_m, std::uint64_t seed);
/// Paving slabs with a curb stripe at u = 0.
cv::Mat MakeSidewalkTexture(const TextureSettings& settings, double width_m, double period_m,
                            std::uint64_t seed);
/// Vehicle atlas: left half side view, right half front (top) and back (bottom).
cv::Mat MakeCarTexture(const TextureSettings& settings, std::uint64_t seed);
/// A street sign plate with a word and a border.
cv::Mat MakeSignTexture(const TextureSettings& settings, std::uint64_t seed);
/// Plain pole or lamp metal with slight noise.
cv::Mat MakePoleTexture(std::uint64_t seed);

/// A pronounceable random word of `letters` capital letters.
std::string RandomWord(Rng& rng, int letters);

}  // namespace hgi::sim
