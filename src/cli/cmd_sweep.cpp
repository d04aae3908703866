// PLACEHOLDER: replaced by the area that implements `vacts sweep`.
#include "commands.hpp"

namespace vacts::cli {

void add_sweep(CLI::App& app, Run& run) {
  auto* cmd = app.add_subcommand("sweep", "(not built yet)");
  cmd->callback([&run] { run = [] { return 1; }; });
}

}  // namespace vacts::cli
