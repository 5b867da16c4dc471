#include "apps/commands.h"

namespace hgi::apps {

void RegisterInfoCommand(CLI::App& app) {
  app.add_subcommand("info", "(not yet available)")->callback([] { throw std::runtime_error("info: not implemented yet"); });
}

}  // namespace hgi::apps
