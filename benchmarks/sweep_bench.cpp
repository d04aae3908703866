// Throughput of the batch engine on the paper's case study (docs/model.md §7: 3 quadrotors,
// point mass, tangent exit) with a winch axis (drum radius) and the common inclination swept
// (studies/bench/throughput.yaml, 100 x 2000 rows):
// compute only (analysis + manipulability per row), compute + CSV formatting (row by row, and two
// rows at a time as the sweep does), CSV number formatting alone, and end to end (run_sweep
// writing results.csv) for 1 and 2 threads.
// Counters: rows/s (items_per_second).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "support/case_study.hpp"
#include "vacts/io/compression.hpp"
#include "vacts/io/files.hpp"
#include "vacts/io/text.hpp"
#include "vacts/study/study.hpp"
#include "vacts/sweep/sweep.hpp"

namespace {

namespace fs = std::filesystem;
using namespace vacts;

const study::Study& bench_study() {
  // studies/bench/throughput.yaml with 100 x 2000 rows instead of its 1000 x 3000.
  static const study::Study s =
      study::load_text(vacts::testing::throughput_study_text({100, 2000}), "throughput.yaml");
  return s;
}

// state.range(0) = 1: with continuation along the inclination (docs/model.md §11b; the rows are
// consecutive, so the engine re-evaluates nothing but at the wrap to row 0).
void BM_ComputeOnly(benchmark::State& state) {
  const study::Study& s = bench_study();
  wrench::Options o;
  o.continuation = state.range(0) != 0;
  sweep::RowEngine e(s, o);
  std::uint64_t r = 0;
  const std::uint64_t rows = s.row_count();
  for (auto _ : state) {
    double margin = 0;
    benchmark::DoNotOptimize(e.evaluate(r, margin));
    benchmark::DoNotOptimize(margin);
    r = (r + 1) % rows;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ComputeOnly)->Arg(0)->Arg(1);

// Rows computed and formatted into a text buffer (no file): state.range(0) significant digits
// (--digits N), 0 for the default shortest round-trip text.
void BM_ComputeAndFormat(benchmark::State& state) {
  const study::Study& s = bench_study();
  sweep::RowEngine e(s, {}, static_cast<int>(state.range(0)));
  io::TextBuffer b;
  std::uint64_t r = 0;
  const std::uint64_t rows = s.row_count();
  for (auto _ : state) {
    if (b.size() > (1u << 20)) b.clear();
    benchmark::DoNotOptimize(e.row(r, b));
    r = (r + 1) % rows;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
// 0: the default table; 6: --digits 6, the row's quantities rounded as they are written.
BENCHMARK(BM_ComputeAndFormat)->Arg(0)->Arg(6);

// The same rows as the sweep evaluates them, two at a time (RowEngine::rows:
// wrench::analyze_pair, docs/sweep.md "Determinism"), the default table's text. Items: rows.
void BM_ComputeAndFormatPairs(benchmark::State& state) {
  const study::Study& s = bench_study();
  sweep::RowEngine e(s, {});
  io::TextBuffer b;
  io::StatusCounts counts;
  io::BestRow best;
  std::uint64_t r = 0;
  const std::uint64_t rows = s.row_count();  // even: pairs never straddle the wrap
  for (auto _ : state) {
    if (b.size() > (1u << 20)) b.clear();
    e.rows(r, r + 2, b, counts, best);
    r = (r + 2) % rows;
  }
  benchmark::DoNotOptimize(counts.ok);
  state.SetItemsProcessed(2 * static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ComputeAndFormatPairs);

// One number formatted, `put(buf, v)`, over 4096 seeded doubles in [-100, 100].
template <class Put>
void format_numbers(benchmark::State& state, Put put) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::vector<double> v(4096);
  for (double& x : v)
    x = u(rng);
  char buf[io::kMaxDoubleChars];
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(put(buf, v[k]));
    k = (k + 1) & 4095;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_FormatDouble(benchmark::State& state) {
  format_numbers(state, [](char* p, double x) { return io::put_double(p, x); });
}
BENCHMARK(BM_FormatDouble);

// --digits N (docs/model.md §9): the same numbers rounded to N significant digits
// (io::put_double_digits: Dragonbox's shortest digits where they decide the rounding, else
// std::to_chars with a precision; then put_double's layout).
void BM_FormatDoubleDigits(benchmark::State& state) {
  const int digits = static_cast<int>(state.range(0));
  format_numbers(state,
                 [digits](char* p, double x) { return io::put_double_digits(p, x, digits); });
}
BENCHMARK(BM_FormatDoubleDigits)->Arg(4)->Arg(6)->Arg(8)->Arg(17);

// The table's text compressed (--compress, docs/sweep.md "Output volume"): 4 MiB of the default
// table's rows (the bench study's first rows) per iteration, as one member into a file of the
// temporary folder (page cache; truncated every iteration, so no fdatasync). Arg: 1 gzip, 2 zstd.
// Bytes: uncompressed bytes per second; counter `ratio`: uncompressed / compressed.
void BM_CompressTable(benchmark::State& state) {
  const study::Study& s = bench_study();
  sweep::RowEngine e(s, {});
  io::TextBuffer b;
  for (std::uint64_t r = 0; b.size() < (4u << 20); ++r)
    e.row(r % s.row_count(), b);
  const std::string_view text = b.view();
  const auto kind = static_cast<io::Compression>(state.range(0));
  const fs::path path =
      fs::temp_directory_path() / ("vacts_compress_bench_" + std::to_string(::getpid()));
  std::uint64_t out = 0;
  for (auto _ : state) {
    io::AppendFile f = io::AppendFile::create(path);
    const std::unique_ptr<io::Compressor> packer = io::make_compressor(kind);
    packer->write(text, f);
    packer->finish(f);
    out = f.size();
    f.close();
  }
  fs::remove(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["ratio"] = static_cast<double>(text.size()) / static_cast<double>(out);
  state.SetLabel(std::string(io::compression_name(kind)));
}
BENCHMARK(BM_CompressTable)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// End to end: the whole 200,000-row table written to a temporary folder (page cache; the fsync
// of each checkpoint is included).
void BM_EndToEnd(benchmark::State& state) {
  const study::Study& s = bench_study();
  const fs::path out =
      fs::temp_directory_path() / ("vacts_sweep_bench_" + std::to_string(::getpid()));
  for (auto _ : state) {
    fs::remove_all(out);
    sweep::SweepOptions o;
    o.out_dir = out;
    o.threads = static_cast<unsigned>(state.range(0));
    const sweep::SweepReport r = sweep::run_sweep(s, o);
    benchmark::DoNotOptimize(r.counts.total());
  }
  fs::remove_all(out);
  state.SetItemsProcessed(
      static_cast<std::int64_t>(state.iterations() * bench_study().row_count()));
}
BENCHMARK(BM_EndToEnd)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
