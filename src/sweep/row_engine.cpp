// The row engine (docs/sweep.md). Determinism: a row's text depends only on its index (each
// thread evaluates from its own copy of the base System, and apply_row leaves it as if it set every
// axis, writing those from the first whose value changed since the thread's last row on). With
// continuation (docs/model.md §11b) it depends on the rows before it in its block as well, and
// the engine makes every evaluation of a row see the same ones (see continue_to).
#include "vacts/sweep/row_engine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "vacts/dynamics/manipulability.hpp"
#include "vacts/optimize/best_yaw.hpp"
#include "vacts/sweep/metadata.hpp"
#include "vacts/wrench/tension_space.hpp"

namespace vacts::sweep {

using io::RowStatus;
using study::rows_need_validation;
using study::validate_system;

// ---------------------------------------------------------------------------------------------
// Row evaluation

/// What one row is computed in and what it gave: a copy of the base System the row's values are
/// written into, its Workspace, and the row's analysis, manipulability and error message.
struct Slot {
  model::System sys;          // this thread's copy of the base, rows written into it by apply_row
  study::AppliedRow applied;  // the row `sys` holds (apply_row then writes only what changed)
  wrench::Workspace ws;
  const wrench::Analysis* analysis = nullptr;
  double manipulability = std::numeric_limits<double>::quiet_NaN();
  std::string message;
  RowStatus status = RowStatus::error;
  Slot(const model::System& base, const wrench::Options& o) : sys(base), ws(base, o) {}
  /// Back to the base System: after an exception, `sys` may be half-written.
  void reset(const model::System& base) {
    sys = base;
    applied.forget();
    analysis = nullptr;
  }
};

struct RowEngine::Impl {
  const Study& study;
  io::Columns columns;
  Slot a;  // the row (and the first of a pair)
  std::vector<double> values;
  std::vector<io::AxisText> axis_text;   // the texts of each axis column's values (append_row)
  std::vector<std::size_t> column_axis;  // the axis of each axis column
  std::vector<std::uint64_t> digits_, axis_index;  // the row's value index per axis, per column
  bool variable_lengths;
  bool validate_rows;     // rows_need_validation: only when two axes meet in a cross-field rule
  model::System yaw_sys;  // analysis: {yaw: optimal}: the row with its best yaws
  std::vector<double> yaw_deg;    // and those yaws (degrees), the yaw_<j> columns
  std::vector<signed char> cert;  // the certified_<i> columns of the last row (append_row)
  int digits;                     // of the computed quantities (append_row), 0: shortest
  // Continuation (Options::continuation): the rows of the fastest axis, the row the Workspace's
  // state continues to (none yet: the largest index), and with `yaw: optimal` a Workspace
  // without it for the yaw search (whose analyses are not consecutive rows).
  bool continuation;
  std::uint64_t run = 1;
  std::uint64_t next_row = std::numeric_limits<std::uint64_t>::max();
  std::optional<wrench::Workspace> ws_search;
  // Rows two at a time (wrench::analyze_pair; docs/sweep.md "Determinism"): the second row's
  // slot. Only where every quadrotor holds one cable, and without `yaw: optimal` (its search
  // analyses one system at a time). With continuation the rows of a block go in pairs on the
  // block's grid (offsets 2k, 2k + 1 from its first row), both continued from the rows before
  // the pair (docs/model.md §11b); `held` is then the row slot b holds, computed with the pair
  // before it and not yet asked for (none: the largest index).
  std::optional<Slot> b;
  std::uint64_t rows_total;
  std::uint64_t held = std::numeric_limits<std::uint64_t>::max();

  Impl(const Study& s, const wrench::Options& o, int d)
      : study(s),
        columns(columns_of(s, o)),
        a(s.system, o),
        variable_lengths(s.system.has_winch),
        validate_rows(rows_need_validation(s)),
        digits(d),
        continuation(o.continuation),
        rows_total(s.row_count()) {
    values.reserve(columns.axes.size());
    // A table of texts for the fastest axis only (at most io::AxisText::kMaxValues entries of 48
    // bytes per column and thread): the others keep one value for count-of-the-faster-axes rows,
    // which the last value's text serves as well.
    for (std::size_t a = 0; a < s.sweep.axes.size(); ++a) {
      for (int i = 0; i < s.sweep.axes[a].target.width; ++i) {
        if (a + 1 == s.sweep.axes.size()) {
          axis_text.emplace_back(s.sweep.axes[a].count());
        } else {
          axis_text.emplace_back();
        }
        column_axis.push_back(a);
      }
    }
    axis_index.resize(column_axis.size());
    yaw_deg.resize(static_cast<std::size_t>(columns.yaw));
    cert.resize(static_cast<std::size_t>(columns.cables));
    if (!s.sweep.axes.empty()) run = std::max<std::uint64_t>(1, s.sweep.axes.back().count());
    if (continuation && columns.yaw > 0) {
      wrench::Options plain = o;
      plain.continuation = false;
      ws_search.emplace(s.system, plain);
    }
    bool single = s.system.n() > 0;
    for (int j = 0; single && j < s.system.n(); ++j)
      single = model::cables_on(s.system, j) == 1;
    if (single && columns.yaw == 0 && 2 * s.system.n() <= wrench::FeasibilityLanes::kConfigs)
      b.emplace(s.system, o);
  }

  /// Continuation in pairs of rows (see `b`).
  [[nodiscard]] bool paired_continuation() const { return continuation && b.has_value(); }

  /// The first row of row `index`'s continuation block (docs/model.md §11b): blocks start every
  /// kContinuationBlock rows of the table and wherever the fastest axis starts again, a grid of
  /// row indices alone.
  [[nodiscard]] std::uint64_t block_start(std::uint64_t index) const {
    return std::max(index - index % kContinuationBlock, index - index % run);
  }

  /// Brings the Workspace's continuation state to what it is after the rows of `index`'s block
  /// before `index`, evaluated in order from a reset: at a block's first row a reset; after the
  /// row before, nothing; elsewhere (a chunk, shard, rank or resume that starts inside a block)
  /// a reset and those rows evaluated again, their results dropped. So every evaluation of a row
  /// sees the same previous rows, whichever thread, chunk, shard or rank computes it.
  /// With pairs (paired_continuation), `index` is a pair's first row and the rows before it are
  /// evaluated in their pairs.
  void continue_to(std::uint64_t index) {
    const std::uint64_t first = block_start(index);
    if (index == first) {
      wrench::reset_continuation(a.ws);
    } else if (next_row != index) {
      wrench::reset_continuation(a.ws);
      if (paired_continuation()) {
        for (std::uint64_t r = first; r < index; r += 2)
          compute_pair(r);
      } else {
        for (std::uint64_t r = first; r < index; ++r)
          compute(r);
      }
    }
  }

  /// Row `index` evaluated in continuation's pairs: the slot that holds it. The pair's first row
  /// (even offset in its block) is computed with the second, whose slot is then held for the
  /// next call; a block's last row at an even offset (no second in the block or the table) is
  /// computed alone, as it would be first of a pair.
  Slot& paired(std::uint64_t index) {
    if (held == index) {
      held = std::numeric_limits<std::uint64_t>::max();
      return *b;
    }
    held = std::numeric_limits<std::uint64_t>::max();
    const std::uint64_t first = block_start(index);
    const std::uint64_t k = index - (index - first) % 2;  // the pair's first row
    continue_to(k);
    if (k + 1 < rows_total && block_start(k + 1) == first) {
      compute_pair(k);
      next_row = k + 2;
      if (index == k) held = k + 1;
      return index == k ? a : *b;
    }
    compute(k);
    next_row = k + 1;
    return a;
  }

  // A non-finite number where a finite one is expected makes the row an error (it would
  // otherwise be an empty field that reads as "not applicable").
  static bool finite_or_error(double v, const char* what, int k, std::string& message) {
    if (std::isfinite(v)) return true;
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on the chained
    // operator+ of temporaries once this is inlined.
    message = "non-finite ";
    message += what;
    if (k >= 0) {
      message += '_';
      message += std::to_string(k);
    }
    return false;
  }

  /// Row `index` evaluated (with continuation after the rows of its block before it): the slot
  /// that holds it.
  Slot& evaluate(std::uint64_t index) {
    if (paired_continuation()) return paired(index);
    if (continuation) continue_to(index);
    compute(index);
    next_row = index + 1;
    return a;
  }

  /// Row `index`'s values written into the slot's System. False (an error row, the slot's
  /// message says why) where the row breaks a cross-field rule. Throws where a quadrotor cannot
  /// be placed.
  bool prepare(std::uint64_t index, Slot& s) {
    s.analysis = nullptr;
    s.manipulability = std::numeric_limits<double>::quiet_NaN();
    study.apply_row(index, s.sys, s.applied);
    // Axis values are validated one by one when the study is loaded; a combination can still
    // break a cross-field rule (e.g. thrust_min > thrust_max) when two axes set its fields:
    // such a row is an error row.
    if (validate_rows) {
      if (auto v = validate_system(s.sys)) {
        s.message = v->path + ": " + v->message;
        return false;
      }
    }
    return true;
  }

  /// The status of a row analysed as `an` (of `row_sys`), into the slot, with its manipulability.
  RowStatus finish(const wrench::Analysis& an, const model::System& row_sys, Slot& s) const {
    s.analysis = &an;
    if (an.status == wrench::Status::error) {
      s.message = wrench::message(an.error);
      return RowStatus::error;
    }
    if (an.status == wrench::Status::infeasible) {
      if (!(an.capacity_margin == -std::numeric_limits<double>::infinity())) {
        s.message = "infeasible analysis with a capacity margin other than -inf";
        return RowStatus::error;
      }
    } else if (!finite_or_error(an.capacity_margin, "capacity_margin", -1, s.message)) {
      return RowStatus::error;
    } else {
      for (std::size_t i = 0; i < an.cables.size(); ++i) {
        if (!finite_or_error(an.cables[i].tension_min, "tension_min", static_cast<int>(i),
                             s.message) ||
            !finite_or_error(an.cables[i].tension_max, "tension_max", static_cast<int>(i),
                             s.message))
          return RowStatus::error;
      }
      for (std::size_t j = 0; j < an.quadrotors.size(); ++j) {
        if (!finite_or_error(an.quadrotors[j].thrust_max, "thrust_max", static_cast<int>(j),
                             s.message))
          return RowStatus::error;
      }
    }
    s.manipulability = dynamics::manipulability(row_sys, variable_lengths);
    if (std::isinf(s.manipulability)) {  // NaN means "not applicable", infinity is a failure
      s.message = "non-finite manipulability";
      return RowStatus::error;
    }
    return an.status == wrench::Status::ok ? RowStatus::ok : RowStatus::infeasible;
  }

  /// Row `index` in slot `a`.
  RowStatus compute(std::uint64_t index) { return compute(index, a); }

  RowStatus compute(std::uint64_t index, Slot& s) {
    try {
      if (!prepare(index, s)) return s.status = RowStatus::error;
      const bool best_yaw = columns.yaw > 0;
      if (best_yaw) {  // docs/model.md §12b: maximise gamma over the yaws, analyse there
        const optimize::BestYaw by =
            optimize::best_yaw(s.sys, yaw_sys, ws_search ? *ws_search : s.ws);
        for (std::size_t j = 0; j < yaw_deg.size(); ++j)
          yaw_deg[j] = by.yaw[j] * 180.0 / std::numbers::pi;
      }
      const model::System& row_sys = best_yaw ? yaw_sys : s.sys;
      return s.status = finish(analyze_in(s, row_sys), row_sys, s);
    } catch (const std::exception& e) {
      s.message = e.what();
    } catch (...) {
      s.message = "unknown exception";
    }
    // The copy may be half-written: start the next row from the base again.
    s.reset(study.system);
    return s.status = RowStatus::error;
  }

  /// Rows `index` (slot a) and `index + 1` (slot b) at once: wrench::analyze_pair, whose results
  /// are bitwise each row's alone, so each row's status and text are what compute gives it
  /// (with continuation: what the pair of rows gives, docs/model.md §11b).
  void compute_pair(std::uint64_t index) {
    Slot& s = *b;
    try {
      const bool ok_a = prepare(index, a);
      const bool ok_b = prepare(index + 1, s);
      if (ok_a && ok_b) {
        const std::array<const wrench::Analysis*, 2> r =
            wrench::analyze_pair(a.sys, a.ws, s.sys, s.ws);
        a.status = finish(*r[0], a.sys, a);
        s.status = finish(*r[1], s.sys, s);
        return;
      }
      a.status = ok_a ? finish(analyze_in(a, a.sys), a.sys, a) : RowStatus::error;
      s.status = ok_b ? finish(analyze_in(s, s.sys), s.sys, s) : RowStatus::error;
      return;
    } catch (...) {
    }
    // A quadrotor that cannot be placed: each row alone from the base, with its own message.
    a.reset(study.system);
    s.reset(study.system);
    compute(index, a);
    compute(index + 1, s);
  }

  /// wrench::analyze of `sys` in slot `s`'s Workspace. With continuation the engine's rows have
  /// one state, slot a's: a row of slot b continues from it, and it then holds that row.
  const wrench::Analysis& analyze_in(Slot& s, const model::System& sys) {
    if (!continuation || &s == &a) return wrench::analyze(sys, s.ws);
    wrench::swap_continuation(a.ws, s.ws);
    struct Back {  // swapped back on an exception too
      Slot &x, &y;
      ~Back() { wrench::swap_continuation(x.ws, y.ws); }
    } back{a, s};
    return wrench::analyze(sys, s.ws);
  }

  /// Whether cable i of the slot's row has a certification to report: its quadrotor's tension
  /// interval (one cable) or polygon (two), docs/model.md §11.
  [[nodiscard]] static bool reported(const Slot& s, std::size_t i) {
    const auto j = static_cast<std::size_t>(s.sys.cables[i].quadrotor);
    const int c = s.analysis->quadrotors[j].cables;
    return c == 1 || c == 2;
  }

  /// Every tension interval and polygon of the slot's row certified (docs/model.md §11).
  [[nodiscard]] static bool certified(const Slot& s) {
    if (s.analysis == nullptr) return true;
    for (std::size_t i = 0; i < s.analysis->cables.size(); ++i)
      if (reported(s, i) && !s.analysis->cables[i].certified) return false;
    return true;
  }

  /// Whether certification corrected a tension space of the slot's row (docs/model.md §11).
  [[nodiscard]] static bool corrected(const Slot& s) {
    if (s.analysis == nullptr) return false;
    for (const wrench::CableResult& c : s.analysis->cables)
      if (c.corrected) return true;
    return false;
  }

  /// The certified_<i> columns of the slot's row: 1 or 0 for a cable whose tension interval or
  /// polygon is or is not certified, -1 (an empty field) past the analysis' cables; the same
  /// cables as certified() counts.
  const signed char* certified_columns(const Slot& s) {
    for (std::size_t i = 0; i < cert.size(); ++i) {
      cert[i] = -1;
      if (s.analysis == nullptr || i >= s.analysis->cables.size()) continue;
      if (reported(s, i)) cert[i] = s.analysis->cables[i].certified ? 1 : 0;
    }
    return cert.data();
  }

  /// Appends the CSV line of row `index`, computed in slot `s` with status `st`.
  void append(std::uint64_t index, const Slot& s, RowStatus st, io::TextBuffer& out) {
    study.row_values(index, s.applied, values, &digits_);
    for (std::size_t k = 0; k < column_axis.size(); ++k)
      axis_index[k] = digits_[column_axis[k]];
    io::append_row(out, columns, index, values.data(), st,
                   st == RowStatus::error ? std::string_view(s.message) : std::string_view(),
                   st == RowStatus::error ? nullptr : s.analysis, s.manipulability,
                   axis_text.data(), axis_index.data(), columns.yaw > 0 ? yaw_deg.data() : nullptr,
                   columns.certified && st != RowStatus::error ? certified_columns(s) : nullptr,
                   digits);
  }

  RowStatus row(std::uint64_t index, io::TextBuffer& out) {
    const Slot& s = evaluate(index);
    append(index, s, s.status, out);
    return s.status;
  }

  /// A row's status, uncertified count and best-row offer.
  static void count(std::uint64_t index, const Slot& s, RowStatus st, io::StatusCounts& counts,
                    io::BestRow& best) {
    counts.add(st);
    if (st != RowStatus::error && !certified(s)) ++counts.uncertified;
    if (st != RowStatus::error && corrected(s)) ++counts.corrected;
    if (st == RowStatus::ok) best.offer(index, s.analysis->capacity_margin);
  }
};

RowEngine::RowEngine(const Study& study, const wrench::Options& analysis, int digits)
    : impl_(std::make_unique<Impl>(study, analysis, digits)) {}
RowEngine::~RowEngine() = default;

io::RowStatus RowEngine::row(std::uint64_t index, io::TextBuffer& out) {
  return impl_->row(index, out);
}

io::RowStatus RowEngine::evaluate(std::uint64_t index, double& margin) {
  const Slot& s = impl_->evaluate(index);
  margin = s.analysis != nullptr ? s.analysis->capacity_margin
                                 : -std::numeric_limits<double>::infinity();
  return s.status;
}

void RowEngine::rows(std::uint64_t begin, std::uint64_t end, io::TextBuffer& out,
                     io::StatusCounts& counts, io::BestRow& best) {
  Impl& m = *impl_;
  std::uint64_t r = begin;
  if (m.paired_continuation()) {  // in the pairs of continuation's blocks
    for (; r < end; ++r) {
      const Slot& s = m.evaluate(r);
      m.append(r, s, s.status, out);
      Impl::count(r, s, s.status, counts, best);
    }
    return;
  }
  if (m.b) {  // two at a time, the last one alone when the count is odd
    for (; end - r >= 2; r += 2) {
      m.compute_pair(r);
      std::uint64_t index = r;
      for (const Slot* s : {&m.a, &*m.b}) {
        m.append(index, *s, s->status, out);
        Impl::count(index++, *s, s->status, counts, best);
      }
    }
  }
  for (; r < end; ++r) {
    const RowStatus st = m.row(r, out);
    Impl::count(r, m.a, st, counts, best);
  }
}

}  // namespace vacts::sweep
