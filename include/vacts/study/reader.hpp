#pragma once
// A small validating reader for study-file sections (docs/model.md §8). Every area that owns a
// section of a study (`optimize:`, `simulate:`) reads it through this, so that every bad input
// gives the same one-line error: "FILE:LINE:COLUMN: PATH: MESSAGE", where PATH is the full dotted
// path (e.g. `optimize.variables[2].lower`) and MESSAGE says what was expected and what was found.
//
// Usage (a map section):
//   study::Reader r(study.optimize, "optimize", study.file);   // a Null node reads as an empty map
//   const double tol = r.number("tolerance", 1e-8, study::Range::positive());
//   const std::string algo = r.choice("algorithm", {"ipopt", "nlopt"}, "ipopt");
//   for (const study::Reader& v : r.list("variables")) {       // path "optimize.variables[k]"
//     const std::string path = v.string("path");
//     const double lo = v.number("lower", study::Range::finite());
//     v.finish();                                              // rejects unknown keys of the
//     element
//   }
//   r.finish();                                                // rejects unknown keys of
//   `optimize`
//
// Numbers: plain YAML numbers only (a quoted "1.0" is a string, not a number); `.inf`, `.nan` and
// values beyond the double range (1e400) are reported as such, never silently accepted.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "vacts/model/schema.hpp"
#include "vacts/model/system.hpp"
#include "vacts/study/study.hpp"

namespace vacts::study {

/// The accepted range of a number. Every range also requires a finite value (NaN-safe checks).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  ///< lo itself excluded
  bool hi_open = false;  ///< hi itself excluded

  [[nodiscard]] static Range finite() { return {}; }
  [[nodiscard]] static Range positive() { return {0.0, Range{}.hi, true, false}; }
  [[nodiscard]] static Range non_negative() { return {0.0, Range{}.hi, false, false}; }
  [[nodiscard]] static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  [[nodiscard]] static Range at_least(double lo) { return {lo, Range{}.hi, false, false}; }
  [[nodiscard]] static Range above(double lo) { return {lo, Range{}.hi, true, false}; }
  /// The range of a schema field (model/schema.hpp), where every field's range is stated.
  [[nodiscard]] static Range of(const model::Bounds& b) {
    return {b.lo, b.hi, b.lo_open, b.hi_open};
  }

  /// True when x is finite and inside the range (false for NaN). Inline: validate_system calls it
  /// ~100 times per sweep row.
  [[nodiscard]] bool contains(double x) const {
    if (!std::isfinite(x)) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
  }
  /// "a finite number > 0", "a number in [0, 180]", ...: used in messages.
  [[nodiscard]] std::string describe() const;
};

/// 1-based location of a node (its mark); line and column 0 when the node has no mark.
Location location_of(const YAML::Node& node, const std::string& file);

/// How a scalar was written, for messages: `1.5`, `"abc"`, `a map`, `a list`, `null`.
std::string describe_node(const YAML::Node& node);

/// Reads one node of a study file (a map, a list or a scalar) at a dotted `path`.
/// Copies share the set of consumed keys, so `finish()` on any copy sees every read.
class Reader {
 public:
  /// `node` at `path` (e.g. "optimize") in `file`. When `node` is a map, duplicate keys and
  /// non-scalar keys are rejected here. A Null or undefined node reads as an empty map.
  Reader(const YAML::Node& node, std::string path, std::string file);
  /// The same, with the location to report when `node` has no mark of its own (an absent key).
  Reader(const YAML::Node& node, std::string path, std::string file, Location fallback);

  [[nodiscard]] const YAML::Node& node() const { return node_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& file() const { return file_; }
  /// Location of this node (of the enclosing map when this node is absent).
  [[nodiscard]] Location where() const { return where_; }
  /// Location of `key`'s value if present, else of this map.
  [[nodiscard]] Location where(std::string_view key) const;
  /// "optimize.variables" for key "variables" under "optimize"; a key alone at the root.
  [[nodiscard]] std::string child_path(std::string_view key) const;

  /// Throws Error at this node with this path.
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws Error at `key`'s value (or this map) with path child_path(key).
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;

  // ---- this node itself -------------------------------------------------------------------
  [[nodiscard]] bool is_null() const;  ///< absent or `null` / `~`
  [[nodiscard]] bool is_map() const;   ///< a map (or null, read as an empty map)
  [[nodiscard]] bool is_list() const;
  [[nodiscard]] bool is_scalar() const;

  /// This node as a number in `range`.
  [[nodiscard]] double as_number(const Range& range = Range::finite()) const;
  /// This node as an integer in [lo, hi] (written without a fraction or exponent).
  [[nodiscard]] std::int64_t as_integer(
      std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
      std::int64_t hi = std::numeric_limits<std::int64_t>::max()) const;
  /// This node as a (plain or quoted) string scalar.
  [[nodiscard]] std::string as_string() const;
  /// This node as one of `allowed`.
  [[nodiscard]] std::string as_choice(std::initializer_list<std::string_view> allowed) const;
  /// This node as `true` or `false`.
  [[nodiscard]] bool as_bool() const;
  /// This node as a list of exactly 3 numbers in `range` (each component).
  [[nodiscard]] model::Vec3 as_vec3(const Range& range = Range::finite()) const;
  /// This node as a list of numbers in `range`, with min_size <= length <= max_size.
  [[nodiscard]] std::vector<double> as_numbers(const Range& range = Range::finite(),
                                               std::size_t min_size = 0,
                                               std::size_t max_size = SIZE_MAX) const;
  /// This node as a list: one Reader per element, paths "path[k]".
  [[nodiscard]] std::vector<Reader> as_list(std::size_t min_size = 0,
                                            std::size_t max_size = SIZE_MAX) const;
  /// This node must be a map (Null reads as an empty map); returns *this.
  const Reader& expect_map() const;

  // ---- keys of this map (each marks the key consumed) -----------------------------------------
  [[nodiscard]] bool has(std::string_view key) const;  ///< present and not null (marks consumed)
  /// The child at `key` (possibly absent/null), path child_path(key).
  [[nodiscard]] Reader field(std::string_view key) const;
  /// The child at `key`, which must be present and not null.
  [[nodiscard]] Reader required(std::string_view key) const;

  [[nodiscard]] double number(std::string_view key, const Range& range = Range::finite()) const;
  [[nodiscard]] double number(std::string_view key, double fallback,
                              const Range& range = Range::finite()) const;
  [[nodiscard]] std::optional<double> optional_number(std::string_view key,
                                                      const Range& range = Range::finite()) const;
  [[nodiscard]] std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi) const;
  [[nodiscard]] std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                                     std::int64_t hi) const;
  [[nodiscard]] std::string string(std::string_view key) const;
  [[nodiscard]] std::string string(std::string_view key, const std::string& fallback) const;
  [[nodiscard]] std::string choice(std::string_view key,
                                   std::initializer_list<std::string_view> allowed) const;
  [[nodiscard]] std::string choice(std::string_view key,
                                   std::initializer_list<std::string_view> allowed,
                                   const std::string& fallback) const;
  [[nodiscard]] bool boolean(std::string_view key) const;
  [[nodiscard]] bool boolean(std::string_view key, bool fallback) const;
  [[nodiscard]] model::Vec3 vec3(std::string_view key, const Range& range = Range::finite()) const;
  [[nodiscard]] model::Vec3 vec3(std::string_view key, const model::Vec3& fallback,
                                 const Range& range = Range::finite()) const;
  /// A list of numbers at `key` (absent: empty when min_size is 0, else an error).
  [[nodiscard]] std::vector<double> numbers(std::string_view key,
                                            const Range& range = Range::finite(),
                                            std::size_t min_size = 0,
                                            std::size_t max_size = SIZE_MAX) const;
  /// A list at `key` (absent: empty when min_size is 0, else an error): one Reader per element.
  [[nodiscard]] std::vector<Reader> list(std::string_view key, std::size_t min_size = 0,
                                         std::size_t max_size = SIZE_MAX) const;
  /// A nested map at `key` (absent or null: an empty map).
  [[nodiscard]] Reader map(std::string_view key) const;

  /// Marks `key` as known without reading it (e.g. a key another area reads later).
  void accept(std::string_view key) const;
  /// Throws Error at the first key of this map that no call consumed: "unknown key 'x'; expected
  /// one of: a, b, c" (the consumed keys, i.e. those this reader asked for).
  void finish() const;
  /// Keys of this map in file order (does not mark them consumed).
  [[nodiscard]] std::vector<std::string> keys() const;

 private:
  YAML::Node node_;
  std::string path_;
  std::string file_;
  Location where_;
  std::shared_ptr<std::set<std::string, std::less<>>> asked_;  // every key asked for
};

}  // namespace vacts::study
