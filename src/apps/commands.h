#pragma once
// Each subcommand of `hgi_slam` lives in its own cmd_<name>.cc and registers itself here.
// A registered command stores its callback; main() runs it and maps errors to exit codes.

#include <CLI/CLI.hpp>

namespace hgi::apps {

void RegisterInfoCommand(CLI::App& app);
void RegisterEvalCommand(CLI::App& app);
void RegisterSimCommand(CLI::App& app);
void RegisterDemoCommand(CLI::App& app);
void RegisterFeaturesCommand(CLI::App& app);
void RegisterRunCommand(CLI::App& app);
void RegisterVocabCommand(CLI::App& app);
void RegisterLoopsCommand(CLI::App& app);

}  // namespace hgi::apps
