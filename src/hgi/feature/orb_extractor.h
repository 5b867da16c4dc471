#pragma once
// ORB features distributed as ORB-SLAM extracts them: a scale pyramid, FAST on a grid of
// cells with an initial and a minimum threshold, a quadtree per level that keeps the strongest
// corner of each node, intensity-centroid orientation, and rotated BRIEF descriptors.
// Descriptors use the learned 256-pair pattern of the ORB paper (computed through OpenCV's
// ORB on our keypoints), so ORB-SLAM2 vocabularies such as ORBvoc.txt apply unchanged.

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "hgi/feature/orb_settings.h"

namespace hgi::feature {

struct OrbFeatures {
  std::vector<cv::KeyPoint> keypoints;  ///< level-0 pixel coordinates; octave = pyramid level
  cv::Mat descriptors;                  ///< CV_8U, one 32-byte row per keypoint
};

class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbSettings& settings = {});

  /// Extracts features from an 8-bit gray image.
  OrbFeatures extract(const cv::Mat& gray) const;

  const OrbSettings& settings() const { return settings_; }
  const std::vector<double>& scaleFactors() const { return scale_factors_; }
  const std::vector<double>& levelSigma2() const { return level_sigma2_; }
  /// Features wanted per level (geometric series over the scale, as ORB-SLAM).
  const std::vector<int>& featuresPerLevel() const { return features_per_level_; }

  /// Pixels kept clear at each level's border: the rotated 31x31 patch must fit.
  static constexpr int kEdgeThreshold = 19;
  /// FAST cell size in pixels (ORB-SLAM uses 30).
  static constexpr int kCellSize = 30;
  /// Half of the 31-pixel orientation and descriptor patch.
  static constexpr int kHalfPatchSize = 15;
  static constexpr int kPatchSize = 31;

 private:
  std::vector<cv::Mat> buildPyramid(const cv::Mat& gray) const;
  std::vector<cv::KeyPoint> detectLevel(const cv::Mat& level_image, int level) const;

  OrbSettings settings_;
  std::vector<double> scale_factors_;
  std::vector<double> level_sigma2_;
  std::vector<int> features_per_level_;
  std::vector<int> umax_;  ///< half-widths of the circular orientation patch per row
  cv::Ptr<cv::ORB> descriptor_;
  /// The diagnostic position noise's generator behind its own mutex; copies and moves take
  /// the generator's state and a fresh mutex, so the extractor stays a value type.
  struct NoiseSource {
    static constexpr std::uint64_t kSeed = 12345;
    NoiseSource() = default;
    NoiseSource(const NoiseSource& other) : rng(other.state()) {}
    NoiseSource& operator=(const NoiseSource& other) {
      if (this != &other) {
        const cv::RNG copied = other.state();
        std::lock_guard lock(mutex);
        rng = copied;
      }
      return *this;
    }
    cv::RNG state() const {
      std::lock_guard lock(mutex);
      return rng;
    }
    mutable std::mutex mutex;  ///< guards rng (settings.position_noise)
    cv::RNG rng{kSeed};
  };
  mutable NoiseSource noise_;
};

/// Keeps at most `count` corners spread over the region by recursive quadtree splits, the
/// strongest (by response) of each final node; as ORB-SLAM's DistributeOctTree.
std::vector<cv::KeyPoint> DistributeQuadtree(const std::vector<cv::KeyPoint>& corners,
                                             const cv::Rect2f& region, int count);

/// Orientation (degrees, [0,360)) by the intensity centroid of the circular patch around pt.
float IntensityCentroidAngle(const cv::Mat& image, cv::Point2f pt, const std::vector<int>& umax);

/// Level-0 position of point `p` of a pyramid level of size `level` built from an image of size
/// `image` by cv::resize (pixel centres at integer coordinates on both).
cv::Point2f LevelToImage(cv::Point2f p, cv::Size image, cv::Size level);

/// Hamming distance between two 32-byte ORB descriptors.
int HammingDistance(const uchar* a, const uchar* b);

}  // namespace hgi::feature
