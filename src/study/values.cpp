// The `values:` syntax (docs/model.md §8): see vacts/study/values.hpp.
#include "vacts/study/values.hpp"

#include <cmath>

#include "vacts/study/detail.hpp"

namespace vacts::study {

namespace {

// Both ends included. The last value is `to` itself when (to - from)/step is within 1e-9 of an
// integer: 0.1 steps from 0 to 1 then give 11 values ending exactly at 1, not 10 values or
// 0.9999999999999999.
std::vector<double> step_values(const Reader& vals, double from, double to, double step,
                                std::size_t max_values) {
  if (!(step != 0.0)) vals.fail("step", "expected a non-zero step, found 0");
  const double span = to - from;
  if (span == 0.0) return {from};
  if ((span > 0.0) != (step > 0.0)) {
    vals.fail("step", "step " + detail::format_number(step) + " moves away from 'to' (from " +
                          detail::format_number(from) + " to " + detail::format_number(to) +
                          "); expected a step of the sign of to - from");
  }
  const double q = span / step;
  if (!(q < static_cast<double>(max_values))) {
    vals.fail("step", "expected at most " + std::to_string(max_values) +
                          " values on one axis, found about " +
                          detail::format_number(std::floor(q) + 1));
  }
  const double nearest = std::round(q);
  const bool exact = std::abs(q - nearest) <= 1e-9;
  const auto last = static_cast<std::size_t>(exact ? nearest : std::floor(q));
  std::vector<double> out(last + 1);
  for (std::size_t i = 0; i <= last; ++i)
    out[i] = from + static_cast<double>(i) * step;
  if (exact) out[last] = to;
  return out;
}

std::vector<double> count_values(const Reader& vals, double from, double to,
                                 std::size_t max_values) {
  const auto count =
      static_cast<std::size_t>(vals.integer("count", 1, static_cast<std::int64_t>(max_values)));
  if (count == 1) {
    if (from != to) {
      vals.fail("count", "count 1 gives one value, but from (" + detail::format_number(from) +
                             ") and to (" + detail::format_number(to) +
                             ") differ; expected from == to, or a count >= 2");
    }
    return {from};
  }
  std::vector<double> out(count);
  const double d = (to - from) / static_cast<double>(count - 1);
  for (std::size_t i = 0; i < count; ++i)
    out[i] = from + static_cast<double>(i) * d;
  out[count - 1] = to;
  return out;
}

}  // namespace

std::vector<double> read_values(const Reader& vals, int width, const std::string& path,
                                std::size_t max_values, std::vector<Reader>* value_nodes) {
  const auto w = static_cast<std::size_t>(width);
  std::vector<double> out;
  std::vector<Reader> nodes;
  if (vals.is_list()) {
    nodes = vals.as_list();
    if (nodes.empty()) vals.fail("expected at least one value, found an empty list");
    if (nodes.size() > max_values)
      vals.fail("expected at most " + std::to_string(max_values) + " values");
    for (const Reader& v : nodes) {
      if (w == 1) {
        out.push_back(v.as_number());
      } else {
        const model::Vec3 x = v.as_vec3();
        out.insert(out.end(), {x[0], x[1], x[2]});
      }
    }
  } else if (vals.is_map()) {
    if (w != 1) {
      vals.fail("'" + path +
                "' is a 3-vector: expected a list of [x, y, z] values (ranges need a scalar path "
                "such as '" +
                path + "[0]')");
    }
    const double from = vals.number("from");
    const double to = vals.number("to");
    const bool has_count = vals.has("count");
    const bool has_step = vals.has("step");
    if (has_count == has_step)
      vals.fail("expected exactly one of 'count' and 'step' with from and to");
    out = has_count ? count_values(vals, from, to, max_values)
                    : step_values(vals, from, to, vals.number("step"), max_values);
    vals.finish();
  } else {
    vals.fail("expected a list of values, {from, to, count} or {from, to, step}; found " +
              describe_node(vals.node()));
  }
  if (value_nodes != nullptr) *value_nodes = std::move(nodes);
  return out;
}

}  // namespace vacts::study
