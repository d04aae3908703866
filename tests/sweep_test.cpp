// Sweep area: the batch engine behind `vacts sweep` and `vacts merge` (docs/model.md §8-§9,
// docs/sweep.md). Checks the table schema, byte-identical output for any thread count, chunk
// size, shard grouping (and MPI ranks when built with MPI), resume after SIGKILL and SIGINT, error
// rows, refusals, and the CSV numbers against an independent evaluation of the same rows.
#include "vacts/sweep/sweep.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/case_study.hpp"
#include "support/process.hpp"
#include "vacts/dynamics/manipulability.hpp"
#include "vacts/io/compression.hpp"
#include "vacts/io/files.hpp"
#include "vacts/io/merge.hpp"
#include "vacts/io/text.hpp"
#include "vacts/study/study.hpp"
#include "vacts/sweep/memory.hpp"
#include "vacts/sweep/row_engine.hpp"
#include "vacts/sweep/run.hpp"
#include "vacts/wrench/analysis.hpp"

namespace fs = std::filesystem;
using namespace vacts;
using vacts::testing::csv_fields;
using vacts::testing::lines_of;
using vacts::testing::run_vacts;
using vacts::testing::spawn_program;
using vacts::testing::spawn_slow_vacts;
using vacts::testing::wait_exit;
using vacts::testing::wait_for_checkpoint;
using vacts::testing::write_study;

namespace {

// The case study of docs/model.md §7 (3 quadrotors, point mass, tangent exit) with `sweep`.
std::string case_study(const std::string& name, const std::string& sweep) {
  return vacts::testing::case_study_text(name, sweep);
}

fs::path fresh_dir(const std::string& name) {
  return vacts::testing::fresh_dir("vacts_sweep_test", name);
}

std::string slurp(const fs::path& p) {
  return vacts::testing::read_text(p);
}

sweep::SweepReport sweep_into(const study::Study& s, const fs::path& out, unsigned threads,
                              std::uint64_t chunk = 0, sweep::Shard shard = {},
                              bool certify = false) {
  sweep::SweepOptions o;
  o.out_dir = out;
  o.threads = threads;
  o.chunk_rows = chunk;
  o.shard = shard;
  o.analysis.certify = certify;
  return sweep::run_sweep(s, o);
}

// Exact equality, NaN equal to NaN (an empty field reads back as NaN).
bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

}  // namespace

TEST(Sweep, ShardRowsTileTheTable) {
  for (std::uint64_t rows : {0ull, 1ull, 7ull, 10ull, 1000003ull}) {
    for (std::uint64_t n : {1ull, 2ull, 3ull, 16ull}) {
      std::uint64_t at = 0;
      for (std::uint64_t i = 0; i < n; ++i) {
        const io::ShardInfo s = sweep::shard_rows(rows, {i, n});
        EXPECT_EQ(s.row_begin, at);
        EXPECT_LE(s.row_end - s.row_begin, rows / n + 1);
        at = s.row_end;
      }
      EXPECT_EQ(at, rows);
    }
  }
  // No overflow near UINT64_MAX.
  const auto big = sweep::shard_rows(UINT64_MAX, {3, 4});
  EXPECT_EQ(big.row_end, UINT64_MAX);
  EXPECT_EQ(sweep::parse_shard("2/5").index, 2u);
  EXPECT_THROW(sweep::parse_shard("5/5"), sweep::SweepError);
  EXPECT_THROW(sweep::parse_shard("1/0"), sweep::SweepError);
  EXPECT_THROW(sweep::parse_shard("a/3"), sweep::SweepError);
  EXPECT_THROW(sweep::parse_shard("1/3x"), sweep::SweepError);
}

TEST(Sweep, SchemaPointMassVectorAxis) {
  const fs::path d = fresh_dir("schema");
  const study::Study s =
      study::load(write_study(d, case_study("schema", vacts::testing::kSmallSweep)).string());
  const sweep::SweepReport r = sweep_into(s, d / "out", 2);
  ASSERT_EQ(r.outcome, sweep::SweepOutcome::complete);
  const auto lines = lines_of(slurp(d / "out" / "results.csv"));
  ASSERT_EQ(lines.size(), 1 + 7 * 2 * 17u);
  EXPECT_EQ(lines[0],
            "index,winch.drum_radius,winch.mount.offset[0],winch.mount.offset[1],"
            "winch.mount.offset[2],cables[*].inclination,status,capacity_margin,"
            "tension_min_0,tension_max_0,limit_0,tension_min_1,tension_max_1,limit_1,"
            "tension_min_2,tension_max_2,limit_2,thrust_max_0,thrust_max_1,thrust_max_2,"
            "manipulability");
  // Row 1 * 17 + 3: drum radius 0.005, second offset, inclination 15 (last axis fastest).
  const auto f = csv_fields(lines[1 + 20]);
  ASSERT_EQ(f.size(), 21u);
  EXPECT_EQ(f[0], "20");
  EXPECT_EQ(f[1], "0.005");
  EXPECT_EQ(f[2], "0.03");
  EXPECT_EQ(f[4], "-0.05");
  EXPECT_EQ(f[5], "15");
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto g = csv_fields(lines[k]);
    ASSERT_EQ(g.size(), 21u) << lines[k];
    EXPECT_EQ(g[0], std::to_string(k - 1));
    EXPECT_TRUE(g[6] == "ok" || g[6] == "infeasible") << lines[k];
  }
  const auto j = nlohmann::json::parse(slurp(d / "out" / "results.json"));
  EXPECT_EQ(j["study"]["sha256"], s.sha256);
  EXPECT_EQ(j["study"]["rows"], 238);
  EXPECT_EQ(j["program"]["version"], VACTS_VERSION);
  EXPECT_EQ(j["rows"]["total"], 238);
  EXPECT_EQ(j["rows"]["ok"].get<std::uint64_t>() + j["rows"]["infeasible"].get<std::uint64_t>(),
            238u);
  EXPECT_EQ(j["columns"].size(), 21u);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_TRUE(j["conventions"].contains("gravity_m_s2"));
  EXPECT_TRUE(j["resolved"].is_object());
  EXPECT_FALSE(fs::exists(d / "out" / "results.csv.partial"));
  EXPECT_FALSE(fs::exists(d / "out" / "results.checkpoint.json"));
  // The best row is the largest margin of the table itself.
  double best = -std::numeric_limits<double>::infinity();
  std::uint64_t best_index = 0;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto g = csv_fields(lines[k]);
    double m = 0;
    ASSERT_TRUE(io::parse_double(g[7], m));
    if (g[6] == "ok" && m > best) {
      best = m;
      best_index = k - 1;
    }
  }
  ASSERT_TRUE(j["best"].is_object());
  EXPECT_EQ(j["best"]["index"], best_index);
  EXPECT_EQ(j["best"]["capacity_margin"].get<double>(), best);
  EXPECT_EQ(j["best"]["axes"]["cables[*].inclination"].get<double>(),
            5.0 * static_cast<double>(best_index % 17));
  fs::remove_all(d);
}

TEST(Sweep, NumbersAreThoseOfAnIndependentEvaluation) {
  // Each CSV row must read back to exactly what analyze + manipulability give for that row's
  // System, built here from the base with apply_row (one fresh copy per row, no reuse).
  const fs::path d = fresh_dir("numbers");
  const study::Study s =
      study::load(write_study(d, case_study("numbers", vacts::testing::kSmallSweep)).string());
  sweep_into(s, d / "out", 2, 16);
  const auto lines = lines_of(slurp(d / "out" / "results.csv"));
  wrench::Workspace ws(s.system);
  for (std::uint64_t r = 0; r < s.row_count(); r += 13) {
    model::System sys = s.system;
    s.apply_row(r, sys);
    const wrench::Analysis& a = wrench::analyze(sys, ws);
    const auto f = csv_fields(lines[1 + r]);
    double v = 0;
    ASSERT_TRUE(io::parse_double(f[7], v));
    EXPECT_EQ(f[6], a.status == wrench::Status::ok ? "ok" : "infeasible");
    EXPECT_TRUE(same(v, a.capacity_margin)) << "row " << r;  // exact: round-trip numbers
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(io::parse_double(f[8 + 3 * i + 1], v));
      EXPECT_TRUE(same(v, a.cables[static_cast<std::size_t>(i)].tension_max)) << "row " << r;
      EXPECT_EQ(f[8 + 3 * i + 2], io::limit_word(a.cables[static_cast<std::size_t>(i)].limit));
    }
    ASSERT_TRUE(io::parse_double(f[17], v));
    EXPECT_TRUE(same(v, a.quadrotors[0].thrust_max)) << "row " << r;
    ASSERT_TRUE(io::parse_double(f[20], v));
    const double w = dynamics::manipulability(sys, true);
    if (std::isnan(w)) {
      EXPECT_TRUE(f[20].empty());
    } else {
      EXPECT_EQ(v, w) << "row " << r;
    }
  }
  fs::remove_all(d);
}

TEST(Sweep, SharedCablesAndRigidPayloadColumns) {
  const fs::path d = fresh_dir("shapes");
  // s_j = 2: cables 0 and 1 end on quadrotor 0 (two quadrotors, three cables), along one direction
  // so that they meet there at every swept inclination (docs/model.md §10b).
  const std::string shared = R"(vacts: 1
name: shared
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, axial_offset: 0.02}
  payload: {type: point, mass: 0.5}
  cables:
    - {quadrotor: 0, azimuth: 0,   inclination: 40}
    - {quadrotor: 0, azimuth: 0,   inclination: 40}
    - {quadrotor: 1, azimuth: -135, inclination: 40}
sweep:
  - {path: "cables[*].inclination", values: [30, 45]}
)";
  const study::Study a = study::load(write_study(d, shared).string());
  sweep_into(a, d / "shared", 1);
  auto lines = lines_of(slurp(d / "shared" / "results.csv"));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "index,cables[*].inclination,status,capacity_margin,tension_min_0,tension_max_0,"
            "limit_0,tension_min_1,tension_max_1,limit_1,tension_min_2,tension_max_2,limit_2,"
            "thrust_max_0,thrust_max_1,manipulability");
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto f = csv_fields(lines[k]);
    ASSERT_EQ(f.size(), 16u);
    EXPECT_TRUE(f.back().empty()) << "manipulability applies to s_j = 1 only: " << lines[k];
  }
  const std::string rigid = R"(vacts: 1
name: rigid
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  payload:
    type: rigid
    mass: 0.5
    inertia: [0.01, 0.01, 0.01]
    attachments: [[0.2, 0, 0], [-0.1, 0.17, 0], [-0.1, -0.17, 0]]
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: 0,    inclination: 40}
    - {quadrotor: 1, attachment: 1, azimuth: 120,  inclination: 40}
    - {quadrotor: 2, attachment: 2, azimuth: -120, inclination: 40}
sweep:
  - {path: "payload.mass", values: [0.3, 0.6, 0.9]}
)";
  const study::Study b = study::load(write_study(d, rigid).string());
  sweep_into(b, d / "rigid", 2);
  lines = lines_of(slurp(d / "rigid" / "results.csv"));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(csv_fields(lines[0]).size(), 1 + 1 + 2 + 9 + 3 + 1u);
  EXPECT_EQ(csv_fields(lines[0])[1], "payload.mass");
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto f = csv_fields(lines[k]);
    ASSERT_EQ(f.size(), 17u);
    EXPECT_TRUE(f.back().empty()) << "no manipulability for a rigid payload: " << lines[k];
  }
  fs::remove_all(d);
}

TEST(Sweep, SameBytesForAnyThreadCountAndChunkSize) {
  const fs::path d = fresh_dir("threads");
  const study::Study s =
      study::load(write_study(d, case_study("threads", vacts::testing::kSmallSweep)).string());
  sweep_into(s, d / "t1", 1);
  sweep_into(s, d / "t2", 2, 7);  // many small chunks, out of order completion
  sweep_into(s, d / "t3", 3, 100);
  const std::string one = slurp(d / "t1" / "results.csv");
  EXPECT_EQ(one, slurp(d / "t2" / "results.csv"));
  EXPECT_EQ(one, slurp(d / "t3" / "results.csv"));
  // With a progress line the rows of a chunk go two at a time between its updates (odd chunks
  // end on a row alone): the same bytes.
  std::FILE* line = std::tmpfile();
  ASSERT_NE(line, nullptr);
  sweep::SweepOptions o;
  o.out_dir = d / "progress";
  o.threads = 2;
  o.chunk_rows = 7;
  o.progress = line;
  ASSERT_EQ(sweep::run_sweep(s, o).outcome, sweep::SweepOutcome::complete);
  EXPECT_GT(std::ftell(line), 0);  // the line was drawn: the progress path ran
  std::fclose(line);
  EXPECT_EQ(one, slurp(d / "progress" / "results.csv"));
  fs::remove_all(d);
}

TEST(Sweep, CertifiedTableSameForAnyThreadCountChunkAndShard) {
  // docs/model.md §11, docs/sweep.md: the certification keeps per-thread scratch (segments, the
  // scan's boundaries) that every tension interval resets, so a row's result cannot depend on
  // which thread computed it or what that thread computed before: 1, 2 and 3 threads, small
  // chunks completing out of order, and three shards merged give the same bytes and counts.
  const fs::path d = fresh_dir("certified_threads");
  const study::Study s = study::load(
      write_study(d, case_study("certified_threads", vacts::testing::kSmallSweep)).string());
  const auto r1 = sweep_into(s, d / "t1", 1, 0, {}, true);
  const auto r2 = sweep_into(s, d / "t2", 2, 7, {}, true);
  const auto r3 = sweep_into(s, d / "t3", 3, 100, {}, true);
  const std::string one = slurp(d / "t1" / "results.csv");
  EXPECT_NE(one.find(",limit_2,certified_2,"), std::string::npos);  // the flags travel too
  EXPECT_EQ(one, slurp(d / "t2" / "results.csv"));
  EXPECT_EQ(one, slurp(d / "t3" / "results.csv"));
  EXPECT_EQ(r1.counts.uncertified, r2.counts.uncertified);
  EXPECT_EQ(r1.counts.uncertified, r3.counts.uncertified);
  std::vector<fs::path> dirs;
  for (std::uint64_t i = 0; i < 3; ++i) {
    dirs.push_back(d / ("s" + std::to_string(i)));
    sweep_into(s, dirs.back(), 2, 5, {i, 3}, true);
  }
  io::merge_tables(dirs, d / "merged");
  EXPECT_EQ(slurp(d / "merged" / "results.csv"), one);
  const auto a = nlohmann::json::parse(slurp(d / "t1" / "results.json"));
  const auto b = nlohmann::json::parse(slurp(d / "merged" / "results.json"));
  EXPECT_EQ(a["rows"], b["rows"]);
  fs::remove_all(d);
}

TEST(Sweep, ThreeShardsMergedEqualOneRun) {
  const fs::path d = fresh_dir("shards");
  const study::Study s =
      study::load(write_study(d, case_study("shards", vacts::testing::kSmallSweep)).string());
  sweep_into(s, d / "whole", 2);
  std::vector<fs::path> dirs;
  for (std::uint64_t i = 0; i < 3; ++i) {
    dirs.push_back(d / ("s" + std::to_string(i)));
    const auto r = sweep_into(s, dirs.back(), 1, 0, {i, 3});
    EXPECT_EQ(r.shard.row_end - r.shard.row_begin, r.counts.total());
  }
  io::merge_tables({dirs[2], dirs[0], dirs[1]}, d / "merged");
  EXPECT_EQ(slurp(d / "merged" / "results.csv"), slurp(d / "whole" / "results.csv"));
  const auto a = nlohmann::json::parse(slurp(d / "whole" / "results.json"));
  const auto b = nlohmann::json::parse(slurp(d / "merged" / "results.json"));
  EXPECT_EQ(a["rows"], b["rows"]);
  EXPECT_EQ(a["best"], b["best"]);
  EXPECT_EQ(a["shard"], b["shard"]);
  EXPECT_EQ(a["resolved"], b["resolved"]);
  // Through the program too.
  EXPECT_EQ(run_vacts({"merge", dirs[0].string(), dirs[1].string(), dirs[2].string(), "--out",
                       (d / "merged2").string()},
                      d),
            0);
  EXPECT_EQ(slurp(d / "merged2" / "results.csv"), slurp(d / "whole" / "results.csv"));
  // A missing shard is refused with status 2.
  EXPECT_EQ(
      run_vacts({"merge", dirs[0].string(), dirs[2].string(), "--out", (d / "merged3").string()},
                d),
      2);
  fs::remove_all(d);
}

TEST(Sweep, RowLimitNeedsForce) {
  const fs::path d = fresh_dir("limit");
  const study::Study s =
      study::load(write_study(d, case_study("limit", vacts::testing::kSmallSweep)).string());
  sweep::SweepOptions o;
  o.out_dir = d / "out";
  o.row_limit = 100;  // the study has 238 rows
  EXPECT_THROW(sweep::run_sweep(s, o), study::Error);
  EXPECT_FALSE(fs::exists(d / "out" / "results.csv.partial"));  // refused before any row
  o.force = true;
  EXPECT_EQ(sweep::run_sweep(s, o).counts.total(), 238u);
  // The program's limit is 10^9: 2 x 10^5 x 10^5 rows are refused without --force (status 2).
  const std::string huge = case_study("huge",
                                      "  - {path: winch.drum_radius, values: {from: 0.01, to: "
                                      "0.05, count: 100000}}\n"
                                      "  - {path: \"cables[*].inclination\", values: {from: 0, "
                                      "to: 80, count: 100000}}\n");
  const fs::path hs = d / "huge.yaml";
  std::ofstream(hs) << huge;
  EXPECT_EQ(run_vacts({"sweep", hs.string(), "--out", (d / "huge").string()}, d), 2);
  EXPECT_FALSE(fs::exists(d / "huge" / "results.csv.partial"));
  EXPECT_NE(slurp(d / "stderr.txt").find("--force"), std::string::npos) << slurp(d / "stderr.txt");
  fs::remove_all(d);
}

TEST(Sweep, RowsInPairsGiveEachRowsOwnText) {
  // RowEngine::rows evaluates two rows at a time where every quadrotor holds one cable
  // (wrench::analyze_pair); each row's text must be the one RowEngine::row gives it alone, byte
  // for byte: error rows (a cross-field rule broken) next to good ones, infeasible rows, with and
  // without certification, a rigid payload, and ranges that start or end on an odd row.
  const std::string axes =
      "  - {path: quadrotor.thrust_min, values: [0, 3]}\n"
      "  - {path: quadrotor.thrust_max, values: [2, 4.5]}\n"
      "  - {path: \"cables[*].inclination\", values: {from: 0, to: 80, count: 9}}\n";
  const study::Study point = study::load_text(case_study("pairs", axes), "pairs.yaml");
  const study::Study rigid =
      study::load(std::string(VACTS_SOURCE_DIR) + "/tests/data/good/rigid.yaml");
  int compared = 0, errors = 0;
  for (const study::Study* st : {&point, &rigid}) {
    for (const bool certify : {false, true}) {
      wrench::Options o;
      o.certify = certify;
      sweep::RowEngine alone(*st, o);
      std::vector<std::string> text;
      std::vector<io::RowStatus> status;
      io::TextBuffer b;
      for (std::uint64_t r = 0; r < st->row_count(); ++r) {
        b.clear();
        status.push_back(alone.row(r, b));
        text.emplace_back(b.view());
        errors += status.back() == io::RowStatus::error ? 1 : 0;
      }
      const std::uint64_t n = st->row_count();
      for (const auto& [begin, end] : std::vector<std::pair<std::uint64_t, std::uint64_t>>{
               {0, n}, {1, n}, {3, n - 2}, {5, 6}}) {
        sweep::RowEngine paired(*st, o);
        io::TextBuffer out;
        io::StatusCounts counts;
        io::BestRow best;
        paired.rows(begin, end, out, counts, best);
        std::string expect;
        io::StatusCounts want;
        for (std::uint64_t r = begin; r < end; ++r) {
          expect += text[r];
          want.add(status[r]);
        }
        ASSERT_EQ(std::string(out.view()), expect)
            << st->name << (certify ? " certified" : "") << " rows " << begin << ".." << end;
        EXPECT_EQ(counts.ok, want.ok);
        EXPECT_EQ(counts.infeasible, want.infeasible);
        EXPECT_EQ(counts.error, want.error);
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 16);
  EXPECT_GT(errors, 0);  // the error rows were exercised
}

TEST(Sweep, ErrorRowKeepsTheRunGoingAndExitsOne) {
  // thrust_min and thrust_max are each valid against the base, but the row (3, 2) breaks
  // thrust_min <= thrust_max: an error row; every other row is evaluated as usual.
  const fs::path d = fresh_dir("errors");
  const fs::path p =
      write_study(d, case_study("errors",
                                "  - {path: quadrotor.thrust_min, values: [0, 3]}\n"
                                "  - {path: quadrotor.thrust_max, values: [2, 4.5]}\n"));
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", (d / "out").string()}, d), 1);
  const auto lines = lines_of(slurp(d / "out" / "results.csv"));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(csv_fields(lines[3])[3].rfind("error: ", 0), 0u) << lines[3];  // row 2: (3, 2)
  EXPECT_NE(lines[3].find("thrust_min"), std::string::npos) << lines[3];
  EXPECT_EQ(csv_fields(lines[3]).size(), csv_fields(lines[0]).size());
  for (int k : {1, 2, 4}) {
    const auto f = csv_fields(lines[static_cast<std::size_t>(k)]);
    EXPECT_TRUE(f[3] == "ok" || f[3] == "infeasible") << lines[static_cast<std::size_t>(k)];
  }
  const auto j = nlohmann::json::parse(slurp(d / "out" / "results.json"));
  EXPECT_EQ(j["rows"]["error"], 1);
  EXPECT_EQ(j["rows"]["total"], 4);
  fs::remove_all(d);
}

namespace {
// 19,200 rows (about 4 MB of CSV): big enough for a write to fail part-way under `ulimit -f 256`,
// and interrupted mid-run by the tests below (interruptible_sweep), small enough for the suite.
const std::string kLongSweep =
    "  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: 60}}\n"
    "  - {path: winch.mount.rot_z, values: [0, 30, 60, 90]}\n"
    "  - {path: \"cables[*].inclination\", values: {from: 0, to: 80, count: 80}}\n";

// Starts `vacts sweep study --out out` on one thread (64-row chunks, each followed by a 2 ms pause
// so that the run lasts about 0.6 s on any machine; a checkpoint every 20 ms) and waits until 128
// rows are checkpointed: a run to interrupt mid-way. Returns its pid, or -1 (the run killed) when
// it never checkpointed.
pid_t interruptible_sweep(const fs::path& study, const std::string& out, const fs::path& dir) {
  const pid_t pid = spawn_slow_vacts({"sweep", study.string(), "--out", out, "--threads", "1",
                                      "--chunk-rows", "64", "--checkpoint-interval", "0.02"},
                                     dir, 2.0);
  if (pid > 0 && wait_for_checkpoint(out, 128) > 0) return pid;
  if (pid > 0) {
    ::kill(pid, SIGKILL);
    wait_exit(pid);
  }
  return -1;
}
}  // namespace

TEST(Sweep, ResumeAfterSigkillGivesTheSameBytes) {
  const fs::path d = fresh_dir("sigkill");
  const fs::path p = write_study(d, case_study("long", kLongSweep));
  const std::string out = (d / "out").string();
  const pid_t pid = interruptible_sweep(p, out, d);
  ASSERT_GT(pid, 0) << "the sweep never checkpointed";
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
  ASSERT_TRUE(fs::exists(d / "out" / "results.csv.partial"));
  ASSERT_FALSE(fs::exists(d / "out" / "results.csv")) << "killed too late: make the sweep longer";
  // Rows written after the last checkpoint are cut; a torn last line too.
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume", "--threads", "2"}, d), 0)
      << slurp(d / "stderr.txt");
  const study::Study s = study::load(p.string());
  sweep_into(s, d / "ref", 2);
  EXPECT_EQ(slurp(d / "out" / "results.csv"), slurp(d / "ref" / "results.csv"));
  const auto a = nlohmann::json::parse(slurp(d / "out" / "results.json"));
  const auto b = nlohmann::json::parse(slurp(d / "ref" / "results.json"));
  EXPECT_EQ(a["rows"], b["rows"]);
  EXPECT_EQ(a["best"], b["best"]);
  EXPECT_EQ(a["resumed"], true);
  fs::remove_all(d);
}

TEST(Sweep, SigintKeepsAResumablePartial) {
  const fs::path d = fresh_dir("sigint");
  const fs::path p = write_study(d, case_study("long", kLongSweep));
  const std::string out = (d / "out").string();
  const pid_t pid = interruptible_sweep(p, out, d);
  ASSERT_GT(pid, 0) << "the sweep never checkpointed";
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 130);
  EXPECT_FALSE(fs::exists(d / "out" / "results.csv"));
  ASSERT_TRUE(fs::exists(d / "out" / "results.csv.partial"));
  // The partial holds exactly the checkpointed rows, all complete lines.
  const auto ck = nlohmann::json::parse(slurp(d / "out" / "results.checkpoint.json"));
  const std::string partial = slurp(d / "out" / "results.csv.partial");
  EXPECT_EQ(partial.size(), ck["bytes"].get<std::uint64_t>());
  EXPECT_EQ(static_cast<std::uint64_t>(std::count(partial.begin(), partial.end(), '\n')),
            1 + ck["rows_done"].get<std::uint64_t>());
  EXPECT_NE(slurp(d / "stderr.txt").find("--resume"), std::string::npos);
  // Without --resume the unfinished sweep is protected.
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out}, d), 2);
  EXPECT_NE(slurp(d / "stderr.txt").find("--resume"), std::string::npos);
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume"}, d), 0);
  const study::Study s = study::load(p.string());
  sweep_into(s, d / "ref", 2);
  EXPECT_EQ(slurp(d / "out" / "results.csv"), slurp(d / "ref" / "results.csv"));
  fs::remove_all(d);
}

TEST(Sweep, ResumeRefusesAChangedStudyOrOtherOptions) {
  const fs::path d = fresh_dir("changed");
  const std::string text = case_study("changed", kLongSweep);
  const fs::path p = write_study(d, text);
  const std::string out = (d / "out").string();
  const pid_t pid = interruptible_sweep(p, out, d);
  ASSERT_GT(pid, 0) << "the sweep never checkpointed";
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit(pid), 130);
  ASSERT_TRUE(fs::exists(d / "out" / "results.csv.partial"));
  // The same study with a changed value (same shape, other sha256).
  std::string changed = text;
  changed.replace(changed.find("mass: 1.0}"), 10, "mass: 1.1}");
  std::ofstream(p) << changed;
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume"}, d), 2);
  EXPECT_NE(slurp(d / "stderr.txt").find("study file changed"), std::string::npos)
      << slurp(d / "stderr.txt");
  // Back to the original study, but another shard: refused too.
  std::ofstream(p) << text;
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume", "--shard", "1/2"}, d), 2);
  EXPECT_NE(slurp(d / "stderr.txt").find("options differ"), std::string::npos)
      << slurp(d / "stderr.txt");
  // A truncated partial (shorter than its checkpoint) is refused, not silently continued.
  const std::string partial = slurp(d / "out" / "results.csv.partial");
  std::ofstream(d / "out" / "results.csv.partial", std::ios::binary | std::ios::trunc)
      << partial.substr(0, partial.size() / 2);
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume"}, d), 2);
  EXPECT_NE(slurp(d / "stderr.txt").find("shorter"), std::string::npos) << slurp(d / "stderr.txt");
  EXPECT_FALSE(fs::exists(d / "out" / "results.csv"));
  fs::remove_all(d);
}

TEST(Sweep, ChunkDelayHookKeepsTheTableAndRefusesBadValues) {
  // VACTS_TEST_CHUNK_DELAY_MS (the interrupt tests' pause after each chunk) must not change a
  // byte of the table; a value that is not milliseconds in [0, 10000] is bad input (status 2)
  // naming the variable, before anything is written.
  const fs::path d = fresh_dir("chunk_delay");
  const fs::path p = write_study(d, case_study("chunk_delay", vacts::testing::kSmallSweep));
  const pid_t slow = spawn_slow_vacts(
      {"sweep", p.string(), "--out", (d / "slow").string(), "--chunk-rows", "50"}, d, 1.0);
  ASSERT_EQ(wait_exit(slow), 0) << slurp(d / "stderr.txt");
  ASSERT_EQ(run_vacts({"sweep", p.string(), "--out", (d / "plain").string()}, d), 0);
  EXPECT_EQ(slurp(d / "slow" / "results.csv"), slurp(d / "plain" / "results.csv"));
  for (const char* bad : {"abc", "-1", "nan", "1e9", "5ms"}) {
    const pid_t pid =
        vacts::testing::spawn_vacts({"sweep", p.string(), "--out", (d / "bad").string()}, d,
                                    {std::string("VACTS_TEST_CHUNK_DELAY_MS=") + bad});
    EXPECT_EQ(wait_exit(pid), 2) << bad;
    EXPECT_NE(slurp(d / "stderr.txt").find("VACTS_TEST_CHUNK_DELAY_MS: expected milliseconds"),
              std::string::npos)
        << bad << ": " << slurp(d / "stderr.txt");
    EXPECT_FALSE(fs::exists(d / "bad")) << bad;
  }
  fs::remove_all(d);
}

TEST(Sweep, UnwritableOutputFolderIsBadInput) {
  const fs::path d = fresh_dir("unwritable");
  const fs::path p = write_study(d, case_study("unwritable", vacts::testing::kSmallSweep));
  // A folder below a regular file cannot be created, even by root.
  std::ofstream(d / "file") << "x";
  const fs::path out = d / "file" / "out";
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out.string()}, d), 2);
  EXPECT_NE(slurp(d / "stderr.txt").find("cannot write results"), std::string::npos)
      << slurp(d / "stderr.txt");
  EXPECT_FALSE(fs::exists(out / "results.csv"));
  if (::geteuid() != 0) {
    fs::create_directories(d / "ro");
    fs::permissions(d / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", (d / "ro").string()}, d), 2);
    EXPECT_FALSE(fs::exists(d / "ro" / "results.csv"));
    fs::permissions(d / "ro", fs::perms::owner_all);
  }
  fs::remove_all(d);
}

TEST(Sweep, WriteFailureMidRunKeepsNoFinalTableAndResumes) {
  // A file-size limit (ulimit -f, SIGXFSZ ignored) makes a write fail with EFBIG part-way, as a
  // full disk does with ENOSPC: exit status 1, a clear message, no results.csv, and --resume
  // completes the table once there is room.
  const fs::path d = fresh_dir("full");
  const fs::path p = write_study(d, case_study("full", kLongSweep));
  const std::string out = (d / "out").string();
  const std::string cmd = "trap '' XFSZ; ulimit -f 256; exec '" + std::string(VACTS_EXECUTABLE) +
                          "' sweep '" + p.string() + "' --out '" + out + "' --threads 1";
  const pid_t pid = spawn_program({"/bin/sh", "-c", cmd}, {"", d / "stderr.txt"});
  ASSERT_GT(pid, 0);
  EXPECT_EQ(wait_exit(pid), 1);
  const std::string err = slurp(d / "stderr.txt");
  EXPECT_NE(err.find("results.csv.partial: cannot write: File too large"), std::string::npos)
      << err;
  EXPECT_NE(err.find("--resume"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "out" / "results.csv"));
  EXPECT_TRUE(fs::exists(d / "out" / "results.csv.partial"));
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume"}, d), 0)
      << slurp(d / "stderr.txt");
  const study::Study s = study::load(p.string());
  sweep_into(s, d / "ref", 2);
  EXPECT_EQ(slurp(d / "out" / "results.csv"), slurp(d / "ref" / "results.csv"));
  fs::remove_all(d);
}

#ifdef VACTS_HAVE_MPI
TEST(Sweep, MpiRanksWriteTheSingleProcessTable) {
  const fs::path d = fresh_dir("mpi");
  const fs::path p = write_study(d, case_study("mpi", vacts::testing::kSmallSweep));
  const study::Study s = study::load(p.string());
  sweep_into(s, d / "single", 2);
  const pid_t pid = spawn_program(
      {"mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", VACTS_EXECUTABLE, "sweep",
       p.string(), "--out", (d / "mpi").string(), "--chunk-rows", "16"},
      {}, true);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(wait_exit(pid), 0);
  EXPECT_EQ(slurp(d / "mpi" / "results.csv"), slurp(d / "single" / "results.csv"));
  const auto j = nlohmann::json::parse(slurp(d / "mpi" / "results.json"));
  EXPECT_EQ(j["ranks"], 2);
  fs::remove_all(d);
}
#endif

TEST(Sweep, InMemoryKeepsWhatTheOutputOptionsKeep) {
  // docs/model.md §14-§15: the in-memory table (the Python module's vacts.sweep) is the text
  // run_sweep writes to results.csv under the same output options, given in the options or by
  // the study's `output:` section, and its metadata records what was kept as results.json does.
  const fs::path d = fresh_dir("memory_output");
  const std::string base = case_study("memory_output", vacts::testing::kSmallSweep);
  const study::Study plain = study::load(write_study(d, base).string());
  ASSERT_EQ(sweep_into(plain, d / "plain", 1).outcome, sweep::SweepOutcome::complete);
  const std::string plain_csv = slurp(d / "plain" / "results.csv");
  struct Case {
    std::string yaml;  // an `output:` section
    bool in_study;     // in the study, else as the options' override
  };
  const std::vector<Case> cases = {
      {"output: {columns: [capacity_margin, status], filter: 'capacity_margin > 0.1', "
       "digits: 4}\n",
       false},
      {"output: {top: {by: capacity_margin, n: 9, order: min}, filter: 'status == ok', "
       "digits: 3}\n",
       true},
      {"output: {columns: [tension_max_1, limit_1], top: {by: tension_max_1, n: 4}}\n", false},
      {"output: {digits: 2}\n", true},
      {"output: {compress: gzip}\n", true},  // in memory the whole table, never compressed
      {"output: {compress: zstd}\n", false},
  };
  int k = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.yaml);
    const study::Study with = study::load(write_study(d, base + c.yaml).string());
    const std::shared_ptr<const study::OutputSpec> spec =
        std::make_shared<study::OutputSpec>(*with.output);
    const study::Study& s = c.in_study ? with : plain;
    sweep::SweepOptions o;
    o.out_dir = d / ("out" + std::to_string(k++));
    o.threads = 2;
    if (!c.in_study) o.output = spec;
    const sweep::SweepReport r = sweep::run_sweep(s, o);
    ASSERT_EQ(r.outcome, sweep::SweepOutcome::complete);
    const auto meta = nlohmann::json::parse(slurp(o.out_dir / "results.json"));
    sweep::MemorySweepOptions m;
    m.threads = 3;
    if (!c.in_study) m.output = spec;
    const sweep::MemorySweep mem = sweep::run_sweep_in_memory(s, m);
    if (spec->compress != "none") {
      EXPECT_EQ(mem.csv, plain_csv);
      EXPECT_FALSE(mem.metadata.contains("output"));
      // On disk: the file results.json names, the whole table once decompressed.
      const std::string file = meta["output"]["file"].get<std::string>();
      EXPECT_EQ(file, spec->compress == "gzip" ? "results.csv.gz" : "results.csv.zst");
      io::TableReader in(o.out_dir / file);
      std::string disk;
      std::vector<char> buf(1 << 16);
      for (std::size_t n; (n = in.read(buf.data(), buf.size())) > 0;)
        disk.append(buf.data(), n);
      EXPECT_EQ(disk, plain_csv);
      continue;
    }
    EXPECT_EQ(mem.csv, slurp(o.out_dir / "results.csv"));
    ASSERT_TRUE(meta.contains("output"));
    EXPECT_EQ(mem.metadata["output"], meta["output"]);
    EXPECT_EQ(mem.metadata["conventions"], meta["conventions"]);
    EXPECT_LE(meta["output"]["rows_written"].get<std::uint64_t>(),
              meta["output"]["rows_computed"].get<std::uint64_t>());
    EXPECT_NE(mem.csv, plain_csv);  // each section keeps less, or other digits
  }
  fs::remove_all(d);
}
