// Continuation along the fastest axis (docs/model.md §11b, wrench::Options::continuation): each
// tension boundary's refinement starts from the extrapolation of the previous rows'. Checked
// against the analysis without it, row by row (the same statuses, piece counts and limits, every
// end within the two brackets' widths, the capacity margin within what those ends move it), on
// the case study and on seeded random systems along an inclination axis; the reset gives the row
// without continuation bit for bit; the predictions mostly close at once (else the option would
// cost without paying); and a sweep's table is one table whatever the thread count and chunk
// size, with the rows at the block starts those of the table without continuation. (Shards,
// merge, MPI ranks and resume: tests/cli/sweep_outputs.py, scenario `continuation`.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "support/case_study.hpp"
#include "support/process.hpp"
#include "vacts/io/text.hpp"
#include "vacts/study/study.hpp"
#include "vacts/sweep/memory.hpp"
#include "vacts/sweep/row_engine.hpp"
#include "vacts/wrench/analysis.hpp"

using namespace vacts;
using vacts::testing::csv_fields;
using vacts::testing::lines_of;

namespace {

constexpr double kTol = 1e-9;  // wrench::Options::tension_tolerance (N)
// Both refinements return the feasible end of a bracket of width <= kTol around the same
// crossing of the scan's bracket, so the two ends are within kTol of each other; 2 kTol leaves
// room for the slack's rounding right at the crossing (~1e-15 N).
constexpr double kEndTol = 2 * kTol;
// gamma = min_j (n_j . c + sum_i h_i |n_j . v_i| - n_j . w_r) with unit normals and unit cables
// (docs/model.md §5): an end moved by e moves c and h by e/2 per cable end, so each facet's
// d_j by at most sum over 3 cables of (e + e) = 6 e; rounding adds ~1e-14 N.
constexpr double kMarginTol = 6 * kEndTol + 1e-12;

struct AxisRun {
  long rows = 0, differing = 0;
  wrench::ContinuationCounts counts;
};

/// The row's analysis against the one without continuation: the same status, piece counts and
/// limits, every end within kEndTol, the margin within kMarginTol; whether it is the same bits.
bool agrees(const wrench::Analysis& a, const wrench::Analysis& b) {
  EXPECT_EQ(a.status, b.status);
  if (a.status != b.status) return false;
  bool same = true;
  for (std::size_t i = 0; i < a.cables.size(); ++i) {
    const wrench::CableResult &x = a.cables[i], &y = b.cables[i];
    EXPECT_EQ(x.pieces, y.pieces) << "cable " << i;
    if (x.pieces == 0) continue;
    EXPECT_EQ(x.limit, y.limit) << "cable " << i;
    EXPECT_NEAR(x.tension_min, y.tension_min, kEndTol) << "cable " << i;
    EXPECT_NEAR(x.tension_max, y.tension_max, kEndTol) << "cable " << i;
    same = same && x.tension_min == y.tension_min && x.tension_max == y.tension_max;
  }
  if (a.status == wrench::Status::ok) EXPECT_NEAR(a.capacity_margin, b.capacity_margin, kMarginTol);
  return same;
}

/// Analyses `base` at `n` inclinations from 0 to 80 deg (every cable), consecutively with
/// continuation (reset every sweep::kContinuationBlock rows, as the row engine does) and alone
/// without, and compares every row. `paired`: with continuation the rows of a block go in pairs
/// (wrench::analyze_pair, the second row extrapolated two rows on), as the row engine runs them.
AxisRun compare_along_inclination(const model::System& base, int n, const std::string& what,
                                  bool paired = false) {
  wrench::Options plain, cont;
  cont.continuation = true;
  wrench::Workspace wp(base, plain), wc(base, cont), wc2(base, cont);
  const auto at = [&base, n](int r) {
    model::System s = base;
    const double incl = (80.0 * r / (n - 1)) * std::numbers::pi / 180.0;
    for (auto& c : s.cables)
      c.inclination = incl;
    return s;
  };
  AxisRun run;
  for (int r = 0; r < n;) {
    const bool block = static_cast<std::uint64_t>(r) % sweep::kContinuationBlock == 0;
    if (block) wrench::reset_continuation(wc);
    const model::System s = at(r);
    const bool pair =
        paired && r + 1 < n && static_cast<std::uint64_t>(r + 1) % sweep::kContinuationBlock != 0;
    std::vector<const wrench::Analysis*> got;
    std::optional<model::System> s2;
    if (pair) {
      s2 = at(r + 1);
      const auto both = wrench::analyze_pair(s, wc, *s2, wc2);
      got = {both[0], both[1]};
    } else {
      got = {&wrench::analyze(s, wc)};
    }
    for (std::size_t k = 0; k < got.size(); ++k) {
      SCOPED_TRACE(what + ", row " + std::to_string(r + static_cast<int>(k)));
      const bool same = agrees(wrench::analyze(k == 0 ? s : *s2, wp), *got[k]);
      if (block && k == 0)
        EXPECT_TRUE(same) << "the first row of a block has no history: the row without it";
      ++run.rows;
      run.differing += same ? 0 : 1;
    }
    r += static_cast<int>(got.size());
  }
  run.counts = wrench::continuation_counts(wc);
  const wrench::ContinuationCounts second = wrench::continuation_counts(wc2);
  EXPECT_EQ(second.hits + second.misses, 0) << "the pair's second Workspace keeps no state";
  return run;
}

/// The table of `st` swept in memory with `threads` threads and chunks of `chunk` rows (0:
/// automatic).
sweep::MemorySweep swept(const study::Study& st, unsigned threads = 1, std::uint64_t chunk = 0) {
  sweep::MemorySweepOptions o;
  o.threads = threads;
  o.chunk_rows = chunk;
  return sweep::run_sweep_in_memory(st, o);
}

}  // namespace

TEST(SweepContinuation, CaseStudyAlongInclinationAgreesAndMostPredictionsCloseAtOnce) {
  // 2,001 inclinations (0.04 deg apart; studies/bench/million.yaml has 5,001, 0.016 deg), row by
  // row and in the row engine's pairs.
  for (const bool paired : {false, true}) {
    const AxisRun run = compare_along_inclination(vacts::testing::case_study_system(), 2001,
                                                  paired ? "case, pairs" : "case", paired);
    const double predicted = static_cast<double>(run.counts.hits + run.counts.misses);
    std::printf(
        "case study%s: %ld rows, %ld with other last bits; %lld predictions closed at once, "
        "%lld did not\n",
        paired ? " in pairs" : "", run.rows, run.differing, run.counts.hits, run.counts.misses);
    EXPECT_EQ(run.rows, 2001);
    EXPECT_GT(run.differing, 0) << "continuation changed no row: was it engaged?";
    // Most boundaries are predicted (all but a block's first row's, and in pairs its second's),
    // and a cubic through four rows 0.04 deg apart closes most of them in one step, also two
    // rows on: measured 0.9+ (0.8+ in pairs); a regression in the extrapolation or the
    // pair-first step would fall far below.
    EXPECT_GT(predicted, (paired ? 0.85 : 0.9) * 3 * run.rows);
    EXPECT_GT(static_cast<double>(run.counts.hits), 0.75 * predicted);
  }
}

TEST(SweepContinuation, RandomSystemsAlongInclinationAgree) {
  // Quadrotor 0 drawn at random (wide: narrow pieces, f_min near f_max, ratings; fixed exits on
  // every quadrotor for odd k), so that boundaries appear, vanish and change kind along the axis.
  const unsigned seed = 20261218u;
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  for (int k = 0; k < 6; ++k) {
    model::System s = vacts::testing::case_study_system();
    vacts::testing::randomize_quadrotor0(s, rng, k % 2, true);
    // Lockstep refinements (and so continuation) need one exit kind on every quadrotor.
    for (model::QuadrotorSlot& q : s.quadrotors) {
      q.winch.exit = s.quadrotors[0].winch.exit;
      q.winch.point = s.quadrotors[0].winch.point;
    }
    for (const bool paired : {false, true}) {
      const AxisRun run = compare_along_inclination(
          s, 2001, "system " + std::to_string(k) + (paired ? ", pairs" : ""), paired);
      std::printf("system %d%s: %ld rows, %ld with other last bits, %lld hits, %lld misses\n", k,
                  paired ? " in pairs" : "", run.rows, run.differing, run.counts.hits,
                  run.counts.misses);
    }
  }
}

TEST(SweepContinuation, OneTableWhateverTheThreadsAndChunks) {
  // 3 drum radii x 2 mount offsets x 150 inclinations: runs of 150 rows, blocks of 64 cut by them.
  const std::string axes =
      "  - {path: winch.drum_radius, values: {from: 0.01, to: 0.05, count: 3}}\n"
      "  - {path: winch.mount.offset, values: [[0, 0, 0], [0.03, 0, -0.05]]}\n"
      "  - {path: \"cables[*].inclination\", values: {from: 0, to: 80, count: 150}}\n";
  const std::string text = vacts::testing::case_study_text("continuation", axes);
  const study::Study plain = study::load_text(text, "continuation.yaml");
  const study::Study cont =
      study::load_text(text + "analysis: {continuation: true}\n", "continuation.yaml");
  const sweep::MemorySweep ref = swept(cont), without = swept(plain);
  ASSERT_EQ(ref.report.counts.error, 0u);
  EXPECT_TRUE(ref.metadata["conventions"].contains("continuation"));
  EXPECT_FALSE(without.metadata["conventions"].contains("continuation"));
  // The option asked on the command line (wrench::Options) is the study's key.
  sweep::MemorySweepOptions flag;
  flag.threads = 1;
  flag.analysis.continuation = true;
  EXPECT_EQ(sweep::run_sweep_in_memory(plain, flag).csv, ref.csv);
  for (const unsigned threads : {1u, 2u, 3u}) {
    for (const std::uint64_t chunk : {0ull, 1ull, 7ull, 64ull, 100ull, 1000ull}) {
      EXPECT_EQ(swept(cont, threads, chunk).csv, ref.csv)
          << threads << " threads, chunks of " << chunk;
    }
  }
  // Row by row against the table without: the block starts (index % 64 == 0, or the start of a
  // run of 150 inclinations) are the same text, and some other rows are not.
  const std::vector<std::string> a = lines_of(ref.csv), b = lines_of(without.csv);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 901u);
  EXPECT_EQ(a[0], b[0]);  // the header
  int differ = 0;
  for (std::size_t r = 0; r + 1 < a.size(); ++r) {
    if (r % sweep::kContinuationBlock == 0 || r % 150 == 0)
      EXPECT_EQ(a[r + 1], b[r + 1]) << "row " << r << " starts a block";
    differ += a[r + 1] != b[r + 1] ? 1 : 0;
  }
  EXPECT_GT(differ, 0);
}

TEST(SweepContinuation, CertifiedTablesAreOneTableToo) {
  // With --certify the cuts follow the refined boundaries (docs/model.md §11b): still a function
  // of the row index alone, with every row certified on the case study.
  const std::string axes =
      "  - {path: winch.drum_radius, values: {from: 0.01, to: 0.05, count: 2}}\n"
      "  - {path: \"cables[*].inclination\", values: {from: 0, to: 80, count: 300}}\n";
  const study::Study st = study::load_text(vacts::testing::case_study_text("certified", axes) +
                                               "analysis: {continuation: true, certify: true}\n",
                                           "certified.yaml");
  const sweep::MemorySweep ref = swept(st);
  EXPECT_EQ(ref.report.counts.uncertified, 0u);
  EXPECT_NE(ref.csv.find("certified_0"), std::string::npos);
  for (const unsigned threads : {2u, 3u}) {
    for (const std::uint64_t chunk : {1ull, 7ull, 100ull}) {
      EXPECT_EQ(swept(st, threads, chunk).csv, ref.csv)
          << threads << " threads, chunks of " << chunk;
    }
  }
}

TEST(SweepContinuation, BestYawSearchRunsWithoutIt) {
  // analysis: {yaw: optimal} (docs/model.md §12b): the yaw search's analyses are not consecutive
  // rows, so they run in a Workspace without continuation: the same yaws as without it, and the
  // row's final analysis continues (ends within 2e-9 N); one table for any threads and chunks.
  const std::string axes =
      "  - {path: \"cables[*].inclination\", values: {from: 20, to: 70, count: 24}}\n";
  const std::string text = vacts::testing::case_study_text("yaw", axes);
  const study::Study plain = study::load_text(text + "analysis: {yaw: optimal}\n", "yaw.yaml");
  const study::Study cont =
      study::load_text(text + "analysis: {yaw: optimal, continuation: true}\n", "yaw.yaml");
  const sweep::MemorySweep a = swept(plain), b = swept(cont);
  std::vector<std::vector<std::string>> ra, rb;
  for (const std::string& line : lines_of(a.csv))
    ra.push_back(csv_fields(line));
  for (const std::string& line : lines_of(b.csv))
    rb.push_back(csv_fields(line));
  ASSERT_EQ(ra.size(), rb.size());
  ASSERT_EQ(ra.size(), 25u);
  const std::vector<std::string>& header = ra[0];
  int differ = 0;
  for (std::size_t r = 1; r < ra.size(); ++r) {
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (header[k].rfind("yaw_", 0) == 0) EXPECT_EQ(ra[r][k], rb[r][k]) << header[k];
      if (header[k].rfind("tension_max_", 0) == 0 && ra[r][k] != rb[r][k]) {
        ++differ;
        EXPECT_NEAR(std::stod(ra[r][k]), std::stod(rb[r][k]), kEndTol) << header[k];
      }
    }
  }
  EXPECT_GT(differ, 0);
  for (const std::uint64_t chunk : {0ull, 7ull})
    EXPECT_EQ(swept(cont, 3, chunk).csv, b.csv) << "chunks of " << chunk;
}

TEST(SweepContinuation, RowsInAnyOrderGiveTheSameText) {
  // sweep::RowEngine (docs/sweep.md "Determinism"): a row evaluated out of order (a chunk, shard,
  // rank or resume that starts inside a block) re-evaluates its block's earlier rows first, so
  // its text is the one of the rows evaluated in order. Seeded shuffles of 300 rows, 3 slow-axis
  // runs of 100 inclinations.
  const std::string axes =
      "  - {path: winch.drum_radius, values: {from: 0.01, to: 0.05, count: 3}}\n"
      "  - {path: \"cables[*].inclination\", values: {from: 0, to: 80, count: 100}}\n";
  const study::Study st = study::load_text(
      vacts::testing::case_study_text("order", axes) + "analysis: {continuation: true}\n",
      "order.yaml");
  wrench::Options o;
  o.continuation = true;
  sweep::RowEngine in_order(st, o);
  std::vector<std::string> text;
  io::TextBuffer b;
  for (std::uint64_t r = 0; r < st.row_count(); ++r) {
    b.clear();
    in_order.row(r, b);
    text.emplace_back(b.view());
  }
  const unsigned seed = 7u;
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::vector<std::uint64_t> order(st.row_count());
  for (std::uint64_t r = 0; r < order.size(); ++r)
    order[r] = r;
  for (int pass = 0; pass < 2; ++pass) {
    std::shuffle(order.begin(), order.end(), rng);
    sweep::RowEngine shuffled(st, o);
    for (const std::uint64_t r : order) {
      b.clear();
      shuffled.row(r, b);
      EXPECT_EQ(std::string(b.view()), text[r]) << "row " << r;
    }
  }
}

TEST(SweepContinuation, AutomaticChunksAreWholeBlocks) {
  // So that an unsharded sweep's chunks start blocks and re-evaluate nothing (with continuation
  // or without: the automatic size does not depend on it).
  for (const std::uint64_t rows : {1ull, 100ull, 7790ull, 123457ull, 1000200ull, 1ull << 40}) {
    for (const unsigned workers : {1u, 2u, 3u, 64u}) {
      const std::uint64_t c = sweep::chunk_rows(0, rows, workers, true);
      EXPECT_EQ(c % sweep::kContinuationBlock, 0u) << rows << " rows, " << workers;
      EXPECT_GE(c, 64u);
      EXPECT_LE(c, 4096u);
      EXPECT_EQ(sweep::chunk_rows(0, rows, workers, false), c);
    }
  }
  // A chunk size asked for is rounded up to whole blocks with continuation, kept without.
  EXPECT_EQ(sweep::chunk_rows(1, 1000, 2, true), 64u);
  EXPECT_EQ(sweep::chunk_rows(64, 1000, 2, true), 64u);
  EXPECT_EQ(sweep::chunk_rows(65, 1000, 2, true), 128u);
  EXPECT_EQ(sweep::chunk_rows(4096, 1000, 2, true), 4096u);
  EXPECT_EQ(sweep::chunk_rows(65, 1000, 2, false), 65u);
  EXPECT_EQ(sweep::chunk_rows(1, 1000, 2, false), 1u);
}
