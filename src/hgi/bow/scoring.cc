#include "hgi/bow/scoring.h"

#include <cmath>
#include <stdexcept>

namespace hgi::bow {

std::string ToString(Weighting weighting) {
  switch (weighting) {
    case Weighting::kTfIdf:
      return "tf-idf";
    case Weighting::kTf:
      return "tf";
    case Weighting::kIdf:
      return "idf";
    case Weighting::kBinary:
      return "binary";
  }
  return "unknown";
}

std::string ToString(Scoring scoring) {
  switch (scoring) {
    case Scoring::kL1:
      return "l1";
    case Scoring::kL2:
      return "l2";
    case Scoring::kCosine:
      return "cosine";
  }
  return "unknown";
}

Weighting ParseWeighting(const std::string& name) {
  for (Weighting w : {Weighting::kTfIdf, Weighting::kTf, Weighting::kIdf, Weighting::kBinary})
    if (ToString(w) == name) return w;
  throw std::invalid_argument("unknown weighting '" + name + "' (tf-idf, tf, idf, binary)");
}

Scoring ParseScoring(const std::string& name) {
  for (Scoring s : {Scoring::kL1, Scoring::kL2, Scoring::kCosine})
    if (ToString(s) == name) return s;
  throw std::invalid_argument("unknown scoring '" + name + "' (l1, l2, cosine)");
}

void Normalize(BowVector& v, Scoring scoring) {
  const double norm = scoring == Scoring::kL1 ? v.l1Norm() : v.l2Norm();
  if (norm > 0) v.scale(1.0 / norm);
}

double FinishScore(double accumulated, Scoring scoring) {
  switch (scoring) {
    case Scoring::kL1:
    case Scoring::kCosine:
      return accumulated > 1.0 ? 1.0 : accumulated;  // rounding can pass 1 by an ulp
    case Scoring::kL2:
      return accumulated >= 1.0 ? 1.0 : 1.0 - std::sqrt(1.0 - accumulated);
  }
  return 0;
}

double Score(const BowVector& a, const BowVector& b, Scoring scoring) {
  double sum = 0;
  auto ia = a.begin(), ib = b.begin();
  while (ia != a.end() && ib != b.end()) {
    if (ia->word < ib->word) {
      ++ia;
    } else if (ib->word < ia->word) {
      ++ib;
    } else {
      sum += ScoreTerm(ia->weight, ib->weight, scoring);
      ++ia;
      ++ib;
    }
  }
  return FinishScore(sum, scoring);
}

}  // namespace hgi::bow
