// PLACEHOLDER: replaced by the area that implements `vacts analyze`.
#include "commands.hpp"

namespace vacts::cli {

void add_analyze(CLI::App& app, Run& run) {
  auto* cmd = app.add_subcommand("analyze", "(not built yet)");
  cmd->callback([&run] { run = [] { return 1; }; });
}

}  // namespace vacts::cli
