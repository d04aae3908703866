// Sweep axes (docs/model.md §8): values (read by study/values.cpp), the
// Cartesian product with the first axis slowest; row expansion into a System.
#include <algorithm>
#include <array>
#include <cmath>

#include "vacts/study/detail.hpp"
#include "vacts/study/geometry.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/study.hpp"
#include "vacts/study/values.hpp"

namespace vacts::study {

void read_sweep(const Reader& sweep, Study& st);

namespace {
/// Every axis writes plain fields (a value per component, whatever the System held before), so
/// that writing an axis again with the value it holds leaves the System as it is. An attitude
/// angle decomposes the current R_p (not exact near pitch = +-90 deg) and a position places the
/// quadrotor's cables: not plain.
bool plain_axes(const Study& st) {
  if (st.any_placed) return false;
  for (const Axis& ax : st.sweep.axes) {
    const model::Field* f = ax.target.field;
    if (f == nullptr || f->kind == model::Kind::attitude ||
        (f->element == model::Element::quadrotor && f->name == "position"))
      return false;
  }
  return true;
}
}  // namespace

void read_sweep(const Reader& sweep, Study& st) {
  if (sweep.is_null()) return;
  if (!sweep.is_list())
    sweep.fail("expected a list of axes {path, values}, found " + describe_node(sweep.node()));
  const std::vector<Reader> items = sweep.as_list();
  if (items.empty()) sweep.fail("expected at least one axis {path, values}, found an empty list");
  std::size_t total_values = 0;  // over every axis: at most kMaxAxisValues (docs/study-format.md)
  for (std::size_t a = 0; a < items.size(); ++a) {
    const Reader& item = items[a];
    item.expect_map();
    const std::string path = item.string("path");
    Axis axis;
    axis.where = item.where();
    axis.target = compile_path(st, path, item.where("path"));
    const auto w = static_cast<std::size_t>(axis.target.width);
    const Reader vals = item.required("values");
    // Where each value came from, for messages (a list element, or the values map).
    std::vector<Reader> value_nodes;
    if (total_values >= kMaxAxisValues) {
      vals.fail("the axes before this one hold " + std::to_string(total_values) +
                " values; expected at most " + std::to_string(kMaxAxisValues) + " in all");
    }
    try {
      axis.values = read_values(vals, axis.target.width, axis.target.path,
                                kMaxAxisValues - total_values, &value_nodes);
    } catch (const Error& e) {
      // Only the budget's own refusal (it names the remaining count) gets the note.
      if (total_values == 0 ||
          e.message().find(std::to_string(kMaxAxisValues - total_values)) == std::string::npos)
        throw;
      // The budget is shared: say so, or "at most 4000000" reads as a per-axis rule.
      throw Error(e.where(), e.path(),
                  e.message() + " (at most " + std::to_string(kMaxAxisValues) +
                      " values in all the axes; the ones before hold " +
                      std::to_string(total_values) + ")");
    }
    total_values += axis.count();
    if (vals.is_map()) {  // a range (read_values accepted it): keep it as written
      Axis::Range r;
      r.from = vals.number("from");
      r.to = vals.number("to");
      if (vals.has("step")) r.step = vals.number("step");
      axis.range = r;
    }
    item.finish();

    // Every value against the leaf's own range, then the system rules (e.g. thrust_min <=
    // thrust_max) with the base values of everything else. For a scalar axis those rules are
    // monotone comparisons, so its smallest and largest values stand for all of them.
    const std::size_t count = axis.values.size() / w;
    const auto value_where = [&](std::size_t k) {
      return value_nodes.empty() ? vals.where() : value_nodes[k].where();
    };
    const std::string vpath = "sweep[" + std::to_string(a) + "].values[";
    const auto value_text = [&](std::size_t k) {
      if (w == 1) return detail::format_number(axis.values[k]);
      return "[" + detail::format_number(axis.values[k * 3]) + ", " +
             detail::format_number(axis.values[k * 3 + 1]) + ", " +
             detail::format_number(axis.values[k * 3 + 2]) + "]";
    };
    for (std::size_t k = 0; k < count; ++k) {
      for (std::size_t c = 0; c < w; ++c) {
        const std::string why = axis.target.check(axis.values[k * w + c]);
        if (!why.empty()) {
          throw Error(value_where(k), vpath + std::to_string(k) + "]",
                      axis.target.path + " = " + value_text(k) + ": " + why);
        }
      }
    }
    std::vector<std::size_t> probe;
    if (w == 1 && count > 2) {
      const auto [lo, hi] = std::minmax_element(axis.values.begin(), axis.values.end());
      probe = {static_cast<std::size_t>(lo - axis.values.begin()),
               static_cast<std::size_t>(hi - axis.values.begin())};
    } else {
      for (std::size_t k = 0; k < count; ++k)
        probe.push_back(k);
    }
    for (std::size_t k : probe) {
      model::System copy = st.system;
      // A position path places its quadrotors as it sets them and throws when it cannot; any
      // other axis may move a placed quadrotor's cables too (a mount, an attachment).
      std::string why;
      try {
        axis.target.set(copy, &axis.values[k * w]);
        if (st.any_placed) why = place_quadrotors(copy);
      } catch (const std::runtime_error& e) {
        why = e.what();
      }
      if (!why.empty()) {
        throw Error(value_where(k), vpath + std::to_string(k) + "]",
                    axis.target.path + " = " + value_text(k) + " breaks " + why);
      }
      if (const auto v = detail::validate_fields(copy)) {
        throw Error(
            value_where(k), vpath + std::to_string(k) + "]",
            axis.target.path + " = " + value_text(k) + " breaks " + v->path + ": " + v->message);
      }
    }
    for (const Axis& other : st.sweep.axes) {
      if (other.target.path == axis.target.path)
        item.fail("path", "the path '" + axis.target.path + "' is already swept by another axis");
    }
    if (w == 1) {
      axis.columns = {axis.target.path};
    } else {
      for (std::size_t c = 0; c < w; ++c)
        axis.columns.push_back(axis.target.path + "[" + std::to_string(c) + "]");
    }
    st.sweep.axes.push_back(std::move(axis));
  }
  st.plain_rows = plain_axes(st);
}

std::uint64_t Study::row_count() const {
  std::uint64_t rows = 1;
  for (const Axis& a : sweep.axes) {
    const std::uint64_t c = a.count();
    if (c == 0) return 0;
    if (rows > UINT64_MAX / c) return UINT64_MAX;
    rows *= c;
  }
  return rows;
}

void Study::apply_row(std::uint64_t index, model::System& sys) const {
  AppliedRow none;
  apply_row(index, sys, none);
}

void Study::apply_row(std::uint64_t index, model::System& sys, AppliedRow& last) const {
  // Mixed radix with the last axis fastest. The digits are found last to first, then the values
  // are written first to last, so that where two axes overlap (cables[*].length, then
  // cables[0].length) the later axis wins.
  const std::size_t n = sweep.axes.size();
  std::array<std::uint64_t, 64> small{};
  std::vector<std::uint64_t> large;
  std::uint64_t* digit = small.data();
  if (n > small.size()) {
    large.resize(n);
    digit = large.data();
  }
  // A few rows on from the last one (the next row, or the next of a pair) within the same run
  // of the fastest axis: its digits are the last row's with the last one moved on, without the
  // divisions (a chain of 64-bit divisions per row, 2 % of a case-study row).
  const std::uint64_t row = index;
  const std::uint64_t c_last = n > 0 ? sweep.axes[n - 1].count() : 0;
  if (n > 0 && last.valid && last.digits.size() == n && index > last.index &&
      index - last.index < c_last - last.digits[n - 1]) {
    for (std::size_t a = 0; a + 1 < n; ++a)
      digit[a] = last.digits[a];
    digit[n - 1] = last.digits[n - 1] + (index - last.index);
  } else {
    for (std::size_t a = n; a-- > 0;) {
      const std::uint64_t c = sweep.axes[a].count();
      digit[a] = index % c;
      index /= c;
    }
  }
  // From the first axis whose digit differs from the last row's: the axes before it hold their
  // values already, and every axis after it is written again, in order. The digits are recorded
  // in the same pass (element by element: a copy loop of its own would be a call of memmove), and
  // `last` is marked unknown until the axes are written: should a setter throw, `sys` is
  // half-written and `last` knows nothing.
  const bool known = last.valid && last.digits.size() == n && plain_rows;
  last.valid = false;
  last.digits.resize(n);
  std::size_t from = known ? n : 0;
  for (std::size_t a = 0; a < n; ++a) {
    if (from == n && digit[a] != last.digits[a]) from = a;
    last.digits[a] = digit[a];
  }
  for (std::size_t a = from; a < n; ++a) {
    const Axis& ax = sweep.axes[a];
    ax.target.set(
        sys,
        &ax.values[static_cast<std::size_t>(digit[a]) * static_cast<std::size_t>(ax.target.width)]);
  }
  // Placed quadrotors' cables follow from the row's values (docs/model.md §10b), after every
  // axis: a mount or an attachment moves them as well as a position does.
  if (any_placed) {
    const std::string why = place_quadrotors(sys);
    if (!why.empty()) throw std::runtime_error(why);
  }
  last.index = row;
  last.valid = true;
}

namespace {
/// The axis values of a row in CSV column order into `out` (after clear), axis by axis from the
/// last: digit(a) names the index of axis a's value, asked for last to first.
template <class Digit>
void put_axis_values(const std::vector<Axis>& axes, Digit&& digit, std::vector<double>& out) {
  out.clear();
  std::size_t width = 0;
  for (const Axis& a : axes)
    width += static_cast<std::size_t>(a.target.width);
  out.resize(width);
  std::size_t end = width;
  for (std::size_t a = axes.size(); a-- > 0;) {
    const Axis& ax = axes[a];
    const auto k = static_cast<std::size_t>(digit(a));
    const auto w = static_cast<std::size_t>(ax.target.width);
    end -= w;
    for (std::size_t i = 0; i < w; ++i)
      out[end + i] = ax.values[k * w + i];
  }
}
}  // namespace

void Study::row_values(std::uint64_t index, const AppliedRow& applied, std::vector<double>& out,
                       std::vector<std::uint64_t>* digits) const {
  if (digits != nullptr) digits->resize(sweep.axes.size());
  const auto keep = [digits](std::size_t a, std::uint64_t k) {
    if (digits != nullptr) (*digits)[a] = k;
    return k;
  };
  if (!(applied.valid && applied.index == index && applied.digits.size() == sweep.axes.size())) {
    put_axis_values(
        sweep.axes,
        [this, &index, &keep](std::size_t a) {
          const std::uint64_t c = sweep.axes[a].count();
          const std::uint64_t k = index % c;
          index /= c;
          return keep(a, k);
        },
        out);
    return;
  }
  put_axis_values(
      sweep.axes, [&applied, &keep](std::size_t a) { return keep(a, applied.digits[a]); }, out);
}

void Study::row_values(std::uint64_t index, std::vector<double>& out) const {
  // Mixed radix with the last axis fastest (put_axis_values asks for the digits last to first).
  row_values(index, AppliedRow{}, out);
}

std::vector<std::string> Study::axis_columns() const {
  std::vector<std::string> cols;
  for (const Axis& a : sweep.axes)
    cols.insert(cols.end(), a.columns.begin(), a.columns.end());
  return cols;
}

void check_row_limit(const Study& study, bool force, std::uint64_t limit) {
  const std::uint64_t rows = study.row_count();
  if (force || rows <= limit) return;
  throw Error(
      study.sweep.where, "sweep",
      (rows == UINT64_MAX ? std::string("more than 18446744073709551614") : std::to_string(rows)) +
          " rows exceed the limit of " + std::to_string(limit) +
          "; expected fewer rows, or --force to run them anyway");
}

}  // namespace vacts::study
