// `hgi_slam eval`: trajectory errors (ate, rpe) with evo's definitions, and loop-detection
// precision/recall against pose ground truth (loops, loop-gt).

#include "apps/commands.h"
#include "apps/eval_commands.h"

namespace hgi::apps {

void RegisterEvalCommand(CLI::App& app) {
  CLI::App* eval =
      app.add_subcommand("eval", "Evaluate trajectories (ATE, RPE) and loop detections");
  eval->require_subcommand(1);
  RegisterEvalAteCommand(*eval);
  RegisterEvalRpeCommand(*eval);
  RegisterEvalLoopsCommand(*eval);
  RegisterEvalLoopGtCommand(*eval);
  RegisterEvalPerturbCommand(*eval);
}

}  // namespace hgi::apps
