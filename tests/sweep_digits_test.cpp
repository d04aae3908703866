// `--digits N` (docs/model.md §9): the N-digit formatter against glibc's printf("%.*e") (an
// independent correctly rounded conversion, read back by strtod), its layout, and the rows it
// writes: rounded by the row engine (append_row) or after a filter/top-N (put_kept), the same
// bytes; the filter and the ranking see the full values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "vacts/io/output_plan.hpp"
#include "vacts/io/results.hpp"
#include "vacts/io/text.hpp"
#include "vacts/study/output.hpp"

using namespace vacts;

namespace {

std::string digits_text(double v, int n) {
  char b[io::kMaxDoubleChars + 8];
  std::memset(b + io::kMaxDoubleChars, 0x5a, 8);
  char* end = io::put_double_digits(b, v, n);
  for (std::size_t k = io::kMaxDoubleChars; k < sizeof b; ++k)
    EXPECT_EQ(b[k], 0x5a) << "put_double_digits wrote past its room";
  return std::string(b, end);
}

/// The double nearest to v rounded to n significant digits, by printf and strtod.
double reference(double v, int n) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*e", n - 1, v);
  return std::strtod(b, nullptr);
}

/// Significant digits of a finite decimal text: the digits of its mantissa without the leading
/// zeros and the trailing zeros (a ".0" adds none).
int significant_digits(const std::string& s) {
  std::string m;
  for (char c : s) {
    if (c == 'e') break;
    if (c >= '0' && c <= '9') m += c;
  }
  const std::size_t a = m.find_first_not_of('0');
  if (a == std::string::npos) return 0;
  const std::size_t b = m.find_last_not_of('0');
  return static_cast<int>(b - a + 1);
}

/// Every kind of double: uniform in a range, any bit pattern (every exponent, subnormals), and
/// decimal midpoints d.dd5 x 10^k (the ties and near-ties of rounding).
std::vector<double> sample_doubles(std::mt19937_64& rng, std::size_t count) {
  std::vector<double> out;
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::uniform_int_distribution<int> exp10(-30, 30), digits(1, 15);
  for (std::size_t k = 0; k < count; ++k) {
    switch (k % 3) {
      case 0:
        out.push_back(u(rng));
        break;
      case 1: {
        std::uint64_t bits = rng();
        double v;
        std::memcpy(&v, &bits, sizeof v);
        if (std::isfinite(v)) out.push_back(v);
        break;
      }
      default: {
        // A decimal with d digits ending in 5: a tie at d - 1 digits before the conversion to
        // double moves it by a fraction of an ulp.
        const int d = digits(rng);
        const std::uint64_t m = (rng() % 900000000000000ull + 100000000000000ull) /
                                    static_cast<std::uint64_t>(std::pow(10.0, 15 - d)) * 10 +
                                5;
        char b[48];
        std::snprintf(b, sizeof b, "%llue%d", static_cast<unsigned long long>(m), exp10(rng));
        out.push_back((rng() & 1) ? std::strtod(b, nullptr) : -std::strtod(b, nullptr));
      }
    }
  }
  return out;
}

}  // namespace

TEST(Digits, CorrectlyRoundedAsPrintfForEveryN) {
  const std::uint64_t seed = 20261218;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  const std::vector<double> values = sample_doubles(rng, 60000);
  int failures = 0;
  for (double v : values) {
    for (int n = io::kMinDigits; n <= io::kMaxDigits; ++n) {
      const std::string s = digits_text(v, n);
      double back = 0.0;
      const bool parsed = io::parse_double(s, back);
      // Rounded beyond the largest double (1.8e308 at 2 digits): the shortest form instead.
      const bool overflow = std::isinf(reference(v, n));
      const double want = overflow ? v : reference(v, n);
      const bool ok = parsed && back == want && (significant_digits(s) <= n || overflow) &&
                      (s.find('.') != std::string::npos || s.find('e') != std::string::npos);
      if (!ok && failures++ < 10) {
        char b[40];
        std::snprintf(b, sizeof b, "%.17g", v);
        ADD_FAILURE() << b << " at " << n << " digits: '" << s << "', printf rounds to " << want;
      }
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(Digits, SeventeenDigitsReadBackToTheSameDouble) {
  const std::uint64_t seed = 1718;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  for (double v : sample_doubles(rng, 30000)) {
    double back = 0.0;
    ASSERT_TRUE(io::parse_double(digits_text(v, 17), back));
    ASSERT_EQ(back, v) << digits_text(v, 17);
  }
}

TEST(Digits, LayoutTrailingZerosAndSpecialValues) {
  // Trailing zeros dropped; %f or %e, the shorter (a ".0" counted), %f on a tie.
  EXPECT_EQ(digits_text(4.718181818181819, 4), "4.718");
  EXPECT_EQ(digits_text(2.5, 6), "2.5");
  EXPECT_EQ(digits_text(2.675, 3), "2.67");  // the double is below 2.675: no double rounding
  EXPECT_EQ(digits_text(0.125, 2), "0.12");  // an exact tie: to even
  EXPECT_EQ(digits_text(0.135, 2), "0.14");  // 0.135000000000000008882: above the tie
  EXPECT_EQ(digits_text(217304.55979920327, 4), "217300.0");  // 2.173e+05 is longer
  EXPECT_EQ(digits_text(217304.55979920327, 2), "2.2e+05");
  EXPECT_EQ(digits_text(217304.55979920327, 6), "217305.0");
  EXPECT_EQ(digits_text(217304.55979920327, 8), "217304.56");
  EXPECT_EQ(digits_text(99.96, 3), "100.0");  // the carry into a new decade
  EXPECT_EQ(digits_text(999.6, 3), "1e+03");  // 1000.0 is longer
  EXPECT_EQ(digits_text(-0.000123456, 3), "-0.000123");
  EXPECT_EQ(digits_text(1.23456e-7, 3), "1.23e-07");
  EXPECT_EQ(digits_text(1.5e300, 2), "1.5e+300");
  EXPECT_EQ(digits_text(4.9406564584124654e-324, 3), "4.94e-324");
  EXPECT_EQ(digits_text(0.0, 4), "0.0");
  EXPECT_EQ(digits_text(-0.0, 4), "-0.0");
  EXPECT_EQ(digits_text(12.0, 4), "12.0");
  EXPECT_EQ(digits_text(std::numeric_limits<double>::infinity(), 4), "inf");
  EXPECT_EQ(digits_text(-std::numeric_limits<double>::infinity(), 4), "-inf");
  EXPECT_EQ(digits_text(std::numeric_limits<double>::quiet_NaN(), 4), "");
  EXPECT_EQ(digits_text(0.1, 17), "0.10000000000000001");
  EXPECT_EQ(digits_text(1.7522144001563834e308, 2), "1.7522144001563834e+308");  // not 1.8e+308
  EXPECT_EQ(digits_text(1.7522144001563834e308, 3), "1.75e+308");
}

namespace {

const std::string kHeader =
    "index,a.b[0],status,capacity_margin,tension_min_0,tension_max_0,limit_0,certified_0,"
    "thrust_max_0,manipulability\n";

io::OutputPlan plan_with(int digits, const std::string& filter, const std::string& top_by) {
  study::OutputSpec s;
  s.digits = digits;
  if (!filter.empty()) {
    s.filter = filter;
    s.conditions = study::parse_filter(filter);
  }
  if (!top_by.empty()) {
    s.top_by = top_by;
    s.top_n = 2;
  }
  return io::compile_output(kHeader, s);
}

std::string row(double margin, double tmax, int digits) {
  io::Columns c;
  c.axes = {"a.b[0]"};
  c.cables = 1;
  c.quadrotors = 1;
  c.certified = true;
  wrench::Analysis a;
  a.capacity_margin = margin;
  a.cables.resize(1);
  a.cables[0].tension_min = 0.0;
  a.cables[0].tension_max = tmax;
  a.cables[0].limit = wrench::Limit::propeller;
  a.quadrotors.resize(1);
  a.quadrotors[0].thrust_max = 16.490181818181817;
  const double axis = 0.123456789;
  const signed char cert = 1;
  io::TextBuffer out;
  io::append_row(out, c, 7, &axis, io::RowStatus::ok, {}, &a, 217304.55979920327, nullptr, nullptr,
                 nullptr, &cert, digits);
  return std::string(out.view());
}

}  // namespace

TEST(Digits, RoundsTheQuantitiesNotTheIndexAxesWordsOrFlags) {
  EXPECT_EQ(row(0.15769408358670306, 4.718181818181819, 3),
            "7,0.123456789,ok,0.158,0.0,4.72,propeller,1,16.5,217000.0\n");
  EXPECT_EQ(row(0.15769408358670306, 4.718181818181819, 0),
            "7,0.123456789,ok,0.15769408358670306,0,4.718181818181819,propeller,1,"
            "16.490181818181817,217304.55979920327\n");
  const io::OutputPlan p = plan_with(3, "", "");
  EXPECT_EQ(p.rounded,
            (std::vector<bool>{false, false, false, true, true, true, false, false, true, true}));
  EXPECT_FALSE(p.identity());
  EXPECT_FALSE(p.rounds_late());
  EXPECT_EQ(io::output_json(p).at("digits"), 3);
  EXPECT_FALSE(io::output_json(plan_with(0, "", "capacity_margin")).contains("digits"));
  // The ranked column stays exact (merge ranks the shards' rows by it).
  const io::OutputPlan t = plan_with(3, "", "capacity_margin");
  EXPECT_TRUE(t.rounds_late());
  EXPECT_FALSE(t.rounded[3]);
  EXPECT_TRUE(t.rounded[9]);
}

TEST(Digits, FilterSeesTheFullValueAndLateRoundingWritesTheSameBytes) {
  // 0.15769408358670306 rounds to 0.158 at 3 digits: a threshold between the two separates the
  // full value from its rounding.
  const std::string full = row(0.15769408358670306, 4.718181818181819, 0);
  const std::string rounded = row(0.15769408358670306, 4.718181818181819, 3);
  std::vector<std::string_view> fields;
  io::TextBuffer out;
  const io::OutputPlan above = plan_with(3, "capacity_margin > 0.1577", "");
  EXPECT_TRUE(above.rounds_late());
  EXPECT_EQ(io::select_rows(above, full, out, fields), 0u);  // 0.15769... is not > 0.1577
  const io::OutputPlan below = plan_with(3, "capacity_margin <= 0.1577", "");
  EXPECT_EQ(io::select_rows(below, full, out, fields), 1u);
  EXPECT_EQ(std::string(out.view()), rounded);  // rounded after the test, as append_row rounds
  // Many random rows: the late rounding (parse the shortest text, round) is the early one.
  std::mt19937_64 rng(99);
  std::printf("seed 99\n");
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  const io::OutputPlan any = plan_with(5, "capacity_margin > -inf", "");
  for (int k = 0; k < 2000; ++k) {
    const double m = u(rng), t = std::abs(u(rng));
    io::select_rows(any, row(m, t, 0), out, fields);
    ASSERT_EQ(std::string(out.view()), row(m, t, 5));
  }
}
