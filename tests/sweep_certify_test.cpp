// Certified sweeps (docs/model.md §9, §11; docs/sweep.md): the certified_<i> columns of
// `vacts sweep --certify`, what the default table keeps, a tangency flagged and counted, a filter
// on the flags, and a certified resume after SIGKILL. (The thread/chunk/shard identity of
// certified tables is in sweep_test.cpp; the CLI and MPI variants in tests/cli/.)
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/case_study.hpp"
#include "support/process.hpp"
#include "vacts/study/study.hpp"
#include "vacts/sweep/run.hpp"
#include "vacts/wrench/analysis.hpp"

namespace fs = std::filesystem;
using namespace vacts;
using vacts::testing::csv_fields;
using vacts::testing::lines_of;
using vacts::testing::run_vacts;
using vacts::testing::spawn_slow_vacts;
using vacts::testing::wait_exit;
using vacts::testing::wait_for_checkpoint;
using vacts::testing::write_study;

namespace {

std::string case_study(const std::string& name, const std::string& sweep) {
  return vacts::testing::case_study_text(name, sweep);
}

// 19,200 rows (about 0.2 s certified): interrupted mid-run below.
const std::string kLongSweep =
    "  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: 60}}\n"
    "  - {path: winch.mount.rot_z, values: [0, 30, 60, 90]}\n"
    "  - {path: \"cables[*].inclination\", values: {from: 0, to: 80, count: 80}}\n";

fs::path fresh_dir(const std::string& name) {
  return vacts::testing::fresh_dir("vacts_sweep_certify_test", name);
}

std::string slurp(const fs::path& p) {
  return vacts::testing::read_text(p);
}

}  // namespace

/// A table's text without the columns whose names start with `prefix` (header and rows; for
/// tables without quoted fields).
std::string without_columns(const std::string& table, const std::string& prefix) {
  std::string out;
  std::vector<bool> keep;
  for (const std::string& line : lines_of(table)) {
    const std::vector<std::string> f = csv_fields(line);
    if (keep.empty()) {
      for (const std::string& name : f)
        keep.push_back(name.rfind(prefix, 0) != 0);
    }
    bool first = true;
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (!keep[k]) continue;
      out += (first ? "" : ",") + f[k];
      first = false;
    }
    out += '\n';
  }
  return out;
}

TEST(SweepCertify, CertificationCountsAndTheDefaultKeepsTheTable) {
  // docs/model.md §11: with --certify every tension interval of the case study is certified
  // (rows.uncertified 0, every certified_<i> column 1); the default (no certification) writes no
  // certified_<i> column and otherwise the same bytes (no row needs a correction), with every
  // row counted as uncertified and the setting in the conventions.
  const fs::path d = fresh_dir("certify");
  const fs::path st = write_study(d, case_study("certify", vacts::testing::kSmallSweep));
  ASSERT_EQ(
      run_vacts({"sweep", st.string(), "--out", (d / "on").string(), "--no-progress", "--certify"},
                d),
      0);
  ASSERT_EQ(run_vacts({"sweep", st.string(), "--out", (d / "off").string(), "--no-progress"}, d),
            0);
  const std::string on_csv = slurp(d / "on" / "results.csv"),
                    off_csv = slurp(d / "off" / "results.csv");
  EXPECT_EQ(off_csv.find("certified"), std::string::npos);
  EXPECT_EQ(without_columns(on_csv, "certified_"), off_csv);
  const std::vector<std::string> rows = lines_of(on_csv);
  const std::vector<std::string> header = csv_fields(rows[0]);
  std::vector<std::size_t> flags;
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k].rfind("certified_", 0) == 0) {
      flags.push_back(k);
      EXPECT_EQ(header[k - 1], "limit_" + header[k].substr(10));  // right after limit_<i>
    }
  }
  ASSERT_EQ(flags.size(), 3u);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    for (const std::size_t k : flags)
      EXPECT_EQ(csv_fields(rows[r])[k], "1") << rows[r];
  }
  const auto on = nlohmann::json::parse(slurp(d / "on" / "results.json"));
  const auto off = nlohmann::json::parse(slurp(d / "off" / "results.json"));
  EXPECT_EQ(on["rows"]["uncertified"], 0);
  EXPECT_EQ(off["rows"]["uncertified"], off["rows"]["total"]);
  EXPECT_EQ(on["conventions"]["certified_tension_intervals"], true);
  EXPECT_EQ(off["conventions"]["certified_tension_intervals"], false);
  EXPECT_EQ(on["columns"].size(), header.size());
  // The study's own `analysis: {certify: true}` (docs/study-format.md) writes the bytes of
  // --certify, with or without the flag, and resuming it with the flag given is the same setting.
  const fs::path asked = write_study(
      d, case_study("certify", vacts::testing::kSmallSweep) + "analysis: {certify: true}\n");
  ASSERT_EQ(
      run_vacts({"sweep", asked.string(), "--out", (d / "study").string(), "--no-progress"}, d), 0);
  EXPECT_EQ(slurp(d / "study" / "results.csv"), on_csv);
  ASSERT_EQ(run_vacts({"sweep", asked.string(), "--out", (d / "both").string(), "--no-progress",
                       "--certify"},
                      d),
            0);
  EXPECT_EQ(slurp(d / "both" / "results.csv"), on_csv);
  const auto by_study = nlohmann::json::parse(slurp(d / "study" / "results.json"));
  EXPECT_EQ(by_study["conventions"]["certified_tension_intervals"], true);
  EXPECT_EQ(by_study["rows"]["uncertified"], 0);
  // The report carries the settings the rows ran with, the study's section applied (the CLI's
  // closing line and results.json read them): certified here without asking in the options.
  sweep::SweepOptions o;
  o.out_dir = d / "report";
  o.threads = 1;
  const sweep::SweepReport r = sweep::run_sweep(study::load(asked.string()), o);
  EXPECT_TRUE(r.analysis.certify);
  EXPECT_EQ(r.counts.uncertified, 0u);
  sweep::SweepOptions plain;
  plain.out_dir = d / "report_off";
  plain.threads = 1;
  const sweep::SweepReport r_off = sweep::run_sweep(
      study::load(write_study(d, case_study("plain", vacts::testing::kSmallSweep)).string()),
      plain);
  EXPECT_FALSE(r_off.analysis.certify);
  fs::remove_all(d);
}

namespace {

/// tests/data/reference/narrow_T.yaml at 74 deg with every quadrotor's thrust_min = the base
/// value and a sweep `sweep` (docs/model.md §11): cable 1's tension space is one narrow piece that
/// shrinks to a point (a tangency of h with 0) as thrust_min rises to about 2.8446 N.
std::string narrow_study(double thrust_min, const std::string& sweep) {
  char f[64];
  std::snprintf(f, sizeof f, "%.17g", thrust_min);
  return std::string("vacts: 1\nname: tangency\nsystem:\n") +
         "  quadrotor: {mass: 1.098, com: [-0.008, 0.0057, -0.0226], arm_length: 0.125,\n" +
         "              k_f: 3.55e-6, k_m: 5.4e-8, thrust_min: " + f + ", thrust_max: 4.5}\n" +
         "  winch: {mass: 0.15, drum_radius: 0.0052, torque_max: 0.109, exit: fixed,\n" +
         "          point: [0.009, 0.0088, -0.0501],\n" +
         "          mount: {offset: [0.0304, 0.0028, 0.0182], rot_z: -130.8}}\n" +
         "  payload: {type: point, mass: 0.5}\n" + "  cables:\n" +
         "    - {quadrotor: 0, azimuth: -10.28, inclination: 74}\n" +
         "    - {quadrotor: 1, azimuth: 110,    inclination: 74}\n" +
         "    - {quadrotor: 2, azimuth: -130,   inclination: 74}\n" + "sweep:\n" + sweep;
}

}  // namespace

TEST(SweepCertify, TangencyRowIsFlaggedAndCounted) {
  // docs/model.md §9, §11: where certification cannot close, the row says so. Bisection on
  // thrust_min (between a narrow piece of T_1 and none) until cable 1's interval cannot be
  // certified: its piece, or the gap to one, is then narrower than the end accuracy (a
  // tangency). Swept with a normal row before it: certified_1 is 1 then 0, rows.uncertified 1,
  // the other cables 1; `--filter 'certified_1 == 0'` keeps the tangency row alone.
  const fs::path d = fresh_dir("tangency");
  double lo = 2.8, hi = 4.5, tangent = -1.0;
  for (int it = 0; it < 200 && tangent < 0.0; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    const study::Study s = study::load(
        write_study(d, narrow_study(mid, "  - {path: quadrotor.thrust_max, values: [4.5]}\n"))
            .string());
    wrench::Options o;
    o.certify = true;
    wrench::Workspace ws(s.system, o);
    const wrench::Analysis& a = wrench::analyze(s.system, ws);
    if (!a.cables[1].certified) {
      tangent = mid;
    } else if (a.cables[1].pieces > 0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  ASSERT_GT(tangent, 0.0) << "no uncertifiable thrust_min found";
  std::printf("tangency at thrust_min = %.17g N\n", tangent);
  char sweep[128];
  std::snprintf(sweep, sizeof sweep, "  - {path: quadrotor.thrust_min, values: [2.8, %.17g]}\n",
                tangent);
  const fs::path st = write_study(d, narrow_study(2.8, sweep));
  ASSERT_EQ(run_vacts({"sweep", st.string(), "--out", (d / "on").string(), "--no-progress",
                       "--certify", "--threads", "1"},
                      d),
            0);
  const std::vector<std::string> rows = lines_of(slurp(d / "on" / "results.csv"));
  ASSERT_EQ(rows.size(), 3u);
  const std::vector<std::string> h = csv_fields(rows[0]);
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  const std::vector<std::string> normal = csv_fields(rows[1]), tangency = csv_fields(rows[2]);
  EXPECT_EQ(normal[col("certified_0")], "1");
  EXPECT_EQ(normal[col("certified_1")], "1");
  EXPECT_EQ(normal[col("certified_2")], "1");
  EXPECT_EQ(tangency[col("certified_0")], "1");
  EXPECT_EQ(tangency[col("certified_1")], "0") << rows[2];
  EXPECT_EQ(tangency[col("certified_2")], "1");
  const auto j = nlohmann::json::parse(slurp(d / "on" / "results.json"));
  EXPECT_EQ(j["rows"]["uncertified"], 1);
  ASSERT_EQ(
      run_vacts({"sweep", st.string(), "--out", (d / "filtered").string(), "--no-progress",
                 "--certify", "--filter", "certified_1 == 0", "--columns", "certified_1,status"},
                d),
      0);
  EXPECT_EQ(slurp(d / "filtered" / "results.csv"),
            "index,certified_1,status\n1,0," + tangency[col("status")] + "\n");
  // `vacts analyze` always certifies (docs/model.md §11): its report flags the same cable, in
  // the cables table (NO) and in the JSON (certified false, conventions.uncertified_cables 1).
  const fs::path single =
      write_study(d, narrow_study(tangent, "  - {path: quadrotor.thrust_max, values: [4.5]}\n"));
  ASSERT_EQ(run_vacts({"analyze", single.string()}, d), 0);
  const std::string report = slurp(d / "stdout.txt");
  EXPECT_NE(report.find("pieces  certified\n"), std::string::npos) << report;
  EXPECT_NE(report.find("1 tension interval NOT certified"), std::string::npos) << report;
  ASSERT_EQ(run_vacts({"analyze", single.string(), "--json"}, d), 0);
  const auto aj = nlohmann::json::parse(slurp(d / "stdout.txt"));
  EXPECT_EQ(aj["cables"][0]["certified"], true);
  EXPECT_EQ(aj["cables"][1]["certified"], false);
  EXPECT_EQ(aj["cables"][2]["certified"], true);
  EXPECT_EQ(aj["conventions"]["certified_tension_intervals"], true);
  EXPECT_EQ(aj["conventions"]["uncertified_cables"], 1);
  fs::remove_all(d);
}

TEST(SweepCertify, CertifiedResumeAfterSigkillGivesTheSameBytes) {
  // docs/model.md §11: a certified table (with its certified_<i> columns) killed mid-run and
  // resumed with --certify is the table of one certified run; resuming it without --certify is
  // refused (the setting is part of the checkpoint's header hash).
  const fs::path d = fresh_dir("sigkill_certified");
  const fs::path p = write_study(d, case_study("long", kLongSweep));
  const std::string out = (d / "out").string();
  // As sweep_test's interruptible runs: one thread, 64-row chunks each followed by a 2 ms pause,
  // a checkpoint every 20 ms; killed once 128 rows are checkpointed.
  const pid_t pid =
      spawn_slow_vacts({"sweep", p.string(), "--out", out, "--threads", "1", "--chunk-rows", "64",
                        "--checkpoint-interval", "0.02", "--certify"},
                       d, 2.0);
  ASSERT_GT(pid, 0);
  if (wait_for_checkpoint(out, 128) <= 0) {
    ::kill(pid, SIGKILL);
    wait_exit(pid);
    FAIL() << "the sweep never checkpointed";
  }
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
  ASSERT_FALSE(fs::exists(d / "out" / "results.csv")) << "killed too late: make the sweep longer";
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume", "--threads", "2"}, d), 2);
  EXPECT_EQ(
      run_vacts({"sweep", p.string(), "--out", out, "--resume", "--threads", "2", "--certify"}, d),
      0)
      << slurp(d / "stderr.txt");
  ASSERT_EQ(
      run_vacts({"sweep", p.string(), "--out", (d / "ref").string(), "--no-progress", "--certify"},
                d),
      0);
  const std::string table = slurp(d / "out" / "results.csv");
  EXPECT_NE(table.find(",limit_0,certified_0,"), std::string::npos);
  EXPECT_EQ(table, slurp(d / "ref" / "results.csv"));
  const auto a = nlohmann::json::parse(slurp(d / "out" / "results.json"));
  const auto b = nlohmann::json::parse(slurp(d / "ref" / "results.json"));
  EXPECT_EQ(a["rows"], b["rows"]);
  EXPECT_EQ(a["resumed"], true);
  fs::remove_all(d);
}
