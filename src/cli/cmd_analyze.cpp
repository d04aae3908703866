// `vacts analyze STUDY [--json]`: the four-space wrench analysis (P -> H -> T -> W_a -> capacity
// margin) of the study's base configuration, without its sweep (docs/model.md §4-§5 and §9).
// Default: a readable report. --json: one object with the fields of docs/model.md §9 and more.
// The CLI loads, analyses and hands the result to the io area's writer
// (vacts/io/analysis_report.hpp). Exit 0 when analysed (feasible or not), 1 when the analysis
// itself failed, 2 on a bad study.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "vacts/io/analysis_report.hpp"
#include "vacts/study/study.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::cli {

namespace {

struct AnalyzeArgs {
  std::string study;
  bool json = false;
};

int run_analyze(const AnalyzeArgs& args) {
  const study::Study st = study::load(args.study);
  // Options, best yaws (analysis: {yaw: optimal}), the analysis and w_s: io::StudyAnalysis, the
  // same steps as the Python module's analyze.
  const io::StudyAnalysis run(st);
  if (args.json) {
    std::cout << run.json().dump(2) << '\n';
  } else {
    run.write_text(std::cout);
  }
  return run.result->status == wrench::Status::error ? 1 : 0;
}

}  // namespace

void add_analyze(CLI::App& app, Run& run) {
  auto args = std::make_shared<AnalyzeArgs>();
  auto* cmd = app.add_subcommand(
      "analyze", "Four-space wrench analysis (P, H, T, W_a, capacity margin) of a study's system");
  cmd->add_option("STUDY", args->study, "study file (YAML, or JSON)")->required();
  cmd->add_flag("--json", args->json, "print one JSON object (docs/model.md §9)");
  cmd->callback([&run, args] { run = [args] { return run_analyze(*args); }; });
}

}  // namespace vacts::cli
