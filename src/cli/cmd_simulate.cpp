// PLACEHOLDER: replaced by the area that implements `vacts simulate`.
#include "commands.hpp"

namespace vacts::cli {

void add_simulate(CLI::App& app, Run& run) {
  auto* cmd = app.add_subcommand("simulate", "(not built yet)");
  cmd->callback([&run] { run = [] { return 1; }; });
}

}  // namespace vacts::cli
