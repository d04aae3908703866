// The `output:` section of a study file (docs/model.md §14): what a sweep writes. Read and checked
// for form here; the column names are resolved by the sweep (io/output_plan.cpp), which knows the
// table's columns.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>

#include "vacts/study/detail.hpp"
#include "vacts/study/output.hpp"
#include "vacts/study/reader.hpp"

namespace vacts::study {

namespace {

/// The words of output.compress and --compress (io::compression_named turns them into a
/// Compression), for both checks below.
constexpr std::string_view kCompress[] = {"none", "gzip", "zstd"};

bool name_char(char c) {
  return !(c == ' ' || c == '\t' || c == '<' || c == '>' || c == '=' || c == '!' || c == '\n' ||
           c == '\r');
}

}  // namespace

std::vector<Condition> parse_filter(std::string_view s) {
  std::vector<Condition> out;
  std::size_t p = 0;
  const auto skip = [&] {
    while (p < s.size() && (s[p] == ' ' || s[p] == '\t'))
      ++p;
  };
  const auto fail = [&](const std::string& m) { throw FilterSyntaxError{static_cast<int>(p), m}; };
  skip();
  if (p == s.size()) fail("expected a comparison such as 'capacity_margin > 0', found nothing");
  for (;;) {
    Condition c;
    c.offset = static_cast<int>(p);
    const std::size_t n0 = p;
    while (p < s.size() && name_char(s[p]))
      ++p;
    if (p == n0) fail("expected a column name");
    c.column = std::string(s.substr(n0, p - n0));
    skip();
    const std::string_view rest = s.substr(p);
    static constexpr std::pair<std::string_view, Compare> ops[] = {
        {"<=", Compare::le}, {">=", Compare::ge}, {"==", Compare::eq},
        {"!=", Compare::ne}, {"<", Compare::lt},  {">", Compare::gt}};
    bool found = false;
    for (const auto& [text, op] : ops) {
      if (rest.substr(0, text.size()) == text) {
        c.op = op;
        p += text.size();
        found = true;
        break;
      }
    }
    if (!found) fail("expected one of < <= > >= == != after '" + c.column + "'");
    skip();
    const std::size_t v0 = p;
    while (p < s.size() && s[p] != ' ' && s[p] != '\t')
      ++p;
    const std::string_view v = s.substr(v0, p - v0);
    if (v.empty()) {
      p = v0;
      fail("expected a number or a word after the comparison");
    }
    double x = 0.0;
    if (v == "inf" || v == "+inf") {
      x = std::numeric_limits<double>::infinity();
    } else if (v == "-inf") {
      x = -std::numeric_limits<double>::infinity();
    } else {
      const char* b = v.data();
      if (*b == '+') ++b;
      const auto [ptr, ec] = std::from_chars(b, v.data() + v.size(), x);
      if (ec != std::errc() || ptr != v.data() + v.size()) {
        bool word = std::isalpha(static_cast<unsigned char>(v[0])) != 0 || v[0] == '_';
        for (char ch : v)
          word = word && (std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_');
        if (!word) {
          p = v0;
          fail("expected a number (e.g. 0, -1.5e3, inf) or a word (e.g. ok), found '" +
               std::string(v) + "'");
        }
        c.is_word = true;
        c.word = std::string(v);
      } else if (std::isnan(x)) {
        p = v0;
        fail("expected a number other than nan");
      }
    }
    c.number = x;
    if (c.is_word && c.op != Compare::eq && c.op != Compare::ne) {
      p = v0;
      fail("a word compares with == or != only, found '" + std::string(v) + "'");
    }
    out.push_back(std::move(c));
    skip();
    if (p == s.size()) break;
    if (s.substr(p, 3) != "and" || (p + 3 < s.size() && s[p + 3] != ' ' && s[p + 3] != '\t'))
      fail("expected 'and' or the end of the filter");
    p += 3;
    skip();
    if (p == s.size()) fail("expected a comparison after 'and'");
  }
  return out;
}

namespace detail {

void read_output(const Reader& r, OutputSpec& out) {
  out = OutputSpec{};
  if (r.is_null()) return;
  r.expect_map();
  if (r.has("columns")) {
    for (const Reader& c : r.field("columns").as_list(1)) {
      out.columns.push_back(c.as_string());
      out.columns_where.push_back(c.where());
    }
  }
  if (r.has("filter")) {
    const Reader f = r.field("filter");
    out.filter = f.as_string();
    out.filter_where = f.where();
    try {
      out.conditions = parse_filter(out.filter);
    } catch (const FilterSyntaxError& e) {
      // A plain or quoted scalar on one line: the mark is its first character (or the quote).
      Location at = out.filter_where;
      const bool quoted = f.node().Tag() == "!";
      at.column += e.offset + (quoted ? 1 : 0);
      throw Error(at, f.path(), e.message);
    }
  }
  if (r.has("top")) {
    const Reader t = r.map("top");
    out.top_where = t.where();
    out.top_by = t.string("by");
    out.top_n = static_cast<std::uint64_t>(t.integer("n", 1, 100'000'000));
    out.top_max = t.choice("order", {"max", "min"}, "max") == "max";
    t.finish();
  }
  out.compress = r.choice("compress", {kCompress[0], kCompress[1], kCompress[2]}, "none");
  out.compress_where = r.where("compress");
  if (r.has("digits")) {
    out.digits = static_cast<int>(r.integer("digits", 1, 17));  // io::kMinDigits, kMaxDigits
    out.digits_where = r.where("digits");
  }
  r.finish();
}

}  // namespace detail

OutputSpec override_output(const OutputSpec* base, const OutputOverrides& a) {
  OutputSpec out;
  if (base != nullptr) out = *base;
  OutputSpec* spec = &out;  // (io::kMinDigits and kMaxDigits are 1 and 17, as the section's)
  const auto at = [&a](const char* key, int column) { return Location{a.prefix + key, 1, column}; };
  if (a.columns) {
    spec->columns.clear();
    spec->columns_where.clear();
    std::size_t p = 0;
    const std::string& c = *a.columns;
    for (;;) {
      const std::size_t q = std::min(c.find(',', p), c.size());
      if (q == p) {
        throw Error(at("columns", static_cast<int>(p) + 1), "output.columns",
                    "expected a comma-separated list of column names");
      }
      spec->columns.push_back(c.substr(p, q - p));
      spec->columns_where.push_back(at("columns", static_cast<int>(p) + 1));
      if (q == c.size()) break;
      p = q + 1;
    }
  }
  if (a.filter) {
    spec->filter = *a.filter;
    spec->filter_where = at("filter", 1);
    try {
      spec->conditions = parse_filter(*a.filter);
    } catch (const FilterSyntaxError& e) {
      throw Error(at("filter", e.offset + 1), "output.filter", e.message);
    }
  }
  if (a.top) {
    // COLUMN:N or COLUMN:N:max|min
    const std::string& t = *a.top;
    const Location top_at = at("top", 1);
    const std::size_t c1 = t.find(':');
    const std::size_t c2 = c1 == std::string::npos ? c1 : t.find(':', c1 + 1);
    const std::string by = t.substr(0, c1);
    const std::string n = c1 == std::string::npos ? "" : t.substr(c1 + 1, c2 - c1 - 1);
    const std::string order = c2 == std::string::npos ? "max" : t.substr(c2 + 1);
    std::uint64_t value = 0;
    const auto [ptr, ec] = std::from_chars(n.data(), n.data() + n.size(), value);
    if (by.empty() || ec != std::errc() || ptr != n.data() + n.size() || value == 0 ||
        value > 100'000'000 || (order != "max" && order != "min")) {
      throw Error(top_at, "output.top",
                  "expected COLUMN:N or COLUMN:N:max|min with 1 <= N <= 100000000 (e.g. "
                  "capacity_margin:100), found '" +
                      t + "'");
    }
    spec->top_by = by;
    spec->top_n = value;
    spec->top_max = order == "max";
    spec->top_where = top_at;
  }
  if (a.compress) {
    if (std::find(std::begin(kCompress), std::end(kCompress), *a.compress) == std::end(kCompress)) {
      throw Error(at("compress", 1), "output.compress",
                  "expected none, gzip or zstd, found '" + *a.compress + "'");
    }
    spec->compress = *a.compress;
    spec->compress_where = at("compress", 1);
  }
  if (a.digits) {
    const std::string& d = *a.digits;
    int value = 0;
    const auto [ptr, ec] = std::from_chars(d.data(), d.data() + d.size(), value);
    if (d.empty() || ec != std::errc() || ptr != d.data() + d.size() || value < 1 || value > 17) {
      throw Error(at("digits", 1), "output.digits",
                  "expected an integer in [1, 17] (significant digits of the computed "
                  "quantities), found '" +
                      d + "'");
    }
    spec->digits = value;
    spec->digits_where = at("digits", 1);
  }
  return out;
}

}  // namespace vacts::study
