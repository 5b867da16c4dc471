#include "apps/commands.h"

namespace hgi::apps {

void RegisterEvalCommand(CLI::App& app) {
  app.add_subcommand("eval", "(not yet available)")->callback([] { throw std::runtime_error("eval: not implemented yet"); });
}

}  // namespace hgi::apps
