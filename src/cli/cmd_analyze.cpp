// `vacts analyze STUDY [--json]`: the four-space wrench analysis (P -> H -> T -> W_a -> capacity
// margin) of the study's base configuration, without its sweep (docs/model.md §4-§5 and §9).
// Default: a readable report. --json: one object with the fields of docs/model.md §9 and more.
// The CLI loads, analyses and hands the result to the io area's writer
// (vacts/io/analysis_report.hpp). Exit 0 when analysed (feasible or not), 1 when the analysis
// itself failed, 2 on a bad study.
#include <iostream>
#include <memory>
#include <numbers>
#include <string>

#include "commands.hpp"
#include "vacts/dynamics/manipulability.hpp"
#include "vacts/io/analysis_report.hpp"
#include "vacts/io/results.hpp"
#include "vacts/io/text.hpp"
#include "vacts/optimize/best_yaw.hpp"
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
  // W_a's vertices, every facet, every tension interval certified: io::analysis_options.
  const wrench::Options opt = io::analysis_options(st);
  wrench::Workspace ws(st.system, opt);
  // analysis: {yaw: optimal} (docs/model.md §12b): analyse at the yaws that maximise gamma.
  model::System best = st.system;
  optimize::BestYaw by;
  if (st.analysis.optimal_yaw) by = optimize::best_yaw(st.system, best, ws);
  const wrench::Analysis& a = wrench::analyze(best, ws);
  const double w_s = dynamics::manipulability(best, best.has_winch);
  if (args.json) {
    nlohmann::json j = io::analysis_json(st, a, w_s);
    if (st.analysis.optimal_yaw) {
      nlohmann::json y = nlohmann::json::array();
      for (double v : by.yaw)
        y.push_back(v * 180.0 / std::numbers::pi);
      j["best_yaw"] = {{"yaw_deg", y},
                       {"capacity_margin_at_study_yaw", io::json_number(by.margin_at_start)},
                       {"analyses", by.analyses},
                       {"gap_bound", by.gap_bound}};
    }
    std::cout << j.dump(2) << '\n';
  } else {
    if (st.analysis.optimal_yaw) {
      std::cout << "best yaw (analysis: {yaw: optimal}):";
      for (double v : by.yaw)
        std::cout << ' ' << io::shortest_text(v * 180.0 / std::numbers::pi);
      std::cout << " deg; capacity margin at the study's yaws "
                << io::shortest_text(by.margin_at_start) << ", " << by.analyses << " analyses\n";
    }
    io::write_analysis_text(std::cout, st, a, w_s);
  }
  return a.status == wrench::Status::error ? 1 : 0;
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
