#include "hgi/slam/optimize/optimizer_settings.h"

namespace hgi::slam {

PoseOptimizerSettings PoseOptimizerSettings::FromSettings(const io::Settings& s) {
  PoseOptimizerSettings o;
  o.rounds = s.getInt("PoseOptimizer.rounds", o.rounds);
  o.iterations_per_round = s.getInt("PoseOptimizer.iterations", o.iterations_per_round);
  return o;
}

BundleAdjustmentSettings BundleAdjustmentSettings::FromSettings(const io::Settings& s) {
  BundleAdjustmentSettings o;
  o.local_iterations_robust = s.getInt("LocalBA.iterationsRobust", o.local_iterations_robust);
  o.local_iterations_refine = s.getInt("LocalBA.iterationsRefine", o.local_iterations_refine);
  o.global_iterations = s.getInt("GlobalBA.iterations", o.global_iterations);
  o.threads = s.getInt("BA.threads", o.threads);
  return o;
}

}  // namespace hgi::slam
