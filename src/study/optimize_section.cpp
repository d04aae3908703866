// The `optimize:` section of a study (docs/optimize.md) read into the typed optimize::OptimizeSpec
// (Study::optimize) with the validating Reader, so that every bad input is one line
// "FILE:LINE:COLUMN: PATH: MESSAGE". Read by the loader, after the rest of the study.

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "vacts/io/text.hpp"
#include "vacts/model/placement.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/study.hpp"
#include "vacts/study/values.hpp"

namespace vacts::study {

using optimize::DesignSpec;
using optimize::DesignVariable;
using optimize::OperatingPoint;
using optimize::Quantity;
using optimize::QuantityBound;

namespace {

using study::Range;
using study::Reader;

/// Numbers in messages: the program's one shortest round-trip formatter.
std::string num(double x) {
  return io::shortest_text(x);
}

void check_value(const study::PathRef& ref, double v, const Reader& at, const std::string& key) {
  const std::string why = ref.check(v);
  if (!why.empty()) at.fail(key, ref.path + " = " + num(v) + ": " + why);
}

/// `quadrotors[j].position[k]` / `quadrotors[*].position[k]` (F_0, m): a design variable that
/// moves quadrotor J and rewrites its cables' azimuth, inclination and length
/// (model::place_quadrotor, docs/model.md §12b), so two cables of one quadrotor stay closed.
/// Returns an empty PathRef for any other path. The value read back is J from the quadrotor's first
/// cable (eq:GM, level attitude).
PathRef position_path(const Study& st, const std::string& path, const Reader& at) {
  static const std::regex re(R"(^quadrotors\[(\*|[0-9]+)\]\.position(\[([0-9]+)\])?$)");
  std::smatch mt;
  PathRef ref;
  if (!std::regex_match(path, mt, re)) return ref;
  const int n = st.system.n();
  std::vector<int> targets;
  if (mt[1] == "*") {
    for (int j = 0; j < n; ++j)
      targets.push_back(j);
  } else {
    const long j = std::stol(mt[1].str());
    if (j >= n) {
      at.fail("path", "quadrotor index " + std::to_string(j) + " out of range; the system has " +
                          std::to_string(n) + " quadrotors");
    }
    targets.push_back(static_cast<int>(j));
  }
  for (int j : targets) {
    if (model::cables_on(st.system, j) < 1)
      at.fail("path", "quadrotor " + std::to_string(j) + " holds no cable: it has no position");
  }
  if (!mt[2].matched) {
    ref.path = path;
    ref.width = 3;
    ref.custom_set = [](model::System&, const double*) {};
    return ref;  // rejected as a 3-vector by the caller
  }
  const long k = std::stol(mt[3].str());
  if (k > 2) at.fail("path", "expected a component index 0, 1 or 2, found " + mt[3].str());
  ref.path = path;
  ref.width = 1;
  ref.custom_set = [targets, k](model::System& s, const double* x) {
    for (int j : targets) {
      const std::vector<int> on = model::cable_indices_on(s, j);
      model::Vec3 p = model::quadrotor_position_from_cable(s, on.front());
      p[k] = *x;
      // A cable that cannot be placed keeps its values: the design is scored as it then is.
      (void)model::place_quadrotor(s, j, p - s.payload.position);
    }
  };
  ref.custom_get = [j0 = targets.front(), k](const model::System& s, double* x) {
    const std::vector<int> on = model::cable_indices_on(s, j0);
    *x = model::quadrotor_position_from_cable(s, on.front())[k];
  };
  return ref;
}

/// Upper limit of the operating set's size (product of its axes).
constexpr std::size_t kMaxOperatingPoints = 1000;

optimize::OptimizeSpec read_optimize_section(const Reader& r, const Study& st) {
  optimize::OptimizeSpec problem;
  DesignSpec& spec = problem.design;
  spec.name = st.name;
  spec.base = st.system;
  r.expect_map();

  // Design variables.
  const std::vector<Reader> vars = r.list("variables", 1, optimize::kMaxDesignVariables);
  for (const Reader& v : vars) {
    v.expect_map();
    const std::string path = v.string("path");
    study::PathRef ref = position_path(st, path, v);
    if (!ref) ref = study::compile_path(st, path, v.where("path"));
    if (ref.width != 1) {
      std::string msg = "'" + path + "' is a 3-vector; a design variable is one number: use '";
      msg.append(path)
          .append("[0]', '")
          .append(path)
          .append("[1]' or '")
          .append(path)
          .append("[2]'");
      v.fail("path", msg);
    }
    const double lo = v.number("lower");
    const double hi = v.number("upper");
    if (!(lo < hi)) v.fail("upper", "expected upper > lower (" + num(lo) + "), found " + num(hi));
    check_value(ref, lo, v, "lower");
    check_value(ref, hi, v, "upper");
    double current = 0.0;
    ref.get(st.system, &current);
    const double init = v.number("initial", std::clamp(current, lo, hi), Range::closed(lo, hi));
    v.finish();
    DesignVariable dv;
    dv.path = path;
    dv.lower = lo;
    dv.upper = hi;
    dv.initial = init;
    dv.set = [ref](model::System& s, double x) { ref.set(s, &x); };
    dv.get = [ref](const model::System& s) {
      double x = 0.0;
      ref.get(s, &x);
      return x;
    };
    spec.variables.push_back(std::move(dv));
  }
  // Cross-field rules (e.g. thrust_min <= thrust_max) at both ends of every variable's range, the
  // others at their initial values: the rules are monotone comparisons, so the ends stand for all.
  for (std::size_t a = 0; a < spec.variables.size(); ++a) {
    for (const bool upper : {false, true}) {
      model::System probe = st.system;
      for (std::size_t b = 0; b < spec.variables.size(); ++b) {
        spec.variables[b].set(probe,
                              b != a ? spec.variables[b].initial
                                     : (upper ? spec.variables[a].upper : spec.variables[a].lower));
      }
      if (auto bad = validate_system_open(probe)) {
        vars[a].fail(upper ? "upper" : "lower",
                     spec.variables[a].path + " = " +
                         num(upper ? spec.variables[a].upper : spec.variables[a].lower) +
                         " makes the system invalid: " + bad->path + ": " + bad->message);
      }
    }
  }
  for (std::size_t a = 0; a < spec.variables.size(); ++a) {
    for (std::size_t b = a + 1; b < spec.variables.size(); ++b) {
      if (spec.variables[a].path == spec.variables[b].path) {
        vars[b].fail("path", "'" + spec.variables[b].path + "' is already design variable " +
                                 std::to_string(a));
      }
    }
  }

  // Operating set: Cartesian product of sweep-syntax axes, first axis slowest.
  struct OpAxis {
    PathRef ref;
    std::vector<double> values;
  };
  std::vector<OpAxis> axes;
  std::size_t total = 1;
  const std::vector<Reader> ops = r.list("operating");
  for (const Reader& o : ops) {
    o.expect_map();
    const std::string path = o.string("path");
    OpAxis ax{compile_path(st, path, o.where("path")), {}};
    const Reader vals = o.required("values");
    // The sweep axes' `values:` reader (one formula for {from, to, count} everywhere).
    ax.values = read_values(vals, ax.ref.width, path, 100000);
    for (double x : ax.values)
      check_value(ax.ref, x, o, "values");
    o.finish();
    total *= ax.values.size() / static_cast<std::size_t>(ax.ref.width);
    if (total > kMaxOperatingPoints) {
      o.fail("values", "the operating set has more than " + std::to_string(kMaxOperatingPoints) +
                           " configurations; expected fewer (it is a product of the axes)");
    }
    axes.push_back(std::move(ax));
  }
  if (!axes.empty()) {
    for (std::size_t idx = 0; idx < total; ++idx) {
      OperatingPoint op;
      std::vector<std::pair<study::PathRef, std::vector<double>>> sets;
      std::size_t rem = idx;
      for (std::size_t a = axes.size(); a-- > 0;) {  // last axis fastest
        const auto w = static_cast<std::size_t>(axes[a].ref.width);
        const std::size_t cnt = axes[a].values.size() / w;
        const std::size_t k = rem % cnt;
        rem /= cnt;
        std::vector<double> v(axes[a].values.begin() + static_cast<std::ptrdiff_t>(k * w),
                              axes[a].values.begin() + static_cast<std::ptrdiff_t>((k + 1) * w));
        op.values.insert(op.values.begin(), {axes[a].ref.path, v});
        sets.insert(sets.begin(), {axes[a].ref, v});
      }
      op.apply = [sets](model::System& s) {
        for (const auto& [ref, v] : sets)
          ref.set(s, v.data());
      };
      // Each configuration (with the initial design) must be a valid System.
      model::System probe = st.system;
      for (const auto& dv : spec.variables)
        dv.set(probe, dv.initial);
      op.apply(probe);
      if (auto bad = validate_system_open(probe)) {
        r.fail("operating",
               "configuration " + std::to_string(idx) + ": " + bad->path + ": " + bad->message);
      }
      spec.operating.push_back(std::move(op));
    }
  }

  // Constraints.
  const Reader c = r.map("constraints");
  spec.constraints.footprint_radius = c.number("footprint_radius", model::kInf, Range::positive());
  if (c.has("footprint_radius") && !std::isfinite(spec.constraints.footprint_radius))
    c.fail("footprint_radius", "expected a finite number > 0 (omit it for no limit)");
  spec.constraints.min_distance = c.number("min_distance", 0.0, Range::non_negative());
  static const std::regex qre(R"(^(cables|quadrotors)\[(\*|[0-9]+)\]\.([a-z_]+)$)");
  for (const Reader& b : c.list("bounds")) {
    b.expect_map();
    QuantityBound qb;
    qb.label = b.string("quantity");
    std::smatch mt;
    if (!std::regex_match(qb.label, mt, qre)) {
      b.fail("quantity",
             "expected 'cables[i].tension_min', 'cables[i].tension_max', "
             "'quadrotors[j].thrust_max' or 'quadrotors[j].footprint' (i, j an index "
             "or *), found '" +
                 qb.label + "'");
    }
    const bool cables = mt[1] == "cables";
    const std::string field = mt[3].str();
    if (cables && field == "tension_min") {
      qb.quantity = Quantity::tension_min;
    } else if (cables && field == "tension_max") {
      qb.quantity = Quantity::tension_max;
    } else if (!cables && field == "thrust_max") {
      qb.quantity = Quantity::thrust_max;
    } else if (!cables && field == "footprint") {
      qb.quantity = Quantity::footprint;
    } else {
      b.fail("quantity", "'" + field + "' is not a bounded quantity of " + std::string(mt[1]) +
                             "; expected " +
                             (cables ? "tension_min or tension_max" : "thrust_max or footprint"));
    }
    const int count = cables ? st.system.m() : st.system.n();
    if (mt[2] == "*") {
      qb.index = -1;
    } else {
      const long k = std::stol(mt[2].str());
      if (k >= count) {
        b.fail("quantity", "index " + std::to_string(k) + " out of range; the system has " +
                               std::to_string(count) + " " + std::string(mt[1]));
      }
      qb.index = static_cast<int>(k);
    }
    const auto lo = b.optional_number("min");
    const auto hi = b.optional_number("max");
    if (!lo && !hi) b.fail("expected 'min', 'max' or both");
    if (lo && hi && !(*lo <= *hi)) b.fail("max", "expected max >= min (" + num(*lo) + ")");
    qb.lower = lo ? *lo : -model::kInf;
    qb.upper = hi ? *hi : model::kInf;
    b.finish();
    spec.constraints.bounds.push_back(qb);
  }
  c.finish();

  // Solver settings.
  const Reader g = r.map("global");
  const std::string algo =
      g.choice("algorithm", {"none", "direct_l", "crs2", "halton"}, "direct_l");
  spec.global.algorithm = algo == "none"     ? optimize::GlobalAlgorithm::none
                          : algo == "crs2"   ? optimize::GlobalAlgorithm::crs2
                          : algo == "halton" ? optimize::GlobalAlgorithm::halton
                                             : optimize::GlobalAlgorithm::direct_l;
  spec.global.evaluations = static_cast<int>(g.integer("evaluations", 200, 1, 1000000));
  spec.global.starts = static_cast<int>(g.integer("starts", 4, 1, 100));
  spec.global.seed = static_cast<unsigned>(g.integer("seed", 1, 0, 4294967295LL));
  g.finish();
  const Reader ip = r.map("ipopt");
  spec.ipopt.tol = ip.number("tol", 1e-8, Range::positive());
  spec.ipopt.acceptable_tol = ip.number("acceptable_tol", 1e-6, Range::positive());
  spec.ipopt.max_iter = static_cast<int>(ip.integer("max_iter", 200, 0, 100000));
  spec.ipopt.max_cpu_time = ip.number("max_cpu_time", 60.0, Range::positive());
  ip.finish();
  const std::string method = r.choice("method", {"auto", "smooth", "derivative_free"}, "auto");
  problem.method = method == "smooth"            ? optimize::Method::smooth
                   : method == "derivative_free" ? optimize::Method::derivative_free
                                                 : optimize::Method::automatic;
  const Reader df = r.map("derivative_free");
  const std::string local = df.choice("algorithm", {"sbplx", "bobyqa", "cobyla"}, "sbplx");
  problem.free.algorithm = local == "bobyqa"   ? optimize::LocalAlgorithm::bobyqa
                           : local == "cobyla" ? optimize::LocalAlgorithm::cobyla
                                               : optimize::LocalAlgorithm::sbplx;
  problem.free.evaluations = static_cast<int>(df.integer("evaluations", 300, 1, 1000000));
  problem.free.xtol = df.number("xtol", 1e-6, Range::positive());
  problem.free.ftol = df.number("ftol", 1e-7, Range::positive());
  problem.free.polygon_rays = static_cast<int>(df.integer("polygon_rays", 64, 3, 4096));
  df.finish();
  r.finish();
  return problem;
}

}  // namespace

void read_optimize(const YAML::Node& section, Study& st) {
  const Reader r(section, "optimize", st.file);
  st.where.optimize = r.where();
  st.where.optimize_method = r.where("method");
  if (r.is_null()) return;  // absent: optimize_spec() refuses it when asked
  st.optimize = read_optimize_section(r, st);
}

const optimize::OptimizeSpec& optimize_spec(const Study& st) {
  if (!st.optimize) {
    throw Error(st.where.optimize, "optimize",
                "the study has no 'optimize:' section; expected one with at least 'variables' "
                "(see docs/optimize.md)");
  }
  return *st.optimize;
}

}  // namespace vacts::study
