// The row engine (docs/sweep.md). Determinism: a row's text depends only on its index (each
// thread evaluates from its own copy of the base System, and apply_row leaves it as if it set every
// axis, writing those from the first whose value changed since the thread's last row on). With
// continuation (docs/model.md §11b) it depends on the rows before it in its block as well, and
// the engine makes every evaluation of a row see the same ones (see continue_to).
#include "vacts/sweep/row_engine.hpp"

#include <algorithm>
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

namespace vacts::sweep {

using io::RowStatus;
using study::rows_need_validation;
using study::validate_system;

// ---------------------------------------------------------------------------------------------
// Row evaluation

struct RowEngine::Impl {
  const Study& study;
  io::Columns columns;
  model::System sys;          // this thread's copy of the base, rows written into it by apply_row
  study::AppliedRow applied;  // the row `sys` holds (apply_row then writes only what changed)
  wrench::Workspace ws;
  std::vector<double> values;
  std::vector<io::RepeatedDouble> axis_text;  // the axes' last text, one per axis
  std::string message;
  bool variable_lengths;
  bool validate_rows;  // rows_need_validation: only when two axes meet in a cross-field rule
  const wrench::Analysis* analysis = nullptr;
  model::System yaw_sys;        // analysis: {yaw: optimal}: the row with its best yaws
  std::vector<double> yaw_deg;  // and those yaws (degrees), the yaw_<j> columns
  double manipulability = std::numeric_limits<double>::quiet_NaN();
  std::vector<signed char> cert;  // the certified_<i> columns of the last row (append_row)
  int digits;                     // of the computed quantities (append_row), 0: shortest
  // Continuation (Options::continuation): the rows of the fastest axis, the row the Workspace's
  // state continues to (none yet: the largest index), and with `yaw: optimal` a Workspace
  // without it for the yaw search (whose analyses are not consecutive rows).
  bool continuation;
  std::uint64_t run = 1;
  std::uint64_t next_row = std::numeric_limits<std::uint64_t>::max();
  std::optional<wrench::Workspace> ws_search;

  Impl(const Study& s, const wrench::Options& o, int d)
      : study(s),
        columns(columns_of(s, o)),
        sys(s.system),
        ws(s.system, o),
        variable_lengths(s.system.has_winch),
        validate_rows(rows_need_validation(s)),
        digits(d),
        continuation(o.continuation) {
    values.reserve(columns.axes.size());
    axis_text.resize(columns.axes.size());
    yaw_deg.resize(static_cast<std::size_t>(columns.yaw));
    cert.resize(static_cast<std::size_t>(columns.cables));
    if (!s.sweep.axes.empty()) run = std::max<std::uint64_t>(1, s.sweep.axes.back().count());
    if (continuation && columns.yaw > 0) {
      wrench::Options plain = o;
      plain.continuation = false;
      ws_search.emplace(s.system, plain);
    }
  }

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
  void continue_to(std::uint64_t index) {
    const std::uint64_t first = block_start(index);
    if (index == first) {
      wrench::reset_continuation(ws);
    } else if (next_row != index) {
      wrench::reset_continuation(ws);
      for (std::uint64_t r = first; r < index; ++r)
        compute(r);
    }
  }

  // A non-finite number where a finite one is expected makes the row an error (it would
  // otherwise be an empty field that reads as "not applicable").
  bool finite_or_error(double v, const char* what, int k) {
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

  RowStatus evaluate(std::uint64_t index) {
    if (continuation) continue_to(index);
    const RowStatus st = compute(index);
    next_row = index + 1;
    return st;
  }

  RowStatus compute(std::uint64_t index) {
    analysis = nullptr;
    manipulability = std::numeric_limits<double>::quiet_NaN();
    try {
      study.apply_row(index, sys, applied);
      // Axis values are validated one by one when the study is loaded; a combination can still
      // break a cross-field rule (e.g. thrust_min > thrust_max) when two axes set its fields:
      // such a row is an error row.
      if (validate_rows) {
        if (auto v = validate_system(sys)) {
          message = v->path + ": " + v->message;
          return RowStatus::error;
        }
      }
      const bool best_yaw = columns.yaw > 0;
      if (best_yaw) {  // docs/model.md §12b: maximise gamma over the yaws, analyse there
        const optimize::BestYaw b = optimize::best_yaw(sys, yaw_sys, ws_search ? *ws_search : ws);
        for (std::size_t j = 0; j < yaw_deg.size(); ++j)
          yaw_deg[j] = b.yaw[j] * 180.0 / std::numbers::pi;
      }
      const model::System& row_sys = best_yaw ? yaw_sys : sys;
      const wrench::Analysis& a = wrench::analyze(row_sys, ws);
      analysis = &a;
      if (a.status == wrench::Status::error) {
        message = wrench::message(a.error);
        return RowStatus::error;
      }
      if (a.status == wrench::Status::infeasible) {
        if (!(a.capacity_margin == -std::numeric_limits<double>::infinity())) {
          message = "infeasible analysis with a capacity margin other than -inf";
          return RowStatus::error;
        }
      } else if (!finite_or_error(a.capacity_margin, "capacity_margin", -1)) {
        return RowStatus::error;
      } else {
        for (std::size_t i = 0; i < a.cables.size(); ++i) {
          if (!finite_or_error(a.cables[i].tension_min, "tension_min", static_cast<int>(i)) ||
              !finite_or_error(a.cables[i].tension_max, "tension_max", static_cast<int>(i)))
            return RowStatus::error;
        }
        for (std::size_t j = 0; j < a.quadrotors.size(); ++j) {
          if (!finite_or_error(a.quadrotors[j].thrust_max, "thrust_max", static_cast<int>(j)))
            return RowStatus::error;
        }
      }
      manipulability = dynamics::manipulability(row_sys, variable_lengths);
      if (std::isinf(manipulability)) {  // NaN means "not applicable", infinity is a failure
        message = "non-finite manipulability";
        return RowStatus::error;
      }
      return a.status == wrench::Status::ok ? RowStatus::ok : RowStatus::infeasible;
    } catch (const std::exception& e) {
      message = e.what();
    } catch (...) {
      message = "unknown exception";
    }
    // The copy may be half-written: start the next row from the base again.
    sys = study.system;
    applied.forget();
    analysis = nullptr;
    return RowStatus::error;
  }

  /// Every tension interval of the last row's quadrotors with one cable certified (docs/model.md
  /// §11; the polygons of two-cable quadrotors are not part of the certification).
  [[nodiscard]] bool certified() const {
    if (analysis == nullptr) return true;
    for (std::size_t i = 0; i < analysis->cables.size(); ++i) {
      const auto j = static_cast<std::size_t>(sys.cables[i].quadrotor);
      if (analysis->quadrotors[j].cables == 1 && !analysis->cables[i].certified) return false;
    }
    return true;
  }

  /// The certified_<i> columns of the last row: 1 or 0 for a cable alone on its quadrotor (its
  /// tension interval), -1 (an empty field) for one that shares it (a polygon) or past the
  /// analysis' cables; the same cables as certified() counts.
  const signed char* certified_columns() {
    for (std::size_t i = 0; i < cert.size(); ++i) {
      cert[i] = -1;
      if (analysis == nullptr || i >= analysis->cables.size()) continue;
      const auto j = static_cast<std::size_t>(sys.cables[i].quadrotor);
      if (analysis->quadrotors[j].cables == 1) cert[i] = analysis->cables[i].certified ? 1 : 0;
    }
    return cert.data();
  }

  RowStatus row(std::uint64_t index, io::TextBuffer& out) {
    const RowStatus st = evaluate(index);
    study.row_values(index, values);
    io::append_row(out, columns, index, values.data(), st,
                   st == RowStatus::error ? std::string_view(message) : std::string_view(),
                   st == RowStatus::error ? nullptr : analysis, manipulability, axis_text.data(),
                   columns.yaw > 0 ? yaw_deg.data() : nullptr,
                   columns.certified && st != RowStatus::error ? certified_columns() : nullptr,
                   digits);
    return st;
  }
};

RowEngine::RowEngine(const Study& study, const wrench::Options& analysis, int digits)
    : impl_(std::make_unique<Impl>(study, analysis, digits)) {}
RowEngine::~RowEngine() = default;

io::RowStatus RowEngine::row(std::uint64_t index, io::TextBuffer& out) {
  return impl_->row(index, out);
}

io::RowStatus RowEngine::evaluate(std::uint64_t index, double& margin) {
  const RowStatus st = impl_->evaluate(index);
  margin = impl_->analysis != nullptr ? impl_->analysis->capacity_margin
                                      : -std::numeric_limits<double>::infinity();
  return st;
}

void RowEngine::rows(std::uint64_t begin, std::uint64_t end, io::TextBuffer& out,
                     io::StatusCounts& counts, io::BestRow& best) {
  for (std::uint64_t r = begin; r < end; ++r) {
    const RowStatus st = impl_->row(r, out);
    counts.add(st);
    if (st != RowStatus::error && !impl_->certified()) ++counts.uncertified;
    if (st == RowStatus::ok) best.offer(r, impl_->analysis->capacity_margin);
  }
}

}  // namespace vacts::sweep
