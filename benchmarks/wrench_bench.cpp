// Speed of the wrench analysis (the hot path of sweeps): one analysis of the paper's case study,
// one tension interval, and hyperplane shifting in 6-D for m = 12 and m = 24.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "support/case_study.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/wrench/analysis.hpp"
#include "vacts/wrench/statics.hpp"
#include "vacts/wrench/tension_space.hpp"
#include "vacts/wrench/zonotope.hpp"

using namespace vacts;
using namespace vacts::wrench;

namespace {

constexpr double kDeg = M_PI / 180.0;

/// The case study of docs/model.md §7: 3 quadrotors, point mass 1 kg, VACTS, inclination 50 deg,
/// drum radius 0.02 m, axial offset 0.02 m, tangent exit, winch at the quadrotor centre.
model::System case_study() {
  return vacts::testing::case_study_system(true, 50.0);
}

void BM_AnalyzeCaseStudy(benchmark::State& state) {
  model::System s = case_study();
  Workspace ws(s);
  // Vary the inclination a little so that nothing is cached by accident.
  int k = 0;
  for (auto _ : state) {
    for (auto& c : s.cables)
      c.inclination = (45.0 + (k % 11)) * kDeg;
    ++k;
    benchmark::DoNotOptimize(analyze(s, ws).capacity_margin);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AnalyzeCaseStudy);

void BM_TensionInterval(benchmark::State& state) {
  const model::System s = case_study();
  const int idx = 0;
  QuadStaticsModel q;
  build_statics_model(s, 0, &idx, 1, q);
  Options o;
  o.scan_points = static_cast<int>(state.range(0));
  int evals = 0;
  for (auto _ : state) {
    const TensionInterval T = tension_interval(q, o);
    evals = T.evaluations;
    benchmark::DoNotOptimize(T.hi);
  }
  state.counters["statics_evaluations"] = evals;
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TensionInterval)->Arg(48)->Arg(16);

void BM_Statics(benchmark::State& state) {
  const model::System s = case_study();
  const int idx = 0;
  QuadStaticsModel q;
  build_statics_model(s, 0, &idx, 1, q);
  double t = 3.0;
  for (auto _ : state) {
    t = t > 20.0 ? 3.0 : t + 0.01;
    benchmark::DoNotOptimize(feasibility(q, &t));
  }
}
BENCHMARK(BM_Statics);

void BM_HyperplaneShifting6D(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  std::mt19937 rng(42);
  std::normal_distribution<double> N(0, 1);
  std::vector<Vec6> g(static_cast<size_t>(m));
  std::vector<double> h(static_cast<size_t>(m), 1.0);
  for (auto& v : g) {
    for (int a = 0; a < 6; ++a)
      v[a] = N(rng);
  }
  std::vector<Facet> facets;
  facets.reserve(2 * binomial(m, 5));
  ZonotopeScratch scratch;
  scratch.reserve(m);
  std::uint64_t cand = 0;
  for (auto _ : state) {
    hyperplane_shifting(6, g.data(), h.data(), m, Vec6::Zero(), facets, cand, scratch);
    benchmark::DoNotOptimize(facets.data());
  }
  state.counters["facets"] = static_cast<double>(facets.size());
  state.counters["subsets"] = static_cast<double>(cand);
}
BENCHMARK(BM_HyperplaneShifting6D)->Arg(12)->Arg(24)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
