// vacts: design-space exploration of Variable Aerial Cable Towed Systems.
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "vacts/study/study.hpp"

namespace vacts::cli {

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const study::Error& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vacts: error: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace vacts::cli

int main(int argc, char** argv) try {
  using namespace vacts::cli;
  CLI::App app{
      "vacts " VACTS_VERSION
      ": design-space exploration and optimisation of Variable Aerial Cable Towed Systems"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("vacts ") + VACTS_VERSION);
  std::vector<Run> runs(6);
  add_analyze(app, runs[0]);
  add_check(app, runs[1]);
  add_sweep(app, runs[2]);
  add_merge(app, runs[3]);
  add_optimize(app, runs[4]);
  add_simulate(app, runs[5]);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    // --help and --version are successes; every other parse error is bad input: status 2.
    return code == 0 ? 0 : 2;
  }
  for (const Run& run : runs)
    if (run) return guarded(run);
  return 2;
} catch (const std::exception& e) {
  // Building the command line itself failed (CLI11 setup, allocation): a bug, not bad input.
  std::cerr << "vacts: error: " << e.what() << '\n';
  return 1;
}
