#include "apps/commands.h"

namespace hgi::apps {

void RegisterSimCommand(CLI::App& app) {
  app.add_subcommand("sim", "(not yet available)")->callback([] { throw std::runtime_error("sim: not implemented yet"); });
}

}  // namespace hgi::apps
