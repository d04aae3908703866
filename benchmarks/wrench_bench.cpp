// Speed of the wrench analysis (the hot path of sweeps): one analysis of the paper's case study,
// one tension interval, and hyperplane shifting in 6-D for m = 12 and m = 24; systems whose
// quadrotors hold two cables (docs/model.md §10a): FlyCrane (6-D, 3 polygons), six two-cable
// quadrotors on a rigid payload (6-D, 6 polygons), a point mass under four (3-D, 4 polygons), each
// as a whole analysis and as the facet enumeration alone, with its facet count. The coupled
// analyses run in both modes: margin only (the default of sweeps, docs/model.md §10c: facets = 1,
// `pruned` branches and candidates cut) and `...AllFacets` (every facet listed, vacts analyze).
// Certified tension intervals (docs/model.md §11): one interval, one analysis, and one batch of
// the interval enclosures at each lane width.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "support/case_study.hpp"
#include "support/coupled_systems.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/wrench/analysis.hpp"
#include "vacts/wrench/minkowski.hpp"
#include "vacts/wrench/statics.hpp"
#include "vacts/wrench/tension_certify.hpp"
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

/// One certified tension interval of the case study (docs/model.md §11), the default 16-point
/// scan; counters: statics evaluations and interval enclosures.
void BM_TensionIntervalCertified(benchmark::State& state) {
  const model::System s = case_study();
  const int idx = 0;
  QuadStaticsModel q;
  build_statics_model(s, 0, &idx, 1, q);
  Options o;
  o.certify = true;
  TensionInterval T;
  for (auto _ : state) {
    T = tension_interval(q, o);
    benchmark::DoNotOptimize(T.hi);
  }
  state.counters["statics_evaluations"] = T.evaluations;
  state.counters["enclosures"] = T.enclosures;
  state.counters["certified"] = T.certified ? 1 : 0;
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TensionIntervalCertified);

/// One certified analysis of the case study (the target: <= 2 us).
void BM_AnalyzeCaseStudyCertified(benchmark::State& state) {
  model::System s = case_study();
  Options o;
  o.certify = true;
  Workspace ws(s, o);
  int k = 0;
  for (auto _ : state) {
    for (auto& c : s.cables)
      c.inclination = (45.0 + (k % 11)) * kDeg;
    ++k;
    benchmark::DoNotOptimize(analyze(s, ws).capacity_margin);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AnalyzeCaseStudyCertified);

/// One batch of the certification's enclosures (docs/model.md §11 "Batches"): 8 segments of the
/// case study's first cable, with derivatives (arg 1: the pieces and bisections) or as points (0:
/// the cuts), evaluated `lanes` at a time (arg 0: 1, 2, 4 = AVX2, 8 = AVX-512 where the
/// processor has them, else as batches of 4 or 2), the rounding mode set and restored once per
/// batch. The bounds do not depend on `lanes` (tests/wrench_certify_test.cpp).
void BM_CertifyEnclosureBatch(benchmark::State& state) {
  const model::System s = case_study();
  const int idx = 0;
  QuadStaticsModel q;
  build_statics_model(s, 0, &idx, 1, q);
  const SingleCableFeasibility hc(q);
  const double a[8] = {1.0, 2.0, 3.0, 4.0, 1.2, 2.2, 3.2, 4.2};
  const double b[8] = {1.5, 2.5, 3.5, 4.5, 1.7, 2.7, 3.7, 4.7};
  bool ok[8];
  SlackEnclosure out[8 * 9];
  const int lanes = static_cast<int>(state.range(0));
  const bool derivative = state.range(1) != 0;
  for (auto _ : state) {
    enclose_slacks_batch(hc, a, b, 8, lanes, derivative, ok, out);
    benchmark::DoNotOptimize(out[0].lower);
  }
  state.SetItemsProcessed(8 * state.iterations());
}
BENCHMARK(BM_CertifyEnclosureBatch)
    ->ArgsProduct({{1, 2, 4, 8}, {0, 1}})
    ->ArgNames({"lanes", "derivative"});

/// The shared batches of a case-study row's tight certificates (docs/model.md §11 "Tight
/// certificate"): its 3 cables' 9 points and 6 segments, each lane with its own cable's
/// constants (with AVX-512 one batch of 8 points and one of 6 segments and a point), the
/// rounding mode set and restored once.
void BM_CertifyCableBatch(benchmark::State& state) {
  const model::System s = case_study();
  std::vector<SingleCableFeasibility> cables;
  for (int j = 0; j < 3; ++j) {
    QuadStaticsModel q;
    build_statics_model(s, j, &j, 1, q);
    cables.emplace_back(q);
  }
  const double B[3] = {3.859, 3.230, 4.186}, top = 8.011, delta = top / 64.0, e = 2e-9;
  const SingleCableFeasibility* hc[15];
  double a[15], b[15];
  for (int j = 0; j < 3; ++j) {
    const double p[3] = {B[j] - delta, B[j] - e, B[j] + e};
    for (int i = 0; i < 3; ++i) {
      hc[3 * j + i] = &cables[static_cast<size_t>(j)];
      a[3 * j + i] = b[3 * j + i] = p[i];
    }
    hc[9 + 2 * j] = hc[10 + 2 * j] = &cables[static_cast<size_t>(j)];
    a[9 + 2 * j] = 0.0;
    b[9 + 2 * j] = p[0];
    a[10 + 2 * j] = p[0];
    b[10 + 2 * j] = top;
  }
  bool ok[15];
  SlackEnclosure out[15 * 9];
  for (auto _ : state) {
    enclose_cables_batch(hc, a, b, 15, 9, ok, out);
    benchmark::DoNotOptimize(out[0].lower);
  }
  state.SetItemsProcessed(15 * state.iterations());
}
BENCHMARK(BM_CertifyCableBatch);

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

/// One whole analysis of a two-cable system with K = state.range(0) polygon rays; counters:
/// facets of W_a, candidate normals, vertices per polygon.
void analyze_coupled(benchmark::State& state, const model::System& s, bool list_facets,
                     bool certify = false) {
  Options o;
  o.polygon_rays = static_cast<int>(state.range(0));
  o.list_facets = list_facets;
  o.certify = certify;
  Workspace ws(s, o);
  const Analysis* a = &analyze(s, ws);
  for (auto _ : state) {
    a = &analyze(s, ws);
    benchmark::DoNotOptimize(a->capacity_margin);
  }
  // Margin only: facets = 1 (the limiting one), pruned = branches and candidates skipped.
  state.counters["facets"] = static_cast<double>(a->wrench_set.facets.size());
  state.counters["candidates"] = static_cast<double>(a->wrench_set.candidate_count);
  if (!list_facets) state.counters["pruned"] = static_cast<double>(a->wrench_set.facets_pruned);
  state.counters["K0"] = static_cast<double>(a->quadrotors[0].polygon.size());
  state.counters["gamma"] = a->capacity_margin;
  state.SetItemsProcessed(state.iterations());
}

// Margin only (the default of sweeps and optimisation: the limiting facet by branch and bound,
// docs/model.md §10b) and the full listing (analyze --json), side by side.
void BM_AnalyzeFlyCrane(benchmark::State& state) {
  analyze_coupled(state, vacts::testing::flycrane(3), false);
}
BENCHMARK(BM_AnalyzeFlyCrane)->Arg(64)->Arg(128)->Unit(benchmark::kMicrosecond);
// With the polygons' rays certified (docs/model.md §11 "Polygons"; what `analyze` does).
void BM_AnalyzeFlyCraneCertified(benchmark::State& state) {
  analyze_coupled(state, vacts::testing::flycrane(3), false, true);
}
BENCHMARK(BM_AnalyzeFlyCraneCertified)->Arg(64)->Unit(benchmark::kMicrosecond);

void BM_AnalyzeFlyCraneAllFacets(benchmark::State& state) {
  analyze_coupled(state, vacts::testing::flycrane(3), true);
}
BENCHMARK(BM_AnalyzeFlyCraneAllFacets)->Arg(64)->Unit(benchmark::kMicrosecond);

void BM_AnalyzeSixTwoCable(benchmark::State& state) {
  analyze_coupled(state, vacts::testing::flycrane(6), false);
}
BENCHMARK(BM_AnalyzeSixTwoCable)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

void BM_AnalyzeSixTwoCableAllFacets(benchmark::State& state) {
  analyze_coupled(state, vacts::testing::flycrane(6), true);
}
BENCHMARK(BM_AnalyzeSixTwoCableAllFacets)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

void BM_AnalyzePointMassFour(benchmark::State& state) {
  analyze_coupled(state, vacts::testing::point_mass_four(), false);
}
BENCHMARK(BM_AnalyzePointMassFour)->Arg(64)->Unit(benchmark::kMicrosecond);

void BM_AnalyzePointMassFourAllFacets(benchmark::State& state) {
  analyze_coupled(state, vacts::testing::point_mass_four(), true);
}
BENCHMARK(BM_AnalyzePointMassFourAllFacets)->Arg(64)->Unit(benchmark::kMicrosecond);

/// The facet enumeration alone on the polygons of one analysis (K = state.range(0)).
void facets_coupled(benchmark::State& state, model::System s) {
  Options o;
  o.polygon_rays = static_cast<int>(state.range(0));
  Workspace ws(s, o);
  const Analysis& a = analyze(s, ws);
  MinkowskiScratch ms;
  const int d = a.wrench_set.dimension;
  ms.reserve(s.n(), o.polygon_rays);
  std::vector<Facet> facets(a.wrench_set.facets.size() + 16);
  std::uint64_t cand = 0;
  // The summands again, from the analysis's polygons and the statics model's cable directions.
  std::vector<Vec6> g(static_cast<size_t>(s.m()));
  for (int j = 0; j < s.n(); ++j) {
    std::vector<int> idx;
    for (int i = 0; i < s.m(); ++i)
      if (s.cables[static_cast<size_t>(i)].quadrotor == j) idx.push_back(i);
    QuadStaticsModel q;
    build_statics_model(s, j, idx.data(), static_cast<int>(idx.size()), q);
    for (size_t k = 0; k < idx.size(); ++k) {
      Vec6 c = Vec6::Zero();
      c.head<3>() = q.cable[k].v;
      if (d == 6) {
        const model::Vec3 xb =
            s.payload.orientation *
            s.payload
                .attachments[static_cast<size_t>(s.cables[static_cast<size_t>(idx[k])].attachment)];
        c.tail<3>() = xb.cross(q.cable[k].v) / s.required.moment_scale;
      }
      g[static_cast<size_t>(idx[k])] = c;
    }
  }
  auto fill = [&] {
    ms.clear(d);
    for (int j = 0; j < s.n(); ++j) {
      std::vector<int> idx;
      for (int i = 0; i < s.m(); ++i)
        if (s.cables[static_cast<size_t>(i)].quadrotor == j) idx.push_back(i);
      const auto& poly = a.quadrotors[static_cast<size_t>(j)].polygon;
      add_polygon(ms, g[static_cast<size_t>(idx[0])], g[static_cast<size_t>(idx[1])], poly.data(),
                  static_cast<int>(poly.size()));
    }
  };
  for (auto _ : state) {
    fill();
    benchmark::DoNotOptimize(minkowski_facets(ms, facets, cand));
  }
  state.counters["facets"] = static_cast<double>(facets.size());
  state.counters["candidates"] = static_cast<double>(cand);
  state.SetItemsProcessed(state.iterations());
}

void BM_FacetsFlyCrane(benchmark::State& state) {
  facets_coupled(state, vacts::testing::flycrane(3));
}
BENCHMARK(BM_FacetsFlyCrane)->Arg(64)->Unit(benchmark::kMicrosecond);

void BM_FacetsPointMassFour(benchmark::State& state) {
  facets_coupled(state, vacts::testing::point_mass_four());
}
BENCHMARK(BM_FacetsPointMassFour)->Arg(64)->Unit(benchmark::kMicrosecond);

/// One FlyCrane polygon (K = state.range(0) rays), without and with the certification of its rays
/// (docs/model.md §11 "Polygons").
void tension_polygon_bench(benchmark::State& state, bool certify) {
  const model::System s = vacts::testing::flycrane(3);
  const int idx[2] = {0, 1};
  QuadStaticsModel q;
  build_statics_model(s, 0, idx, 2, q);
  Options o;
  o.polygon_rays = static_cast<int>(state.range(0));
  o.certify = certify;
  std::vector<Vec2> poly;
  PolygonScratch scratch;
  TensionPolygon P;
  for (auto _ : state) {
    P = tension_polygon(q, o, poly, scratch);
    benchmark::DoNotOptimize(poly.data());
  }
  state.counters["statics_evaluations"] = P.evaluations;
  state.counters["vertices"] = static_cast<double>(poly.size());
  if (certify) {
    state.counters["enclosures"] = P.enclosures;
    state.counters["certified"] = P.certified ? 1 : 0;
  }
}
void BM_TensionPolygon(benchmark::State& state) {
  tension_polygon_bench(state, false);
}
BENCHMARK(BM_TensionPolygon)->Arg(32)->Arg(64)->Unit(benchmark::kMicrosecond);
void BM_TensionPolygonCertified(benchmark::State& state) {
  tension_polygon_bench(state, true);
}
BENCHMARK(BM_TensionPolygonCertified)->Arg(32)->Arg(64)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
