#pragma once
// What a sweep writes of its table (docs/model.md §14, docs/sweep.md "Output volume"): a study's
// `output:` section (or the command line's --columns/--filter/--top/--compress) resolved against
// the table's columns, and the row operations it needs: split a CSV line into fields, test a row
// filter, write the kept columns, keep the best N rows in bounded memory.
//
// Every operation works on the text rows the row engine writes, so a kept field is the very bytes
// of the full table (no number is parsed and printed again), with one exception: `--digits` with
// a filter or top-N. The rows are then written in full, filtered and ranked on those full values,
// and only the rows kept are rounded (their shortest text reads back to the very double, so the
// rounding is the one the row engine would have made).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "vacts/io/compression.hpp"
#include "vacts/io/results.hpp"
#include "vacts/io/text.hpp"
#include "vacts/study/output.hpp"

namespace vacts::io {

/// The resolved output options. The default (`identity()`) writes the full table unchanged.
struct OutputPlan {
  std::vector<std::string> names;  ///< every column of the full table
  std::size_t fields = 0;          ///< names.size()
  std::vector<std::size_t> keep;   ///< kept fields, in output order (empty: all)
  std::vector<std::string> kept_names;
  std::string header;  ///< the written header line, with '\n'

  /// One comparison of the filter on field `field`.
  struct Test {
    std::size_t field = 0;
    study::Compare op = study::Compare::gt;
    bool word = false;  ///< compares the text (status: the word before ':')
    double number = 0.0;
    std::string text;
    bool status = false;  ///< the status field: `error: message` compares as `error`
  };
  std::vector<Test> tests;  ///< all must hold (and)
  std::string filter;       ///< as written

  std::uint64_t top_n = 0;    ///< 0: every passing row
  std::size_t top_field = 0;  ///< ranked field (in the full row)
  std::size_t top_kept = 0;   ///< its position among the kept fields
  bool top_max = true;
  std::string top_by;

  Compression compress = Compression::none;  ///< of the table file

  /// Significant digits of the computed quantities (docs/model.md §9), 0: shortest round-trip.
  int digits = 0;
  /// Per field of the full table: rounded to `digits` (the computed quantities after `status`:
  /// capacity_margin, tension_min/max_i, thrust_max_j, manipulability, yaw_j). Not the index,
  /// the axes, the words and flags, nor the top-N column, which stays exact so that `vacts
  /// merge` ranks the shards' rows as one run ranks them.
  std::vector<bool> rounded;

  [[nodiscard]] bool identity() const {
    return keep.empty() && tests.empty() && top_n == 0 && compress == Compression::none &&
           digits == 0;
  }
  /// Whether rows are rounded after the selection (filter or top-N on the full values) rather
  /// than by the row engine as it writes them.
  [[nodiscard]] bool rounds_late() const { return digits > 0 && (!tests.empty() || top_n > 0); }
  /// The digits the rows are formatted with (the row engine's): `digits`, or 0 (shortest round
  /// trip) when they are rounded late.
  [[nodiscard]] int row_digits() const { return rounds_late() ? 0 : digits; }
  /// Whether rows are transformed (filtered, projected or ranked) before they are written.
  [[nodiscard]] bool selects() const { return !keep.empty() || !tests.empty() || top_n > 0; }
  /// The table's file name: results.csv, results.csv.gz or results.csv.zst.
  [[nodiscard]] std::string file_name() const { return std::string(table_file_name(compress)); }
};

/// Resolves `spec` against the columns of `header` (the full header line, as csv_header writes
/// it). `index` is always kept (first, when not listed: rows stay identifiable and mergeable) and
/// so is the `top` column (last, when not listed: merging shards ranks by it). Throws
/// study::Error at the offending entry: an unknown or repeated column, a number compared with a
/// word column or a word with a numeric one, a status other than ok/infeasible/error.
OutputPlan compile_output(const std::string& header, const study::OutputSpec& spec);

/// The plan as results.json records it (`output`): columns, filter, top, compress, and digits
/// when given (absent otherwise, so that the records of earlier tables are unchanged).
nlohmann::json output_json(const OutputPlan& plan);

/// Splits one CSV line (without its '\n') into fields; a quoted field (only error messages are)
/// keeps its quotes. `out` is cleared first.
void split_fields(std::string_view line, std::vector<std::string_view>& out);

/// Whether a row (its fields) passes every test. An empty field (NaN, not applicable, or an
/// error row's results) fails every comparison, `!=` included: the row has no value there.
bool passes(const OutputPlan& plan, const std::vector<std::string_view>& fields);

/// Appends the kept fields of a row (all of them when the plan keeps all), with its '\n'; with
/// rounds_late(), the `rounded` fields rounded to plan.digits.
void put_kept(const OutputPlan& plan, const std::vector<std::string_view>& fields, TextBuffer& out);

/// The ranking value of a row: false when the field is empty or not a number.
bool rank_key(std::string_view field, double& key);

/// The best N rows seen so far, by a key (max or min), ties to the lowest index: a total order,
/// so any grouping of the rows (chunks, shards, ranks, a resume) keeps the same N rows. Memory:
/// N lines.
class TopRows {
 public:
  TopRows() = default;
  TopRows(std::uint64_t n, bool max) : n_(n), max_(max) {}
  /// Offers a row (its whole line, with '\n'); keeps it when it is among the best N.
  void offer(double key, std::uint64_t index, std::string_view line);
  [[nodiscard]] std::size_t size() const { return heap_.size(); }
  /// The kept lines, in index order (sweep order).
  [[nodiscard]] std::vector<std::string> lines_in_order() const;

 private:
  struct Entry {
    double key;
    std::uint64_t index;
    std::string line;
  };
  // a ranks before b
  [[nodiscard]] bool better(double ka, std::uint64_t ia, double kb, std::uint64_t ib) const {
    if (ka != kb) return max_ ? ka > kb : ka < kb;
    return ia < ib;
  }
  std::uint64_t n_ = 0;
  bool max_ = true;
  std::vector<Entry> heap_;  // the worst kept row on top
};

/// Offers each of `lines` (whole CSV lines with '\n', as select_rows leaves them with top-N) to
/// `top`, keyed by the plan's ranked column (a line whose field there is empty or not a number is
/// not ranked) and ordered by its index (field 0). `fields` is scratch.
void offer_top_rows(const OutputPlan& plan, std::string_view lines, TopRows& top,
                    std::vector<std::string_view>& fields);

/// The rows `top` kept, in sweep order, as the plan writes them (its kept columns; with
/// rounds_late() rounded now), appended to `out`. `fields` is scratch.
void put_top_rows(const OutputPlan& plan, const TopRows& top, TextBuffer& out,
                  std::vector<std::string_view>& fields);

/// The rows of one chunk (CSV lines) as the plan writes them, into `out` (cleared first): those
/// that pass the filter, with the kept columns. With top-N, the chunk's own best N rows as whole
/// lines instead (any row of the overall best N is among its chunk's best N), for TopRows.
/// `fields` is scratch. Returns the number of lines in `out`.
std::uint64_t select_rows(const OutputPlan& plan, std::string_view rows, TextBuffer& out,
                          std::vector<std::string_view>& fields);

}  // namespace vacts::io
