// Reliability (docs/reliability.md): hostile input found by fuzzing, injected faults and
// determinism, through the library and the real `vacts` program (VACTS_EXECUTABLE).
//
// What tests/sweep_test.cpp already covers is not repeated here (one SIGKILL then --resume, one
// SIGINT, a changed value before --resume, a folder below a regular file, EFBIG through ulimit -f,
// thread counts and 3 shards through the library). This file adds: repeated SIGKILLs at random
// moments with both thread counts, SIGKILL before the first row, SIGTERM and a double SIGINT, a
// real full disk (ENOSPC on a 64 KiB tmpfs) and a read-only folder (a read-only tmpfs), an
// --out that is a file, a results.csv that is a folder, a damaged checkpoint or partial table, a
// comment-only edit and a deleted study before --resume, and determinism through the program
// (threads 1/2, a repeated run, 2 and 3 shards merged by `vacts merge`, the recorded sha256
// against `sha256sum`).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../fuzz/path_bases.hpp"
#include "../fuzz/study_checks.hpp"
#include "support/case_study.hpp"
#include "support/finite_difference.hpp"
#include "support/process.hpp"
#include "vacts/study/study.hpp"

namespace fs = std::filesystem;
using vacts::testing::run_vacts;
using vacts::testing::spawn_slow_vacts;
using vacts::testing::wait_exit;
using vacts::testing::wait_for_checkpoint;

namespace {

std::string slurp(const fs::path& p) {
  return vacts::testing::read_text(p);
}

fs::path fresh_dir(const std::string& name) {
  return vacts::testing::fresh_dir("vacts_reliability", name);
}

// ---- fuzz regressions ---------------------------------------------------------------------------

// Every file under `dir` (recursively), sorted, for a stable order of failures.
std::vector<fs::path> files_under(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(FuzzRegressions, EveryKeptInputLoadsOrFailsCleanly) {
  // tests/data/fuzz-regressions/load holds the inputs scripts/fuzz.sh found (crash, timeout,
  // oom) once their bug was fixed; fuzz/seeds/load the hand-written hostile seeds. Each must load
  // into a study that keeps its promises or throw study::Error with a one-line message
  // (fuzz/study_checks.hpp); any other exception is a failure.
  std::vector<fs::path> files =
      files_under(fs::path(VACTS_SOURCE_DIR) / "tests/data/fuzz-regressions/load");
  const std::vector<fs::path> seeds = files_under(fs::path(VACTS_SOURCE_DIR) / "fuzz/seeds/load");
  files.insert(files.end(), seeds.begin(), seeds.end());
  ASSERT_GE(seeds.size(), 10u) << "the hostile seeds are missing";
  for (const fs::path& f : files) {
    const std::string text = slurp(f);
    try {
      const std::string broken = vacts::fuzzcheck::check_load(text, "fuzz.yaml");
      EXPECT_TRUE(broken.empty()) << f << ": " << broken;
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": load_text threw something else than study::Error: " << e.what();
    }
  }
}

TEST(FuzzRegressions, EveryKeptPathResolvesOrFailsCleanly) {
  // Path inputs: first byte selects the base study (fuzz/path_bases.hpp), the rest is the path.
  std::vector<vacts::study::Study> bases;
  for (const char* text : vacts::fuzzcheck::kPathBases)
    bases.push_back(vacts::study::load_text(text, "base.yaml"));
  std::vector<fs::path> files =
      files_under(fs::path(VACTS_SOURCE_DIR) / "tests/data/fuzz-regressions/path");
  const std::vector<fs::path> seeds = files_under(fs::path(VACTS_SOURCE_DIR) / "fuzz/seeds/path");
  files.insert(files.end(), seeds.begin(), seeds.end());
  ASSERT_GE(seeds.size(), 5u);
  int compiled = 0;
  for (const fs::path& f : files) {
    const std::string data = slurp(f);
    if (data.empty()) continue;
    const auto& st = bases[static_cast<unsigned char>(data[0]) % vacts::fuzzcheck::kPathBaseCount];
    const std::string path = data.substr(1);
    try {
      const std::string broken = vacts::fuzzcheck::check_path(st, path);
      EXPECT_TRUE(broken.empty()) << f << ": " << broken;
      try {
        (void)vacts::study::compile_path(st, path, {"fuzz.yaml", 1, 1});
        ++compiled;
      } catch (const vacts::study::Error&) {
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": compile_path threw something else than study::Error: " << e.what();
    }
  }
  // The seeds hold valid paths (cables[*].inclination, winch.mount.rot_z, ...): some compile.
  EXPECT_GE(compiled, 5);
}

// ---- the real program ---------------------------------------------------------------------------

// The paper's case study (docs/model.md §7) with a sweep of `a x b x c` rows: drum radius,
// winch rotation and common inclination.
std::string study_text(const std::string& name, int drums, int rotations, int inclinations) {
  std::ostringstream s;
  s << "  - {path: winch.drum_radius, values: {from: 0.005, to: 0.05, count: " << drums << "}}\n"
    << "  - {path: winch.mount.rot_z, values: {from: 0, to: 90, count: " << rotations << "}}\n"
    << "  - {path: \"cables[*].inclination\", values: {from: 0, to: 80, count: " << inclinations
    << "}}\n";
  return vacts::testing::case_study_text(name, s.str());
}

// 14400 rows (~3 MB of CSV, about 0.07 s of CPU): short enough to run several times in the
// suite. The runs a test interrupts pause kChunkDelayMs after each chunk (spawn_slow_vacts), so
// they last 0.2-1 s on any machine and are killed mid-run with checkpoints every 20 ms; the
// uninterrupted runs do not pause.
constexpr int kLongRows = 40 * 3 * 120;
constexpr double kChunkDelayMs = 2.0;

fs::path write_long_study(const fs::path& d) {
  fs::path p = d / "long.yaml";
  std::ofstream(p) << study_text("long", 40, 3, 120);
  return p;
}

// A reference table of the same study by an uninterrupted run (cached per study text).
const std::string& reference_csv(const fs::path& study, const fs::path& work) {
  static std::string cached;
  static std::string cached_text;
  const std::string text = slurp(study);
  if (cached.empty() || cached_text != text) {
    const fs::path out = work / "reference";
    fs::remove_all(out);
    EXPECT_EQ(run_vacts({"sweep", study.string(), "--out", out.string(), "--threads", "2"}, work),
              0)
        << slurp(work / "stderr.txt");
    cached = slurp(out / "results.csv");
    cached_text = text;
  }
  return cached;
}

// The table holds rows 0..rows-1 exactly once and in order (no row lost, none repeated).
::testing::AssertionResult every_row_once(const std::string& csv, std::uint64_t rows) {
  std::istringstream in(csv);
  std::string line;
  if (!std::getline(in, line)) return ::testing::AssertionFailure() << "no header";
  std::uint64_t expect = 0;
  while (std::getline(in, line)) {
    const std::string idx = line.substr(0, line.find(','));
    if (idx != std::to_string(expect))
      return ::testing::AssertionFailure() << "row " << expect << " missing; found index " << idx;
    ++expect;
  }
  if (expect != rows) return ::testing::AssertionFailure() << expect << " rows, expected " << rows;
  return ::testing::AssertionSuccess();
}

TEST(Faults, RepeatedSigkillAtRandomMomentsLosesNoRow) {
  // Three SIGKILLs at random checkpointed row counts, alternating 1 and 2 threads and chunk
  // sizes, each followed by --resume; the last resume runs to the end. The table must be the
  // uninterrupted run's, byte for byte.
  const unsigned seed = vacts::testing::test_seed(20261214);
  std::printf("seed %u (set VACTS_SEED to repeat)\n", seed);
  std::mt19937_64 rng(seed);
  const fs::path d = fresh_dir("sigkill");
  const fs::path p = write_long_study(d);
  const std::string out = (d / "out").string();
  std::uint64_t done = 0;
  for (int round = 0; round < 3; ++round) {
    std::vector<std::string> args = {"sweep",
                                     p.string(),
                                     "--out",
                                     out,
                                     "--threads",
                                     round % 2 == 0 ? "1" : "2",
                                     "--chunk-rows",
                                     round % 2 == 0 ? "64" : "17",
                                     "--checkpoint-interval",
                                     "0.02"};
    if (round > 0) args.push_back("--resume");
    const pid_t pid = spawn_slow_vacts(args, d, kChunkDelayMs);
    // A target a little beyond what is done, at a random point of the next ~15 % of the table.
    const std::uint64_t target =
        done + 1 + std::uniform_int_distribution<std::uint64_t>(0, kLongRows / 7)(rng);
    const std::uint64_t seen = wait_for_checkpoint(out, target);
    ::kill(pid, SIGKILL);
    const int rc = wait_exit(pid);
    ASSERT_EQ(rc, 128 + SIGKILL) << slurp(d / "stderr.txt");
    ASSERT_GT(seen, 0u) << "no checkpoint within 60 s";
    done = seen;
    ASSERT_FALSE(fs::exists(d / "out" / "results.csv")) << "killed after the end: longer sweep?";
  }
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume", "--threads", "2"}, d), 0)
      << slurp(d / "stderr.txt");
  const std::string csv = slurp(d / "out" / "results.csv");
  EXPECT_TRUE(every_row_once(csv, kLongRows));
  EXPECT_TRUE(csv == reference_csv(p, d)) << "resumed table differs from the uninterrupted one";
  EXPECT_FALSE(fs::exists(d / "out" / "results.csv.partial"));
  EXPECT_FALSE(fs::exists(d / "out" / "results.checkpoint.json"));
  const auto j = nlohmann::json::parse(slurp(d / "out" / "results.json"));
  EXPECT_EQ(j["rows"]["total"], kLongRows);
  EXPECT_EQ(j["resumed"], true);
  fs::remove_all(d);
}

TEST(Faults, SigkillRightAfterStartThenResume) {
  // Killed within a few milliseconds: before or just after the first checkpoint. --resume must
  // start or continue, and give the same table.
  const fs::path d = fresh_dir("early");
  const fs::path p = write_long_study(d);
  const std::string out = (d / "out").string();
  const pid_t pid =
      spawn_slow_vacts({"sweep", p.string(), "--out", out, "--threads", "1", "--chunk-rows", "64"},
                       d, kChunkDelayMs);
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
  EXPECT_FALSE(fs::exists(d / "out" / "results.csv"));
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume"}, d), 0)
      << slurp(d / "stderr.txt");
  EXPECT_TRUE(slurp(d / "out" / "results.csv") == reference_csv(p, d));
  fs::remove_all(d);
}

TEST(Faults, ResumeAfterAKillBeforeTheFirstCheckpoint) {
  // The window SigkillRightAfterStartThenResume hits only sometimes: the partial table holds its
  // header and no checkpoint exists yet. --resume must start again (no row can be lost: rows are
  // appended only after the first checkpoint); a partial with rows but no checkpoint is refused.
  const fs::path d = fresh_dir("header-only");
  const fs::path p = write_long_study(d);
  const std::string ref = reference_csv(p, d);
  const std::string header = ref.substr(0, ref.find('\n') + 1);
  fs::create_directories(d / "out");
  { std::ofstream(d / "out" / "results.csv.partial", std::ios::binary) << header; }
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", (d / "out").string(), "--resume"}, d), 0)
      << slurp(d / "stderr.txt");
  EXPECT_TRUE(slurp(d / "out" / "results.csv") == ref);
  fs::create_directories(d / "out2");
  {
    std::ofstream(d / "out2" / "results.csv.partial", std::ios::binary)
        << ref.substr(0, ref.find('\n', header.size()) + 1);
  }
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", (d / "out2").string(), "--resume"}, d), 2);
  EXPECT_NE(slurp(d / "stderr.txt").find("cannot be resumed safely"), std::string::npos)
      << slurp(d / "stderr.txt");
  fs::remove_all(d);
}

TEST(Faults, SigtermAndDoubleSigintKeepAResumablePartial) {
  const fs::path d = fresh_dir("signals");
  const fs::path p = write_long_study(d);
  const std::string out = (d / "out").string();
  const std::vector<std::string> base = {"sweep",
                                         p.string(),
                                         "--out",
                                         out,
                                         "--threads",
                                         "2",
                                         "--chunk-rows",
                                         "32",
                                         "--checkpoint-interval",
                                         "0.02"};
  // SIGTERM: like SIGINT, status 130 and the --resume command on stderr.
  pid_t pid = spawn_slow_vacts(base, d, kChunkDelayMs);
  ASSERT_GT(wait_for_checkpoint(out, 200), 0u);
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit(pid), 130);
  EXPECT_NE(slurp(d / "stderr.txt").find("--resume"), std::string::npos) << slurp(d / "stderr.txt");
  EXPECT_FALSE(fs::exists(d / "out" / "results.csv"));
  const auto ck = nlohmann::json::parse(slurp(d / "out" / "results.checkpoint.json"));
  const std::uint64_t after_term = ck["rows_done"].get<std::uint64_t>();
  // The partial holds exactly the checkpointed rows (docs/sweep.md, resume protocol step 2).
  EXPECT_EQ(slurp(d / "out" / "results.csv.partial").size(), ck["bytes"].get<std::uint64_t>());
  // Two SIGINTs back to back: the second ends the process at once (docs/sweep.md); the last
  // checkpoint still holds.
  std::vector<std::string> again = base;
  again.push_back("--resume");
  pid = spawn_slow_vacts(again, d, kChunkDelayMs);
  ASSERT_GT(wait_for_checkpoint(out, after_term + 200), 0u);
  ::kill(pid, SIGINT);
  ::kill(pid, SIGINT);
  const int rc = wait_exit(pid);
  EXPECT_TRUE(rc == 130 || rc == 128 + SIGINT) << rc;
  EXPECT_FALSE(fs::exists(d / "out" / "results.csv"));
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume"}, d), 0)
      << slurp(d / "stderr.txt");
  const std::string csv = slurp(d / "out" / "results.csv");
  EXPECT_TRUE(every_row_once(csv, kLongRows));
  EXPECT_TRUE(csv == reference_csv(p, d));
  fs::remove_all(d);
}

// Removes a test folder when the test ends (declared before a Tmpfs inside it, so it runs after the
// unmount).
struct RemoveAtEnd {
  fs::path dir;
  ~RemoveAtEnd() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// A tmpfs mounted at `dir` for the scope of a test (root only): unmounted on every exit path so
// that a failing test leaves no mount behind.
struct Tmpfs {
  fs::path dir;
  bool mounted = false;
  Tmpfs(fs::path d, const std::string& options) : dir(std::move(d)) {
    fs::create_directories(dir);
    mounted = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) == 0;
  }
  ~Tmpfs() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
};

TEST(Faults, FullDiskIsAClearErrorAndResumesWhenThereIsRoom) {
  const fs::path d = fresh_dir("enospc");
  const RemoveAtEnd cleanup{d};
  const fs::path mnt = d / "mnt";
  Tmpfs disk(mnt, "size=64k");
  if (!disk.mounted)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN): " << strerror(errno);
  const fs::path p = write_long_study(d);  // the table is ~3 MB: the 64 KiB disk fills up
  const std::string out = (mnt / "out").string();
  const int rc = run_vacts({"sweep", p.string(), "--out", out, "--threads", "2"}, d);
  const std::string err = slurp(d / "stderr.txt");
  EXPECT_EQ(rc, 1) << err;
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  EXPECT_NE(err.find("results.csv.partial"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "not one line: " << err;
  EXPECT_FALSE(fs::exists(mnt / "out" / "results.csv")) << "a partial table under the final name";
  EXPECT_TRUE(fs::exists(mnt / "out" / "results.csv.partial"));
  // Room again (remount with 64 MiB): --resume completes the same table.
  ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", MS_REMOUNT, "size=64m"), 0) << strerror(errno);
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", out, "--resume"}, d), 0)
      << slurp(d / "stderr.txt");
  const std::string csv = slurp(mnt / "out" / "results.csv");
  EXPECT_TRUE(every_row_once(csv, kLongRows));
  EXPECT_TRUE(csv == reference_csv(p, d));
}

TEST(Faults, UnwritableOutputIsBadInputAndWritesNothing) {
  const fs::path d = fresh_dir("readonly");
  const RemoveAtEnd cleanup{d};
  const fs::path p = d / "small.yaml";
  std::ofstream(p) << study_text("small", 3, 2, 4);
  // --out names an existing regular file.
  std::ofstream(d / "file") << "x";
  EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", (d / "file").string()}, d), 2);
  EXPECT_EQ(slurp(d / "file"), "x");
  EXPECT_FALSE(slurp(d / "stderr.txt").empty());
  // A read-only file system (root ignores permission bits, not a read-only mount).
  const fs::path ro = d / "ro";
  Tmpfs disk(ro, "size=1m");
  if (disk.mounted) {
    fs::create_directories(ro / "out");
    ASSERT_EQ(::mount("tmpfs", ro.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=1m"), 0);
    EXPECT_EQ(run_vacts({"sweep", p.string(), "--out", (ro / "out").string()}, d), 2);
    const std::string err = slurp(d / "stderr.txt");
    EXPECT_NE(err.find("Read-only file system"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "not one line: " << err;
    EXPECT_TRUE(fs::is_empty(ro / "out"));
  } else {
    std::printf("read-only tmpfs part skipped: cannot mount (%s)\n", strerror(errno));
  }
}

TEST(Faults, ResultsCsvThatIsAFolderIsAClearError) {
  // Something occupies the final name: the sweep must fail with a message naming it, keep its
  // partial table for --resume, and not crash.
  const fs::path d = fresh_dir("occupied");
  const fs::path p = d / "small.yaml";
  std::ofstream(p) << study_text("small", 3, 2, 4);
  fs::create_directories(d / "out" / "results.csv" / "inside");
  const int rc = run_vacts({"sweep", p.string(), "--out", (d / "out").string()}, d);
  const std::string err = slurp(d / "stderr.txt");
  EXPECT_TRUE(rc == 1 || rc == 2) << rc << ": " << err;
  EXPECT_NE(err.find("results.csv"), std::string::npos) << err;
  EXPECT_TRUE(fs::is_directory(d / "out" / "results.csv" / "inside"));
  fs::remove_all(d);
}

TEST(Faults, DamagedResumeStateIsRefusedWithTheReason) {
  const fs::path d = fresh_dir("damaged");
  const fs::path p = write_long_study(d);
  const fs::path out = d / "out";
  const auto interrupted = [&] {
    fs::remove_all(out);
    const pid_t pid = spawn_slow_vacts({"sweep", p.string(), "--out", out.string(), "--threads",
                                        "1", "--chunk-rows", "64", "--checkpoint-interval", "0.02"},
                                       d, kChunkDelayMs);
    EXPECT_GT(wait_for_checkpoint(out, 300), 0u);
    ::kill(pid, SIGINT);
    EXPECT_EQ(wait_exit(pid), 130);
  };
  const auto resume = [&] {
    return run_vacts({"sweep", p.string(), "--out", out.string(), "--resume"}, d);
  };
  // 1. A checkpoint that is not JSON (a disk error, an editor): status 2 naming the checkpoint,
  //    and the partial table untouched.
  interrupted();
  const std::string partial = slurp(out / "results.csv.partial");
  std::ofstream(out / "results.checkpoint.json") << "{\"rows_done\": 12, garbage";
  EXPECT_EQ(resume(), 2);
  EXPECT_NE(slurp(d / "stderr.txt").find("results.checkpoint.json"), std::string::npos)
      << slurp(d / "stderr.txt");
  EXPECT_EQ(slurp(out / "results.csv.partial"), partial);
  // 2. A partial table shorter than its checkpoint claims: refused (docs/sweep.md step 3).
  interrupted();
  const std::uint64_t bytes = fs::file_size(out / "results.csv.partial");
  fs::resize_file(out / "results.csv.partial", bytes / 2);
  EXPECT_EQ(resume(), 2);
  EXPECT_FALSE(slurp(d / "stderr.txt").empty());
  // 3. Garbage after the checkpointed bytes (a torn write): cut, and the table is the reference.
  interrupted();
  std::ofstream(out / "results.csv.partial", std::ios::app) << "123,torn line without end";
  EXPECT_EQ(resume(), 0) << slurp(d / "stderr.txt");
  EXPECT_TRUE(slurp(out / "results.csv") == reference_csv(p, d));
  // 4. The study edited between the run and --resume, by a comment only: the bytes (and their
  //    sha256) differ, so the resume is refused with the reason.
  interrupted();
  std::ofstream(p, std::ios::app) << "# a comment added after the run\n";
  EXPECT_EQ(resume(), 2);
  EXPECT_NE(slurp(d / "stderr.txt").find("study file changed"), std::string::npos)
      << slurp(d / "stderr.txt");
  // 5. The study deleted: bad input, status 2, the partial kept.
  fs::remove(p);
  EXPECT_EQ(resume(), 2);
  EXPECT_TRUE(fs::exists(out / "results.csv.partial"));
  fs::remove_all(d);
}

// ---- determinism through the program --------------------------------------------------------

std::string sha256sum(const fs::path& p) {
  const std::string cmd = "sha256sum '" + p.string() + "'";
  FILE* f = ::popen(cmd.c_str(), "r");
  if (f == nullptr) return {};
  char buf[128] = {0};
  const std::size_t n = std::fread(buf, 1, 64, f);
  ::pclose(f);
  return std::string(buf, n);
}

TEST(Determinism, ThreadsShardsAndRepeatsGiveTheSameBytes) {
  const fs::path d = fresh_dir("determinism");
  const fs::path p = d / "det.yaml";
  std::ofstream(p) << study_text("det", 8, 3, 60);  // 1440 rows
  const auto sweep = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"sweep", p.string(), "--out", (d / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    EXPECT_EQ(run_vacts(args, d), 0) << out << ": " << slurp(d / "stderr.txt");
    return slurp(d / out / "results.csv");
  };
  const std::string one = sweep("t1", {"--threads", "1"});
  ASSERT_TRUE(every_row_once(one, 1440));
  EXPECT_TRUE(one == sweep("t2", {"--threads", "2"})) << "threads 1 vs 2";
  EXPECT_TRUE(one == sweep("t2again", {"--threads", "2", "--chunk-rows", "7"})) << "repeat";
  for (int n : {2, 3}) {
    std::vector<std::string> merge = {"merge"};
    // Shards listed last to first: merge must order them by their rows.
    for (int i = n - 1; i >= 0; --i) {
      const std::string name = "shard" + std::to_string(i) + "of" + std::to_string(n);
      sweep(name, {"--shard", std::to_string(i) + "/" + std::to_string(n), "--threads", "1"});
      merge.push_back((d / name).string());
    }
    const std::string merged = "merged" + std::to_string(n);
    merge.push_back("--out");
    merge.push_back((d / merged).string());
    EXPECT_EQ(run_vacts(merge, d), 0) << slurp(d / "stderr.txt");
    EXPECT_TRUE(one == slurp(d / merged / "results.csv")) << n << " shards merged";
    const auto jm = nlohmann::json::parse(slurp(d / merged / "results.json"));
    const auto j1 = nlohmann::json::parse(slurp(d / "t1" / "results.json"));
    EXPECT_EQ(jm["rows"], j1["rows"]);
    EXPECT_EQ(jm["best"], j1["best"]);
    EXPECT_EQ(jm["study"]["sha256"], j1["study"]["sha256"]);
  }
  // results.json records the sha256 of the study file's bytes: the same as sha256sum's.
  const std::string expected = sha256sum(p);
  ASSERT_EQ(expected.size(), 64u);
  for (const char* out : {"t1", "t2", "merged3"}) {
    const auto j = nlohmann::json::parse(slurp(d / out / "results.json"));
    EXPECT_EQ(j["study"]["sha256"], expected) << out;
  }
  fs::remove_all(d);
}

}  // namespace
