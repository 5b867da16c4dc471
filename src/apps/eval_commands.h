#pragma once
// The subcommands of `hgi_slam eval`, registered by cmd_eval.cc.

#include <CLI/CLI.hpp>

namespace hgi::apps {

void RegisterEvalAteCommand(CLI::App& eval);
void RegisterEvalRpeCommand(CLI::App& eval);
void RegisterEvalLoopsCommand(CLI::App& eval);
void RegisterEvalLoopGtCommand(CLI::App& eval);
void RegisterEvalPerturbCommand(CLI::App& eval);

}  // namespace hgi::apps
