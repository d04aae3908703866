// `vacts simulate STUDY --out DIR`: closed-loop simulation of the study's base configuration
// (its sweep, if any, is ignored) with the `simulate:` section (docs/simulation.md). Writes
// DIR/trajectory.csv and DIR/summary.json atomically (temporary file + rename).
// Exit 0 when the run completed, 1 when it diverged, 2 on bad input.
#include <filesystem>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "vacts/io/simulate_study.hpp"
#include "vacts/sim/simulation.hpp"
#include "vacts/study/study.hpp"

namespace vacts::cli {
namespace {

struct SimulateArgs {
  std::string study;
  std::string out;
  bool quiet = false;
};

int run_simulate(const SimulateArgs& a) {
  const study::Study st = study::load(a.study);
  const io::SimulateOutcome out = io::simulate_study(st);
  const sim::Summary& S = out.summary;
  const bool rigid = out.rigid;
  const std::filesystem::path dir(a.out);
  io::write_simulation(dir, out.trajectory, out.summary_json);
  if (!a.quiet) {
    std::cout << "simulated " << S.simulated_time << " s in " << S.wall_time << " s wall ("
              << (S.wall_time > 0 ? S.simulated_time / S.wall_time : 0.0) << " x real time)"
              << (S.diverged ? ", DIVERGED" : "") << "\n";
    std::cout << "payload error mean [cm]: " << 100 * S.payload_error_mean.transpose()
              << "   std [cm]: " << 100 * S.payload_error_std.transpose() << "\n";
    if (rigid) {
      std::cout << "attitude error mean [deg]: "
                << (180.0 / std::numbers::pi) * S.attitude_error_mean.transpose()
                << "   std [deg]: " << (180.0 / std::numbers::pi) * S.attitude_error_std.transpose()
                << "\n";
    }
    std::cout << "length error mean [cm]: " << 100 * S.length_error_mean.transpose()
              << "   std [cm]: " << 100 * S.length_error_std.transpose() << "\n";
    std::cout << "wrote " << (dir / "trajectory.csv").string() << " and "
              << (dir / "summary.json").string() << "\n";
  }
  return S.diverged ? 1 : 0;
}

}  // namespace

void add_simulate(CLI::App& app, Run& run) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand(
      "simulate", "Closed-loop simulation of a study's configuration (its `simulate:` section)");
  cmd->add_option("study", args->study, "Study file (YAML or JSON)")->required();
  cmd->add_option("--out,-o", args->out, "Output folder for trajectory.csv and summary.json")
      ->required();
  cmd->add_flag("--quiet,-q", args->quiet, "Print nothing on success");
  cmd->callback([&run, args] { run = [args] { return run_simulate(*args); }; });
}

}  // namespace vacts::cli
