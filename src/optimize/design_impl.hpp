#pragma once
// Private to src/optimize: the design model's implementation (DesignModel::Impl) shared by
// design.cpp (construction, evaluation, constraint rows), epigraph.cpp (the Ipopt problem) and
// pipeline.cpp (global stage, local solves, best design). docs/optimize.md describes the
// formulation; docs/model.md §12a its conventions.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "vacts/optimize/design.hpp"
#include "vacts/optimize/leg_constraints.hpp"
#include "vacts/wrench/margin_kernel.hpp"
#include "vacts/wrench/tension_space.hpp"
#include "vacts/wrench/zonotope.hpp"

namespace vacts::optimize {

namespace design_detail {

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

inline AD make_ad(double v, const Der& d) {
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
inline double leg_violation(const QuadStaticsModel& q, double t, int* arg) {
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
inline int active_beyond(const QuadStaticsModel& q, double t, double dir) {
  int arg = -1;
  leg_violation(q, t + dir * 1e-7 * std::max(1.0, std::abs(t)), &arg);
  return arg;
}

/// T_i of a leg (s = 1) from its statics model q (tensions in N).
inline Interval tension_interval(const QuadStaticsModel& q) {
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

inline const char* limit_name(int active) {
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

/// Gaussian elimination with partial pivoting (on the values) of the N x N system A y = b,
/// templated for AutoDiff; returns false when a pivot is below 1e-12 of the largest entry.
/// `det` receives det(A).
template <class T, int N>
bool solve_pivot(Eigen::Matrix<T, N, N> A, Eigen::Matrix<T, N, 1> b, Eigen::Matrix<T, N, 1>& y,
                 T& det) {
  double scale = 0.0;
  for (int r = 0; r < N; ++r) {
    for (int c = 0; c < N; ++c)
      scale = std::max(scale, std::abs(val(A(r, c))));
  }
  det = T(1.0);
  for (int k = 0; k < N; ++k) {
    int piv = k;
    for (int r = k + 1; r < N; ++r)
      if (std::abs(val(A(r, k))) > std::abs(val(A(piv, k)))) piv = r;
    if (!(std::abs(val(A(piv, k))) > 1e-12 * scale)) {
      det = T(0.0);
      return false;
    }
    if (piv != k) {
      A.row(k).swap(A.row(piv));
      std::swap(b[k], b[piv]);
      det = -det;
    }
    det *= A(k, k);
    for (int r = k + 1; r < N; ++r) {
      const T f = A(r, k) / A(k, k);
      for (int c = k; c < N; ++c)
        A(r, c) -= f * A(k, c);
      b[r] -= f * b[k];
    }
  }
  for (int k = N - 1; k >= 0; --k) {
    T acc = b[k];
    for (int c = k + 1; c < N; ++c)
      acc -= A(k, c) * y[c];
    y[k] = acc / A(k, k);
  }
  return true;
}

}  // namespace design_detail

using namespace design_detail;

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
  std::vector<std::pair<int, int>> pair_index;   // cable pairs (a < b), 3-D facets
  int d = 3;                                     // wrench dimension: 3 point mass, 6 rigid
  std::vector<std::array<int, 5>> subset_index;  // 5-subsets of cables, 6-D facets
  int facets = 0;                                // pairs (3-D) or 5-subsets (6-D)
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
    // Rigid payload (d = 6), constants of the design: R_p x_B,i (m, F_0), R_p x_C (m, F_0), the
    // external moment m_e (N m, F_0) and the moment scale L (m) of docs/model.md §5.
    std::vector<model::Vec3> xB;
    model::Vec3 xC = model::Vec3::Zero(), me = model::Vec3::Zero();
    double L = 1.0;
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
      if (d == 6) {
        K.xB.resize(static_cast<std::size_t>(m));
        for (int i = 0; i < m; ++i) {
          const int a = K.sys.cables[static_cast<std::size_t>(i)].attachment;
          K.xB[static_cast<std::size_t>(i)] =
              K.Rp * K.sys.payload.attachments[static_cast<std::size_t>(a)];
        }
        K.xC = K.Rp * K.sys.payload.com;
        K.me = K.sys.required.external_moment;
        K.L = K.sys.required.moment_scale;
      }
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

  /// The epigraph rows s |N| - (offset - N . w_k) of every facet (both orientations) and
  /// required-wrench vertex w_k (docs/model.md §12a), by the wrench area's kernels: the facet
  /// normal N of each generator pair (3-D, wrench::pair_normal_t) or 5-subset (6-D,
  /// wrench::subset_normal_t), unnormalised so that the rows stay smooth where |N| -> 0, its
  /// offset by hyperplane shifting over the tension box [lo, hi] (wrench::segment_zonotope_t,
  /// wrench::facet_support_t) and the margin at w_k (wrench::vertex_margin_t). `gamma` receives
  /// the smallest margin (offset - N . w_k)/|N| (N) and `gamma_row` its facet row. g: the m
  /// generators (3-D: the cable directions v_l); lo, hi: tensions (N).
  template <int D, class T>
  void margin_rows(const Eigen::Matrix<T, D, 1>* g, const T* lo, const T* hi,
                   const Eigen::Matrix<T, D, 1>* w, const T& s, T* out, int& r, double& gamma,
                   int& gamma_row) const {
    using std::sqrt;
    using VD = Eigen::Matrix<T, D, 1>;
    std::array<VD, 64> unit;
    std::array<T, 64> half, weight;
    VD c;
    wrench::segment_zonotope_t(g, lo, hi, m, c, half.data());
    for (int l = 0; l < m; ++l) {
      unit[l].setZero();
      wrench::unit_generator_t<D>(g[l], half[l], unit[l], weight[l]);
    }
    for (int fi = 0; fi < facets; ++fi) {
      VD n0;
      if constexpr (D == 3) {
        const auto [a, b] = pair_index[static_cast<std::size_t>(fi)];
        n0 = wrench::pair_normal_t(g[a], g[b]);
      } else {
        const std::array<int, 5>& S = subset_index[static_cast<std::size_t>(fi)];
        Eigen::Matrix<T, 6, 5> G;
        for (int k = 0; k < 5; ++k)
          G.col(k) = g[S[static_cast<std::size_t>(k)]];
        n0 = wrench::subset_normal_t(G);
      }
      const T nn2 = n0.dot(n0);
      const bool degenerate = !(val(nn2) > 1e-20);
      const T nn = degenerate ? T(0.0) : T(sqrt(nn2));
      // Generators in the plane (the subset itself) add nothing: the kernel's tolerance on
      // |N . u_l| is kRankTol |N|, the double path's kRankTol on a unit normal.
      int plane = 0;
      const T support = degenerate ? T(0.0)
                                   : wrench::facet_support_t<D>(n0, unit.data(), weight.data(), m,
                                                                wrench::kRankTol * val(nn),
                                                                static_cast<T*>(nullptr), plane);
      const T nc = n0.dot(c);
      for (int sg = 0; sg < 2; ++sg) {
        const VD N = sg == 0 ? VD(n0) : VD(-n0);
        const T offset = (sg == 0 ? nc : T(-nc)) + support;
        for (int k = 0; k < V; ++k, ++r) {
          if (degenerate) {
            out[r] = T(0.0);
            continue;
          }
          const T slack = wrench::vertex_margin_t(N, offset, w[k]);
          out[r] = s * nn - slack;
          const double gj = val(slack) / val(nn);
          if (gj < gamma) {
            gamma = gj;
            gamma_row = fi * 2 + sg;
          }
        }
      }
    }
  }

  /// Every smooth row of one configuration (<= 0 when satisfied), templated: doubles for values,
  /// AutoDiff for values and derivatives. p: leg parameters, legs: their statics models
  /// (leg_model(p)). Optionally fills the report of the configuration.
  template <class T>
  bool rows(const Config& K, const std::vector<StaticsParams<T>>& p,
            const std::vector<QuadStaticsModelT<T>>& legs, const std::array<T, kPayloadCount>& q,
            const std::vector<T>& tmin, const std::vector<T>& tmax, const T& s, T* out,
            ConfigEvaluation* ev, const std::vector<T>* tlo = nullptr,
            const std::vector<T>* thi = nullptr) const {
    using std::sqrt;
    std::array<V3<T>, 64> v;  // m <= 64 checked at construction
    for (int i = 0; i < m; ++i)
      v[i] = legs[i].cable[0].v;
    // Required wrench (docs/model.md §5, wrench::required_wrench_t) and the vertices of its
    // disturbance box (force components only: a moment box is refused at construction).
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
    // The tension box of the zonotope: the interval ends, or the lifted tension variables.
    std::array<T, 64> lo, hi;
    for (int l = 0; l < m; ++l) {
      lo[l] = tlo ? (*tlo)[l] : tmin[l];
      hi[l] = thi ? (*thi)[l] : tmax[l];
    }
    int r = 0;
    double gamma = model::kInf;
    int gamma_row = -1;
    using V6 = wrench::Vec6T<T>;
    std::array<V6, 64> g;  // 6-D generators [v_l; (R_p x_B,l x v_l)/L] (d = 6 only)
    V6 wr = V6::Zero();    // 6-D required wrench
    if (d == 3) {
      margin_rows<3, T>(v.data(), lo.data(), hi.data(), w.data(), s, out, r, gamma, gamma_row);
    } else {
      const T L = T(K.L);
      for (int i = 0; i < m; ++i) {
        g[i] = wrench::wrench_generator_t(
            6, v[i], V3<T>(K.xB[static_cast<std::size_t>(i)].template cast<T>()), L);
      }
      wr = wrench::required_wrench_t(q[kPayloadMass], q[kPGravity], fe,
                                     V3<T>(K.xC.template cast<T>()), V3<T>(K.me.template cast<T>()),
                                     L);
      std::array<V6, 8> w6;
      for (int k = 0; k < V; ++k) {
        w6[k].template head<3>() = w[k];
        w6[k].template tail<3>() = wr.template tail<3>();
      }
      margin_rows<6, T>(g.data(), lo.data(), hi.data(), w6.data(), s, out, r, gamma, gamma_row);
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
    // Equilibrium tensions (minimum norm, exact for m = d): W t = w_r, t = W^T (W W^T)^{-1} w_r.
    std::array<V3<T>, 64> rel;  // x_j - x_p of every quadrotor (m, F_0), eq:GM
    std::array<T, 64> teq;
    bool full_rank = false;
    if (d == 3) {
      M3<T> VVt = M3<T>::Zero();
      for (int i = 0; i < m; ++i)
        VVt += v[i] * v[i].transpose();
      V3<T> y;
      full_rank = solve3(VVt, wc, y);
      for (int i = 0; i < m; ++i)
        teq[i] = full_rank ? T(v[i].dot(y)) : T(0.0);
    } else {
      Eigen::Matrix<T, 6, 6> WWt = Eigen::Matrix<T, 6, 6>::Zero();
      for (int i = 0; i < m; ++i)
        WWt += g[i] * g[i].transpose();
      V6 y;
      T det;
      full_rank = solve_pivot<T, 6>(WWt, wr, y, det);
      for (int i = 0; i < m; ++i)
        teq[i] = full_rank ? T(g[i].dot(y)) : T(0.0);
    }
    for (int i = 0; i < m; ++i) {
      const QuadStaticsStateT<T> st = leg_state(legs[i], teq[i]);
      if (!st.attitude_ok) return false;
      const V3<T> xb =
          d == 6 ? V3<T>(K.xB[static_cast<std::size_t>(i)].template cast<T>()) : V3<T>::Zero();
      rel[i] = model::quadrotor_offset_t(xb, p[i][kLength], v[i], st.R, st.xI[0]);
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

}  // namespace vacts::optimize
