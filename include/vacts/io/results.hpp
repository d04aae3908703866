#pragma once
// The result table of a sweep (docs/model.md §9): CSV columns and rows, per-status counts, the
// best row, the checkpoint of an unfinished table, and the results.json metadata.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "vacts/io/sha256.hpp"
#include "vacts/io/text.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::io {

/// The shape of a table: axis column names (vector axes already split into path[k]) and the
/// numbers of cables m and quadrotors n of the swept system (which the sweep never changes).
struct Columns {
  std::vector<std::string> axes;
  int cables = 0;
  int quadrotors = 0;
  int yaw = 0;  ///< yaw_<j> columns after manipulability (analysis: {yaw: optimal}), else 0
  /// certified_<i> after limit_<i> (docs/model.md §11): the sweep certifies its tension
  /// intervals (--certify); without it the columns are not written.
  bool certified = false;
};

/// The header line (with its '\n'): index, axes..., status, capacity_margin, per cable i
/// tension_min_i, tension_max_i, limit_i (and certified_i when columns.certified), per quadrotor
/// j thrust_max_j, manipulability, then yaw_<j> (degrees) when columns.yaw > 0.
std::string csv_header(const Columns& columns);

/// Number of fields in a row.
std::size_t field_count(const Columns& columns);

enum class RowStatus : std::uint8_t { ok, infeasible, error };

/// The CSV text of a row status (`error` rows add ": <message>").
const char* to_string(RowStatus s);

/// The CSV word of a tension limit: `propeller`, `winch_torque`, `cap`; empty for none.
std::string_view limit_word(wrench::Limit l);

/// Appends one row with its '\n'. `axis_values` holds columns.axes.size() numbers (file units).
/// For RowStatus::error only index, axes and `error: <message>` are written (every result field
/// empty); otherwise the numbers of `analysis` (NaN -> empty) and `manipulability`. Line breaks in
/// `message` become spaces so that one row is always one line (merge and resume count lines).
/// `axis_text` (optional): one AxisText per axis column, kept by the caller from row to row, and
/// `axis_index` the index of the row's value in each column's axis (required with axis_text).
/// `yaw_deg` (columns.yaw values, degrees; optional): the best yaws of `analysis: {yaw: optimal}`.
/// `certified` (columns.cables values; read when columns.certified): per cable 1 (its tension
/// interval certified), 0 (not: a tangency or a degenerate attitude, docs/model.md §11) or -1
/// (not a tension interval: a cable that shares its quadrotor, whose polygon is not certified),
/// written as `1`, `0` and an empty field; nullptr: every field empty.
/// `digits` (0, or kMinDigits..kMaxDigits: `--digits`, docs/model.md §9): the computed quantities
/// (capacity margin, tension ends, thrust_max, manipulability, yaws) rounded to that many
/// significant digits (put_double_digits); 0, and always for the index and the axes: the
/// shortest text that reads back to the same double.
void append_row(TextBuffer& out, const Columns& columns, std::uint64_t index,
                const double* axis_values, RowStatus status, std::string_view message,
                const wrench::Analysis* analysis, double manipulability,
                AxisText* axis_text = nullptr, const std::uint64_t* axis_index = nullptr,
                const double* yaw_deg = nullptr, const signed char* certified = nullptr,
                int digits = 0);

/// Rows per status.
struct StatusCounts {
  std::uint64_t ok = 0;
  std::uint64_t infeasible = 0;
  std::uint64_t error = 0;
  /// Rows (ok or infeasible) with at least one tension interval that certification could not
  /// close (docs/model.md §11); not a status of its own, so not part of total().
  std::uint64_t uncertified = 0;
  /// Rows (ok or infeasible) where certification corrected what the uncertified search found
  /// (a missed piece or exit, a polygon wrongly empty: CableResult::corrected); likewise not a
  /// status.
  std::uint64_t corrected = 0;
  void add(RowStatus s) {
    if (s == RowStatus::ok) {
      ++ok;
    } else if (s == RowStatus::infeasible) {
      ++infeasible;
    } else {
      ++error;
    }
  }
  void add(const StatusCounts& o) {
    ok += o.ok;
    infeasible += o.infeasible;
    error += o.error;
    uncertified += o.uncertified;
    corrected += o.corrected;
  }
  [[nodiscard]] std::uint64_t total() const { return ok + infeasible + error; }
  bool operator==(const StatusCounts&) const = default;
};

/// The row of largest capacity margin among `ok` rows; ties go to the lowest index, so merging
/// partial results in any grouping gives the same row.
struct BestRow {
  bool found = false;
  std::uint64_t index = 0;
  double capacity_margin = -std::numeric_limits<double>::infinity();
  void offer(std::uint64_t i, double margin) {
    if (!found || margin > capacity_margin || (margin == capacity_margin && i < index)) {
      found = true;
      index = i;
      capacity_margin = margin;
    }
  }
  void offer(const BestRow& o) {
    if (o.found) offer(o.index, o.capacity_margin);
  }
};

/// Which contiguous block of the study's rows a table holds (global indices [row_begin, row_end)).
struct ShardInfo {
  std::uint64_t index = 0;
  std::uint64_t count = 1;
  std::uint64_t row_begin = 0;
  std::uint64_t row_end = 0;
};

/// What a checkpoint records: enough to continue a killed sweep and to refuse one that does not
/// match (docs/model.md §9; docs/sweep.md "Resume protocol").
struct Checkpoint {
  std::string study_sha256;
  std::string version;        ///< VACTS_VERSION that wrote the rows
  std::string header_sha256;  ///< of the CSV header line: same columns
  ShardInfo shard;
  std::uint64_t rows_done = 0;  ///< rows complete after row_begin, all in the first `bytes`
  std::uint64_t bytes = 0;      ///< flushed size of the partial table
  StatusCounts counts;
  BestRow best;
  double elapsed_s = 0.0;  ///< wall time spent so far (all runs)
  /// Output options (docs/model.md §14): rows written (filter, top-N) and, with top-N, the best
  /// rows so far (whole lines), recorded only when `selects` (a table of every row has neither).
  bool selects = false;
  std::uint64_t rows_written = 0;
  bool has_top = false;
  std::vector<std::string> top;
};

nlohmann::json to_json(const Checkpoint& c);
/// Throws std::runtime_error naming the missing or wrong field.
Checkpoint checkpoint_from_json(const nlohmann::json& j);

/// A double in a JSON document: the shortest round-trip text for a finite number, the string
/// "-inf"/"inf" for infinities, null for NaN (JSON has no infinities).
nlohmann::json json_number(double v);
/// Inverse of json_number; throws std::runtime_error for anything else.
double from_json_number(const nlohmann::json& j);

}  // namespace vacts::io
