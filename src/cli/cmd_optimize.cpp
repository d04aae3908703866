// PLACEHOLDER: replaced by the area that implements `vacts optimize`.
#include "commands.hpp"

namespace vacts::cli {

void add_optimize(CLI::App& app, Run& run) {
  auto* cmd = app.add_subcommand("optimize", "(not built yet)");
  cmd->callback([&run] { run = [] { return 1; }; });
}

}  // namespace vacts::cli
