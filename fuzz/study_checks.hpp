#pragma once
// Invariants of the study loader that hold for EVERY input (docs/model.md §8, study.hpp):
// shared by the libFuzzer targets (fuzz/*_fuzz.cpp) and the regression replay in
// tests/reliability_test.cpp, so that a crash or a broken promise found by fuzzing stays tested.
//
// Each check returns an empty string when the invariant holds, else one line naming what broke.
// Only promises the contract makes are checked:
//  - a bad study throws vacts::study::Error whose what() is ONE line "FILE:LINE:COLUMN: PATH: MSG";
//  - a loaded study is resolved and validated: finite numbers, cables ending on existing
//    quadrotors (at most 2 per quadrotor) and attachments, lengths > 0, every sweep value
//    finite and applicable, the resolved JSON printable (results.json is written from it).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vacts/model/system.hpp"
#include "vacts/study/study.hpp"

namespace vacts::fuzzcheck {

inline bool finite3(const model::Vec3& v) {
  return v.allFinite();
}

/// The System invariants a validated study promises. `where` names the row in messages.
inline std::string check_system(const model::System& s, const std::string& where) {
  const auto bad = [&](const std::string& what) { return where + ": " + what; };
  if (!(std::isfinite(s.gravity) && s.gravity >= 0.0)) return bad("gravity not finite >= 0");
  if (s.n() < 1) return bad("no quadrotor");
  if (s.m() < 1) return bad("no cable");
  for (int j = 0; j < s.n(); ++j) {
    const model::QuadrotorSlot& q = s.quadrotors[static_cast<std::size_t>(j)];
    const model::QuadrotorParams& b = q.body;
    if (!(std::isfinite(b.mass) && b.mass > 0.0)) return bad("quadrotor mass not finite > 0");
    if (!(std::isfinite(b.arm_length) && b.arm_length > 0.0)) return bad("arm_length not > 0");
    if (!(std::isfinite(b.k_f) && std::isfinite(b.k_m) && std::isfinite(b.thrust_min) &&
          std::isfinite(b.thrust_max) && finite3(b.com) && finite3(b.inertia) &&
          std::isfinite(q.yaw) && finite3(q.attach)))
      return bad("quadrotor " + std::to_string(j) + " has a non-finite parameter");
    if (s.has_winch) {
      const model::WinchParams& w = q.winch;
      if (!(std::isfinite(w.mass) && std::isfinite(w.drum_radius) && std::isfinite(w.torque_max) &&
            std::isfinite(w.axial_offset) && finite3(w.com) && finite3(w.point) &&
            std::isfinite(w.drum_inertia) && std::isfinite(w.speed_max)))
        return bad("winch of quadrotor " + std::to_string(j) + " has a non-finite parameter");
      if (w.side != 1 && w.side != -1) return bad("winch side not +-1");
    }
    if (model::cables_on(s, j) > 2) return bad("more than 2 cables on one quadrotor");
  }
  const model::PayloadParams& p = s.payload;
  if (!(std::isfinite(p.mass) && p.mass >= 0.0 && finite3(p.com) && finite3(p.inertia) &&
        finite3(p.position) && p.orientation.allFinite()))
    return bad("payload has a non-finite parameter");
  for (const model::Vec3& a : p.attachments)
    if (!finite3(a)) return bad("non-finite payload attachment");
  for (int i = 0; i < s.m(); ++i) {
    const model::Cable& c = s.cables[static_cast<std::size_t>(i)];
    const std::string ci = "cable " + std::to_string(i) + ": ";
    if (c.quadrotor < 0 || c.quadrotor >= s.n()) return bad(ci + "quadrotor index out of range");
    if (c.attachment < 0 ||
        (!p.attachments.empty() && c.attachment >= static_cast<int>(p.attachments.size())) ||
        (p.attachments.empty() && c.attachment != 0))
      return bad(ci + "attachment index out of range");
    if (!(std::isfinite(c.azimuth) && std::isfinite(c.inclination)))
      return bad(ci + "non-finite angle");
    if (!(std::isfinite(c.length) && c.length > 0.0)) return bad(ci + "length not finite > 0");
    if (!(std::isfinite(c.tension_min) && c.tension_min >= 0.0))
      return bad(ci + "tension_min not finite >= 0");
    if (std::isnan(c.tension_max)) return bad(ci + "tension_max is NaN");
    if (!(finite3(c.mount.offset) && std::isfinite(c.mount.rot_z) && std::isfinite(c.mount.rot_y) &&
          std::isfinite(c.mount.rot_x)))
      return bad(ci + "non-finite mount");
  }
  const model::Required& r = s.required;
  if (!(finite3(r.external_force) && finite3(r.external_moment) && finite3(r.disturbance_force) &&
        finite3(r.disturbance_moment)))
    return bad("required wrench not finite");
  if (!(std::isfinite(r.moment_scale) && r.moment_scale > 0.0)) return bad("moment_scale not > 0");
  return {};
}

/// A study::Error: one line, naming the file first.
inline std::string check_error(const study::Error& e, const std::string& file) {
  const std::string w = e.what();
  if (w.find('\n') != std::string::npos || w.find('\r') != std::string::npos)
    return "error message is not one line: " + w;
  if (w.rfind(file + ":", 0) != 0) return "error message does not start with the file name: " + w;
  if (e.message().empty()) return "error without a message: " + w;
  if (e.where().line < 0 || e.where().column < 0) return "negative line/column: " + w;
  return {};
}

/// Reads a whole-vector or scalar target back after a row was applied and compares it with the
/// row's values: catches setters that write somewhere else than their getter reads. Degrees go
/// through radians and back, so a relative 1e-12 tolerance (a few ulps of 180) is used.
inline bool close(double a, double b) {
  return a == b || std::fabs(a - b) <= 1e-12 * std::max(1.0, std::max(std::fabs(a), std::fabs(b)));
}

/// Every promise of a successfully loaded study, checked on a bounded number of rows.
inline std::string check_study(const study::Study& st, const std::string& file) {
  if (st.file != file) return "Study::file differs from the name given";
  if (st.sha256.size() != 64 || !std::all_of(st.sha256.begin(), st.sha256.end(), [](char c) {
        return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
      }))
    return "sha256 is not 64 lowercase hex digits";
  if (std::string e = check_system(st.system, "base system"); !e.empty()) return e;
  try {
    (void)st.resolved.dump();
  } catch (const std::exception& e) {
    return std::string("resolved JSON cannot be printed (results.json): ") + e.what();
  }
  const std::uint64_t rows = st.row_count();
  if (rows < 1) return "row_count() is 0";
  std::size_t ncols = 0;
  for (const study::Axis& a : st.sweep.axes) {
    if (a.target.width != 1 && a.target.width != 3) return "axis width not 1 or 3";
    if (a.count() < 1) return "axis without values: " + a.target.path;
    if (a.values.size() != a.count() * static_cast<std::size_t>(a.target.width))
      return "axis values not a whole number of rows: " + a.target.path;
    if (a.columns.size() != static_cast<std::size_t>(a.target.width))
      return "axis column count differs from its width: " + a.target.path;
    // Every value up to 10^5, else an even sample of 10^5 and the last one: an axis may hold
    // 10^7 values (kMaxAxisValues), and the loader has checked each already.
    const std::size_t n = a.values.size(), stride = std::max<std::size_t>(1, n / 100000);
    const auto bad_value = [&](double v) -> std::string {
      if (!std::isfinite(v)) return "non-finite sweep value on " + a.target.path;
      if (!a.target.check(v).empty())
        return "sweep value on " + a.target.path + " fails its check: " + a.target.check(v);
      return {};
    };
    for (std::size_t k = 0; k < n; k += stride)
      if (std::string e = bad_value(a.values[k]); !e.empty()) return e;
    if (std::string e = bad_value(a.values[n - 1]); !e.empty()) return e;
    if (!a.target) return "axis without a field: " + a.target.path;
    ncols += a.columns.size();
  }
  if (st.axis_columns().size() != ncols) return "axis_columns() size differs from the axes";
  // A few rows: first, last, and two in between (a sweep may have 2^64 rows).
  const std::uint64_t probe[4] = {0, rows - 1, rows / 2, rows / 3};
  std::vector<double> values;
  for (std::uint64_t r : probe) {
    model::System sys = st.system;
    st.apply_row(r, sys);
    const std::string where = "row " + std::to_string(r);
    if (std::string e = check_system(sys, where); !e.empty()) return e;
    if (sys.n() != st.system.n() || sys.m() != st.system.m()) return where + ": shape changed";
    st.row_values(r, values);
    if (values.size() != ncols) return where + ": row_values size differs from the columns";
    // Later axes may overwrite earlier ones on the same leaf (e.g. cables[*].length then
    // cables[0].length); only the last axis touching a leaf is guaranteed to read back, so each
    // axis is checked on a fresh copy with only its own value applied.
    std::size_t col = 0;
    for (const study::Axis& a : st.sweep.axes) {
      model::System one = st.system;
      a.target.set(one, values.data() + col);
      double back[3] = {0, 0, 0};
      a.target.get(one, back);
      for (int k = 0; k < a.target.width; ++k) {
        if (!close(back[k], values[col + static_cast<std::size_t>(k)])) {
          return where + ": " + a.target.path + " reads back " + std::to_string(back[k]) +
                 " after setting " + std::to_string(values[col + static_cast<std::size_t>(k)]);
        }
      }
      col += static_cast<std::size_t>(a.target.width);
    }
  }
  return {};
}

/// load_text on `text`: a study that keeps check_study's promises, or an Error that keeps
/// check_error's. Any other exception propagates (the caller reports it: the CLI would exit 1
/// instead of the bad-input status 2).
inline std::string check_load(std::string_view text, const std::string& file) {
  // Constructed in place: Study's move assignment goes through YAML::Node::operator=, which may
  // throw (bugprone-exception-escape).
  std::optional<study::Study> st;
  try {
    st.emplace(study::load_text(text, file));
  } catch (const study::Error& e) {
    return check_error(e, file);
  }
  return check_study(*st, file);
}

/// compile_path on `path` against the valid study `st`: either an Error that keeps check_error's
/// promises, or a setter/getter pair of width 1 or 3 that reads back what it wrote, starts from a
/// finite value and leaves the System's shape alone.
inline std::string check_path(const study::Study& st, const std::string& path) {
  const study::Location where{"fuzz.yaml", 7, 11};
  study::PathRef ref;
  try {
    ref = study::compile_path(st, path, where);
  } catch (const study::Error& e) {
    return check_error(e, "fuzz.yaml");
  }
  if (ref.width != 1 && ref.width != 3) return "width not 1 or 3 for " + path;
  if (!ref) return "compiled path without a field: " + path;
  double before[3] = {0, 0, 0};
  ref.get(st.system, before);
  // +inf is a base value only where the schema says it means "no limit" (tension_max).
  const bool inf_is_none = ref.field != nullptr && ref.field->infinite_means_none;
  for (int k = 0; k < ref.width; ++k) {
    if (!std::isfinite(before[k]) && !(inf_is_none && before[k] > 0))
      return "base value of " + path + " is not finite";
  }
  // The base value passes the leaf's own range check (the loader validated it with the same
  // rule); a new value is written when the check accepts it, else the base value again.
  model::System sys = st.system;
  double value[3];
  for (int k = 0; k < ref.width; ++k) {
    // A "no limit" +inf base passed the loader; a swept value must be finite, so the path's
    // check (rightly) refuses inf itself.
    if (std::isfinite(before[k]) && !ref.check(before[k]).empty())
      return "base value of " + path + " fails its own check: " + ref.check(before[k]);
    value[k] = std::isfinite(before[k]) ? before[k] * 0.5 + 0.25 + 0.125 * k : 10.0 + k;
    if (!ref.check(value[k]).empty()) value[k] = before[k];
  }
  ref.set(sys, value);
  double after[3] = {0, 0, 0};
  ref.get(sys, after);
  for (int k = 0; k < ref.width; ++k) {
    if (!close(after[k], value[k])) {
      return path + " reads back " + std::to_string(after[k]) + " after setting " +
             std::to_string(value[k]);
    }
  }
  if (sys.n() != st.system.n() || sys.m() != st.system.m()) return path + " changed the shape";
  return {};
}

}  // namespace vacts::fuzzcheck
