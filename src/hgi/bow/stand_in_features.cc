#include "hgi/bow/stand_in_features.h"

#include <stdexcept>
#include <vector>

#include <opencv2/features2d.hpp>

#include "hgi/feature/orb_settings.h"

namespace hgi::bow {

namespace {

// cv::ORB's default patch (31) and edge threshold, as ORB-SLAM2's extractor (PATCH_SIZE 31).
constexpr int kOrbPatchSize = 31;
// SIFT with OpenCV's (Lowe's) defaults: 3 layers per octave, contrast 0.04, edge 10, sigma 1.6.
constexpr int kSiftOctaveLayers = 3;
constexpr double kSiftContrastThreshold = 0.04;
constexpr double kSiftEdgeThreshold = 10;
constexpr double kSiftSigma = 1.6;
// The second SIFT support for the 256-d stand-in: twice the keypoint's own.
constexpr float kWideSupportScale = 2.0f;

cv::Mat Orb(const cv::Mat& gray, int max_features) {
  const feature::OrbSettings s;
  auto orb =
      cv::ORB::create(max_features, static_cast<float>(s.scale_factor), s.num_levels, kOrbPatchSize,
                      0, 2, cv::ORB::HARRIS_SCORE, kOrbPatchSize, s.initial_fast_threshold);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb->detectAndCompute(gray, cv::noArray(), keypoints, descriptors);
  return descriptors;
}

cv::Ptr<cv::SIFT> Sift(int max_features, int descriptor_type) {
  return cv::SIFT::create(max_features, kSiftOctaveLayers, kSiftContrastThreshold,
                          kSiftEdgeThreshold, kSiftSigma, descriptor_type);
}

cv::Mat SiftBytes(const cv::Mat& gray, int max_features) {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  Sift(max_features, CV_8U)->detectAndCompute(gray, cv::noArray(), keypoints, descriptors);
  return descriptors;
}

cv::Mat SiftTwoScales(const cv::Mat& gray, int max_features) {
  auto sift = Sift(max_features, CV_32F);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat narrow, wide;
  sift->detectAndCompute(gray, cv::noArray(), keypoints, narrow);
  if (keypoints.empty()) return cv::Mat(0, FloatDescriptor256::kLength, CV_32F);
  std::vector<cv::KeyPoint> widened = keypoints;
  for (cv::KeyPoint& k : widened) k.size *= kWideSupportScale;
  sift->compute(gray, widened, wide);
  const int rows = std::min(narrow.rows, wide.rows);
  cv::Mat out(rows, FloatDescriptor256::kLength, CV_32F);
  for (int r = 0; r < rows; ++r) {
    narrow.row(r).copyTo(out.row(r).colRange(0, narrow.cols));
    wide.row(r).copyTo(out.row(r).colRange(narrow.cols, narrow.cols + wide.cols));
    cv::normalize(out.row(r), out.row(r));
  }
  return out;
}

}  // namespace

cv::Mat ExtractTrainingDescriptors(DescriptorType type, const cv::Mat& gray, int max_features) {
  if (gray.type() != CV_8UC1) throw std::invalid_argument("training images must be 8-bit gray");
  switch (type) {
    case DescriptorType::kBinary256:
      return Orb(gray, max_features);
    case DescriptorType::kUint8x128:
      return SiftBytes(gray, max_features);
    case DescriptorType::kFloat256:
      return SiftTwoScales(gray, max_features);
  }
  return {};
}

std::string TrainingExtractorName(DescriptorType type) {
  switch (type) {
    case DescriptorType::kBinary256:
      return "cv::ORB with ORB-SLAM2 settings (stand-in for the project ORB extractor)";
    case DescriptorType::kUint8x128:
      return "SIFT as uint8 (stand-in for the salient descriptor)";
    case DescriptorType::kFloat256:
      return "SIFT at 1x and 2x support, 256 floats (shape-only stand-in for SuperPoint; not for "
             "real use)";
  }
  return "unknown";
}

}  // namespace hgi::bow
