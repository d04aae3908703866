// The design model of `vacts optimize` (include/vacts/optimize/design.hpp, docs/optimize.md):
// tension intervals with their implicit derivatives, zonotope facets in epigraph form, geometric
// and reported-quantity constraints, and the global-then-local pipeline.
#include "vacts/optimize/design.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <unsupported/Eigen/AutoDiff>

#include "vacts/optimize/leg_constraints.hpp"
#include "vacts/wrench/margin_kernel.hpp"
#include "vacts/wrench/tension_space.hpp"

namespace vacts::optimize {

using namespace detail;
using wrench::kLength;
using wrench::kStaticsParamCount;
using wrench::kTensionMin;
using wrench::QuadStaticsModel;
using wrench::QuadStaticsModelT;
using wrench::QuadStaticsStateT;
template <class T>
using V3 = wrench::Vec3T<T>;
template <class T>
using M3 = wrench::Mat3T<T>;

const char* to_string(Quantity q) {
  switch (q) {
    case Quantity::tension_min:
      return "tension_min";
    case Quantity::tension_max:
      return "tension_max";
    case Quantity::thrust_max:
      return "thrust_max";
    case Quantity::footprint:
      return "footprint";
  }
  return "?";
}

namespace {

/// AutoDiff directions: the design variables, then one slot for the tension (leg partials) or for
/// the margin s (constraint rows), then the 2m tension variables of one configuration (lifted
/// rows). Fixed size: constants get zero derivatives, nothing allocates.
constexpr int kDirections = 32;
using Der = Eigen::Matrix<double, kDirections, 1>;
using AD = Eigen::AutoDiffScalar<Der>;

inline double val(double x) {
  return x;
}
inline double val(const AD& x) {
  return x.value();
}

AD make_ad(double v, const Der& d) {
  return AD(v, d);
}

/// The tension interval of one leg (docs/model.md §5, T_i): the wrench area's interval
/// (wrench::tension_interval: scan and secant refinement, the one used by `analyze` and `sweep`),
/// with the leg constraint (leg_constraints.hpp) active at each end, which the implicit
/// derivative dt/dp = -(dc/dp)/(dc/dt) differentiates. `lo_active` = -1 when the lower end is
/// tension_min itself.
struct Interval {
  bool ok = false;
  double lo = 0.0, hi = 0.0;
  int lo_active = -1, hi_active = -1;
  int pieces = 0;
};

/// Tolerance of the interval ends (N): far below what gamma is reported to, so that the margin
/// the optimiser reports and differentiates is the interval's to rounding.
constexpr double kIntervalTolerance = 1e-12;

/// max_k c_k(t) at tension t (N): <= 0 iff t is feasible; +inf where no attitude exists. `arg`
/// gets the argmax.
double leg_violation(const QuadStaticsModel& q, double t, int* arg) {
  const QuadStaticsStateT<double> s = leg_state(q, t);
  if (!s.attitude_ok) {
    if (arg) *arg = -1;
    return model::kInf;
  }
  double worst = -model::kInf;
  for (int k = 0; k < kLegConstraints; ++k) {
    const double c = leg_constraint(q, s, t, k);
    if (c > worst) {
      worst = c;
      if (arg) *arg = k;
    }
  }
  return worst;
}

/// The leg constraint that ends the interval at `t` (N) on side `dir` (+1 above, -1 below): the
/// largest constraint just beyond the end (1e-7 N relative: well past the end's tolerance, well
/// below the distance at which two constraints' zeros could be told apart in gamma).
int active_beyond(const QuadStaticsModel& q, double t, double dir) {
  int arg = -1;
  leg_violation(q, t + dir * 1e-7 * std::max(1.0, std::abs(t)), &arg);
  return arg;
}

/// T_i of a leg (s = 1) from its statics model q (tensions in N).
Interval tension_interval(const QuadStaticsModel& q) {
  Interval out;
  wrench::Options options;
  options.tension_tolerance = kIntervalTolerance;
  const wrench::TensionInterval ti = wrench::tension_interval(q, options);
  if (ti.pieces == 0) return out;
  out.ok = true;
  out.pieces = ti.pieces;
  out.lo = ti.lo;
  out.hi = ti.hi;
  out.lo_active = ti.lo == q.cable[0].tension_min ? -1 : active_beyond(q, ti.lo, -1.0);
  out.hi_active = ti.hi == q.cable[0].tension_cap ? 9 : active_beyond(q, ti.hi, 1.0);
  return out;
}

const char* limit_name(int active) {
  if (active < 0) return "tension_min";
  switch (leg_limit_kind(active)) {
    case LegLimit::propeller_max:
    case LegLimit::propeller_min:  // model.md section 9: either propeller bound
      return "propeller";
    case LegLimit::winch_torque:
      return "winch_torque";
    case LegLimit::cap:
      return "cap";
  }
  return "?";
}

/// Solves the 3x3 system A y = b by the adjugate (templated for AutoDiff); false if singular.
template <class T>
bool solve3(const M3<T>& A, const V3<T>& b, V3<T>& y) {
  const T det = A.determinant();
  if (!(std::abs(val(det)) >
        1e-12 * std::max(1.0, std::pow(std::abs(val(A(0, 0))) + std::abs(val(A(1, 1))) +
                                           std::abs(val(A(2, 2))),
                                       3.0))))
    return false;
  M3<T> adj;
  adj(0, 0) = A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1);
  adj(0, 1) = A(0, 2) * A(2, 1) - A(0, 1) * A(2, 2);
  adj(0, 2) = A(0, 1) * A(1, 2) - A(0, 2) * A(1, 1);
  adj(1, 0) = A(1, 2) * A(2, 0) - A(1, 0) * A(2, 2);
  adj(1, 1) = A(0, 0) * A(2, 2) - A(0, 2) * A(2, 0);
  adj(1, 2) = A(0, 2) * A(1, 0) - A(0, 0) * A(1, 2);
  adj(2, 0) = A(1, 0) * A(2, 1) - A(1, 1) * A(2, 0);
  adj(2, 1) = A(0, 1) * A(2, 0) - A(0, 0) * A(2, 1);
  adj(2, 2) = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
  y = adj * b / det;
  return true;
}

}  // namespace

// ------------------------------------------------------------------------------------------------

struct DesignModel::Impl {
  DesignSpec spec;
  int nx = 0, m = 0, C = 0, V = 1;
  int pairs = 0, qpairs = 0;
  int rows_per_config = 0;
  int lifted_rows = 0;        // leg rows of the lifted formulation, per configuration
  int lifted_per_config = 0;  // all lifted-problem rows of one configuration
  std::vector<std::string> lifted_names;
  int epi_rows = 0, foot_rows = 0, dist_rows = 0;
  struct BoundRow {
    int bound;
    int element;
    bool upper;
  };
  std::vector<BoundRow> bound_rows;  // per config
  std::vector<std::string> names;
  std::vector<std::pair<int, int>> pair_index;   // cable pairs (a < b)
  std::vector<std::pair<int, int>> qpair_index;  // quadrotor pairs

  struct Config {
    model::System sys;
    std::vector<StaticsShape> shape;
    std::vector<Eigen::MatrixXd> dleg;  // kStaticsParamCount x nx
    Eigen::MatrixXd dpay;               // kPayloadCount x nx
    model::Mat3 Rp = model::Mat3::Identity();
    std::vector<StaticsParams<double>> pd;
    std::vector<StaticsParams<AD>> pa;
    std::vector<QuadStaticsModelT<double>> md;  // leg_model(pd): the statics of each leg
    std::vector<QuadStaticsModelT<AD>> ma;      // leg_model(pa), after seed_parameters
    std::array<double, kPayloadCount> qd{};
    std::array<AD, kPayloadCount> qa{};
    std::vector<Interval> iv;
    Eigen::VectorXd iv_x;  // design at which `iv` was computed (empty: none)
    bool iv_ok = false;
    std::vector<double> tmin_d, tmax_d;
    std::vector<AD> tmin_a, tmax_a;
    std::vector<AD> tlo_a, thi_a;  // lifted tension variables
    std::vector<double> rows_d;
    std::vector<AD> rows_a;
  };
  std::vector<Config> cfg;
  std::vector<int> cable_of_quad;  // s_j = 1: quadrotor j -> its cable

  void set_design(model::System& sys, const Eigen::VectorXd& x, int c) const {
    for (int k = 0; k < nx; ++k)
      spec.variables[static_cast<std::size_t>(k)].set(sys, x[k]);
    const auto& op = spec.operating;
    if (!op.empty() && op[static_cast<std::size_t>(c)].apply)
      op[static_cast<std::size_t>(c)].apply(sys);
  }

  void load(const Eigen::VectorXd& x) {
    for (int c = 0; c < C; ++c) {
      Config& K = cfg[static_cast<std::size_t>(c)];
      set_design(K.sys, x, c);
      K.Rp = K.sys.payload.orientation;
      for (int i = 0; i < m; ++i) {
        wrench::extract_statics_params(K.sys, K.sys.cables[static_cast<std::size_t>(i)].quadrotor,
                                       i, K.pd[i], K.shape[i]);
        K.md[i] = leg_model(K.pd[i], K.shape[i], K.Rp);
      }
      extract_payload(K.sys, K.qd);
    }
  }

  /// Tension intervals of configuration c at the loaded design x; false if any is empty. Ipopt
  /// asks for the rows and their Jacobian at the same x: the last result is reused.
  bool intervals(Config& K, const Eigen::VectorXd& x) {
    if (K.iv_x.size() == x.size() && K.iv_x == x) return K.iv_ok;
    bool ok = true;
    for (int i = 0; i < m; ++i) {
      K.iv[i] = tension_interval(K.md[i]);
      if (!K.iv[i].ok) {
        ok = false;
        K.tmin_d[i] = K.tmax_d[i] = 0.0;
        continue;
      }
      K.tmin_d[i] = K.iv[i].lo;
      K.tmax_d[i] = K.iv[i].hi;
    }
    K.iv_x = x;
    K.iv_ok = ok;
    return ok;
  }

  /// AutoDiff copies of the loaded parameters, seeded with their (constant) derivatives with
  /// respect to the design variables, and the leg statics models built from them.
  void seed_parameters(Config& K) {
    for (int i = 0; i < m; ++i) {
      for (int k = 0; k < kStaticsParamCount; ++k) {
        Der d = Der::Zero();
        const double pv = K.pd[i][k];
        if (std::isfinite(pv)) d.head(nx) = K.dleg[i].row(k).transpose();
        K.pa[i][k] = make_ad(pv, d);
      }
      K.ma[i] = leg_model(K.pa[i], K.shape[i], K.Rp);
    }
    for (int k = 0; k < kPayloadCount; ++k) {
      Der d = Der::Zero();
      d.head(nx) = K.dpay.row(k).transpose();
      K.qa[k] = make_ad(K.qd[k], d);
    }
  }

  /// AutoDiff seeds of the loaded parameters and the implicit derivatives of the tension ends.
  bool seed(Config& K) {
    seed_parameters(K);
    for (int i = 0; i < m; ++i) {
      auto end = [&](double t, int active, AD& out) -> bool {
        if (active < 0) {  // the lower bound tension_min itself
          out = K.pa[i][kTensionMin];
          return true;
        }
        // Implicit function theorem on c*(t, p) = 0: dt/dx = -(dc/dx)/(dc/dt).
        Der dt = Der::Zero();
        dt[nx] = 1.0;
        const AD ta = make_ad(t, dt);
        const QuadStaticsStateT<AD> s = leg_state(K.ma[i], ta);
        if (!s.attitude_ok) return false;
        const AD cst = leg_constraint(K.ma[i], s, ta, active);
        const double ct = cst.derivatives()[nx];
        if (!(std::abs(ct) > 1e-300)) return false;
        Der d = Der::Zero();
        d.head(nx) = -cst.derivatives().head(nx) / ct;
        out = make_ad(t, d);
        return true;
      };
      if (!end(K.tmin_d[i], K.iv[i].lo_active, K.tmin_a[i])) return false;
      if (!end(K.tmax_d[i], K.iv[i].hi_active, K.tmax_a[i])) return false;
    }
    return true;
  }

  /// Every smooth row of one configuration (<= 0 when satisfied), templated: doubles for values,
  /// AutoDiff for values and derivatives. p: leg parameters, legs: their statics models
  /// (leg_model(p)). Optionally fills the report of the configuration.
  template <class T>
  bool rows(const std::vector<StaticsParams<T>>& p, const std::vector<QuadStaticsModelT<T>>& legs,
            const std::array<T, kPayloadCount>& q, const std::vector<T>& tmin,
            const std::vector<T>& tmax, const T& s, T* out, ConfigEvaluation* ev,
            const std::vector<T>* tlo = nullptr, const std::vector<T>* thi = nullptr) const {
    using std::sqrt;
    std::array<V3<T>, 64> v;  // m <= 64 checked at construction
    for (int i = 0; i < m; ++i)
      v[i] = legs[i].cable[0].v;
    // Required wrench w_r = -(m_p g + f_e) (model.md section 5) and its disturbance-box vertices.
    const V3<T> fe(q[kForceExt], q[kForceExt + 1], q[kForceExt + 2]);
    const V3<T> wc = wrench::required_force_t(q[kPayloadMass], q[kPGravity], fe);
    std::array<V3<T>, 8> w;
    for (int k = 0; k < V; ++k) {
      w[k] = wc;
      if (V > 1) {
        for (int a = 0; a < 3; ++a)
          w[k][a] += ((k >> a) & 1 ? 1.0 : -1.0) * q[kDistForce + a];
      }
    }
    int r = 0;
    double gamma = model::kInf;
    int gamma_row = -1;
    for (int pi = 0; pi < pairs; ++pi) {
      const auto [a, b] = pair_index[static_cast<std::size_t>(pi)];
      const V3<T> n0 = v[a].cross(v[b]);
      const T nn2 = n0.dot(n0);
      const bool degenerate = !(val(nn2) > 1e-20);
      const T nn = degenerate ? T(0.0) : T(sqrt(nn2));
      for (int sg = 0; sg < 2; ++sg) {
        const V3<T> N = sg == 0 ? V3<T>(n0) : V3<T>(-n0);
        // Hyperplane shifting: D = sum_l max over the tension box of t_l N.v_l.
        T D = T(0.0);
        for (int l = 0; l < m; ++l) {
          if (l == a || l == b) continue;  // N.v_a = N.v_b = 0 identically
          const T sigma = N.dot(v[l]);
          D += val(sigma) > 0.0 ? T((thi ? (*thi)[l] : tmax[l]) * sigma)
                                : T((tlo ? (*tlo)[l] : tmin[l]) * sigma);
        }
        for (int k = 0; k < V; ++k, ++r) {
          if (degenerate) {
            out[r] = T(0.0);
            continue;
          }
          const T slack = D - N.dot(w[k]);
          out[r] = s * nn - slack;
          const double gj = val(slack) / val(nn);
          if (gj < gamma) {
            gamma = gj;
            gamma_row = pi * 2 + sg;
          }
        }
      }
    }
    if (thi) {
      // Lifted rows: both ends of every tension box must be feasible tensions of their leg
      // (model.md section 4), tlo <= thi, and tlo >= tension_min.
      for (int i = 0; i < m; ++i) {
        for (const std::vector<T>* tv : {tlo, thi}) {
          const QuadStaticsStateT<T> st = leg_state(legs[i], (*tv)[i]);
          if (!st.attitude_ok) return false;
          for (int k = 0; k < kLegConstraints; ++k)
            out[r++] = leg_constraint(legs[i], st, (*tv)[i], k);
        }
      }
      for (int i = 0; i < m; ++i)
        out[r++] = (*tlo)[i] - (*thi)[i];
      for (int i = 0; i < m; ++i)
        out[r++] = legs[i].cable[0].tension_min - (*tlo)[i];
    }
    // Equilibrium tensions (minimum norm, exact for m = 3): V t = w_r, t = V^T (V V^T)^{-1} w_r.
    M3<T> VVt = M3<T>::Zero();
    for (int i = 0; i < m; ++i)
      VVt += v[i] * v[i].transpose();
    V3<T> y;
    const bool full_rank = solve3(VVt, wc, y);
    std::array<V3<T>, 64> rel;  // x_j - x_p of every quadrotor (m, F_0), eq:GM
    std::array<T, 64> teq;
    for (int i = 0; i < m; ++i) {
      teq[i] = full_rank ? T(v[i].dot(y)) : T(0.0);
      const QuadStaticsStateT<T> st = leg_state(legs[i], teq[i]);
      if (!st.attitude_ok) return false;
      rel[i] = p[i][kLength] * v[i] - st.R * st.xI[0];
    }
    const int n = m;  // s_j = 1
    if (foot_rows > 0) {
      const double R2 = spec.constraints.footprint_radius * spec.constraints.footprint_radius;
      for (int j = 0; j < n; ++j, ++r) {
        const int i = cable_of_quad[static_cast<std::size_t>(j)];
        out[r] = rel[i][0] * rel[i][0] + rel[i][1] * rel[i][1] - R2;
      }
    }
    double dmin = model::kInf;
    if (dist_rows > 0 || ev) {
      const double d2 = spec.constraints.min_distance * spec.constraints.min_distance;
      for (int pi = 0; pi < qpairs; ++pi) {
        const auto [ja, jb] = qpair_index[static_cast<std::size_t>(pi)];
        const V3<T> d = rel[cable_of_quad[ja]] - rel[cable_of_quad[jb]];
        const T dd = d.dot(d);
        dmin = std::min(dmin, std::sqrt(val(dd)));
        if (dist_rows > 0) out[r++] = d2 - dd;
      }
    }
    // Reported quantities at this design.
    auto quantity = [&](Quantity qt, int e) -> T {
      switch (qt) {
        case Quantity::tension_min:
          return tmin[e];
        case Quantity::tension_max:
          return tmax[e];
        case Quantity::thrust_max: {
          const int i = cable_of_quad[static_cast<std::size_t>(e)];
          return leg_fz_hi(legs[i], leg_state(legs[i], tmax[i]));
        }
        case Quantity::footprint: {
          const int i = cable_of_quad[static_cast<std::size_t>(e)];
          const T h2 = rel[i][0] * rel[i][0] + rel[i][1] * rel[i][1];
          return val(h2) > 1e-24 ? T(sqrt(h2)) : T(0.0);
        }
      }
      return T(0.0);
    };
    for (const BoundRow& br : bound_rows) {
      const QuantityBound& b = spec.constraints.bounds[static_cast<std::size_t>(br.bound)];
      const T qv = quantity(b.quantity, br.element);
      out[r++] = br.upper ? T(qv - b.upper) : T(b.lower - qv);
    }
    if (ev) {
      ev->capacity_margin = full_rank ? gamma : -model::kInf;
      ev->limiting_facet = gamma_row;
      ev->tension_min.resize(static_cast<std::size_t>(m));
      ev->tension_max.resize(static_cast<std::size_t>(m));
      ev->equilibrium_tension.resize(static_cast<std::size_t>(m));
      ev->thrust_max.resize(static_cast<std::size_t>(n));
      ev->footprint.resize(static_cast<std::size_t>(n));
      for (int i = 0; i < m; ++i) {
        ev->tension_min[i] = val(tmin[i]);
        ev->tension_max[i] = val(tmax[i]);
        ev->equilibrium_tension[i] = val(teq[i]);
      }
      for (int j = 0; j < n; ++j) {
        ev->thrust_max[j] = val(quantity(Quantity::thrust_max, j));
        ev->footprint[j] = val(quantity(Quantity::footprint, j));
      }
      ev->min_distance = dmin;
    }
    return full_rank;
  }
};

DesignModel::DesignModel(DesignSpec spec) : impl_(nullptr) {
  // Owned until the body has validated everything: a throw below must not leak the Impl (the
  // destructor does not run for a constructor that throws; found by LeakSanitizer).
  auto owner = std::make_unique<Impl>();
  Impl& I = *owner;
  I.spec = std::move(spec);
  const model::System& base = I.spec.base;
  I.nx = static_cast<int>(I.spec.variables.size());
  I.m = base.m();
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (I.nx < 1) bad("optimize: at least one design variable is needed");
  if (I.nx > kMaxDesignVariables)
    bad("optimize: at most " + std::to_string(kMaxDesignVariables) + " design variables");
  if (base.payload.type != model::PayloadType::point)
    bad("optimize: the smooth formulation covers a point-mass payload only");
  if (I.m < 3 || I.m > 64) bad("optimize: needs 3 to 64 cables (3-D wrench space)");
  if (base.n() != I.m) bad("optimize: needs one cable per quadrotor (s_j = 1)");
  I.cable_of_quad.assign(static_cast<std::size_t>(base.n()), -1);
  for (int i = 0; i < I.m; ++i) {
    const int j = base.cables[static_cast<std::size_t>(i)].quadrotor;
    if (j < 0 || j >= base.n() || I.cable_of_quad[static_cast<std::size_t>(j)] >= 0)
      bad("optimize: needs one cable per quadrotor (s_j = 1)");
    I.cable_of_quad[static_cast<std::size_t>(j)] = i;
  }
  for (const DesignVariable& v : I.spec.variables) {
    if (!(std::isfinite(v.lower) && std::isfinite(v.upper) && v.lower <= v.upper))
      bad("optimize: variable " + v.path + ": bounds must be finite with lower <= upper");
  }
  I.C = I.spec.operating.empty() ? 1 : static_cast<int>(I.spec.operating.size());
  for (int a = 0; a < I.m; ++a) {
    for (int b = a + 1; b < I.m; ++b)
      I.pair_index.emplace_back(a, b);
  }
  for (int a = 0; a < base.n(); ++a) {
    for (int b = a + 1; b < base.n(); ++b)
      I.qpair_index.emplace_back(a, b);
  }
  I.pairs = static_cast<int>(I.pair_index.size());
  I.qpairs = static_cast<int>(I.qpair_index.size());

  Eigen::VectorXd x0(I.nx);
  for (int k = 0; k < I.nx; ++k)
    x0[k] = I.spec.variables[static_cast<std::size_t>(k)].initial;

  // Per configuration: a System to write into, and the constant derivative of the leg parameters
  // with respect to the design variables (setters are affine in the file value: one unit probe).
  I.cfg.resize(static_cast<std::size_t>(I.C));
  bool any_disturbance = false;
  std::vector<bool> has_effect(static_cast<std::size_t>(I.nx), false);
  for (int c = 0; c < I.C; ++c) {
    Impl::Config& K = I.cfg[static_cast<std::size_t>(c)];
    K.sys = base;
    K.shape.resize(static_cast<std::size_t>(I.m));
    K.pd.resize(static_cast<std::size_t>(I.m));
    K.pa.resize(static_cast<std::size_t>(I.m));
    K.md.resize(static_cast<std::size_t>(I.m));
    K.ma.resize(static_cast<std::size_t>(I.m));
    K.iv.resize(static_cast<std::size_t>(I.m));
    K.tmin_d.resize(static_cast<std::size_t>(I.m));
    K.tmax_d.resize(static_cast<std::size_t>(I.m));
    K.tmin_a.resize(static_cast<std::size_t>(I.m));
    K.tmax_a.resize(static_cast<std::size_t>(I.m));
    K.dleg.assign(static_cast<std::size_t>(I.m), Eigen::MatrixXd::Zero(kStaticsParamCount, I.nx));
    K.dpay = Eigen::MatrixXd::Zero(kPayloadCount, I.nx);
    model::System s0 = base;
    I.set_design(s0, x0, c);
    if (s0.payload.type != model::PayloadType::point || s0.m() != I.m || s0.n() != base.n())
      bad("optimize: an operating configuration changes the system's shape");
    std::vector<StaticsParams<double>> p0(static_cast<std::size_t>(I.m));
    std::array<double, kPayloadCount> q0{};
    StaticsShape sh;
    for (int i = 0; i < I.m; ++i)
      wrench::extract_statics_params(s0, s0.cables[static_cast<std::size_t>(i)].quadrotor, i, p0[i],
                                     K.shape[i]);
    extract_payload(s0, q0);
    if (q0[kDistForce] != 0.0 || q0[kDistForce + 1] != 0.0 || q0[kDistForce + 2] != 0.0)
      any_disturbance = true;
    for (int k = 0; k < I.nx; ++k) {
      Eigen::VectorXd x1 = x0;
      x1[k] += 1.0;
      model::System s1 = base;
      I.set_design(s1, x1, c);
      for (int i = 0; i < I.m; ++i) {
        StaticsParams<double> p1;
        wrench::extract_statics_params(s1, s1.cables[static_cast<std::size_t>(i)].quadrotor, i, p1,
                                       sh);
        for (int e = 0; e < kStaticsParamCount; ++e) {
          const double d =
              (std::isfinite(p1[e]) && std::isfinite(p0[i][e])) ? p1[e] - p0[i][e] : 0.0;
          K.dleg[i](e, k) = d;
          if (d != 0.0) has_effect[k] = true;
        }
      }
      std::array<double, kPayloadCount> q1{};
      extract_payload(s1, q1);
      for (int e = 0; e < kPayloadCount; ++e) {
        K.dpay(e, k) = q1[e] - q0[e];
        if (K.dpay(e, k) != 0.0) has_effect[k] = true;
      }
    }
  }
  for (int k = 0; k < I.nx; ++k) {
    if (!has_effect[static_cast<std::size_t>(k)]) {
      bad("optimize: variable " + I.spec.variables[static_cast<std::size_t>(k)].path +
          " changes nothing the capacity margin depends on (or every operating configuration "
          "overrides it)");
    }
  }
  I.V = any_disturbance ? 8 : 1;

  // Row layout per configuration: epigraph, footprint, distance, bounds.
  I.epi_rows = I.pairs * 2 * I.V;
  I.foot_rows = std::isfinite(I.spec.constraints.footprint_radius) ? base.n() : 0;
  I.dist_rows = I.spec.constraints.min_distance > 0.0 ? I.qpairs : 0;
  for (int b = 0; b < static_cast<int>(I.spec.constraints.bounds.size()); ++b) {
    const QuantityBound& qb = I.spec.constraints.bounds[static_cast<std::size_t>(b)];
    const int count = (qb.quantity == Quantity::tension_min || qb.quantity == Quantity::tension_max)
                          ? I.m
                          : base.n();
    if (qb.index >= count) bad("optimize: bound " + qb.label + ": index out of range");
    for (int e = 0; e < count; ++e) {
      if (qb.index >= 0 && e != qb.index) continue;
      if (std::isfinite(qb.lower)) I.bound_rows.push_back({b, e, false});
      if (std::isfinite(qb.upper)) I.bound_rows.push_back({b, e, true});
    }
  }
  I.rows_per_config =
      I.epi_rows + I.foot_rows + I.dist_rows + static_cast<int>(I.bound_rows.size());
  I.lifted_rows = I.m * 2 * kLegConstraints + 2 * I.m;
  I.lifted_per_config = I.rows_per_config + I.lifted_rows;
  if (I.nx + 1 + 2 * I.m > kDirections) {
    bad("optimize: too many design variables and cables for the lifted formulation (need "
        "variables + 1 + 2 x cables <= 32)");
  }
  for (int c = 0; c < I.C; ++c) {
    Impl::Config& K = I.cfg[static_cast<std::size_t>(c)];
    K.rows_d.resize(static_cast<std::size_t>(I.rows_per_config));
    K.rows_a.resize(static_cast<std::size_t>(I.lifted_per_config));
    K.tlo_a.resize(static_cast<std::size_t>(I.m));
    K.thi_a.resize(static_cast<std::size_t>(I.m));
    const std::string cs = "c" + std::to_string(c) + " ";
    for (const auto& [a, b] : I.pair_index) {
      for (const char* sg : {"+", "-"}) {
        for (int k = 0; k < I.V; ++k) {
          I.names.push_back(cs + "margin facet(" + std::to_string(a) + "," + std::to_string(b) +
                            "," + sg + ") vertex " + std::to_string(k));
        }
      }
    }
    const std::size_t epi_end = I.names.size();
    for (std::size_t r = epi_end - static_cast<std::size_t>(I.epi_rows); r < epi_end; ++r)
      I.lifted_names.push_back(I.names[r]);
    static const char* kLegNames[kLegConstraints] = {"propeller 0 <= f_max", "propeller 1 <= f_max",
                                                     "propeller 2 <= f_max", "propeller 3 <= f_max",
                                                     "propeller 0 >= f_min", "propeller 1 >= f_min",
                                                     "propeller 2 >= f_min", "propeller 3 >= f_min",
                                                     "winch torque",         "tension cap"};
    for (int i = 0; i < I.m; ++i) {
      for (const char* end : {"tension_lo", "tension_hi"}) {
        for (int k = 0; k < kLegConstraints; ++k) {
          I.lifted_names.push_back(cs + "leg cable " + std::to_string(i) + " " + end + ": " +
                                   kLegNames[k]);
        }
      }
    }
    for (int i = 0; i < I.m; ++i)
      I.lifted_names.push_back(cs + "leg cable " + std::to_string(i) + " tension_lo <= tension_hi");
    for (int i = 0; i < I.m; ++i) {
      I.lifted_names.push_back(cs + "leg cable " + std::to_string(i) +
                               " tension_lo >= tension_min");
    }
    const std::size_t side_begin = I.names.size();
    for (int j = 0; j < I.foot_rows; ++j)
      I.names.push_back(cs + "footprint_radius quadrotor " + std::to_string(j));
    if (I.dist_rows > 0) {
      for (const auto& [a, b] : I.qpair_index) {
        I.names.push_back(cs + "min_distance quadrotors " + std::to_string(a) + "," +
                          std::to_string(b));
      }
    }
    for (const auto& br : I.bound_rows) {
      const QuantityBound& qb = I.spec.constraints.bounds[static_cast<std::size_t>(br.bound)];
      I.names.push_back(cs + qb.label + " [" + std::to_string(br.element) + "] " +
                        (br.upper ? "max" : "min"));
    }
    for (std::size_t r = side_begin; r < I.names.size(); ++r)
      I.lifted_names.push_back(I.names[r]);
  }
  impl_ = owner.release();
}

DesignModel::~DesignModel() {
  delete impl_;
}
DesignModel::DesignModel(DesignModel&& o) noexcept : impl_(o.impl_) {
  o.impl_ = nullptr;
}
DesignModel& DesignModel::operator=(DesignModel&& o) noexcept {
  std::swap(impl_, o.impl_);
  return *this;
}
const DesignSpec& DesignModel::spec() const {
  return impl_->spec;
}
int DesignModel::variable_count() const {
  return impl_->nx;
}
int DesignModel::config_count() const {
  return impl_->C;
}
int DesignModel::constraint_count() const {
  return impl_->C * impl_->rows_per_config;
}
const std::vector<std::string>& DesignModel::constraint_names() const {
  return impl_->names;
}

model::System DesignModel::system_at(const Eigen::VectorXd& x, int c) const {
  model::System s = impl_->spec.base;
  impl_->set_design(s, x, c);
  return s;
}

bool DesignModel::evaluate(const Eigen::VectorXd& x, std::vector<ConfigEvaluation>& out) {
  Impl& I = *impl_;
  I.load(x);
  out.assign(static_cast<std::size_t>(I.C), ConfigEvaluation{});
  bool all = true;
  for (int c = 0; c < I.C; ++c) {
    Impl::Config& K = I.cfg[static_cast<std::size_t>(c)];
    ConfigEvaluation& ev = out[static_cast<std::size_t>(c)];
    const bool ok = I.intervals(K, x);
    ev.limit.resize(static_cast<std::size_t>(I.m));
    ev.limit_min.resize(static_cast<std::size_t>(I.m));
    for (int i = 0; i < I.m; ++i) {
      ev.limit[i] = K.iv[i].ok ? limit_name(K.iv[i].hi_active) : "empty";
      ev.limit_min[i] = K.iv[i].ok ? limit_name(K.iv[i].lo_active) : "empty";
    }
    if (!ok) {
      all = false;
      ev.tension_min = K.tmin_d;
      ev.tension_max = K.tmax_d;
      continue;
    }
    ev.feasible = I.rows(K.pd, K.md, K.qd, K.tmin_d, K.tmax_d, 0.0, K.rows_d.data(), &ev);
    // keep limit names (rows() does not touch them)
    if (!ev.feasible) all = false;
  }
  return all;
}

bool DesignModel::constraints(const Eigen::VectorXd& x, double s, Eigen::VectorXd& g,
                              Eigen::MatrixXd* jac) {
  Impl& I = *impl_;
  I.load(x);
  const int R = I.rows_per_config;
  g.resize(Eigen::Index{I.C} * R);
  if (jac) jac->resize(Eigen::Index{I.C} * R, I.nx + 1);
  for (int c = 0; c < I.C; ++c) {
    Impl::Config& K = I.cfg[static_cast<std::size_t>(c)];
    if (!I.intervals(K, x)) return false;
    if (!jac) {
      if (!I.rows(K.pd, K.md, K.qd, K.tmin_d, K.tmax_d, s, K.rows_d.data(), nullptr)) return false;
      for (int r = 0; r < R; ++r)
        g[c * R + r] = K.rows_d[r];
      continue;
    }
    if (!I.seed(K)) return false;
    Der ds = Der::Zero();
    ds[I.nx] = 1.0;
    const AD sa = make_ad(s, ds);
    if (!I.rows(K.pa, K.ma, K.qa, K.tmin_a, K.tmax_a, sa, K.rows_a.data(), nullptr)) return false;
    for (int r = 0; r < R; ++r) {
      g[c * R + r] = K.rows_a[r].value();
      jac->row(c * R + r) = K.rows_a[r].derivatives().head(I.nx + 1).transpose();
    }
  }
  return true;
}

int DesignModel::lifted_constraint_count() const {
  return impl_->C * impl_->lifted_per_config;
}
int DesignModel::tension_variable_count() const {
  return impl_->C * 2 * impl_->m;
}
const std::vector<std::string>& DesignModel::lifted_constraint_names() const {
  return impl_->lifted_names;
}

bool DesignModel::lifted_constraints(const Eigen::VectorXd& x, double s, const Eigen::VectorXd& tau,
                                     Eigen::VectorXd& g, Eigen::MatrixXd* jac) {
  Impl& I = *impl_;
  I.load(x);
  const int R = I.lifted_per_config, m = I.m, nx = I.nx;
  const bool reduced = !I.bound_rows.empty();  // bound rows need the true tension intervals
  g.resize(Eigen::Index{I.C} * R);
  if (jac) jac->setZero(Eigen::Index{I.C} * R, nx + 1 + I.C * 2 * m);
  for (int c = 0; c < I.C; ++c) {
    Impl::Config& K = I.cfg[static_cast<std::size_t>(c)];
    if (reduced) {
      if (!I.intervals(K, x)) return false;
      if (!I.seed(K)) return false;
    } else {
      // Only the parameters' seeds are needed; the reduced tensions are unused placeholders.
      K.iv_x.resize(0);  // the placeholders overwrite the cached intervals
      for (int i = 0; i < m; ++i) {
        K.tmin_d[i] = K.tmax_d[i] = 0.0;
        K.iv[i].lo_active = -1;
        K.iv[i].hi_active = 9;
      }
      I.seed_parameters(K);
      for (int i = 0; i < m; ++i)
        K.tmin_a[i] = K.tmax_a[i] = AD(0.0, Der::Zero());
    }
    for (int i = 0; i < m; ++i) {
      Der dl = Der::Zero(), dh = Der::Zero();
      dl[nx + 1 + i] = 1.0;
      dh[nx + 1 + m + i] = 1.0;
      K.tlo_a[i] = make_ad(tau[c * 2 * m + i], dl);
      K.thi_a[i] = make_ad(tau[c * 2 * m + m + i], dh);
    }
    Der ds = Der::Zero();
    ds[nx] = 1.0;
    const AD sa = make_ad(s, ds);
    if (!I.rows(K.pa, K.ma, K.qa, K.tmin_a, K.tmax_a, sa, K.rows_a.data(), nullptr, &K.tlo_a,
                &K.thi_a))
      return false;
    for (int r = 0; r < R; ++r) {
      const AD& a = K.rows_a[static_cast<std::size_t>(r)];
      g[c * R + r] = a.value();
      if (!jac) continue;
      const Der& d = a.derivatives();
      for (int k = 0; k <= nx; ++k)
        (*jac)(c * R + r, k) = d[k];
      for (int k = 0; k < 2 * m; ++k)
        (*jac)(c * R + r, nx + 1 + c * 2 * m + k) = d[nx + 1 + k];
    }
  }
  return true;
}

// ------------------------------------------------------------------------------------------------

EpigraphProblem::EpigraphProblem(DesignModel& model) : model_(model) {
  const int nx = model.variable_count();
  lo_.resize(nx);
  span_.resize(nx);
  for (int k = 0; k < nx; ++k) {
    const DesignVariable& v = model.spec().variables[static_cast<std::size_t>(k)];
    lo_[k] = v.lower;
    span_[k] = v.upper - v.lower;
  }
}
int EpigraphProblem::n() const {
  return model_.variable_count() + 1 + model_.tension_variable_count();
}
int EpigraphProblem::m() const {
  return model_.lifted_constraint_count();
}
void EpigraphProblem::bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl,
                             Eigen::VectorXd& gu) const {
  const int nx = model_.variable_count();
  xl = Eigen::VectorXd::Zero(n());  // u >= 0, tau >= 0
  xu = Eigen::VectorXd::Constant(n(), model::kInf);
  xu.head(nx).setOnes();
  xl[nx] = -model::kInf;  // s free
  gl = Eigen::VectorXd::Constant(m(), -model::kInf);
  gu = Eigen::VectorXd::Zero(m());
}
void EpigraphProblem::jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const {
  // A row of configuration c depends on the design, s and that configuration's 2m tensions only.
  rows.clear();
  cols.clear();
  const int nx = model_.variable_count(), C = model_.config_count();
  const int R = model_.lifted_constraint_count() / C;
  const int tpc = model_.tension_variable_count() / C;
  for (int c = 0; c < C; ++c) {
    for (int r = 0; r < R; ++r) {
      for (int k = 0; k <= nx; ++k) {
        rows.push_back(c * R + r);
        cols.push_back(k);
      }
      for (int k = 0; k < tpc; ++k) {
        rows.push_back(c * R + r);
        cols.push_back(nx + 1 + c * tpc + k);
      }
    }
  }
}
Eigen::VectorXd EpigraphProblem::design(const Eigen::VectorXd& z) const {
  return lo_ + span_.cwiseProduct(z.head(lo_.size()));
}
Eigen::VectorXd EpigraphProblem::scaled(const Eigen::VectorXd& x, double s,
                                        const Eigen::VectorXd& tau) const {
  Eigen::VectorXd z(n());
  for (int k = 0; k < x.size(); ++k)
    z[k] = span_[k] > 0 ? (x[k] - lo_[k]) / span_[k] : 0.0;
  z[x.size()] = s;
  z.tail(tau.size()) = tau;
  return z;
}
bool EpigraphProblem::eval_f(const Eigen::VectorXd& z, double& f, Eigen::VectorXd* grad) {
  const int nx = model_.variable_count();
  f = -z[nx];  // maximise the margin s
  if (grad) {
    grad->setZero(z.size());
    (*grad)[nx] = -1.0;
  }
  return true;
}
bool EpigraphProblem::eval_g(const Eigen::VectorXd& z, Eigen::VectorXd& g, Eigen::MatrixXd* jac) {
  const int nx = model_.variable_count();
  x_ = design(z);
  tau_ = z.tail(model_.tension_variable_count());
  if (!model_.lifted_constraints(x_, z[nx], tau_, g, jac)) return false;
  if (jac) {  // chain rule through the scaling x = lo + span u
    for (int k = 0; k < nx; ++k)
      jac->col(k) *= span_[k];
  }
  return true;
}

// ------------------------------------------------------------------------------------------------

namespace {

double min_margin(const std::vector<ConfigEvaluation>& ev) {
  double g = model::kInf;
  for (const ConfigEvaluation& e : ev)
    g = std::min(g, e.feasible ? e.capacity_margin : -model::kInf);
  return g;
}

}  // namespace

OptimizeResult optimize(DesignModel& model) {
  const auto t0 = std::chrono::steady_clock::now();
  OptimizeResult res;
  const DesignSpec& spec = model.spec();
  const int nx = model.variable_count();
  const std::vector<std::string>& names = model.constraint_names();
  auto is_margin_row = [&](int r) {
    return names[static_cast<std::size_t>(r)].find(" margin ") != std::string::npos;
  };

  Eigen::VectorXd lower(nx), upper(nx), x_init(nx);
  for (int k = 0; k < nx; ++k) {
    lower[k] = spec.variables[static_cast<std::size_t>(k)].lower;
    upper[k] = spec.variables[static_cast<std::size_t>(k)].upper;
    x_init[k] = std::clamp(spec.variables[static_cast<std::size_t>(k)].initial, lower[k], upper[k]);
  }
  std::vector<ConfigEvaluation> ev;
  Eigen::VectorXd g;
  // Largest violation of the side (non-margin) rows at design x.
  auto violation = [&](const Eigen::VectorXd& x) -> double {
    if (!model.constraints(x, 0.0, g, nullptr)) return model::kInf;
    double worst = 0.0;
    for (int r = 0; r < g.size(); ++r)
      if (!is_margin_row(r)) worst = std::max(worst, g[r]);
    return worst;
  };

  // Global stage: minimise -gamma_min + 1e3 * violation (finite everywhere: 1e6 where T is empty).
  std::vector<std::pair<std::string, Eigen::VectorXd>> starts;
  starts.emplace_back("initial", x_init);
  if (spec.global.algorithm != GlobalAlgorithm::none) {
    auto merit = [&](const Eigen::VectorXd& x) -> double {
      if (!model.evaluate(x, ev)) return 1e6;
      const double gm = min_margin(ev);
      if (!std::isfinite(gm)) return 1e6;
      return -gm + 1e3 * violation(x);
    };
    res.global = global_search(merit, lower, upper, spec.global);
    for (std::size_t k = 0; k < res.global.starts.size(); ++k) {
      const Eigen::VectorXd& xs = res.global.starts[k].x;
      bool dup = false;
      for (const auto& [o, x] : starts)
        if ((x - xs).cwiseAbs().maxCoeff() <= 1e-12) dup = true;
      if (!dup) starts.emplace_back("global #" + std::to_string(k), xs);
    }
  }

  EpigraphProblem problem(model);
  for (const auto& [origin, xs] : starts) {
    StartOutcome so;
    so.origin = origin;
    so.start = xs;
    model.evaluate(xs, ev);
    so.start_margin = min_margin(ev);
    const double s0 = std::isfinite(so.start_margin) ? so.start_margin : 0.0;
    IpoptSettings st = spec.ipopt;
    st.bound_push_small = origin != "initial";
    // Tension variables start at the true intervals of the start design (0 where empty).
    const int m = spec.base.m();
    Eigen::VectorXd tau0 = Eigen::VectorXd::Zero(model.tension_variable_count());
    for (int c = 0; c < model.config_count(); ++c) {
      for (int i = 0; i < m; ++i) {
        const ConfigEvaluation& e = ev[static_cast<std::size_t>(c)];
        if (e.tension_max.size() != static_cast<std::size_t>(m)) continue;
        tau0[c * 2 * m + i] = std::max(0.0, e.tension_min[i]);
        tau0[c * 2 * m + m + i] = std::max(0.0, e.tension_max[i]);
      }
    }
    so.ipopt = solve_ipopt(problem, problem.scaled(xs, s0, tau0), st);
    so.design = problem.design(so.ipopt.x);
    // Record the history in file units: the design and s (the tension variables are left out).
    for (IterationRecord& rec : so.ipopt.history) {
      if (rec.x.size() == problem.n()) {
        const double s = rec.x[nx];
        rec.x = problem.design(rec.x);
        rec.x.conservativeResize(nx + 1);
        rec.x[nx] = s;
      }
    }
    const bool ok = model.evaluate(so.design, ev);
    so.margin = ok ? min_margin(ev) : -model::kInf;
    so.max_violation = violation(so.design);
    so.feasible = ok && std::isfinite(so.margin) && so.max_violation <= 1e-6;
    res.starts.push_back(std::move(so));
  }

  // Best: the feasible outcome with the largest margin; none feasible: the least violation.
  for (int k = 0; k < static_cast<int>(res.starts.size()); ++k) {
    const StartOutcome& s = res.starts[static_cast<std::size_t>(k)];
    if (res.best < 0) {
      res.best = k;
      continue;
    }
    const StartOutcome& b = res.starts[static_cast<std::size_t>(res.best)];
    if (s.feasible != b.feasible) {
      if (s.feasible) res.best = k;
    } else if (s.feasible ? s.margin > b.margin : s.max_violation < b.max_violation) {
      res.best = k;
    }
  }
  const StartOutcome& best = res.starts[static_cast<std::size_t>(res.best)];
  res.design = best.design;
  res.margin = best.margin;
  model.evaluate(res.design, res.configs);
  if (!best.feasible) {
    res.status = "infeasible";
  } else {
    res.status = best.ipopt.converged ? "optimal" : "not_converged";
  }

  // Active constraints at the best design.
  if (model.constraints(res.design, res.margin, g, nullptr)) {
    for (int r = 0; r < g.size(); ++r) {
      if (is_margin_row(r)) {
        // Active facet: its own margin equals the optimum (g_r = s|N| - slack = 0).
        if (g[r] > -1e-6 * std::max(1.0, std::abs(res.margin)))
          res.active.push_back(names[static_cast<std::size_t>(r)]);
      } else if (g[r] > -1e-6) {
        res.active.push_back(names[static_cast<std::size_t>(r)]);
      }
    }
  }
  for (int k = 0; k < nx; ++k) {
    const double span = upper[k] - lower[k];
    const std::string& p = spec.variables[static_cast<std::size_t>(k)].path;
    if (res.design[k] <= lower[k] + 1e-7 * span) {
      res.active.push_back(p + " at lower bound");
    } else if (res.design[k] >= upper[k] - 1e-7 * span) {
      res.active.push_back(p + " at upper bound");
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace vacts::optimize
