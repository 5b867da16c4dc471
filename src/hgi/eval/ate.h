#pragma once
// Absolute trajectory error (evo's APE): the estimate is aligned onto the reference, then each
// pair gives the error pose E = inv(P_aligned) * Q and one scalar of it (translation part:
// |t_ref - t_est_aligned|).

#include <vector>

#include "hgi/eval/alignment.h"
#include "hgi/eval/association.h"
#include "hgi/eval/error_statistics.h"
#include "hgi/eval/pose_relation.h"

namespace hgi::eval {

struct AteOptions {
  PoseRelation relation = PoseRelation::kTranslationPart;
  AlignmentMode alignment = AlignmentMode::kSim3;  ///< monocular default (DESIGN.md section 5)
  int n_to_align = -1;                             ///< pairs used for alignment; -1 = all
};

struct AteResult {
  ErrorStatistics statistics;
  std::vector<double> errors;       ///< one per associated pair, in pair order (for plots)
  std::vector<double> timestamps;   ///< the reference stamp (or index) of each pair
  geometry::Sim3 alignment;         ///< maps the estimate onto the reference
  io::Trajectory reference;         ///< associated reference poses
  io::Trajectory aligned_estimate;  ///< associated estimate after alignment
};

AteResult ComputeAte(const AssociatedTrajectories& pairs, const AteOptions& options = {});

}  // namespace hgi::eval
