// `vacts check STUDY [--json]`: loads and validates a study file, prints a summary (or, with
// --json, the resolved study with every default filled in). Exit 0 when the study is valid,
// 2 (one line on stderr: FILE:LINE:COLUMN: PATH: MESSAGE) when it is not.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "vacts/study/study.hpp"
#include "vacts/wrench/minkowski.hpp"

namespace vacts::cli {

namespace {

struct CheckArgs {
  std::string study;
  bool json = false;
};

int run_check(const CheckArgs& args) {
  const study::Study st = study::load(args.study);
  if (args.json) {
    nlohmann::json out = st.resolved;
    out["sha256"] = st.sha256;
    out["rows"] = st.row_count();
    std::cout << out.dump(2) << '\n';
    return 0;
  }
  const model::System& sys = st.system;
  std::cout << "study:    " << st.name << " (" << st.file << ")\n"
            << "system:   " << (sys.has_winch ? "VACTS (winches)" : "ACTS (fixed cables)") << ", "
            << "n = " << sys.n() << " quadrotors, m = " << sys.m() << " cables, payload "
            << (sys.payload.type == model::PayloadType::point ? "point mass" : "rigid body") << " "
            << sys.payload.mass << " kg\n";
  // The size of the work per analysis (docs/model.md §10): each quadrotor with two cables has a
  // tension polygon of polygon_rays rays, and those polygons make W_a a Minkowski sum.
  int polygons = 0;
  int placed = 0;
  for (int j = 0; j < sys.n(); ++j) {
    polygons += model::cables_on(sys, j) == 2 ? 1 : 0;
    placed += sys.quadrotors[static_cast<std::size_t>(j)].placed ? 1 : 0;
  }
  if (polygons > 0) {
    std::cout << "analysis: " << polygons << " tension polygon" << (polygons > 1 ? "s" : "")
              << " of " << st.analysis.polygon_rays << " rays (analysis.polygon_rays), wrench "
              << (sys.payload.type == model::PayloadType::rigid ? 6 : 3) << "-D\n";
  }
  if (placed > 0) {
    std::cout << "placed:   " << placed << " quadrotor" << (placed > 1 ? "s" : "")
              << " by position (their cables derived, docs/model.md §10b)\n";
  }
  if (st.sweep.axes.empty()) {
    std::cout << "sweep:    none (one configuration)\n";
  } else {
    std::cout << "sweep:    " << st.sweep.axes.size() << " axes, first slowest\n";
    for (const study::Axis& a : st.sweep.axes) {
      std::cout << "  " << a.target.path << (a.target.width == 3 ? " (3-vector)" : "")
                << (a.target.angle ? " (deg)" : "") << ": " << a.count() << " values\n";
    }
  }
  {
    // The size of one analysis (wrench/minkowski.hpp): what the facet enumeration will examine.
    // The study's `analysis:` section sets K (polygon_rays).
    wrench::Options opt;
    opt.polygon_rays = st.analysis.polygon_rays;
    const wrench::WorkEstimate w = wrench::estimate_work(sys, opt);
    std::cout << "work:     " << w.dimension << "-D, " << w.polygons << " polygons";
    if (w.polygons > 0) std::cout << " (K = " << w.polygon_vertices << ")";
    std::cout << ", " << w.segments << " segments, " << std::llround(w.candidate_faces)
              << " candidate faces\n";
  }
  const std::uint64_t rows = st.row_count();
  std::cout << "rows:     "
            << (rows == UINT64_MAX ? std::string(">= 18446744073709551615") : std::to_string(rows))
            << '\n';
  if (st.optimize) std::cout << "optimize: section present\n";
  if (st.simulate) std::cout << "simulate: section present\n";
  std::cout << "sha256:   " << st.sha256 << '\n';
  return 0;
}

}  // namespace

void add_check(CLI::App& app, Run& run) {
  auto args = std::make_shared<CheckArgs>();
  auto* cmd = app.add_subcommand(
      "check", "Validate a study file and print a summary (or the resolved study with --json)");
  cmd->add_option("study", args->study, "Study file (YAML or JSON)")->required();
  cmd->add_flag("--json", args->json,
                "Print the resolved study (every default filled in, angles in degrees) as JSON");
  cmd->callback([&run, args] { run = [args] { return run_check(*args); }; });
}

}  // namespace vacts::cli
