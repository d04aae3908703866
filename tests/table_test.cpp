// Table area: CSV number formatting, RFC 4180 fields, row layout, checkpoints, durable files and
// `merge` of shard tables (docs/model.md §9). Independent of the analysis: rows are built from
// hand-made Analysis values.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "support/finite_difference.hpp"
#include "vacts/io/files.hpp"
#include "vacts/io/merge.hpp"
#include "vacts/io/results.hpp"
#include "vacts/io/text.hpp"

namespace fs = std::filesystem;
using namespace vacts::io;

namespace {

std::string fmt(double v) {
  char buf[kMaxDoubleChars];
  return std::string(buf, put_double(buf, v));
}

fs::path fresh_dir(const std::string& name) {
  fs::path d =
      fs::temp_directory_path() / ("vacts_table_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

/// The threads of this process (Linux: the entries of /proc/self/task), or -1 elsewhere.
int thread_count() {
  std::error_code ec;
  int n = 0;
  for (fs::directory_iterator it("/proc/self/task", ec), end; !ec && it != end; it.increment(ec))
    ++n;
  return ec ? -1 : n;
}

std::string slurp(const fs::path& p) {
  return read_file(p);
}

}  // namespace

TEST(Text, PutDoubleWritesWhatStdToCharsWrites) {
  // put_double lays out Dragonbox's digits itself (src/io/text.cpp); it must write exactly
  // what std::to_chars (the C++ standard's shortest form, %f or %e whichever is shorter) writes,
  // byte for byte: tables do not depend on which formatter wrote them. Doubles of every kind:
  // random bit patterns (every exponent, subnormals), uniform values of the sizes a sweep writes,
  // integers around 2^53 and beyond (where %f holds the exact digits), powers of ten and their
  // neighbours (the %f/%e ties and the exponent widths), and the extremes. Exhaustive testing is
  // impossible; 3.4 million cases run in about a second.
  const unsigned seed = vacts::testing::test_seed(20261215);
  std::printf("seed %u (set VACTS_SEED to repeat)\n", seed);
  std::mt19937_64 rng(seed);
  int failures = 0;
  const auto check = [&](double v) {
    if (std::isnan(v) || std::isinf(v)) return;
    // put_double stores its digits 8 bytes at a time and may write past its end, but never past
    // its kMaxDoubleChars bytes of room: the bytes after them keep a sentinel.
    char a[kMaxDoubleChars + 8], b[kMaxDoubleChars];
    std::memset(a + kMaxDoubleChars, 0x5a, 8);
    const std::string mine(a, put_double(a, v));
    const std::string ref(b, std::to_chars(b, b + sizeof b, v).ptr);
    for (std::size_t k = kMaxDoubleChars; k < sizeof a; ++k) {
      if (a[k] != 0x5a && failures++ < 10) ADD_FAILURE() << "put_double wrote past its room";
    }
    if (mine != ref && failures++ < 10) {
      ADD_FAILURE() << "put_double " << mine << " but std::to_chars " << ref << " (bits 0x"
                    << std::hex << std::bit_cast<std::uint64_t>(v) << std::dec << ")";
    }
  };
  for (int i = 0; i < 2000000; ++i)
    check(std::bit_cast<double>(rng()));
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int i = 0; i < 1000000; ++i)
    check(u(rng));
  for (int i = 0; i < 200000; ++i) {
    const int bits = 1 + static_cast<int>(rng() % 64);
    const std::uint64_t x = rng() >> (64 - bits);
    check(static_cast<double>(x));
    check(-static_cast<double>(x));
  }
  for (int k = -325; k <= 309; ++k) {
    const double p10 = std::pow(10.0, k);
    for (double m : {1.0, 1.5, 2.5, 9.5, 1.2345678901234567, 9.999999999999999}) {
      for (double x : {m * p10, std::nextafter(m * p10, 0.0), std::nextafter(m * p10, 1e308)}) {
        check(x);
        check(-x);
      }
    }
  }
  // Every count of digits n (1..17) with the point after every k < n (fixed form: magnitudes 1 to
  // 10^16), where put_double writes the digits one byte on and moves the first k back to make
  // room for the point: values of d significant digits.
  for (int j = 0; j <= 16; ++j) {
    std::uniform_real_distribution<double> mag(std::pow(10.0, j), std::pow(10.0, j + 1));
    for (int d = 1; d <= 17; ++d) {
      for (int i = 0; i < 200; ++i) {
        char t[40];
        std::snprintf(t, sizeof t, "%.*e", d - 1, mag(rng));
        check(std::strtod(t, nullptr));
        check(-std::strtod(t, nullptr));
      }
    }
  }
  for (int k = 0; k < 1100; ++k) {
    const double two_k = std::ldexp(1.0, k - 1074);
    check(two_k);
    check(std::nextafter(two_k, 0.0));
  }
  for (double x :
       {std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
        std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::epsilon(),
        9007199254740992.0, 9007199254740993.0, 1e15, 1e16, 1e17, 123456789012345680.0, 0.0001,
        0.00001, 1e-4, 1.5e-5, 100.0, 1e21, 1e22, 1e23})
    check(x);
  EXPECT_EQ(failures, 0);
}

TEST(Text, RepeatedDoubleWritesWhatPutDoubleWrites) {
  // The cache compares bits, so 0.0 after -0.0 (equal as doubles, different text), NaN after NaN
  // and a value after its neighbour must each come out as put_double writes them.
  const double vals[] = {0.0,
                         -0.0,
                         -0.0,
                         0.0,
                         std::nan(""),
                         std::nan(""),
                         0.1,
                         0.1,
                         std::nextafter(0.1, 1.0),
                         0.1,
                         std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity(),
                         1e-300,
                         1e-300,
                         2.5};
  RepeatedDouble cache;
  for (double v : vals) {
    char buf[kMaxDoubleChars];
    EXPECT_EQ(std::string(buf, cache.put(buf, v)), fmt(v)) << v;
  }
}

TEST(Text, AxisTextWritesWhatPutDoubleWrites) {
  // AxisText keeps each value's text by its index in the axis; a text is reused only for the
  // bits it was made from, so an index that comes back with another value (0.0 and -0.0, a
  // neighbour, NaN) is written anew, and an axis longer than kMaxValues keeps only the last.
  const unsigned seed = vacts::testing::test_seed(20261224u);
  std::printf("seed %u\n", seed);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, 9);
  const double special[] = {0.0,
                            -0.0,
                            std::nan(""),
                            std::numeric_limits<double>::infinity(),
                            1e-300,
                            0.1,
                            std::nextafter(0.1, 1.0)};
  for (const std::uint64_t count :
       {std::uint64_t{7}, std::uint64_t{5001}, AxisText::kMaxValues, AxisText::kMaxValues + 1}) {
    AxisText text(count);
    std::vector<double> values(count);
    for (std::uint64_t k = 0; k < count; ++k)
      values[k] = 0.016 * static_cast<double>(k);  // an axis {from: 0, to: 80, count: 5001}
    int rewritten = 0;
    for (int row = 0; row < 30000; ++row) {
      const std::uint64_t k = static_cast<std::uint64_t>(row) % count;
      double v = values[k];
      if (pick(rng) == 0) {  // the same index with other bits
        v = special[static_cast<std::size_t>(row) % std::size(special)];
        ++rewritten;
      }
      char buf[kMaxDoubleChars];
      ASSERT_EQ(std::string(buf, text.put(buf, v, k)), fmt(v))
          << "count " << count << ", row " << row << ", value " << v;
    }
    EXPECT_GT(rewritten, 1000);
  }
}

TEST(Text, SpecialValues) {
  EXPECT_EQ(fmt(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(fmt(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(fmt(std::nan("")), "");  // NaN is never written
  EXPECT_EQ(fmt(0.0), "0");
  EXPECT_EQ(fmt(-0.0), "-0");
  EXPECT_EQ(fmt(0.1), "0.1");
  EXPECT_EQ(fmt(1e-300), "1e-300");
  EXPECT_EQ(fmt(2.5), "2.5");
  char buf[kMaxUintChars];
  EXPECT_EQ(std::string(buf, put_uint(buf, 18446744073709551615ull)), "18446744073709551615");
  EXPECT_EQ(std::string(buf, put_uint(buf, 0)), "0");
}

TEST(Text, NumbersReadBackToTheSameDouble) {
  // Random bit patterns cover every exponent and subnormals; the check is exact (==), because
  // docs/model.md §9 asks for round-trip numbers, not approximations.
  const unsigned seed = vacts::testing::test_seed(20261214u);
  std::cout << "seed " << seed << '\n';
  std::mt19937_64 rng(seed);
  int checked = 0;
  for (int k = 0; k < 200000; ++k) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isnan(v)) continue;
    const std::string s = fmt(v);
    ASSERT_LE(s.size(), kMaxDoubleChars);
    double back = 0;
    ASSERT_TRUE(parse_double(s, back)) << s;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(back), bits) << s;
    // Shortest: dropping the last significant digit must not round-trip in general, but the
    // text must never be longer than the 17 significant digits of %.17g.
    char g[64];
    std::snprintf(g, sizeof g, "%.17g", v);
    ASSERT_LE(s.size(), std::strlen(g) + 1) << s << " vs " << g;
    ++checked;
  }
  EXPECT_GT(checked, 199000);
  double v = 0;
  EXPECT_TRUE(parse_double("", v) && std::isnan(v));
  EXPECT_TRUE(parse_double("-inf", v) && v == -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(parse_double("1.5x", v));
  EXPECT_FALSE(parse_double("abc", v));
}

TEST(Text, Rfc4180Fields) {
  char buf[128];
  const auto field = [&](std::string_view s) { return std::string(buf, put_field(buf, s)); };
  EXPECT_EQ(field("plain"), "plain");
  EXPECT_EQ(field("a,b"), "\"a,b\"");
  EXPECT_EQ(field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(field("two\nlines"), "\"two\nlines\"");
  EXPECT_FALSE(needs_quotes("error: bad"));
  EXPECT_TRUE(needs_quotes("x,y"));
}

TEST(Text, BufferGrowsAndKeepsContents) {
  TextBuffer b;
  std::string expect;
  for (int k = 0; k < 10000; ++k) {
    const std::string s = std::to_string(k) + ",";
    b.append(s);
    expect += s;
  }
  EXPECT_EQ(b.view(), expect);
  const std::size_t cap = b.capacity();
  b.clear();
  EXPECT_EQ(b.size(), 0u);
  EXPECT_EQ(b.capacity(), cap);  // reused without reallocating
}

TEST(Rows, HeaderColumnsInOrder) {
  Columns c{{"winch.drum_radius", "winch.mount.offset[0]", "winch.mount.offset[1]",
             "winch.mount.offset[2]"},
            2,
            1};
  EXPECT_EQ(csv_header(c),
            "index,winch.drum_radius,winch.mount.offset[0],winch.mount.offset[1],"
            "winch.mount.offset[2],status,capacity_margin,tension_min_0,tension_max_0,limit_0,"
            "tension_min_1,tension_max_1,limit_1,thrust_max_0,manipulability\n");
  EXPECT_EQ(field_count(c), 15u);
}

TEST(Rows, OkInfeasibleAndErrorRows) {
  Columns c{{"a", "b"}, 2, 2};
  vacts::wrench::Analysis an;
  an.status = vacts::wrench::Status::ok;
  an.capacity_margin = 1.25;
  an.cables.resize(2);
  an.cables[0] = {0.0, 3.5, vacts::wrench::Limit::propeller, 1};
  an.cables[1] = {0.5, 0.1, vacts::wrench::Limit::winch_torque, 1};
  an.quadrotors.resize(2);
  an.quadrotors[0].thrust_max = 17.0;
  an.quadrotors[1].thrust_max = std::nan("");
  const double axes[2] = {0.02, 50};
  TextBuffer b;
  append_row(b, c, 7, axes, RowStatus::ok, {}, &an, 0.5);
  EXPECT_EQ(b.view(), "7,0.02,50,ok,1.25,0,3.5,propeller,0.5,0.1,winch_torque,17,,0.5\n");
  b.clear();
  an.capacity_margin = -std::numeric_limits<double>::infinity();
  an.cables[1].limit = vacts::wrench::Limit::none;
  append_row(b, c, 8, axes, RowStatus::infeasible, {}, &an, std::nan(""));
  EXPECT_EQ(b.view(), "8,0.02,50,infeasible,-inf,0,3.5,propeller,0.5,0.1,,17,,\n");
  b.clear();
  append_row(b, c, 9, axes, RowStatus::error, "bad \"value\", really\nyes", nullptr, 0);
  // One field, quoted, inner quotes doubled, the line break made a space; results empty.
  EXPECT_EQ(b.view(), "9,0.02,50,\"error: bad \"\"value\"\", really yes\",,,,,,,,,,\n");
  b.clear();
  append_row(b, c, 10, axes, RowStatus::error, "plain", nullptr, 0);
  EXPECT_EQ(b.view(), "10,0.02,50,error: plain,,,,,,,,,,\n");
  // Every row has field_count fields (error rows too).
  EXPECT_EQ(std::count(b.view().begin(), b.view().end(), ',') + 1,
            static_cast<long>(field_count(c)));
}

TEST(Rows, CertifiedColumnsFollowEachLimit) {
  // docs/model.md §9, §11: with a certified sweep, certified_<i> after limit_<i>: 1, 0, or empty
  // (-1: none to report); error rows leave it empty like every result field.
  Columns c{{"a"}, 3, 2};
  c.certified = true;
  EXPECT_EQ(csv_header(c),
            "index,a,status,capacity_margin,tension_min_0,tension_max_0,limit_0,certified_0,"
            "tension_min_1,tension_max_1,limit_1,certified_1,tension_min_2,tension_max_2,limit_2,"
            "certified_2,thrust_max_0,thrust_max_1,manipulability\n");
  EXPECT_EQ(field_count(c), 19u);
  vacts::wrench::Analysis an;
  an.status = vacts::wrench::Status::ok;
  an.capacity_margin = 1.25;
  an.cables.resize(3);
  an.cables[0] = {0.0, 3.5, vacts::wrench::Limit::propeller, 1};
  an.cables[1] = {0.5, 1.5, vacts::wrench::Limit::winch_torque, 1};
  an.cables[2] = {0.25, 2.0, vacts::wrench::Limit::propeller, 0};
  an.quadrotors.resize(2);
  an.quadrotors[0].thrust_max = 17.0;
  an.quadrotors[1].thrust_max = 16.0;
  const double axes[1] = {3};
  const signed char flags[3] = {1, 0, -1};
  TextBuffer b;
  append_row(b, c, 4, axes, RowStatus::ok, {}, &an, 0.5, nullptr, nullptr, nullptr, flags);
  EXPECT_EQ(b.view(),
            "4,3,ok,1.25,0,3.5,propeller,1,0.5,1.5,winch_torque,0,0.25,2,propeller,,17,16,0.5\n");
  b.clear();
  append_row(b, c, 5, axes, RowStatus::error, "x", nullptr, 0);
  EXPECT_EQ(b.view(), "5,3,error: x,,,,,,,,,,,,,,,,\n");
  EXPECT_EQ(std::count(b.view().begin(), b.view().end(), ',') + 1,
            static_cast<long>(field_count(c)));
}

TEST(Rows, BestRowTiesGoToLowestIndexWhateverTheGrouping) {
  BestRow a, b, all;
  const double m[6] = {1.0, 3.0, 2.0, 3.0, -1.0, 3.0};
  for (int i = 0; i < 6; ++i) {
    all.offer(static_cast<std::uint64_t>(i), m[i]);
    (i < 3 ? b : a).offer(static_cast<std::uint64_t>(i), m[i]);  // two groups, merged backwards
  }
  a.offer(b);
  EXPECT_TRUE(all.found && a.found);
  EXPECT_EQ(all.index, 1u);
  EXPECT_EQ(a.index, 1u);
  EXPECT_EQ(a.capacity_margin, 3.0);
}

TEST(Checkpoint, JsonRoundTrip) {
  Checkpoint c;
  c.study_sha256 = "ab";
  c.version = "0.1.0";
  c.header_sha256 = "cd";
  c.shard = {1, 3, 10, 20};
  c.rows_done = 5;
  c.bytes = 1234;
  c.counts = {3, 1, 1, 2, 1};   // uncertified and corrected rows travel too (docs/model.md §11)
  c.best.offer(12, 0.1 + 0.2);  // not a short decimal: must survive exactly
  c.elapsed_s = 1.5;
  const Checkpoint d = checkpoint_from_json(nlohmann::json::parse(to_json(c).dump()));
  EXPECT_EQ(d.study_sha256, "ab");
  EXPECT_EQ(d.shard.row_end, 20u);
  EXPECT_EQ(d.counts, c.counts);
  EXPECT_TRUE(d.best.found);
  EXPECT_EQ(d.best.index, 12u);
  EXPECT_EQ(d.best.capacity_margin, 0.1 + 0.2);
  EXPECT_EQ(d.bytes, 1234u);
  // A checkpoint from before the corrected count resumes with 0.
  nlohmann::json older = nlohmann::json::parse(to_json(c).dump());
  older["counts"].erase("corrected");
  EXPECT_EQ(checkpoint_from_json(older).counts.corrected, 0u);
  EXPECT_EQ(checkpoint_from_json(older).counts.uncertified, 2u);
  nlohmann::json broken = to_json(c);
  broken.erase("bytes");
  EXPECT_THROW(checkpoint_from_json(broken), std::runtime_error);
}

TEST(Checkpoint, Sha256KnownVector) {
  // FIPS 180-2 example "abc".
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Files, ReopenCutsToTheCheckpointedSize) {
  const fs::path d = fresh_dir("reopen");
  const fs::path p = d / "t.csv";
  {
    AppendFile f = AppendFile::create(p);
    f.write("header\nrow0\nrow1\nrow2 (half");
    f.sync();
    f.close();
  }
  {
    AppendFile f = AppendFile::reopen_at(p, 17);  // "header\nrow0\nrow1\n"
    EXPECT_EQ(f.size(), 17u);
    f.write("row2\n");
    f.close();
  }
  EXPECT_EQ(slurp(p), "header\nrow0\nrow1\nrow2\n");
  EXPECT_THROW(AppendFile::reopen_at(p, 1000), IoError);  // shorter than its checkpoint
  EXPECT_EQ(read_file(p, 6), "header");
  fs::remove_all(d);
}

TEST(Files, LargeFileSyncsInTheBackgroundAndKeepsEveryByte) {
  // Past AppendFile::kBackgroundSyncBytes a thread of the file's own runs fdatasync while
  // writes go on; the bytes must be exactly those written, across syncs and a move, and the
  // thread must end with the file. 1 MiB blocks, each filled with its own letter.
  const fs::path d = fresh_dir("background");
  const fs::path p = d / "t.csv";
  const std::size_t block = std::size_t{1} << 20;
  const int blocks = static_cast<int>(3 * AppendFile::kBackgroundSyncBytes / block) + 1;
  const int before = thread_count();
  {
    AppendFile f = AppendFile::create(p);
    f.write(std::string(block, 'a'));
    if (before > 0) EXPECT_EQ(thread_count(), before) << "a small file starts no thread";
    for (int i = 1; i < blocks; ++i) {
      f.write(std::string(block, static_cast<char>('a' + i % 26)));
      if (i == blocks / 2) {
        f.sync();  // waits for the background sync in progress, then its own
        AppendFile moved = std::move(f);
        moved.write("x");
        f = std::move(moved);
      }
    }
    if (before > 0) EXPECT_EQ(thread_count(), before + 1) << "one background thread";
    f.sync();
    f.close();
    if (before > 0) EXPECT_EQ(thread_count(), before) << "the thread ends with the file";
  }
  const std::string got = slurp(p);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(blocks) * block + 1);
  std::size_t at = 0;
  for (int i = 0; i < blocks; ++i) {
    const std::size_t end = at + block == got.size() ? std::string::npos : at + block;
    ASSERT_EQ(got.find_first_not_of(static_cast<char>('a' + i % 26), at), end) << "block " << i;
    at += block;
    if (i == blocks / 2) ASSERT_EQ(got[at++], 'x');
  }
  fs::remove_all(d);
}

TEST(Files, FullDeviceIsAnErrorNamingTheReason) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  AppendFile f = AppendFile::create("/dev/full");
  try {
    f.write(std::string(100000, 'x'));
    FAIL() << "writing to /dev/full succeeded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.error_number(), ENOSPC);
    EXPECT_EQ(std::string(e.what()), "/dev/full: cannot write: No space left on device");
  }
}

TEST(Files, AtomicReplaceLeavesNoTemporary) {
  const fs::path d = fresh_dir("atomic");
  write_file_atomic(d / "a.json", "one");
  write_file_atomic(d / "a.json", "two");
  EXPECT_EQ(slurp(d / "a.json"), "two");
  EXPECT_FALSE(fs::exists(d / "a.json.tmp"));
  fs::remove_all(d);
}

TEST(Files, UnwritableFolderIsAClearError) {
  if (::geteuid() == 0) {
    // root writes anywhere: use a path below a regular file instead (ENOTDIR).
    const fs::path d = fresh_dir("unwritable");
    write_text(d / "file", "x");
    try {
      ensure_writable_directory(d / "file" / "sub");
      FAIL() << "no error";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("cannot create folder"), std::string::npos) << e.what();
    }
    fs::remove_all(d);
    return;
  }
  const fs::path d = fresh_dir("unwritable");
  fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(ensure_writable_directory(d), IoError);
  fs::permissions(d, fs::perms::owner_all);
  fs::remove_all(d);
}

// ---------------------------------------------------------------------------------------------
// merge: shard folders written by hand in the format of `vacts sweep`.

namespace {

const char* kHeader = "index,x,status,capacity_margin,manipulability\n";

nlohmann::json shard_meta(std::uint64_t i, std::uint64_t n, std::uint64_t b, std::uint64_t e,
                          std::uint64_t rows, const std::string& sha, nlohmann::json best) {
  return {{"vacts_results", 1},
          {"program", {{"name", "vacts"}, {"version", "0.1.0"}}},
          {"study", {{"file", "s.yaml"}, {"name", "s"}, {"sha256", sha}, {"rows", rows}}},
          {"columns", {"index", "x", "status", "capacity_margin", "manipulability"}},
          {"shard", {{"index", i}, {"count", n}, {"row_begin", b}, {"row_end", e}}},
          {"rows", {{"total", e - b}, {"ok", e - b}, {"infeasible", 0}, {"error", 0}}},
          {"best", best},
          {"wall_time_s", 1.0},
          {"threads", 2}};
}

// Writes a shard of the table whose row r is "r,r/2,ok,margin(r),".
fs::path make_shard(const fs::path& root, std::uint64_t i, std::uint64_t n, std::uint64_t b,
                    std::uint64_t e, std::uint64_t rows, const std::string& sha = "s1") {
  fs::path d = root / ("shard" + std::to_string(i));
  fs::create_directories(d);
  std::string csv = kHeader;
  BestRow best;
  for (std::uint64_t r = b; r < e; ++r) {
    const double margin = std::sin(static_cast<double>(r));
    csv += std::to_string(r) + "," + fmt(static_cast<double>(r) / 2) + ",ok," + fmt(margin) + ",\n";
    best.offer(r, margin);
  }
  write_text(d / "results.csv", csv);
  nlohmann::json bj = nullptr;
  if (best.found)
    bj = {{"index", best.index}, {"capacity_margin", best.capacity_margin}, {"axes", {{"x", 0}}}};
  write_text(d / "results.json", shard_meta(i, n, b, e, rows, sha, bj).dump());
  return d;
}

}  // namespace

TEST(Merge, ThreeShardsGiveTheWholeTable) {
  const fs::path root = fresh_dir("merge_ok");
  const auto s0 = make_shard(root, 0, 3, 0, 3, 10);
  const auto s1 = make_shard(root, 1, 3, 3, 6, 10);
  const auto s2 = make_shard(root, 2, 3, 6, 10, 10);
  const auto whole = make_shard(root, 9, 1, 0, 10, 10);            // what one process would write
  const MergeReport r = merge_tables({s2, s0, s1}, root / "out");  // any order
  EXPECT_EQ(r.rows, 10u);
  EXPECT_EQ(r.counts.ok, 10u);
  EXPECT_EQ(slurp(root / "out" / "results.csv"), slurp(whole / "results.csv"));
  const auto meta = nlohmann::json::parse(slurp(root / "out" / "results.json"));
  // max sin(r) over r = 0..9 is at r = 8 (sin 8 = 0.989).
  EXPECT_EQ(meta["best"]["index"], 8);
  EXPECT_EQ(meta["rows"]["total"], 10);
  EXPECT_EQ(meta["shard"]["count"], 1);
  EXPECT_EQ(meta["merged_from"].size(), 3u);
  EXPECT_FALSE(fs::exists(root / "out" / "results.csv.partial"));
  fs::remove_all(root);
}

TEST(Merge, RefusesGapsOverlapsAndOtherStudies) {
  const fs::path root = fresh_dir("merge_bad");
  const auto a = make_shard(root, 0, 3, 0, 3, 10);
  const auto b = make_shard(root, 1, 3, 3, 6, 10);
  const auto c = make_shard(root, 2, 3, 6, 10, 10);
  const auto expect_refusal = [&](const std::vector<fs::path>& dirs, const std::string& words) {
    try {
      merge_tables(dirs, root / "out");
      ADD_FAILURE() << "merge accepted " << words;
    } catch (const MergeError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(root / "out" / "results.csv"));
  };
  expect_refusal({a, c}, "in no shard");    // rows 3..6 missing
  expect_refusal({a, b}, "in no shard");    // rows 6..10 missing
  expect_refusal({a, b, c, b}, "overlap");  // a shard twice
  const fs::path other = root / "other";
  fs::create_directories(other);
  fs::copy(c / "results.csv", other / "results.csv");
  auto meta = nlohmann::json::parse(slurp(c / "results.json"));
  meta["study"]["sha256"] = "different";
  write_text(other / "results.json", meta.dump());
  expect_refusal({a, b, other}, "another study file");
  // Continuation (docs/model.md §11b): shards swept with it and without, or with another scheme
  // of it (another build's text of conventions.continuation), are not one table.
  const auto with_continuation = [&](const fs::path& from, const std::string& name,
                                     const std::string& scheme) {
    fs::path d = root / name;
    fs::create_directories(d);
    fs::copy(from / "results.csv", d / "results.csv");
    auto m = nlohmann::json::parse(slurp(from / "results.json"));
    m["conventions"]["continuation"] = scheme;
    write_text(d / "results.json", m.dump());
    return d;
  };
  const fs::path ca = with_continuation(a, "ca", "in pairs"),
                 cb = with_continuation(b, "cb", "in pairs"),
                 cc = with_continuation(c, "cc", "row by row");
  expect_refusal({ca, cb, c}, "without --continuation");
  expect_refusal({ca, cb, cc}, "another continuation");
  EXPECT_EQ(merge_tables({ca, cb, with_continuation(c, "cc2", "in pairs")}, root / "out").rows,
            10u);
  fs::remove_all(root / "out");
  // A table whose row count disagrees with its results.json.
  const fs::path cut = root / "cut";
  fs::create_directories(cut);
  fs::copy(c / "results.json", cut / "results.json");
  std::string csv = slurp(c / "results.csv");
  csv.resize(csv.rfind('\n', csv.size() - 2) + 1);  // drop the last row
  write_text(cut / "results.csv", csv);
  expect_refusal({a, b, cut}, "holds 3 rows");
  // An unfinished shard.
  const fs::path unfinished = root / "unfinished";
  fs::create_directories(unfinished);
  write_text(unfinished / "results.csv.partial", kHeader);
  expect_refusal({a, b, unfinished}, "unfinished");
  fs::remove_all(root);
}
