// PLACEHOLDER: replaced by the area that implements `vacts merge`.
#include "commands.hpp"

namespace vacts::cli {

void add_merge(CLI::App& app, Run& run) {
  auto* cmd = app.add_subcommand("merge", "(not built yet)");
  cmd->callback([&run] { run = [] { return 1; }; });
}

}  // namespace vacts::cli
