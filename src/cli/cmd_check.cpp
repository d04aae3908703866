// PLACEHOLDER: replaced by the area that implements `vacts check`.
#include "commands.hpp"

namespace vacts::cli {

void add_check(CLI::App& app, Run& run) {
  auto* cmd = app.add_subcommand("check", "(not built yet)");
  cmd->callback([&run] { run = [] { return 1; }; });
}

}  // namespace vacts::cli
