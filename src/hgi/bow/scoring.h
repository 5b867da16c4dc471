#pragma once
// Word weighting and BoW similarity, as DBoW2 defines them (Galvez-Lopez and Tardos, "Bags of
// binary words for fast place recognition in image sequences", T-RO 2012):
//   tf-idf: a word's weight is idf = ln(N / N_i) (N training images, N_i of them holding the
//   word), summed over the image's features of that word, then the vector is normalised;
//   L1 score: s(v, w) = 1 - 0.5 * |v/|v| - w/|w||_1, in [0, 1] (1 identical, 0 disjoint).

#include <string>

#include "hgi/bow/bow_vector.h"

namespace hgi::bow {

/// Numbering follows DBoW2's WeightingType, so the DBoW2 text header can store it unchanged.
enum class Weighting { kTfIdf = 0, kTf = 1, kIdf = 2, kBinary = 3 };

/// kL1 and kL2 follow DBoW2's ScoringType numbering (L1_NORM = 0, L2_NORM = 1); kCosine is ours
/// (dot product of L2-normalised vectors) and has no DBoW2 code.
enum class Scoring { kL1 = 0, kL2 = 1, kCosine = 100 };

std::string ToString(Weighting weighting);  // tf-idf, tf, idf, binary
std::string ToString(Scoring scoring);      // l1, l2, cosine
/// Parse the names above; throw std::invalid_argument naming the accepted values.
Weighting ParseWeighting(const std::string& name);
Scoring ParseScoring(const std::string& name);

/// Whether the word weights of one image are summed over its features (tf, tf-idf) or counted
/// once (idf, binary).
inline bool AccumulatesTermFrequency(Weighting w) {
  return w == Weighting::kTf || w == Weighting::kTfIdf;
}

/// Scales `v` to unit norm for `scoring` (L1 norm for kL1, L2 norm for kL2 and kCosine).
void Normalize(BowVector& v, Scoring scoring);

/// Similarity of two vectors normalised for `scoring`, in [0, 1]:
///   kL1: sum over shared words of min(v_i, w_i)  (= 1 - 0.5 |v - w|_1 for unit L1 vectors),
///   kL2: 1 - sqrt(1 - v.w)                       (DBoW2's L2 score; = 1 - |v - w|_2 / sqrt 2),
///   kCosine: v.w.
double Score(const BowVector& a, const BowVector& b, Scoring scoring);

/// The per-word contribution summed by Score(), and the final mapping of the sum; the database
/// accumulates the same terms over its inverted index.
inline double ScoreTerm(double a, double b, Scoring scoring) {
  return scoring == Scoring::kL1 ? (a < b ? a : b) : a * b;
}
double FinishScore(double accumulated, Scoring scoring);

}  // namespace hgi::bow
