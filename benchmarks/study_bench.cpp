// Micro-benchmark of the range and cross-field rules of a resolved System (model/validate.hpp),
// which a sweep runs per row when study::rows_need_validation is true.
#include <benchmark/benchmark.h>

#include <string>

#include "vacts/study/study.hpp"

static void BM_ValidateSystem(benchmark::State& state) {
  const vacts::study::Study st =
      vacts::study::load(std::string(VACTS_SOURCE_DIR) + "/tests/data/good/vacts.yaml");
  for (auto _ : state)
    benchmark::DoNotOptimize(vacts::study::validate_system(st.system));
}
BENCHMARK(BM_ValidateSystem);

static void BM_ValidateSystemOpen(benchmark::State& state) {
  const vacts::study::Study st =
      vacts::study::load(std::string(VACTS_SOURCE_DIR) + "/tests/data/good/vacts.yaml");
  for (auto _ : state)
    benchmark::DoNotOptimize(vacts::study::validate_system_open(st.system));
}
BENCHMARK(BM_ValidateSystemOpen);
BENCHMARK_MAIN();
