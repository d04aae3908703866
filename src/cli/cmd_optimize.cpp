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
#include "vacts/optimize/study_section.hpp"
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
  optimize::Problem problem = optimize::read_problem(st);
  const std::filesystem::path dir = args.out.empty() ? std::filesystem::path("results") / st.name
                                                     : std::filesystem::path(args.out);
  if (!problem.formulation.smooth) {
    optimize::FreeModel model =
        optimize::make_free_model(st, std::move(problem.spec), problem.free);
    io::ensure_writable_directory(dir);  // fail before the solve, not after it
    const optimize::FreeResult res = optimize::optimize_free(model, problem.formulation);
    io::write_file_atomic(dir / "optimum.json", io::result_json(st, model, res).dump(2) + "\n");
    io::write_file_atomic(dir / "history.csv", io::history_csv(model, res));
    if (!args.quiet) {
      std::cout << io::summary_text(model, res);
      std::cout << "wrote " << (dir / "optimum.json").string() << " and "
                << (dir / "history.csv").string() << '\n';
    }
    return res.status == "optimal" ? 0 : 1;
  }
  optimize::DesignModel model = optimize::make_model(st, std::move(problem.spec));
  io::ensure_writable_directory(dir);  // fail before the solve, not after it
  const optimize::OptimizeResult res = optimize::optimize(model);
  const nlohmann::json j = io::result_json(st, model, res);
  io::write_file_atomic(dir / "optimum.json", j.dump(2) + "\n");
  io::write_file_atomic(dir / "history.csv", io::history_csv(model, res));
  if (!args.quiet) {
    std::cout << io::summary_text(model, res);
    std::cout << "wrote " << (dir / "optimum.json").string() << " and "
              << (dir / "history.csv").string() << '\n';
  }
  return res.status == "optimal" ? 0 : 1;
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
