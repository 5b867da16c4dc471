#include "hgi/loop/geometric_verification.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace hgi::loop {

namespace {

// The fewest correspondences a fundamental matrix can be estimated from (8-point algorithm).
constexpr int kMinFundamentalMatches = 8;

}  // namespace

std::size_t VerificationFeatures::bytes() const {
  return points.size() * sizeof(cv::Point2f) + descriptors.total() * descriptors.elemSize();
}

VerificationResult VerifyPair(const VerificationFeatures& query, const VerificationFeatures& candidate,
                              const VerificationSettings& settings) {
  VerificationResult result;
  if (static_cast<int>(query.points.size()) < kMinFundamentalMatches ||
      static_cast<int>(candidate.points.size()) < kMinFundamentalMatches)
    return result;
  // Rows are L2-normalised: squared distance = 2 - 2 cos, so one matrix product gives all.
  cv::Mat similarity;
  cv::gemm(query.descriptors, candidate.descriptors, 1.0, cv::Mat(), 0.0, similarity,
           cv::GEMM_2_T);
  const int rows = similarity.rows, cols = similarity.cols;
  std::vector<int> best_of_column(static_cast<std::size_t>(cols), -1);
  std::vector<float> best_column_similarity(static_cast<std::size_t>(cols),
                                            -std::numeric_limits<float>::infinity());
  for (int r = 0; r < rows; ++r) {
    const float* row = similarity.ptr<float>(r);
    for (int c = 0; c < cols; ++c)
      if (row[c] > best_column_similarity[static_cast<std::size_t>(c)]) {
        best_column_similarity[static_cast<std::size_t>(c)] = row[c];
        best_of_column[static_cast<std::size_t>(c)] = r;
      }
  }
  std::vector<cv::Point2f> from, to;
  const double ratio_squared = settings.ratio * settings.ratio;
  for (int r = 0; r < rows; ++r) {
    const float* row = similarity.ptr<float>(r);
    int best = -1;
    float first = -std::numeric_limits<float>::infinity(), second = first;
    for (int c = 0; c < cols; ++c) {
      if (row[c] > first) {
        second = first;
        first = row[c];
        best = c;
      } else if (row[c] > second) {
        second = row[c];
      }
    }
    if (best < 0 || best_of_column[static_cast<std::size_t>(best)] != r) continue;  // not mutual
    const double d1 = std::max(0.0, 2.0 - 2.0 * first), d2 = std::max(0.0, 2.0 - 2.0 * second);
    if (d1 >= ratio_squared * d2) continue;  // ambiguous: Lowe's ratio on distances
    from.push_back(query.points[static_cast<std::size_t>(r)]);
    to.push_back(candidate.points[static_cast<std::size_t>(best)]);
  }
  result.matches = static_cast<int>(from.size());
  if (result.matches < kMinFundamentalMatches) return result;
  std::vector<unsigned char> mask;
  const cv::Mat f = cv::findFundamentalMat(from, to, cv::FM_RANSAC, settings.ransac_threshold_px,
                                           settings.ransac_confidence, mask);
  if (f.empty()) return result;
  result.inliers = cv::countNonZero(mask);
  return result;
}

void CandidateVerifier::store(const VerificationFeatures& features) {
  if (settings_.enabled) stored_.push_back(features);
}

VerificationResult CandidateVerifier::verify(const VerificationFeatures& query,
                                             std::size_t entry) const {
  if (entry >= stored_.size()) throw std::out_of_range("CandidateVerifier: no such entry");
  return VerifyPair(query, stored_[entry], settings_);
}

std::size_t CandidateVerifier::storedBytes() const {
  std::size_t sum = 0;
  for (const auto& f : stored_) sum += f.bytes();
  return sum;
}

}  // namespace hgi::loop
