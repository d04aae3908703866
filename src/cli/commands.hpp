#pragma once
// Subcommands of the `vacts` program. Each lives in its own file cmd_<name>.cpp and only parses,
// wires one area of the library, and prints. Exit status: 0 success, 1 some result failed or was
// infeasible where that is an error, 2 bad input (study file or command line).

#include <CLI/CLI.hpp>
#include <functional>

namespace vacts::cli {

/// A subcommand's body, run after parsing; returns the process exit status.
using Run = std::function<int()>;

/// Each add_* declares its subcommand on `app` and stores its body in `run` (called when the
/// subcommand was chosen).
void add_analyze(CLI::App& app, Run& run);
void add_check(CLI::App& app, Run& run);
void add_sweep(CLI::App& app, Run& run);
void add_merge(CLI::App& app, Run& run);
void add_optimize(CLI::App& app, Run& run);
void add_simulate(CLI::App& app, Run& run);

/// Runs `body`, turning a study::Error (or any bad-input exception) into one line on stderr and
/// exit status 2, and any other exception into "vacts: error: ..." and status 1.
int guarded(const std::function<int()>& body);

}  // namespace vacts::cli
