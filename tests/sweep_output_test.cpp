// Output options of a sweep (docs/model.md §14): the filter grammar, resolving options against a
// table's columns, row tests, the best-N selection (against a full sort, in any grouping of the
// rows) and the gzip members and zstd frames (through TableReader; tests/cli reads them
// independently).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "vacts/io/compression.hpp"
#include "vacts/io/files.hpp"
#include "vacts/io/output_plan.hpp"
#include "vacts/study/output.hpp"

using namespace vacts;

namespace {

const std::string kHeader =
    "index,a.b[0],status,capacity_margin,tension_min_0,tension_max_0,limit_0,manipulability\n";

study::OutputSpec spec_with_filter(const std::string& f) {
  study::OutputSpec s;
  s.filter = f;
  s.conditions = study::parse_filter(f);
  s.filter_where = {"f.yaml", 3, 11};
  return s;
}

bool passes(const io::OutputPlan& plan, const std::string& line) {
  std::vector<std::string_view> fields;
  io::split_fields(line, fields);
  return io::passes(plan, fields);
}

std::string read_all(const std::filesystem::path& p) {
  io::TableReader r(p);
  std::string out;
  char buf[7];  // small reads cross member boundaries
  for (std::size_t n; (n = r.read(buf, sizeof buf)) > 0;)
    out.append(buf, n);
  return out;
}

}  // namespace

TEST(OutputFilter, ParsesComparisonsJoinedByAnd) {
  const auto c = study::parse_filter("  capacity_margin > 0 and status == ok and a.b[0]<=-1.5e3");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].column, "capacity_margin");
  EXPECT_EQ(c[0].op, study::Compare::gt);
  EXPECT_EQ(c[0].number, 0.0);
  EXPECT_EQ(c[0].offset, 2);
  EXPECT_TRUE(c[1].is_word);
  EXPECT_EQ(c[1].word, "ok");
  EXPECT_EQ(c[2].column, "a.b[0]");
  EXPECT_EQ(c[2].op, study::Compare::le);
  EXPECT_EQ(c[2].number, -1500.0);
  EXPECT_EQ(study::parse_filter("x != -inf")[0].number, -std::numeric_limits<double>::infinity());
}

TEST(OutputFilter, RefusesBadExpressionsAtTheirPosition) {
  const auto offset = [](const std::string& f) {
    try {
      (void)study::parse_filter(f);
    } catch (const study::FilterSyntaxError& e) {
      return e.offset;
    }
    return -1;
  };
  EXPECT_EQ(offset(""), 0);
  EXPECT_EQ(offset("x"), 1);               // no comparison
  EXPECT_EQ(offset("x >"), 3);             // no value
  EXPECT_EQ(offset("x > 1 or y < 2"), 6);  // only `and`
  EXPECT_EQ(offset("x > 1 and"), 9);       // nothing after and
  EXPECT_EQ(offset("status > ok"), 9);     // a word compares with == and != only
  EXPECT_EQ(offset("x > nan"), 4);         // no NaN
  EXPECT_EQ(offset("x > 1e999"), 4);       // out of the double range
  EXPECT_EQ(offset("x > 1.5.2"), 4);
}

TEST(OutputPlan, ResolvesColumnsKeepingIndexAndTheRankedColumn) {
  study::OutputSpec s;
  s.columns = {"capacity_margin", "a.b[0]"};
  s.columns_where = {{"f.yaml", 2, 13}, {"f.yaml", 2, 30}};
  s.top_by = "manipulability";
  s.top_n = 3;
  const io::OutputPlan p = io::compile_output(kHeader, s);
  EXPECT_EQ(p.header, "index,capacity_margin,a.b[0],manipulability\n");
  EXPECT_EQ(p.top_field, 7u);
  EXPECT_EQ(p.top_kept, 3u);
  EXPECT_TRUE(p.selects());
  EXPECT_FALSE(p.identity());

  s.columns = {"capacity_margin", "nope"};
  try {
    (void)io::compile_output(kHeader, s);
    FAIL() << "unknown column accepted";
  } catch (const study::Error& e) {
    EXPECT_EQ(e.where().column, 30);
    EXPECT_NE(std::string(e.what()).find("unknown column 'nope'"), std::string::npos);
  }
  s.columns = {"status", "status"};
  EXPECT_THROW((void)io::compile_output(kHeader, s), study::Error);
  EXPECT_TRUE(io::compile_output(kHeader, study::OutputSpec{}).identity());
  EXPECT_EQ(io::compile_output(kHeader, study::OutputSpec{}).header, kHeader);
}

TEST(OutputPlan, RefusesComparisonsOfTheWrongKind) {
  for (const char* f :
       {"status == fine", "status == 1", "capacity_margin == ok", "limit_0 == rope", "nope > 1"}) {
    try {
      (void)io::compile_output(kHeader,
                               spec_with_filter(std::string("manipulability > 0 and ") + f));
      ADD_FAILURE() << f << " accepted";
    } catch (const study::Error& e) {
      EXPECT_EQ(e.where().line, 3);
      EXPECT_EQ(e.where().column, 11 + 23) << f;  // the second comparison, 23 characters in
    }
  }
}

TEST(OutputPlan, RowTests) {
  const io::OutputPlan p =
      io::compile_output(kHeader, spec_with_filter("capacity_margin >= 0.5 and status == ok"));
  EXPECT_TRUE(passes(p, "3,1,ok,0.5,0,1,propeller,2"));
  EXPECT_FALSE(passes(p, "3,1,ok,0.49,0,1,propeller,2"));
  EXPECT_FALSE(passes(p, "3,1,infeasible,-inf,,,,"));
  // An empty field fails every comparison, != included.
  const io::OutputPlan ne = io::compile_output(kHeader, spec_with_filter("manipulability != 1"));
  EXPECT_FALSE(passes(ne, "3,1,ok,0.5,0,1,propeller,"));
  EXPECT_TRUE(passes(ne, "3,1,ok,0.5,0,1,propeller,2"));
  // An error row's status is `error: message`, quoted when the message holds a comma.
  const io::OutputPlan err = io::compile_output(kHeader, spec_with_filter("status == error"));
  EXPECT_TRUE(passes(err, "4,1,\"error: a, \"\"b\"\"\",,,,,"));
  EXPECT_TRUE(passes(err, "4,1,error: thrust_min > thrust_max,,,,,"));
  EXPECT_FALSE(passes(err, "3,1,ok,0.5,0,1,propeller,2"));
  // limit words; `none` is the empty field of an interval without a limit.
  const io::OutputPlan lim = io::compile_output(kHeader, spec_with_filter("limit_0 == none"));
  EXPECT_TRUE(passes(lim, "3,1,ok,0.5,0,1,,2"));
  EXPECT_FALSE(passes(lim, "3,1,ok,0.5,0,1,cap,2"));
  std::vector<std::string_view> f;
  io::split_fields("4,1,\"error: a, \"\"b\"\"\",,,,,", f);
  ASSERT_EQ(f.size(), 8u);
  EXPECT_EQ(f[2], "\"error: a, \"\"b\"\"\"");
  EXPECT_EQ(f[7], "");
}

// The best N rows by a key with many ties, against a full sort; the rows reach TopRows through
// select_rows' per-chunk pre-selection in chunks of random sizes, as in a sweep, a resume (the
// kept rows offered again) or a merge of shards.
TEST(OutputTop, BestNInAnyGroupingEqualsAFullSort) {
  const unsigned seed = 20261217;
  std::printf("seed %u\n", seed);
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t rows = 1 + rng() % 3000;
    const std::uint64_t n = 1 + rng() % 60;
    const bool max = trial % 2 == 0;
    std::vector<std::string> lines(rows);
    std::vector<double> keys(rows);
    std::vector<bool> has(rows);
    for (std::size_t i = 0; i < rows; ++i) {
      has[i] = rng() % 10 != 0;  // some rows have no value (error rows, NaN)
      keys[i] = static_cast<double>(static_cast<int>(rng() % 40) - 20) / 4.0;  // many ties
      lines[i] =
          std::to_string(i) + ",0,ok," + (has[i] ? std::to_string(keys[i]) : "") + ",0,1,cap,1\n";
    }
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < rows; ++i)
      if (has[i]) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return max ? keys[a] > keys[b] : keys[a] < keys[b];
    });
    order.resize(std::min<std::size_t>(order.size(), n));
    std::sort(order.begin(), order.end());
    std::string want;
    for (std::size_t i : order)
      want += lines[i];

    study::OutputSpec s;
    s.top_by = "capacity_margin";
    s.top_n = n;
    s.top_max = max;
    const io::OutputPlan plan = io::compile_output(kHeader, s);
    io::TopRows top(n, max);
    io::TextBuffer chunk, out;
    std::vector<std::string_view> fields;
    for (std::size_t b = 0; b < rows;) {
      const std::size_t e = std::min(rows, b + 1 + rng() % 500);
      chunk.clear();
      for (std::size_t i = b; i < e; ++i)
        chunk.append(lines[i]);
      const std::uint64_t kept = io::select_rows(plan, chunk.view(), out, fields);
      EXPECT_LE(kept, n);
      std::string_view v = out.view();
      while (!v.empty()) {
        const std::size_t nl = v.find('\n');
        const std::string_view line = v.substr(0, nl + 1);
        io::split_fields(line.substr(0, nl), fields);
        double key = 0;
        ASSERT_TRUE(io::rank_key(fields[plan.top_field], key));
        top.offer(key, std::stoull(std::string(fields[0])), line);
        v.remove_prefix(nl + 1);
      }
      b = e;
    }
    std::string got;
    for (const std::string& l : top.lines_in_order())
      got += l;
    EXPECT_EQ(got, want) << "trial " << trial << " rows " << rows << " n " << n;
    // Offering the kept rows again (a resume) changes nothing.
    io::TopRows again = top;
    for (const std::string& l : top.lines_in_order()) {
      io::split_fields(std::string_view(l).substr(0, l.size() - 1), fields);
      double key = 0;
      ASSERT_TRUE(io::rank_key(fields[plan.top_field], key));
      again.offer(key, std::stoull(std::string(fields[0])), l);
    }
    EXPECT_EQ(again.size(), top.size());
  }
}

class OutputCompression : public ::testing::TestWithParam<io::Compression> {};

TEST_P(OutputCompression, MembersReadBackAsOneStream) {
  // gzip members or zstd frames, one per checkpoint, read back as one stream by TableReader (the
  // format told by the magic bytes, not the name); the CLI tests read them with gzip/zstd -d and
  // pandas as well (tests/cli/sweep_outputs.py).
  const io::Compression kind = GetParam();
  const auto dir =
      std::filesystem::temp_directory_path() / ("vacts_output_test_" + std::to_string(::getpid()) +
                                                "_" + std::string(io::compression_name(kind)));
  std::filesystem::create_directories(dir);
  const auto path = dir / "t.csv.z";
  std::string text;
  {
    io::AppendFile f = io::AppendFile::create(path);
    const std::unique_ptr<io::Compressor> packer = io::make_compressor(kind);
    ASSERT_NE(packer, nullptr);
    for (int m = 0; m < 5; ++m) {
      std::string part;
      for (int i = 0; i < 1000 * m; ++i)
        part += std::to_string(m * 100000 + i) + ",ok,0.25\n";
      packer->write(part, f);
      packer->finish(f);  // a checkpoint: member m ends (an empty one writes nothing)
      text += part;
    }
    // One member larger than every buffer (the compressor's, the reader's 256 kB of input).
    std::string big;
    for (int i = 0; i < 200000; ++i)
      big += std::to_string(i * 7919 % 100003) + "," + std::to_string(i) + "\n";
    packer->write(big, f);
    packer->finish(f);
    text += big;
    f.close();
  }
  EXPECT_EQ(read_all(path), text);
  // Read in small pieces: the same bytes.
  {
    io::TableReader in(path);
    std::string back;
    char buf[7];
    EXPECT_EQ(in.read(buf, 0), 0u);  // nothing asked, nothing read (and no wait)
    for (std::size_t n; (n = in.read(buf, sizeof buf)) > 0;)
      back.append(buf, n);
    EXPECT_EQ(back, text);
  }
  // A member cut short is an error, not a silently shorter table.
  const auto size = std::filesystem::file_size(path);
  std::filesystem::copy_file(path, dir / "whole");
  std::filesystem::resize_file(path, size - 3);
  EXPECT_THROW((void)read_all(path), io::IoError);
  // So is a changed byte in the middle (the member's CRC-32 or the frame's checksum).
  std::filesystem::copy_file(dir / "whole", path,
                             std::filesystem::copy_options::overwrite_existing);
  {
    std::FILE* fp = std::fopen(path.c_str(), "r+b");
    ASSERT_NE(fp, nullptr);
    ASSERT_EQ(std::fseek(fp, static_cast<long>(size / 2), SEEK_SET), 0);
    const int c = std::fgetc(fp);
    ASSERT_EQ(std::fseek(fp, static_cast<long>(size / 2), SEEK_SET), 0);
    std::fputc(c ^ 0x10, fp);
    std::fclose(fp);
  }
  EXPECT_THROW((void)read_all(path), io::IoError);
  // A plain file reads as it is.
  {
    io::AppendFile f = io::AppendFile::create(dir / "p.csv");
    f.write("index\n1\n");
    f.close();
  }
  EXPECT_EQ(read_all(dir / "p.csv"), "index\n1\n");
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(GzipAndZstd, OutputCompression,
                         ::testing::Values(io::Compression::gzip, io::Compression::zstd),
                         [](const auto& info) {
                           return std::string(io::compression_name(info.param));
                         });

TEST(OutputCompression, NamesFilesAndWords) {
  using io::Compression;
  EXPECT_EQ(io::table_file_name(Compression::none), "results.csv");
  EXPECT_EQ(io::table_file_name(Compression::gzip), "results.csv.gz");
  EXPECT_EQ(io::table_file_name(Compression::zstd), "results.csv.zst");
  for (const Compression c : {Compression::none, Compression::gzip, Compression::zstd})
    EXPECT_EQ(io::compression_named(io::compression_name(c)), c);
  EXPECT_FALSE(io::compression_named("zip").has_value());
  EXPECT_FALSE(io::compression_named("ZSTD").has_value());
  EXPECT_EQ(io::make_compressor(Compression::none), nullptr);
}

TEST(OutputOverrides, ReplaceTheSectionsKeysOneByOneAndLocateTheirErrors) {
  // study::override_output (the command line's --columns ... --digits, the Python keywords): a
  // given key replaces the section's, the others stay; a bad value is an Error located in the
  // override itself (PREFIX<key>:1:COLUMN).
  study::OutputSpec base = spec_with_filter("capacity_margin > 0");
  base.columns = {"capacity_margin"};
  base.digits = 3;
  study::OutputOverrides o;
  o.digits = "6";
  o.top = "tension_max_0:5:min";
  const study::OutputSpec s = study::override_output(&base, o);
  EXPECT_EQ(s.columns, base.columns);
  EXPECT_EQ(s.filter, "capacity_margin > 0");
  EXPECT_EQ(s.digits, 6);
  EXPECT_EQ(s.top_by, "tension_max_0");
  EXPECT_EQ(s.top_n, 5u);
  EXPECT_FALSE(s.top_max);
  EXPECT_EQ(s.top_where.file, "--top");
  const study::OutputSpec none = study::override_output(nullptr, study::OutputOverrides{});
  EXPECT_TRUE(none.columns.empty() && none.filter.empty() && none.top_n == 0 && none.digits == 0);
  const auto message = [](const study::OutputOverrides& bad) {
    try {
      (void)study::override_output(nullptr, bad);
    } catch (const study::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  study::OutputOverrides f;
  f.filter = "capacity_margin >> 0";
  EXPECT_EQ(message(f).rfind("--filter:1:18: output.filter: expected a number", 0), 0u)
      << message(f);
  f.prefix = "";
  EXPECT_EQ(message(f).rfind("filter:1:18: output.filter:", 0), 0u) << message(f);
  study::OutputOverrides c;
  c.columns = "a,,b";
  EXPECT_EQ(message(c).rfind("--columns:1:3: output.columns:", 0), 0u) << message(c);
  for (const char* t : {"x", "x:0", "x:5:up", ":5", "x:100000001", "x:-1"}) {
    study::OutputOverrides top;
    top.top = t;
    EXPECT_EQ(message(top).rfind("--top:1:1: output.top: expected COLUMN:N", 0), 0u) << t;
  }
  for (const char* d : {"0", "18", "3.5", "", "x"}) {
    study::OutputOverrides dg;
    dg.digits = d;
    EXPECT_EQ(message(dg).rfind("--digits:1:1: output.digits: expected an integer in [1, 17]", 0),
              0u)
        << d;
  }
  study::OutputOverrides z;
  z.compress = "zip";
  EXPECT_EQ(message(z).rfind("--compress:1:1: output.compress: expected none, gzip or zstd", 0), 0u)
      << message(z);
  z.compress = "zstd";
  EXPECT_EQ(study::override_output(nullptr, z).compress, "zstd");
}
