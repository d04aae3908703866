// `vacts optimize STUDY [--out DIR]`: optimal design (docs/optimize.md). Reads the study's
// `optimize:` section, runs the global search and Ipopt (smooth systems) or the derivative-free
// local method (rigid payloads, s_j = 2; docs/model.md §12b), writes DIR/optimum.json and
// DIR/history.csv atomically and prints a summary. Exit status: 0 optimal, 1 the solve did not
// reach a feasible optimum (the best point found is still written), 2 bad input.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "vacts/io/files.hpp"
#include "vacts/io/optimize_output.hpp"
#include "vacts/study/study.hpp"

namespace vacts::cli {

namespace {

struct OptimizeArgs {
  std::string study;
  std::string out;
  bool quiet = false;
};

int run_optimize(const OptimizeArgs& args) {
  const study::Study st = study::load(args.study);
  const std::filesystem::path dir = args.out.empty() ? std::filesystem::path("results") / st.name
                                                     : std::filesystem::path(args.out);
  // The folder is checked once the model is built: a bad study fails first, a bad folder before
  // the solve rather than after it.
  const io::OptimizeOutcome out =
      io::optimize_study(st, [&dir] { io::ensure_writable_directory(dir); });
  io::write_optimize_outputs(dir, out);
  if (!args.quiet) {
    std::cout << out.summary;
    std::cout << "wrote " << (dir / "optimum.json").string() << " and "
              << (dir / "history.csv").string() << '\n';
  }
  return out.status == "optimal" ? 0 : 1;
}

}  // namespace

void add_optimize(CLI::App& app, Run& run) {
  auto args = std::make_shared<OptimizeArgs>();
  auto* cmd = app.add_subcommand(
      "optimize",
      "Optimal design: maximise the worst capacity margin over the study's operating set "
      "(NLopt global search, then Ipopt, or a derivative-free local method where the margin is not "
      "smooth)");
  cmd->add_option("study", args->study, "Study file (YAML or JSON) with an optimize: section")
      ->required();
  cmd->add_option("--out", args->out, "Output folder (default: results/<study name>)");
  cmd->add_flag("--quiet", args->quiet, "Print nothing on success");
  cmd->callback([&run, args] { run = [args] { return run_optimize(*args); }; });
}

}  // namespace vacts::cli
