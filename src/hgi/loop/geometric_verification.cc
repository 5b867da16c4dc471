#include "hgi/loop/geometric_verification.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "hgi/util/error.h"

namespace hgi::loop {

namespace {

// The fewest correspondences a fundamental matrix can be estimated from (8-point algorithm).
constexpr int kMinFundamentalMatches = 8;
// RANSAC iterations of the homography (OpenCV's findHomography default).
constexpr int kHomographyIterations = 2000;

}  // namespace

std::size_t VerificationFeatures::bytes() const {
  return points.size() * sizeof(cv::Point2f) + descriptors.total() * descriptors.elemSize();
}

namespace {

constexpr float kNoMatch = std::numeric_limits<float>::infinity();

// Nearest neighbours of every query row among the candidate rows, and of every candidate row
// among the query rows (for the mutual test), from one pass over all pairs. Distances are
// squared (2 - 2 cos for L2-normalised rows, Hamming squared for binary rows), so that one
// ratio test on squared distances serves both.
struct Neighbours {
  explicit Neighbours(int rows, int cols)
      : best(static_cast<std::size_t>(rows), -1),
        first(static_cast<std::size_t>(rows), kNoMatch),
        second(static_cast<std::size_t>(rows), kNoMatch),
        best_of_column(static_cast<std::size_t>(cols), -1),
        best_column_distance(static_cast<std::size_t>(cols), kNoMatch) {}
  void add(int r, int c, float d) {
    const auto ri = static_cast<std::size_t>(r), ci = static_cast<std::size_t>(c);
    if (d < first[ri]) {
      second[ri] = first[ri];
      first[ri] = d;
      best[ri] = c;
    } else if (d < second[ri]) {
      second[ri] = d;
    }
    if (d < best_column_distance[ci]) {
      best_column_distance[ci] = d;
      best_of_column[ci] = r;
    }
  }
  std::vector<int> best;
  std::vector<float> first, second;
  std::vector<int> best_of_column;
  std::vector<float> best_column_distance;
};

Neighbours FloatNeighbours(const cv::Mat& query, const cv::Mat& candidate) {
  cv::Mat similarity;  // one matrix product gives every cosine
  cv::gemm(query, candidate, 1.0, cv::Mat(), 0.0, similarity, cv::GEMM_2_T);
  Neighbours n(similarity.rows, similarity.cols);
  for (int r = 0; r < similarity.rows; ++r) {
    const float* row = similarity.ptr<float>(r);
    for (int c = 0; c < similarity.cols; ++c) n.add(r, c, std::max(0.0f, 2.0f - 2.0f * row[c]));
  }
  return n;
}

// Hamming distances with 64-bit popcounts; the popcnt clone runs where the CPU has it (the
// default x86-64 target has no popcount instruction). Not under ThreadSanitizer or
// AddressSanitizer: the clones' ifunc resolver runs at load time, before the sanitizer's
// runtime is up, and crashes there (scripts/tsan.sh).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && \
    !defined(__SANITIZE_THREAD__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("popcnt", "default")))
#endif
void AddBinaryNeighbours(const cv::Mat& query, const cv::Mat& candidate, int max_hamming,
                         Neighbours* n) {
  const int words = query.cols / 8, tail = query.cols % 8;
  for (int r = 0; r < query.rows; ++r) {
    const unsigned char* a = query.ptr(r);
    for (int c = 0; c < candidate.rows; ++c) {
      const unsigned char* b = candidate.ptr(c);
      int d = 0;
      for (int w = 0; w < words; ++w) {
        std::uint64_t x, y;
        std::memcpy(&x, a + 8 * w, 8);
        std::memcpy(&y, b + 8 * w, 8);
        d += __builtin_popcountll(x ^ y);
      }
      for (int t = 8 * words; t < 8 * words + tail; ++t)
        d += __builtin_popcount(static_cast<unsigned>(a[t] ^ b[t]));
      if (d <= max_hamming) n->add(r, c, static_cast<float>(d) * static_cast<float>(d));
    }
  }
}

Neighbours BinaryNeighbours(const cv::Mat& query, const cv::Mat& candidate, int max_hamming) {
  Neighbours n(query.rows, candidate.rows);
  AddBinaryNeighbours(query, candidate, max_hamming, &n);
  return n;
}

}  // namespace

VerificationFeatureKind ParseVerificationFeatureKind(const std::string& name) {
  if (name == "geometric") return VerificationFeatureKind::kGeometric;
  if (name == "orb") return VerificationFeatureKind::kOrb;
  if (name == "both") return VerificationFeatureKind::kBoth;
  throw InputError(name, "verification features must be geometric, orb or both");
}

std::string ToString(VerificationFeatureKind kind) {
  switch (kind) {
    case VerificationFeatureKind::kGeometric: return "geometric";
    case VerificationFeatureKind::kOrb: return "orb";
    case VerificationFeatureKind::kBoth: return "both";
  }
  return "geometric";
}

VerificationFeatures FirstFeatures(const VerificationFeatures& features, std::size_t max_features) {
  if (max_features == 0 || features.points.size() <= max_features) return features;
  VerificationFeatures first;
  first.points.assign(features.points.begin(),
                      features.points.begin() + static_cast<std::ptrdiff_t>(max_features));
  first.descriptors = features.descriptors.rowRange(0, static_cast<int>(max_features));
  return first;
}

VerificationResult VerifyPair(const VerificationFeatures& all_query,
                              const VerificationFeatures& all_candidate,
                              const VerificationSettings& settings) {
  const VerificationFeatures query = FirstFeatures(all_query, settings.max_features);
  const VerificationFeatures candidate = FirstFeatures(all_candidate, settings.max_features);
  VerificationResult result;
  if (static_cast<int>(query.points.size()) < kMinFundamentalMatches ||
      static_cast<int>(candidate.points.size()) < kMinFundamentalMatches)
    return result;
  if (query.descriptors.type() != candidate.descriptors.type() ||
      query.descriptors.cols != candidate.descriptors.cols)
    throw std::invalid_argument("VerifyPair: descriptors of different kinds");
  const Neighbours n =
      query.descriptors.type() == CV_8U
          ? BinaryNeighbours(query.descriptors, candidate.descriptors, settings.max_hamming)
          : FloatNeighbours(query.descriptors, candidate.descriptors);
  std::vector<cv::Point2f> from, to;
  const double ratio_squared = settings.ratio * settings.ratio;
  for (std::size_t r = 0; r < n.best.size(); ++r) {
    const int best = n.best[r];
    // Mutual nearest neighbours only.
    if (best < 0 || n.best_of_column[static_cast<std::size_t>(best)] != static_cast<int>(r))
      continue;
    // Lowe's ratio on distances (squared: ratio squared); no second neighbour passes.
    if (n.second[r] != kNoMatch && n.first[r] >= ratio_squared * n.second[r]) continue;
    from.push_back(query.points[r]);
    to.push_back(candidate.points[static_cast<std::size_t>(best)]);
  }
  result.matches = static_cast<int>(from.size());
  // Inliers are a subset of the matches: too few matches cannot pass, skip the RANSAC.
  if (result.matches < std::max(kMinFundamentalMatches, settings.min_inliers)) return result;
  std::vector<unsigned char> mask;
  const cv::Mat f = cv::findFundamentalMat(from, to, cv::FM_RANSAC, settings.ransac_threshold_px,
                                           settings.ransac_confidence, mask);
  if (f.empty()) return result;
  result.inliers = cv::countNonZero(mask);
  // The planar test only when asked for (a second RANSAC).
  if (result.inliers < settings.min_inliers || settings.max_planar_ratio >= 1) return result;
  const cv::Mat h = cv::findHomography(from, to, cv::RANSAC, settings.homography_threshold_px,
                                       mask, kHomographyIterations, settings.ransac_confidence);
  if (!h.empty()) result.homography_inliers = cv::countNonZero(mask);
  return result;
}

bool Passes(const VerificationResult& result, const VerificationSettings& settings) {
  // The ORB set alone, where the geometric set failed with min_orb_only_inliers on or was too
  // small to judge (min_geometric_points), needs the higher of the two counts.
  const bool orb_alone_allowed = !result.geometric_judged || settings.min_orb_only_inliers > 0;
  const bool orb_alone =
      orb_alone_allowed &&
      result.inliers >= std::max(settings.min_inliers, settings.min_orb_only_inliers);
  const bool geometric_ok = settings.features != VerificationFeatureKind::kBoth ||
                            result.geometric_inliers >= settings.min_geometric_inliers || orb_alone;
  return result.inliers >= settings.min_inliers && geometric_ok &&
         result.inliers >= settings.min_inlier_ratio * result.matches &&
         result.homography_inliers <= settings.max_planar_ratio * result.inliers;
}

namespace {

VerificationFeatures StoredCopy(const VerificationFeatures& features, std::size_t max_features) {
  VerificationFeatures first = FirstFeatures(features, max_features);
  first.descriptors = first.descriptors.clone();  // its own rows, not the caller's whole set
  return first;
}

}  // namespace

void CandidateVerifier::store(const VerificationFeatures& geometric,
                              const VerificationFeatures& orb) {
  if (!settings_.enabled) return;
  const bool uses_orb = UsesOrbFeatures(settings_.features);
  stored_.push_back(StoredCopy(uses_orb ? orb : geometric, settings_.max_features));
  if (settings_.features == VerificationFeatureKind::kBoth)
    stored_geometric_.push_back(StoredCopy(geometric, settings_.max_features));
}

VerificationResult CandidateVerifier::verify(const VerificationFeatures& geometric,
                                             const VerificationFeatures& orb, std::size_t entry,
                                             int to_beat) const {
  if (entry >= stored_.size()) throw std::out_of_range("CandidateVerifier: no such entry");
  VerificationSettings primary = settings_;
  if (to_beat >= settings_.min_inliers) primary.min_inliers = to_beat + 1;
  const bool uses_orb = UsesOrbFeatures(settings_.features);
  if (settings_.features != VerificationFeatureKind::kBoth)
    return VerifyPair(uses_orb ? orb : geometric, stored_[entry], primary);
  // The ORB set alone decides, with its own (higher) count when min_orb_only_inliers is on.
  const auto orb_alone = [&] {
    VerificationSettings alone = primary;
    alone.min_inliers = std::max(primary.min_inliers, settings_.min_orb_only_inliers);
    return VerifyPair(orb, stored_[entry], alone);
  };
  // Both sets: the merged geometric set first (about 100 points, a few times cheaper to match
  // than the ORB set); a candidate it rejects cannot pass, so its ORB set is not matched.
  const std::size_t fewest_points =
      std::min(geometric.points.size(), stored_geometric_[entry].points.size());
  if (fewest_points < static_cast<std::size_t>(settings_.min_geometric_points)) {
    // Too few points to judge the place by the geometric set.
    VerificationResult result = orb_alone();
    result.geometric_judged = false;
    return result;
  }
  VerificationSettings second = settings_;
  second.min_inliers = settings_.min_geometric_inliers;
  second.ratio = settings_.geometric_ratio;
  second.min_inlier_ratio = 0;  // the ratio and planar tests are the ORB set's
  second.max_planar_ratio = 1;
  const int geometric_inliers = VerifyPair(geometric, stored_geometric_[entry], second).inliers;
  VerificationResult result;
  if (geometric_inliers >= settings_.min_geometric_inliers) {
    result = VerifyPair(orb, stored_[entry], primary);
  } else if (settings_.min_orb_only_inliers > 0) {
    result = orb_alone();  // the geometric set failed
  }
  result.geometric_inliers = geometric_inliers;
  return result;
}

std::size_t CandidateVerifier::storedBytes() const {
  std::size_t sum = 0;
  for (const auto& f : stored_) sum += f.bytes();
  for (const auto& f : stored_geometric_) sum += f.bytes();
  return sum;
}

}  // namespace hgi::loop
