#pragma once
// The `output:` section of a study (docs/model.md §14, docs/sweep.md "Output volume"): which part
// of a sweep's table is written (columns, a row filter, the best N rows, compression). Typed and
// located, but by name only: the sweep engine resolves the names against the table's columns
// (io/output_plan.hpp), so that its messages still point into the study file.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vacts/study/study.hpp"

namespace vacts::study {

/// A comparison of a row filter.
enum class Compare { lt, le, gt, ge, eq, ne };

/// One comparison `column OP value` of a filter: a number (numeric columns) or a word (`status`,
/// `limit_<i>`). `offset` is the 0-based position of the column name in the filter text.
struct Condition {
  std::string column;
  Compare op = Compare::gt;
  bool is_word = false;
  double number = 0.0;
  std::string word;
  int offset = 0;
};

/// A filter expression that cannot be read: `offset` (0-based) in the text and what was expected.
struct FilterSyntaxError {
  int offset = 0;
  std::string message;
};

/// Parses `cond (and cond)*`, cond = `NAME OP VALUE`, OP one of < <= > >= == !=, VALUE a number
/// (also inf, -inf) or a word of letters, digits and '_'. NAME is any run of characters other
/// than blanks and < > = ! (axis columns hold '.', '[', ']'). Throws FilterSyntaxError.
std::vector<Condition> parse_filter(std::string_view text);

/// The `output:` section, or the command line's --columns/--filter/--top/--compress/--digits (which
/// override it key by key). Every field is "not given" by default: the full table, plain CSV.
struct OutputSpec {
  std::vector<std::string> columns;  ///< kept columns, in this order (empty: all)
  std::vector<Location> columns_where;
  std::string filter;  ///< as written (empty: none)
  std::vector<Condition> conditions;
  Location filter_where;  ///< of the filter's first character
  std::string top_by;     ///< column ranked by (empty: no top-N)
  std::uint64_t top_n = 0;
  bool top_max = true;  ///< keep the largest values (order: max), else the smallest
  Location top_where;
  std::string compress = "none";  ///< none | gzip | zstd
  Location compress_where;
  /// Significant digits of the computed quantities (docs/model.md §9), 1..17; 0: not given (the
  /// shortest text that reads back to the same double).
  int digits = 0;
  Location digits_where;
};

/// Overrides of `output:` keys as text, as the command line gives them (docs/model.md §14): each
/// absent when not given. columns: names joined by ','; filter: the filter text; top:
/// `COLUMN:N` or `COLUMN:N:max|min`; compress: none | gzip | zstd; digits: an integer in [1, 17].
struct OutputOverrides {
  std::optional<std::string> columns, filter, top, compress, digits;
  /// Where a message locates them: the option's name after this prefix ("--filter:1:COLUMN:
  /// output.filter: ..." for the CLI's "--").
  std::string prefix = "--";
};

/// `base` (a study's `output:` section, or null for none) with `over` applied key by key.
/// Throws Error located in the override (PREFIX<key>:1:COLUMN) for a bad value.
OutputSpec override_output(const OutputSpec* base, const OutputOverrides& over);

}  // namespace vacts::study
