#pragma once
// How well a rendered sequence serves feature-based SLAM: ORB matches between two frames that
// survive a fundamental-matrix RANSAC, for consecutive frames, revisits of a place and
// unrelated frames. The docs' inlier figures and the tests use this one measure.

#include <cstddef>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hgi/io/trajectory.h"

namespace hgi::sim {

struct FeatureCheckSettings {
  int orb_features = 2000;        ///< cv::ORB keypoints per image
  double ratio = 0.8;             ///< Lowe's ratio test on the two nearest descriptors
  double ransac_threshold = 1.5;  ///< epipolar distance, pixels
  double ransac_confidence = 0.99;
  std::size_t pairs = 20;            ///< pairs drawn of each kind
  double revisit_distance = 2.0;     ///< a revisit pair lies this close, metres
  int revisit_min_gap = 50;          ///< ... more than this many frames apart
  double max_heading_change = 0.25;  ///< ... looking the same way within this many radians
  double unrelated_distance = 80;    ///< an unrelated pair lies farther apart than this, metres
  std::uint64_t seed = 1;            ///< which pairs are drawn
};

/// ORB matches of two gray images that are inliers of a RANSAC fundamental matrix.
int CountOrbInliers(const cv::Mat& a, const cv::Mat& b, const FeatureCheckSettings& settings);

struct FramePair {
  std::size_t a = 0, b = 0;
};

/// Pairs of each kind drawn from a trajectory, evenly spread over the sequence.
std::vector<FramePair> ConsecutivePairs(const io::Trajectory& t, const FeatureCheckSettings& s);
std::vector<FramePair> RevisitPairs(const io::Trajectory& t, const FeatureCheckSettings& s);
std::vector<FramePair> UnrelatedPairs(const io::Trajectory& t, const FeatureCheckSettings& s);

struct InlierStats {
  std::size_t pairs = 0;
  double median = 0, mean = 0, min = 0, max = 0;
};
InlierStats Summarise(std::vector<int> counts);
std::string Describe(const InlierStats& s);

}  // namespace hgi::sim
