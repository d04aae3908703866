// The validating reader of study-file sections (include/vacts/study/reader.hpp).
#include "vacts/study/reader.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>
#include <unordered_set>

#include "vacts/io/text.hpp"

namespace vacts::study {

namespace {

// A quoted scalar has the non-specific tag "!" in yaml-cpp; a plain one "?" (or an explicit tag).
bool is_quoted(const YAML::Node& n) {
  return n.Tag() == "!";
}

std::string clip(const std::string& s) {
  // Messages stay one line and short: cut long scalars and show control characters escaped.
  std::string out;
  for (char c : s) {
    if (out.size() >= 40) {
      out += "...";
      break;
    }
    if (c == '\n') {
      out += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += '?';
    } else {
      out += c;
    }
  }
  return out;
}

enum class NumberParse { ok, not_number, non_finite, out_of_range };

// Parses a plain YAML scalar as a double (YAML 1.2 core schema floats and ints in decimal).
NumberParse parse_number(const std::string& text, double& out) {
  std::string_view s = text;
  if (s.empty()) return NumberParse::not_number;
  // YAML spells infinities and NaN .inf / .nan (any case listed by the core schema).
  static const std::unordered_set<std::string_view> special = {
      ".inf",  ".Inf", ".INF", "+.inf", "+.Inf", "+.INF", "-.inf", "-.Inf",
      "-.INF", ".nan", ".NaN", ".NAN",  "inf",   "nan",   "-inf",  "+inf"};
  if (special.count(s) != 0) return NumberParse::non_finite;
  const bool neg = s.front() == '-';
  if (s.front() == '+' || s.front() == '-') s.remove_prefix(1);
  if (s.empty() || !(std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '.'))
    return NumberParse::not_number;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ptr != s.data() + s.size()) return NumberParse::not_number;
  if (r.ec == std::errc::result_out_of_range) return NumberParse::out_of_range;
  if (r.ec != std::errc()) return NumberParse::not_number;
  if (!std::isfinite(v)) return NumberParse::non_finite;
  out = neg ? -v : v;
  return NumberParse::ok;
}

}  // namespace

// ---- Range
// ---------------------------------------------------------------------------------------

std::string Range::describe() const {
  return model::Bounds{lo, hi, lo_open, hi_open}.describe();
}

// ---- nodes
// ---------------------------------------------------------------------------------------

Location location_of(const YAML::Node& node, const std::string& file) {
  Location loc{file, 0, 0};
  try {
    const YAML::Mark m = node.Mark();
    if (!m.is_null() && m.line >= 0) {
      loc.line = m.line + 1;
      loc.column = m.column + 1;
    }
  } catch (const YAML::Exception&) {
    // An invalid node has no mark; the caller's fallback location applies.
  }
  return loc;
}

std::string describe_node(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  const std::string& s = node.Scalar();
  if (is_quoted(node)) return "the string \"" + clip(s) + "\"";
  return clip(s);
}

// ---- Reader
// --------------------------------------------------------------------------------------

Reader::Reader(const YAML::Node& node, std::string path, std::string file)
    : Reader(node, std::move(path), std::move(file), Location{}) {}

Reader::Reader(const YAML::Node& node, std::string path, std::string file, Location fallback)
    : node_(node),
      path_(std::move(path)),
      file_(std::move(file)),
      asked_(std::make_shared<std::set<std::string, std::less<>>>()) {
  where_ = location_of(node_, file_);
  if (where_.line == 0) {
    where_ = std::move(fallback);
    where_.file = file_;
  }
  if (node_.IsDefined() && node_.IsMap()) {
    // yaml-cpp keeps duplicate keys of a map; a study must not (which value would win?).
    std::set<std::string, std::less<>> seen;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) {
        throw Error(location_of(kv.first, file_), path_,
                    "expected a plain key (a name), found " + describe_node(kv.first));
      }
      const std::string& k = kv.first.Scalar();
      if (!seen.insert(k).second)
        throw Error(location_of(kv.first, file_), child_path(k), "duplicate key '" + clip(k) + "'");
    }
  }
}

std::string Reader::child_path(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  return path_ + "." + std::string(key);
}

Location Reader::where(std::string_view key) const {
  if (node_.IsDefined() && node_.IsMap()) {
    for (const auto& kv : node_) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) {
        Location loc = location_of(kv.second, file_);
        if (loc.line == 0) loc = location_of(kv.first, file_);  // e.g. `key:` with no value
        if (loc.line != 0) return loc;
      }
    }
  }
  return where_;
}

void Reader::fail(const std::string& message) const {
  throw Error(where_, path_, message);
}

void Reader::fail(std::string_view key, const std::string& message) const {
  throw Error(where(key), child_path(key), message);
}

bool Reader::is_null() const {
  return !node_.IsDefined() || node_.IsNull();
}
bool Reader::is_map() const {
  return is_null() || node_.IsMap();
}
bool Reader::is_list() const {
  return node_.IsDefined() && node_.IsSequence();
}
bool Reader::is_scalar() const {
  return node_.IsDefined() && node_.IsScalar();
}

double Reader::as_number(const Range& range) const {
  const std::string expected = "expected " + range.describe();
  if (!is_scalar() || is_quoted(node_)) fail(expected + ", found " + describe_node(node_));
  double v = 0.0;
  switch (parse_number(node_.Scalar(), v)) {
    case NumberParse::ok:
      break;
    case NumberParse::not_number:
      fail(expected + ", found " + describe_node(node_));
    case NumberParse::non_finite:
      fail(expected + ", found the non-finite value " + describe_node(node_));
    case NumberParse::out_of_range:
      fail(expected + ", found " + describe_node(node_) +
           ", which is not representable as a double");
  }
  if (!range.contains(v)) fail(expected + ", found " + describe_node(node_));
  return v;
}

std::int64_t Reader::as_integer(std::int64_t lo, std::int64_t hi) const {
  std::string expected = "expected an integer";
  if (lo != std::numeric_limits<std::int64_t>::min() ||
      hi != std::numeric_limits<std::int64_t>::max())
    expected += " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!is_scalar() || is_quoted(node_)) fail(expected + ", found " + describe_node(node_));
  std::string_view s = node_.Scalar();
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  std::int64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    fail(expected + ", found " + describe_node(node_));
  if (v < lo || v > hi) fail(expected + ", found " + describe_node(node_));
  return v;
}

std::string Reader::as_string() const {
  if (!is_scalar()) fail("expected a string, found " + describe_node(node_));
  return node_.Scalar();
}

std::string Reader::as_choice(std::initializer_list<std::string_view> allowed) const {
  std::string expected = "expected one of";
  bool first = true;
  for (std::string_view a : allowed) {
    expected += first ? " " : ", ";
    expected += a;
    first = false;
  }
  if (!is_scalar()) fail(expected + "; found " + describe_node(node_));
  const std::string& s = node_.Scalar();
  for (std::string_view a : allowed)
    if (s == a) return s;
  fail(expected + "; found " + describe_node(node_));
}

bool Reader::as_bool() const {
  if (is_scalar() && !is_quoted(node_)) {
    const std::string& s = node_.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail("expected true or false, found " + describe_node(node_));
}

std::vector<Reader> Reader::as_list(std::size_t min_size, std::size_t max_size) const {
  std::vector<Reader> out;
  if (is_null() && min_size == 0) return out;
  if (!is_list()) fail("expected a list, found " + describe_node(node_));
  const std::size_t n = node_.size();
  if (n < min_size) {
    fail("expected a list of at least " + std::to_string(min_size) + " element" +
         (min_size == 1 ? "" : "s") + ", found " + std::to_string(n));
  }
  if (n > max_size) {
    fail("expected a list of at most " + std::to_string(max_size) + " element" +
         (max_size == 1 ? "" : "s") + ", found " + std::to_string(n));
  }
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k)
    out.emplace_back(node_[k], path_ + "[" + std::to_string(k) + "]", file_, where_);
  return out;
}

std::vector<double> Reader::as_numbers(const Range& range, std::size_t min_size,
                                       std::size_t max_size) const {
  std::vector<double> out;
  if (!is_list()) fail("expected a list of numbers, found " + describe_node(node_));
  for (const Reader& e : as_list(min_size, max_size))
    out.push_back(e.as_number(range));
  return out;
}

model::Vec3 Reader::as_vec3(const Range& range) const {
  if (!is_list() || node_.size() != 3) {
    fail("expected a list of 3 numbers [x, y, z], found " +
         (is_list() ? "a list of " + std::to_string(node_.size()) : describe_node(node_)));
  }
  const std::vector<Reader> e = as_list();
  return {e[0].as_number(range), e[1].as_number(range), e[2].as_number(range)};
}

const Reader& Reader::expect_map() const {
  if (!is_map()) fail("expected a map, found " + describe_node(node_));
  return *this;
}

// ---- keys
// ----------------------------------------------------------------------------------------

bool Reader::has(std::string_view key) const {
  return !field(key).is_null();
}

Reader Reader::field(std::string_view key) const {
  expect_map();
  asked_->emplace(key);
  if (!is_null()) {
    for (const auto& kv : node_) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) {
        Location fallback = location_of(kv.first, file_);
        return Reader(kv.second, child_path(key), file_, fallback);
      }
    }
  }
  return Reader(YAML::Node(), child_path(key), file_, where_);
}

Reader Reader::required(std::string_view key) const {
  Reader r = field(key);
  if (r.is_null()) fail(key, "missing required key '" + std::string(key) + "'");
  return r;
}

double Reader::number(std::string_view key, const Range& range) const {
  Reader r = field(key);
  if (r.is_null())
    fail(key, "missing required key '" + std::string(key) + "': expected " + range.describe());
  return r.as_number(range);
}

double Reader::number(std::string_view key, double fallback, const Range& range) const {
  Reader r = field(key);
  return r.is_null() ? fallback : r.as_number(range);
}

std::optional<double> Reader::optional_number(std::string_view key, const Range& range) const {
  Reader r = field(key);
  if (r.is_null()) return std::nullopt;
  return r.as_number(range);
}

std::int64_t Reader::integer(std::string_view key, std::int64_t lo, std::int64_t hi) const {
  Reader r = field(key);
  if (r.is_null()) {
    fail(key, "missing required key '" + std::string(key) + "': expected an integer in [" +
                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return r.as_integer(lo, hi);
}

std::int64_t Reader::integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                             std::int64_t hi) const {
  Reader r = field(key);
  return r.is_null() ? fallback : r.as_integer(lo, hi);
}

std::string Reader::string(std::string_view key) const {
  Reader r = field(key);
  if (r.is_null()) fail(key, "missing required key '" + std::string(key) + "': expected a string");
  return r.as_string();
}

std::string Reader::string(std::string_view key, const std::string& fallback) const {
  Reader r = field(key);
  return r.is_null() ? fallback : r.as_string();
}

std::string Reader::choice(std::string_view key,
                           std::initializer_list<std::string_view> allowed) const {
  Reader r = field(key);
  if (r.is_null()) fail(key, "missing required key '" + std::string(key) + "'");
  return r.as_choice(allowed);
}

std::string Reader::choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                           const std::string& fallback) const {
  Reader r = field(key);
  return r.is_null() ? fallback : r.as_choice(allowed);
}

bool Reader::boolean(std::string_view key) const {
  Reader r = field(key);
  if (r.is_null())
    fail(key, "missing required key '" + std::string(key) + "': expected true or false");
  return r.as_bool();
}

bool Reader::boolean(std::string_view key, bool fallback) const {
  Reader r = field(key);
  return r.is_null() ? fallback : r.as_bool();
}

model::Vec3 Reader::vec3(std::string_view key, const Range& range) const {
  Reader r = field(key);
  if (r.is_null())
    fail(key, "missing required key '" + std::string(key) + "': expected a list of 3 numbers");
  return r.as_vec3(range);
}

model::Vec3 Reader::vec3(std::string_view key, const model::Vec3& fallback,
                         const Range& range) const {
  Reader r = field(key);
  return r.is_null() ? fallback : r.as_vec3(range);
}

std::vector<double> Reader::numbers(std::string_view key, const Range& range, std::size_t min_size,
                                    std::size_t max_size) const {
  Reader r = field(key);
  if (r.is_null()) {
    if (min_size == 0) return {};
    fail(key, "missing required key '" + std::string(key) + "': expected a list of numbers");
  }
  return r.as_numbers(range, min_size, max_size);
}

std::vector<Reader> Reader::list(std::string_view key, std::size_t min_size,
                                 std::size_t max_size) const {
  Reader r = field(key);
  if (r.is_null() && min_size > 0)
    fail(key, "missing required key '" + std::string(key) + "': expected a list");
  return r.as_list(min_size, max_size);
}

Reader Reader::map(std::string_view key) const {
  Reader r = field(key);
  r.expect_map();
  return r;
}

void Reader::accept(std::string_view key) const {
  asked_->emplace(key);
}

std::vector<std::string> Reader::keys() const {
  std::vector<std::string> out;
  if (!node_.IsDefined() || !node_.IsMap()) return out;
  for (const auto& kv : node_)
    out.push_back(kv.first.Scalar());
  return out;
}

void Reader::finish() const {
  if (!node_.IsDefined() || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string& k = kv.first.Scalar();
    if (asked_->count(k) != 0) continue;
    std::string msg = "unknown key '" + clip(k) + "'";
    if (asked_->empty()) {
      msg += "; this map takes no keys";
    } else {
      msg += "; expected one of: ";
      bool first = true;
      for (const std::string& a : *asked_) {
        msg += first ? "" : ", ";
        msg += a;
        first = false;
      }
    }
    throw Error(location_of(kv.first, file_), child_path(k), msg);
  }
}

}  // namespace vacts::study
