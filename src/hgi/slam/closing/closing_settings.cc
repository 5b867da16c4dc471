#include "hgi/slam/closing/closing_settings.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hgi/util/error.h"

namespace hgi::slam {

OrbLoopSourceSettings OrbLoopSourceSettings::FromSettings(const io::Settings& s) {
  OrbLoopSourceSettings o;
  o.consistency_threshold = s.getInt("LoopClosing.consistencyThreshold", o.consistency_threshold);
  o.min_common_words_ratio =
      static_cast<float>(s.getDouble("LoopClosing.minCommonWordsRatio", o.min_common_words_ratio));
  o.record_queries = s.getBool("LoopClosing.recordQueries", o.record_queries);
  return o;
}

LoopClosingSettings LoopClosingSettings::FromSettings(const io::Settings& s) {
  LoopClosingSettings o;
  o.orb = OrbLoopSourceSettings::FromSettings(s);
  o.min_bow_matches = s.getInt("LoopClosing.minBowMatches", o.min_bow_matches);
  const int region =
      s.getInt("LoopClosing.bowCandidateCovisibles", static_cast<int>(o.bow_candidate_covisibles));
  if (region < 0)
    throw InputError(s.path(), "LoopClosing.bowCandidateCovisibles must not be negative");
  o.bow_candidate_covisibles = static_cast<std::size_t>(region);
  o.region_ransac_min_inliers =
      s.getInt("LoopClosing.regionRansacMinInliers", o.region_ransac_min_inliers);
  o.region_min_guided_matches =
      s.getInt("LoopClosing.regionMinGuidedMatches", o.region_min_guided_matches);
  o.min_sim3_inliers = s.getInt("LoopClosing.minSim3Inliers", o.min_sim3_inliers);
  o.min_projected_matches = s.getInt("LoopClosing.minProjectedMatches", o.min_projected_matches);
  o.max_correction_per_travel =
      s.getDouble("LoopClosing.maxCorrectionPerTravel", o.max_correction_per_travel);
  o.max_correction_rotation_deg =
      s.getDouble("LoopClosing.maxCorrectionRotation", o.max_correction_rotation_deg);
  if (o.max_correction_rotation_deg < 0)
    throw InputError(s.path(), "LoopClosing.maxCorrectionRotation must not be negative");
  const int covisibles =
      s.getInt("LoopClosing.covisibleKeyFrames", static_cast<int>(o.covisible.keyframes));
  if (covisibles < 0)
    throw InputError(s.path(), "LoopClosing.covisibleKeyFrames must not be negative");
  o.covisible.keyframes = static_cast<std::size_t>(covisibles);
  o.covisible.min_matches = s.getInt("LoopClosing.covisibleMinMatches", o.covisible.min_matches);
  o.covisible.min_keyframes =
      s.getInt("LoopClosing.covisibleMinKeyFrames", o.covisible.min_keyframes);
  LoopConfirmationSettings& c = o.confirmation;
  c.keyframes = s.getInt("LoopClosing.confirmKeyFrames", c.keyframes);
  c.max_misses = s.getInt("LoopClosing.confirmMaxMisses", c.max_misses);
  c.min_projected = s.getInt("LoopClosing.confirmMinProjected", c.min_projected);
  c.min_optimised = s.getInt("LoopClosing.confirmMinOptimised", c.min_optimised);
  c.min_reprojected = s.getInt("LoopClosing.confirmMinReprojected", c.min_reprojected);
  if (c.keyframes < 0)
    throw InputError(s.path(), "LoopClosing.confirmKeyFrames must not be negative");
  if (c.min_projected < 0 || c.min_optimised < 0 || c.min_reprojected < 0)
    throw InputError(s.path(), "LoopClosing.confirmMin* must not be negative");
  if (c.max_misses < 1)
    throw InputError(s.path(), "LoopClosing.confirmMaxMisses must be at least 1");
  LowTextureSettings& lt = o.low_texture;
  lt.projected_fraction =
      s.getDouble("LoopClosing.lowTexture.projectedFraction", lt.projected_fraction);
  lt.optimised_fraction =
      s.getDouble("LoopClosing.lowTexture.optimisedFraction", lt.optimised_fraction);
  lt.reprojected_fraction =
      s.getDouble("LoopClosing.lowTexture.reprojectedFraction", lt.reprojected_fraction);
  lt.min_scale = s.getDouble("LoopClosing.lowTexture.minScale", lt.min_scale);
  for (const double f : {lt.projected_fraction, lt.optimised_fraction, lt.reprojected_fraction})
    if (!(f >= 0 && f <= 1))
      throw InputError(s.path(), "LoopClosing.lowTexture.*Fraction must lie in [0, 1]");
  if (!(lt.min_scale > 0 && lt.min_scale <= 1))
    throw InputError(s.path(), "LoopClosing.lowTexture.minScale must lie in (0, 1]");
  o.essential_min_weight = s.getInt("LoopClosing.essentialMinWeight", o.essential_min_weight);
  PoseGraphSettings& pg = o.essential_solver;
  pg.iterations = s.getInt("LoopClosing.essentialIterations", pg.iterations);
  const std::string library =
      s.getString("LoopClosing.essentialSolver",
                  pg.library == SparseLibrary::kSuiteSparse ? "suite_sparse" : "eigen");
  if (library == "suite_sparse")
    pg.library = SparseLibrary::kSuiteSparse;
  else if (library == "eigen")
    pg.library = SparseLibrary::kEigen;
  else
    throw InputError(s.path(), "LoopClosing.essentialSolver must be suite_sparse or eigen, not '" +
                                   library + "'");
  pg.initial_trust_region_radius =
      s.getDouble("LoopClosing.essentialTrustRegion", pg.initial_trust_region_radius);
  if (!(pg.initial_trust_region_radius > 0))
    throw InputError(s.path(), "LoopClosing.essentialTrustRegion must be positive");
  pg.function_tolerance =
      s.getDouble("LoopClosing.essentialFunctionTolerance", pg.function_tolerance);
  if (!(pg.function_tolerance >= 0))
    throw InputError(s.path(), "LoopClosing.essentialFunctionTolerance must not be negative");
  const std::string strategy = s.getString("LoopClosing.essentialStrategy",
                                           pg.strategy == TrustRegion::kDogleg ? "dogleg" : "lm");
  if (strategy == "lm")
    pg.strategy = TrustRegion::kLevenbergMarquardt;
  else if (strategy == "dogleg")
    pg.strategy = TrustRegion::kDogleg;
  else
    throw InputError(s.path(),
                     "LoopClosing.essentialStrategy must be lm or dogleg, not '" + strategy + "'");
  pg.threads = s.getInt("LoopClosing.essentialSolveThreads", pg.threads);
  o.essential_update_threads =
      s.getInt("LoopClosing.essentialUpdateThreads", o.essential_update_threads);
  if (pg.threads < 1 || o.essential_update_threads < 1)
    throw InputError(
        s.path(),
        "LoopClosing.essentialSolveThreads and essentialUpdateThreads must be at least 1");
  o.global_ba_iterations = s.getInt("LoopClosing.globalBAIterations", o.global_ba_iterations);
  o.global_ba = s.getBool("LoopClosing.globalBA", o.global_ba);
  return o;
}

int LowTextureSettings::Threshold(int absolute, double fraction, int points) const {
  if (fraction <= 0) return absolute;
  const int floor = static_cast<int>(std::ceil(min_scale * absolute));
  const int scaled = static_cast<int>(std::ceil(fraction * points));
  return std::clamp(scaled, floor, absolute);
}

PoseGraphSettings LoopClosingSettings::EssentialSolverDefaults() {
  PoseGraphSettings pg;  // Ceres' defaults but where the header says otherwise
  pg.library = SparseLibrary::kSuiteSparse;
  pg.initial_trust_region_radius = 1e8;
  pg.function_tolerance = 1e-4;
  return pg;
}

}  // namespace hgi::slam
