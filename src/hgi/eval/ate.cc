#include "hgi/eval/ate.h"

namespace hgi::eval {

AteResult ComputeAte(const AssociatedTrajectories& pairs, const AteOptions& options) {
  AteResult result;
  result.alignment =
      ComputeAlignment(pairs.reference, pairs.estimate, options.alignment, options.n_to_align);
  result.reference = pairs.reference;
  result.aligned_estimate = ApplyAlignment(result.alignment, pairs.estimate);
  result.errors.reserve(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const geometry::SE3& Q = result.reference.poses[k].pose;
    const geometry::SE3& P = result.aligned_estimate.poses[k].pose;
    const double error = options.relation == PoseRelation::kTranslationPart
                             ? (Q.translation() - P.translation()).norm()
                             : PoseError(P.inverse() * Q, options.relation);
    result.errors.push_back(error);
    result.timestamps.push_back(result.reference.poses[k].timestamp);
  }
  result.statistics = ComputeStatistics(result.errors);
  return result;
}

}  // namespace hgi::eval
