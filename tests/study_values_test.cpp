// The one `values:` reader (vacts/study/values.hpp, docs/model.md §8) that sweep axes and optimize
// operating sets share, and the one shortest-double formatter (io::shortest_text) that messages
// and reports share. Checked against the formulas written out here and against std::to_chars.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "vacts/io/text.hpp"
#include "vacts/study/values.hpp"

namespace {

std::vector<double> read(const std::string& yaml, int width = 1, std::size_t max = 1000) {
  const YAML::Node n = YAML::Load(yaml);
  return vacts::study::read_values(vacts::study::Reader(n, "values", "t.yaml"), width, "p", max);
}

std::string read_error(const std::string& yaml, int width = 1, std::size_t max = 1000) {
  try {
    read(yaml, width, max);
  } catch (const vacts::study::Error& e) {
    return e.path() + ": " + e.message();
  }
  return "";
}

TEST(StudyValues, CountIsFromPlusIStepWithTheLastValueExactlyTo) {
  const std::vector<double> v = read("{from: 0.005, to: 0.05, count: 10}");
  ASSERT_EQ(v.size(), 10u);
  const double d = (0.05 - 0.005) / 9.0;
  for (std::size_t i = 0; i + 1 < v.size(); ++i)
    EXPECT_EQ(v[i], 0.005 + static_cast<double>(i) * d) << i;  // bitwise: the sweep's formula
  EXPECT_EQ(v.back(), 0.05);
  EXPECT_EQ(read("{from: 3, to: 3, count: 1}"), std::vector<double>{3.0});
  EXPECT_NE(read_error("{from: 1, to: 2, count: 1}").find("count 1 gives one value"),
            std::string::npos);
}

TEST(StudyValues, StepIncludesToWhenTheSpanIsAMultipleWithin1e9) {
  const std::vector<double> v = read("{from: 0, to: 1, step: 0.1}");
  ASSERT_EQ(v.size(), 11u);
  EXPECT_EQ(v.back(), 1.0);
  EXPECT_EQ(v[3], 3 * 0.1);
  EXPECT_EQ(read("{from: 0, to: 1, step: 0.3}").size(), 4u);  // 0, 0.3, 0.6, 0.9
  EXPECT_NE(read_error("{from: 0, to: 1, step: -0.1}").find("sign of to - from"),
            std::string::npos);
  EXPECT_NE(read_error("{from: 0, to: 1, step: 0}").find("non-zero step"), std::string::npos);
}

TEST(StudyValues, ListsVectorsAndLimits) {
  EXPECT_EQ(read("[1, 2.5, -3]"), (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(read("[[0, 0, -0.05], [0.03, 0, -0.05]]", 3),
            (std::vector<double>{0, 0, -0.05, 0.03, 0, -0.05}));
  EXPECT_NE(read_error("{from: 0, to: 1, count: 2}", 3).find("'p' is a 3-vector"),
            std::string::npos);
  EXPECT_NE(read_error("[1, 2, 3]", 1, 2).find("at most 2 values"), std::string::npos);
  EXPECT_NE(read_error("{from: 0, to: 1, count: 3}", 1, 2).find("values.count: "),
            std::string::npos);
  EXPECT_NE(read_error("{from: 0, to: 1}").find("exactly one of 'count' and 'step'"),
            std::string::npos);
  EXPECT_NE(read_error("[]").find("at least one value"), std::string::npos);
}

TEST(IoShortestText, EqualsToCharsAndNamesTheSpecialValues) {
  const std::uint64_t seed = 12;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  for (int k = 0; k < 100000; ++k) {
    std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    char b[64];
    const auto r = std::to_chars(b, b + sizeof b, v);
    ASSERT_EQ(vacts::io::shortest_text(v), std::string(b, r.ptr)) << bits;
  }
  EXPECT_EQ(vacts::io::shortest_text(0.1), "0.1");
  EXPECT_EQ(vacts::io::shortest_text(-0.0), "-0");
  EXPECT_EQ(vacts::io::shortest_text(1e22), "1e+22");
  EXPECT_EQ(vacts::io::shortest_text(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(vacts::io::shortest_text(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(vacts::io::shortest_text(std::nan("")), "nan");
  EXPECT_EQ(vacts::io::shortest_text(-std::nan("")), "nan");
}

}  // namespace
