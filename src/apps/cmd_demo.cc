#include "apps/commands.h"

namespace hgi::apps {

void RegisterDemoCommand(CLI::App& app) {
  app.add_subcommand("demo", "(not yet available)")->callback([] { throw std::runtime_error("demo: not implemented yet"); });
}

}  // namespace hgi::apps
