// Speed of `vacts optimize` (docs/optimize.md): the 5-variable winch placement of
// studies/paper/winch_placement.yaml at one operating point and over the 10-configuration
// operating set of studies/paper/winch_placement_operating.yaml; Ipopt alone from the initial
// point, and the whole pipeline (DIRECT-L then Ipopt from the best points); plus one evaluation of
// the constraint rows with their exact Jacobian; and the rigid payload held by six quadrotors of
// studies/rigid/six_quadrotors_optimize_2d.yaml (6-D smooth formulation, 2 variables; target
// <= 2 s, the paper's winch placement < 0.5 s).
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <string>

#include "vacts/optimize/derivative_free.hpp"
#include "vacts/optimize/design.hpp"
#include "vacts/io/optimize_problem.hpp"
#include "vacts/study/study.hpp"

namespace {

vacts::optimize::DesignSpec load_spec(const char* file, bool global) {
  const std::string path = std::string(file).find('/') == std::string::npos
                               ? std::string(VACTS_SOURCE_DIR) + "/studies/paper/" + file
                               : std::string(VACTS_SOURCE_DIR) + "/studies/" + file;
  const vacts::study::Study st = vacts::study::load(path);
  vacts::optimize::DesignSpec spec = vacts::study::optimize_spec(st).design;
  if (!global) spec.global.algorithm = vacts::optimize::GlobalAlgorithm::none;
  return spec;
}

void run(benchmark::State& state, const char* file, bool global) {
  vacts::optimize::DesignModel model(load_spec(file, global));
  int iterations = 0;
  double margin = 0.0;
  for (auto _ : state) {
    const vacts::optimize::OptimizeResult r = vacts::optimize::optimize(model);
    iterations = 0;
    for (const auto& s : r.starts)
      iterations += s.ipopt.iterations;
    margin = r.margin;
    benchmark::DoNotOptimize(r.margin);
  }
  state.counters["ipopt_iterations"] = iterations;
  state.counters["gamma_N"] = margin;
  state.counters["configs"] = model.config_count();
}

void BM_WinchPlacement_OnePoint_Ipopt(benchmark::State& s) {
  run(s, "winch_placement.yaml", false);
}
void BM_WinchPlacement_OnePoint_Full(benchmark::State& s) {
  run(s, "winch_placement.yaml", true);
}
void BM_WinchPlacement_Operating10_Ipopt(benchmark::State& s) {
  run(s, "winch_placement_operating.yaml", false);
}
void BM_WinchPlacement_Operating10_Full(benchmark::State& s) {
  run(s, "winch_placement_operating.yaml", true);
}

void BM_RigidSixQuadrotors_TwoVariables_Full(benchmark::State& s) {
  run(s, "rigid/six_quadrotors_optimize_2d.yaml", true);
}

void BM_ConstraintJacobian(benchmark::State& state) {
  vacts::optimize::DesignModel model(load_spec(
      state.range(0) == 1 ? "winch_placement.yaml" : "winch_placement_operating.yaml", false));
  Eigen::VectorXd x(model.variable_count());
  for (int k = 0; k < x.size(); ++k)
    x[k] = model.spec().variables[k].initial;
  Eigen::VectorXd g;
  Eigen::MatrixXd J;
  for (auto _ : state) {
    const bool ok = model.constraints(x, 0.0, g, &J);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(J.data());
  }
  state.counters["rows"] = model.constraint_count();
}

// The derivative-free path (docs/model.md §12b) on the studies of studies/optimize/: the whole
// `vacts optimize` solve (global stage and local SBPLX) without the output files.
void run_free(benchmark::State& state, const char* file, bool two_variables) {
  std::ifstream in(std::string(VACTS_SOURCE_DIR) + "/studies/optimize/" + file);
  std::stringstream text;
  text << in.rdbuf();
  std::string t = text.str();
  if (two_variables) {
    // The 2-variable case: the quadrotors' common yaw (degrees) added to the study's one.
    const std::string one = "    - {path: \"cables[*].inclination\", lower: 5, upper: 70}\n";
    const std::size_t at = t.find(one);
    if (at == std::string::npos) {
      state.SkipWithError("the study's variable line changed");
      return;
    }
    t.insert(at + one.size(), "    - {path: \"quadrotors[*].yaw\", lower: -90, upper: 90}\n");
  }
  const vacts::study::Study st = vacts::study::load_text(t, file);
  vacts::io::OptimizeProblem p = vacts::io::optimize_problem(st);
  double margin = 0.0;
  int evals = 0;
  for (auto _ : state) {
    vacts::optimize::FreeModel model = vacts::io::make_free_model(st, p.spec, p.free);
    const vacts::optimize::FreeResult r = vacts::optimize::optimize_free(model, p.formulation);
    margin = r.margin;
    evals = r.global.evaluations;
    for (const auto& so : r.starts)
      evals += so.evaluations;
    benchmark::DoNotOptimize(margin);
  }
  state.counters["margin_N"] = margin;
  state.counters["analyses"] = evals;
}
void BM_RigidSix_TwoVariables_Free(benchmark::State& s) {
  run_free(s, "rigid_six.yaml", true);
}
void BM_RigidSix_OneVariable_Free(benchmark::State& s) {
  run_free(s, "rigid_six.yaml", false);
}
// FlyCrane-like height, 1 variable (s_j = 2): on the CGAL hull path one analysis takes ~17 s, so
// run it on purpose only: --benchmark_filter=FlyCrane.
void BM_FlyCraneHeight_OneVariable_Free(benchmark::State& s) {
  run_free(s, "flycrane_height.yaml", false);
}

BENCHMARK(BM_WinchPlacement_OnePoint_Ipopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WinchPlacement_OnePoint_Full)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WinchPlacement_Operating10_Ipopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WinchPlacement_Operating10_Full)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RigidSixQuadrotors_TwoVariables_Full)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ConstraintJacobian)->Arg(1)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RigidSix_OneVariable_Free)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RigidSix_TwoVariables_Free)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlyCraneHeight_OneVariable_Free)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
