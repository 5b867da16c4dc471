#pragma once
// The HGI fusion formula (paper, Sec. III-C; DESIGN.md section 3): two per-model distances
// d = 1 - clamp(score / s_hat, 0, 1) combine into one similarity
//   s = F(|d_s - d_g|) * F(w_s d_s + w_g d_g),  F(x) = 1 - exp(-1/x),  F(0) = 1,
// high when both models agree that the place is near.

#include <cstddef>
#include <deque>
#include <string>

namespace hgi::loop {

struct FusionSettings {
  double salient_weight = 0.3;    ///< w_s (paper)
  double geometric_weight = 0.7;  ///< w_g (paper)
  double threshold = 0.82;        ///< s_th: a loop when s > s_th (paper)
};

/// F(x) = 1 - exp(-1/x) for x > 0, and F(0) = 1 (its limit).
double FusionKernel(double x);

/// Fused similarity of two distances in [0, 1].
double FuseDistances(double salient_distance, double geometric_distance, const FusionSettings& settings);

/// Distance of a bag-of-words score under a normaliser s_hat > 0: 1 - clamp(score/s_hat, 0, 1).
double ScoreToDistance(double score, double normaliser);

/// How s_hat is chosen (DESIGN.md section 3; the default is picked by PR curves).
enum class NormaliserKind {
  kConstant,       ///< a constant per vocabulary (1 = raw L1 scores)
  kPreviousFrame,  ///< DLoopDetector: the score of the query against the previous HGI frame
  kRunningQuantile ///< a high quantile of the model's recent best scores
};
NormaliserKind ParseNormaliserKind(const std::string& name);  // constant, previous, quantile
std::string ToString(NormaliserKind kind);

struct NormaliserSettings {
  NormaliserKind kind = NormaliserKind::kConstant;
  double constant = 1.0;        ///< s_hat for kConstant (1: raw L1 scores)
  double quantile = 0.95;       ///< for kRunningQuantile
  std::size_t window = 100;     ///< recent best scores kept for kRunningQuantile
  double min_normaliser = 1e-3; ///< floor so a tiny previous-frame score cannot blow up distances
};

/// Per-model normaliser state, updated once per query.
class ScoreNormaliser {
 public:
  explicit ScoreNormaliser(const NormaliserSettings& settings = {});
  /// s_hat for the current query. previous_frame_score is the query's score against the
  /// previous HGI frame (used by kPreviousFrame; pass a negative value when there is none).
  double normaliser(double previous_frame_score) const;
  /// Records the query's best candidate score (used by kRunningQuantile).
  void observeBestScore(double score);

 private:
  NormaliserSettings settings_;
  std::deque<double> recent_best_;
};

}  // namespace hgi::loop
