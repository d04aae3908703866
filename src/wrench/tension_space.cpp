// Tension space T (model.md section 5): intervals (s_j = 1) and polygons (s_j = 2).
#include "vacts/wrench/tension_space.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace vacts::wrench {

double feasibility(const QuadStaticsModel& q, const double* t, int* argmin) {
  QuadStaticsState st;
  quad_statics(q, t, st);
  double slack[10] = {};
  const int n = constraint_slacks(q, st, slack);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (slack[i] < slack[best]) best = i;
  if (argmin) *argmin = best;
  return slack[best];
}

SingleCableFeasibility::SingleCableFeasibility(const QuadStaticsModel& q)
    : exit_(q.exit),
      v_(q.cable[0].v),
      W_(q.mass * q.g0),
      WxG_(q.mass * q.g0 * q.xG),
      cy_(q.cos_yaw),
      sy_(q.sin_yaw),
      inv2r_(1.0 / (2.0 * q.r)),
      inv4k_(1.0 / (4.0 * q.kappa)),
      f_min_(q.f_min),
      f_max_(q.f_max),
      inv_f_(1.0 / q.f_max),
      rd_(q.drum_radius),
      tau_max_(q.tau_max),
      inv_tau_(q.exit == ExitKind::attach ? 0.0 : 1.0 / q.tau_max),
      a_(q.axial_offset),
      side_rd_(q.side * q.drum_radius),
      Rw_(q.cable[0].Rw),
      xw_(q.cable[0].xw),
      point_(q.cable[0].point) {}

void SingleCableFeasibility::slacks_batch(const double* t, int n, double* out, double* h,
                                          int* arg) const {
  // A full batch runs with a constant trip count (vectorised without remainder loops); a partial
  // one is padded with its last point. Same operations either way, so the values do not depend
  // on how the points are grouped.
  if (n == kBatch) {
    full_batch(t, out, h, arg);
    return;
  }
  double tp[kBatch], hp[kBatch];
  int ap[kBatch];
  for (int i = 0; i < kBatch; ++i)
    tp[i] = t[std::min(i, n - 1)];
  double all[9 * kBatch];
  full_batch(tp, all, hp, ap);
  for (int k = 0; k < count(); ++k) {
    for (int i = 0; i < n; ++i)
      out[k * kBatch + i] = all[k * kBatch + i];
  }
  for (int i = 0; i < n; ++i) {
    h[i] = hp[i];
    arg[i] = ap[i];
  }
}

// The full batch is compiled twice: for the x86-64 baseline (SSE2, 2 doubles per vector) and for
// AVX2 (4), chosen at run time. Neither enables FMA, so both round every operation the same way
// and a table does not depend on the machine that computed it.
#if defined(__GNUC__) && defined(__x86_64__)
[[gnu::target("avx2")]] void SingleCableFeasibility::full_batch_avx2(const double* t, double* out,
                                                                     double* h, int* arg) const {
  kernel<kBatch>(t, out, h, arg);
}

void SingleCableFeasibility::full_batch(const double* t, double* out, double* h, int* arg) const {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    full_batch_avx2(t, out, h, arg);
    return;
  }
  kernel<kBatch>(t, out, h, arg);
}
#else
void SingleCableFeasibility::full_batch(const double* t, double* out, double* h, int* arg) const {
  kernel<kBatch>(t, out, h, arg);
}
#endif

template <int n>
inline void SingleCableFeasibility::kernel(const double* t, double* out, double* h,
                                           int* arg) const {
  // Structure of arrays over the points; each loop is one step of `slacks` of the scalar form
  // (model.md section 4; attitude as attitude_from_thrust_t; tangent exit as section 3). Output
  // slack k of point i at out[k * kBatch + i].
  constexpr int B = kBatch;
  // Members copied to locals: `out` could alias *this as far as the compiler knows, which would
  // force a reload of every constant in every iteration and block vectorisation.
  const double vx = v_.x(), vy = v_.y(), vz = v_.z(), W = W_, cyaw = cy_, syaw = sy_;
  const double gx = WxG_.x(), gy = WxG_.y(), gz = WxG_.z();
  const double inv2r = inv2r_, inv4k = inv4k_, f_min = f_min_, f_max = f_max_, inv_f = inv_f_;
  const double rd = rd_, tau_max = tau_max_, inv_tau = inv_tau_, a = a_, side_rd = side_rd_;
  double fx[B], fy[B], fzc[B], fz[B], ok[B];
  double b1[3][B], b2[3][B], b3[3][B], vb[3][B], mb[3][B], xI[3][B], tau[B];
  for (int i = 0; i < n; ++i) {
    fx[i] = t[i] * vx;
    fy[i] = t[i] * vy;
    fzc[i] = t[i] * vz + W;
    const double n2 = fx[i] * fx[i] + fy[i] * fy[i] + fzc[i] * fzc[i];
    ok[i] = n2 > 1e-24 ? 1.0 : 0.0;
    fz[i] = std::sqrt(n2 > 1e-24 ? n2 : 1.0);
  }
  for (int i = 0; i < n; ++i) {
    // One division and three products (divisions are the slowest vector operation here).
    const double inv_fz = 1.0 / fz[i];
    b3[0][i] = fx[i] * inv_fz;
    b3[1][i] = fy[i] * inv_fz;
    b3[2][i] = fzc[i] * inv_fz;
    // b3 x b1d, b1d = (cos psi, sin psi, 0)
    const double cx = -b3[2][i] * syaw, cy = b3[2][i] * cyaw,
                 cz = b3[0][i] * syaw - b3[1][i] * cyaw;
    const double c2 = cx * cx + cy * cy + cz * cz;
    ok[i] = c2 > 1e-24 ? ok[i] : 0.0;  // a select, not a branch: the loop vectorises
    const double inv_nc = 1.0 / std::sqrt(c2 > 1e-24 ? c2 : 1.0);
    b2[0][i] = cx * inv_nc;
    b2[1][i] = cy * inv_nc;
    b2[2][i] = cz * inv_nc;
  }
  for (int i = 0; i < n; ++i) {
    // b1 = b2 x b3; R^T e3 = (b1_z, b2_z, b3_z); v_b = R^T v.
    b1[0][i] = b2[1][i] * b3[2][i] - b2[2][i] * b3[1][i];
    b1[1][i] = b2[2][i] * b3[0][i] - b2[0][i] * b3[2][i];
    b1[2][i] = b2[0][i] * b3[1][i] - b2[1][i] * b3[0][i];
    vb[0][i] = b1[0][i] * vx + b1[1][i] * vy + b1[2][i] * vz;
    vb[1][i] = b2[0][i] * vx + b2[1][i] * vy + b2[2][i] * vz;
    vb[2][i] = b3[0][i] * vx + b3[1][i] * vy + b3[2][i] * vz;
    const double ex = b1[2][i], ey = b2[2][i], ez = b3[2][i];
    mb[0][i] = gy * ez - gz * ey;
    mb[1][i] = gz * ex - gx * ez;
    mb[2][i] = gx * ey - gy * ex;
  }
  if (exit_ == ExitKind::tangent) {
    const Mat3 Rw = Rw_;
    const Vec3 xw = xw_;
    for (int i = 0; i < n; ++i) {
      // d = -(R_w^T v_b) in F_w; d_perp = (0, d_y, d_z); x_I^w = a x + side r_d (x cross e).
      const double dy = -(Rw(0, 1) * vb[0][i] + Rw(1, 1) * vb[1][i] + Rw(2, 1) * vb[2][i]);
      const double dz = -(Rw(0, 2) * vb[0][i] + Rw(1, 2) * vb[1][i] + Rw(2, 2) * vb[2][i]);
      const double dp2 = dy * dy + dz * dz;
      const bool exits = dp2 > 1e-18;
      const double dp = std::sqrt(exits ? dp2 : 1.0);
      const double k = side_rd / dp;
      // Every operation runs unconditionally and the results are selected: GCC does not
      // if-convert a floating-point operation that only one branch evaluates (it could trap), and
      // the loop would stay scalar. Same values as the branches.
      const double kdz = -k * dz, kdy = k * dy, tau_i = t[i] * rd * dp;
      const double wy = exits ? kdz : 0.0, wz = exits ? kdy : 0.0;
      tau[i] = exits ? tau_i : 0.0;
      for (int r = 0; r < 3; ++r)
        xI[r][i] = xw[r] + (Rw(r, 0) * a + Rw(r, 1) * wy + Rw(r, 2) * wz);
    }
  } else {
    const double per_newton = exit_ == ExitKind::fixed ? rd : 0.0;
    const Vec3 p = point_;
    for (int i = 0; i < n; ++i) {
      tau[i] = t[i] * per_newton;
      for (int r = 0; r < 3; ++r)
        xI[r][i] = p[r];
    }
  }
  const int nc = count();
  for (int i = 0; i < n; ++i) {
    // m_b += t x_I x v_b; f_p = M^{-1}[f_z; m_b] (propeller.hpp); slacks as constraint_slacks.
    const double mx = mb[0][i] + t[i] * (xI[1][i] * vb[2][i] - xI[2][i] * vb[1][i]);
    const double my = mb[1][i] + t[i] * (xI[2][i] * vb[0][i] - xI[0][i] * vb[2][i]);
    const double mz = mb[2][i] + t[i] * (xI[0][i] * vb[1][i] - xI[1][i] * vb[0][i]);
    const double yaw = mz * inv4k, roll = mx * inv2r, pitch = my * inv2r;
    const double q = 0.25 * fz[i];
    const double fp[4] = {q - yaw - pitch, q + yaw + roll, q - yaw + pitch, q + yaw - roll};
    const bool good = ok[i] != 0.0;
    for (int k = 0; k < 4; ++k) {
      const double below = (fp[k] - f_min) * inv_f, above = (f_max - fp[k]) * inv_f;
      out[k * B + i] = good ? below : -1.0;
      out[(4 + k) * B + i] = good ? above : -1.0;
    }
  }
  if (nc == 9) {
    for (int i = 0; i < n; ++i) {
      const double winch = (tau_max - tau[i]) * inv_tau;
      out[8 * B + i] = ok[i] != 0.0 ? winch : -1.0;
    }
  }
  // Minimum over the constraints, first index kept on ties; constraint-major so that it
  // vectorises like the rest.
  double best[B], which[B];
  for (int i = 0; i < n; ++i) {
    best[i] = out[i];
    which[i] = 0.0;
  }
  for (int k = 1; k < nc; ++k) {
    for (int i = 0; i < n; ++i) {
      const double sk = out[k * B + i];
      const bool lower = sk < best[i];
      best[i] = lower ? sk : best[i];
      which[i] = lower ? static_cast<double>(k) : which[i];
    }
  }
  for (int i = 0; i < n; ++i) {
    h[i] = best[i];
    arg[i] = static_cast<int>(which[i]);
  }
}

namespace {

/// The slacks of point i of a kernel's output (constraint-major, kBatch points per constraint).
void copy_point(const double* all, int i, int count, double* out) {
  for (int k = 0; k < count; ++k)
    out[k] = all[k * SingleCableFeasibility::kBatch + i];
}

}  // namespace

double SingleCableFeasibility::slacks(double t, double* out, int& argmin) const {
  double all[9 * kBatch], h;
  kernel<1>(&t, all, &h, &argmin);
  copy_point(all, 0, count(), out);
  return h;
}

void SingleCableFeasibility::slacks2(const double* t, double* out0, double* out1, double& h0,
                                     double& h1, int& arg0, int& arg1) const {
  double all[9 * kBatch], h[2];
  int arg[2];
  kernel<2>(t, all, h, arg);
  copy_point(all, 0, count(), out0);
  copy_point(all, 1, count(), out1);
  h0 = h[0];
  h1 = h[1];
  arg0 = arg[0];
  arg1 = arg[1];
}

double SingleCableFeasibility::operator()(double t, int* argmin) const {
  double s[9];
  int arg = 0;
  const double h = slacks(t, s, arg);
  if (argmin) *argmin = arg;
  return h;
}

double thrust_tension_bound(const QuadStaticsModel& q) {
  const double W = q.mass * q.g0, F = 4.0 * q.f_max, vz = q.cable[0].v.z();
  const double disc = F * F - W * W * (1.0 - vz * vz);
  if (!(disc >= 0.0)) return -model::kInf;
  return -W * vz + std::sqrt(disc);
}

namespace {

/// Safeguarded Illinois iteration on a bracket [a feasible (fa >= 0), b infeasible (fb < 0)] of a
/// scalar function h; returns the feasible end once |b - a| <= tol. Regula falsi alone can keep one
/// end fixed for ever, so (i) the Illinois rule halves the stale end's value, (ii) every step keeps
/// at least tol/2 from both ends (so the far end moves once the root is found), and (iii) a
/// bisection is forced when three steps did not halve the bracket.
template <class H>
double refine_boundary(H&& h, double a, double fa, double b, double fb, double tol, int& evals) {
  int side = 0, since = 0;
  double width_ref = std::abs(b - a);
  for (int iter = 0; iter < 200 && std::abs(b - a) > tol; ++iter) {
    const double lo = std::min(a, b), hi = std::max(a, b);
    double c;
    if (since >= 3) {
      c = 0.5 * (a + b);
      since = 0;
      width_ref = std::abs(b - a);
    } else {
      c = (a * fb - b * fa) / (fb - fa);
      if (!(c > lo && c < hi)) c = 0.5 * (a + b);
    }
    c = std::clamp(c, lo + 0.5 * tol, hi - 0.5 * tol);
    const double fc = h(c);
    ++evals;
    if (fc >= 0.0) {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    } else {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    }
    if (std::abs(b - a) <= 0.5 * width_ref) {
      since = 0;
      width_ref = std::abs(b - a);
    } else {
      ++since;
    }
  }
  return a;
}

}  // namespace

Limit limit_beyond(const QuadStaticsModel& q, const double* t_outside) {
  int arg = 0;
  feasibility(q, t_outside, &arg);
  return is_winch_constraint(arg) ? Limit::winch_torque : Limit::propeller;
}

namespace {

/// A point of the scan with every slack: the refinement needs the slack of the constraint that
/// turns out active at both ends of a bracket.
struct Sample {
  double t = 0.0;
  double h = 0.0;
  int arg = 0;
  double s[9] = {};
};

/// The feasibility boundary between a feasible sample `a` (h >= 0) and an infeasible one `b`
/// (h < 0), to |b - a| <= tol; returns the feasible end, and in b_arg the constraint violated at
/// the infeasible end.
///
/// h = min_k g_k has kinks where the minimising constraint changes, and regula falsi on h itself
/// ends in bisection-like steps (13 evaluations per boundary on the case study). Here secant steps
/// run on the single constraint g_k violated at b, a smooth function, so the root estimate
/// converges superlinearly (the first estimate may come from the caller's interpolation of the
/// scan); once the estimated error is below tol/10, the pair of points a quarter tolerance either
/// side of the estimate, evaluated as one vector, closes the bracket (4 evaluations, 3 of them
/// sequential, per boundary on the case study). Every point is still classified by h: if another
/// constraint j is violated first (g_k(c) >= 0 but h(c) < 0) the bracket shrinks to [a, c] and the
/// iteration continues on g_j. So the returned point is always h-feasible and within tol of an
/// h-infeasible point, the guarantee of refine_boundary. Safeguard: a bisection whenever the secant
/// leaves the bracket or three steps did not halve it.
double refine_active(const SingleCableFeasibility& hc, const Sample& a0, const Sample& b0,
                     double tol, int& evals, int* b_arg,
                     double guess = std::numeric_limits<double>::quiet_NaN()) {
  Sample a = a0;
  double b = b0.t;
  int k = b0.arg, arg_b = b0.arg;
  double x0 = a.t, g0 = a.s[k], x1 = b, g1 = b0.s[k];  // the secant pair, on g_k
  Sample c;
  // Files an evaluated point into the bracket (a feasible, b infeasible) and the secant pair.
  const auto file = [&](const Sample& p) {
    if (p.h >= 0.0) {
      a = p;
    } else if (p.s[k] < 0.0) {
      b = p.t;
      arg_b = p.arg;
    } else {  // another constraint is violated before g_k's root: continue on it, on [a, p]
      b = p.t;
      k = arg_b = p.arg;
      x0 = a.t;
      g0 = a.s[k];
      x1 = p.t;
      g1 = p.s[k];
      return;
    }
    x0 = x1;
    g0 = g1;
    x1 = p.t;
    g1 = p.s[k];
  };
  const auto classify = [&](double x) {
    c.t = x;
    c.h = hc.slacks(x, c.s, c.arg);
    ++evals;
    file(c);
  };
  double width_ref = std::abs(b - a.t);
  int since = 0;
  for (int iter = 0; iter < 200 && std::abs(b - a.t) > tol; ++iter) {
    const double lo = std::min(a.t, b), hi = std::max(a.t, b);
    double x = g1 != g0 ? x1 - g1 * (x1 - x0) / (g1 - g0) : lo - 1.0;
    if (iter == 0 && guess > lo && guess < hi) x = guess;  // the caller's interpolated root
    // Once both points of the secant pair are near the root (from the third step on), the steps
    // shrink superlinearly and |x - x1|^2 / |x1 - x0| estimates the error of x.
    const double step = std::abs(x - x1);
    const bool converged =
        step <= 0.5 * tol || (iter >= 2 && step * step <= 0.1 * tol * std::abs(x1 - x0));
    if (since >= 3 || !(x > lo && x < hi)) {
      since = 0;
      width_ref = hi - lo;
      classify(0.5 * (lo + hi));
    } else if (converged) {
      // Converged: the two points a quarter tolerance either side of the estimate, evaluated
      // together (one vector evaluation), close the bracket to <= 0.5 tol.
      const double dir = b > a.t ? 1.0 : -1.0;  // from the feasible end towards the infeasible
      const double y[2] = {std::clamp(x - dir * 0.25 * tol, lo + 0.125 * tol, hi - 0.125 * tol),
                           std::clamp(x + dir * 0.25 * tol, lo + 0.125 * tol, hi - 0.125 * tol)};
      Sample p[2];
      hc.slacks2(y, p[0].s, p[1].s, p[0].h, p[1].h, p[0].arg, p[1].arg);
      evals += 2;
      p[0].t = y[0];
      p[1].t = y[1];
      // Each point only where it still shrinks the bracket (p[0] may have moved an end past p[1]).
      for (const Sample& pt : p)
        if (pt.t > std::min(a.t, b) && pt.t < std::max(a.t, b)) file(pt);
    } else {
      classify(x);
    }
    if (std::abs(b - a.t) <= 0.5 * width_ref) {
      since = 0;
      width_ref = std::abs(b - a.t);
    } else {
      ++since;
    }
  }
  if (b_arg) *b_arg = arg_b;
  return a.t;
}

}  // namespace

namespace {

/// First estimate of where constraint c crosses zero between samples k-1 and k of a batch: the
/// inverse cubic (Lagrange in g) through samples k-2..k+1 (as many as the batch has, at least 3),
/// when g_c is strictly monotone over them; NaN otherwise. g_c is smooth, so this is ~100 times
/// closer than the secant through the two bracketing samples and saves one of the refinement's
/// sequential evaluations.
double interpolated_root(const double* ts, const double* all, int nb, int k, int c) {
  constexpr int B = SingleCableFeasibility::kBatch;
  const int first = std::max(0, k - 2), last = std::min(nb - 1, k + 1);
  if (k < 1 || last - first < 2) return std::numeric_limits<double>::quiet_NaN();
  const double* g = all + static_cast<std::ptrdiff_t>(c) * B;
  const bool up = g[k] > g[k - 1];
  for (int i = first; i < last; ++i) {
    if (up ? !(g[i + 1] > g[i]) : !(g[i + 1] < g[i]))
      return std::numeric_limits<double>::quiet_NaN();
  }
  double t = 0.0;
  for (int i = first; i <= last; ++i) {
    double w = 1.0;
    for (int j = first; j <= last; ++j)
      if (j != i) w *= (0.0 - g[j]) / (g[i] - g[j]);
    t += w * ts[i];
  }
  return t;
}

}  // namespace

TensionInterval tension_interval(const QuadStaticsModel& q, const Options& options) {
  TensionInterval out;
  const CableStaticsT<double>& c = q.cable[0];
  const double t_thrust = thrust_tension_bound(q);
  const bool capped = c.tension_cap < t_thrust;
  const double lo = c.tension_min, hi = capped ? c.tension_cap : t_thrust;
  if (!(hi >= lo)) return out;  // empty (also when t_thrust is -inf)
  const double tol = options.tension_tolerance > 0 ? options.tension_tolerance : 1e-9;
  const SingleCableFeasibility hc(q);
  const int N = std::max(2, options.scan_points);

  // Scan, tracking the runs of feasible samples; only the longest run is kept, and each run's ends
  // are refined (they decide which run is the longest). The samples are evaluated kBatch at a
  // time (slacks_batch), then walked in order.
  constexpr int B = SingleCableFeasibility::kBatch;
  double best_lo = 0.0, best_hi = -1.0;
  int best_arg = -1;  // constraint violated just beyond best_hi; -1: feasible to the end
  double run_lo = 0.0;
  bool in_run = false;
  Sample last;  // the previous batch's last sample (the left neighbour of this batch's first)
  const double step = (hi - lo) / (N - 1);
  double ts[B], hs[B], all[9 * B];
  int args[B];
  const int nc = hc.count();
  // The two highest local maxima of the sampled h, each with its neighbours (for the search of a
  // piece that falls between samples when none is feasible).
  struct Peak {
    double h = -model::kInf, left = 0.0, right = 0.0;
  };
  Peak peaks[2];
  double win_t[2] = {lo, lo}, win_h[2] = {-model::kInf, -model::kInf};  // samples i-2, i-1
  const auto offer_peak = [&](double left, double h_mid, double right) {
    if (h_mid > peaks[0].h) {
      peaks[1] = peaks[0];
      peaks[0] = {h_mid, left, right};
    } else if (h_mid > peaks[1].h) {
      peaks[1] = {h_mid, left, right};
    }
  };
  const auto close_run = [&](double run_hi, int arg) {
    in_run = false;
    if (run_hi - run_lo > best_hi - best_lo) {
      best_lo = run_lo;
      best_hi = run_hi;
      best_arg = arg;
    }
  };
  for (int i0 = 0; i0 < N; i0 += B) {
    const int nb = std::min(B, N - i0);
    for (int k = 0; k < nb; ++k) {
      const int i = i0 + k;
      ts[k] = (i == N - 1) ? hi : lo + step * i;
    }
    hc.slacks_batch(ts, nb, all, hs, args);
    out.evaluations += nb;
    // Samples with their slacks are made only where a boundary is refined.
    const auto sample = [&](int k) {
      if (k < 0) return last;
      Sample smp;
      smp.t = ts[k];
      smp.h = hs[k];
      smp.arg = args[k];
      copy_point(all, k, nc, smp.s);
      return smp;
    };
    static_assert(B < 32, "one bit per sample of a batch");
    std::uint32_t feasible = 0;  // bit k: sample k has h >= 0 (NaN counts as infeasible)
    for (int k = 0; k < nb; ++k)
      feasible |= static_cast<std::uint32_t>(hs[k] >= 0.0) << k;
    if (feasible == 0 && out.pieces == 0) {
      // Nothing feasible so far: track the local maxima of h, for the search below. (Once a
      // sample is feasible they are never used, so a scan with a feasible sample skips this.)
      for (int k = 0; k < nb; ++k) {
        const int i = i0 + k;
        // Sample i-1 is a local maximum if h(i-1) >= both neighbours (a missing one is -inf).
        if (i >= 1 && win_h[1] >= win_h[0] && win_h[1] >= hs[k])
          offer_peak(i >= 2 ? win_t[0] : win_t[1], win_h[1], ts[k]);
        if (i == N - 1 && hs[k] >= win_h[1]) offer_peak(win_t[1], hs[k], ts[k]);
        win_t[0] = win_t[1];
        win_h[0] = win_h[1];
        win_t[1] = ts[k];
        win_h[1] = hs[k];
      }
    }
    // Walk only the samples where feasibility changes: a run starts at a feasible sample after an
    // infeasible one (refined against it unless it is the first sample of the scan) and ends at
    // an infeasible sample after a feasible one (refined, with the interpolated first estimate).
    const std::uint32_t before = (feasible << 1) | (in_run ? 1u : 0u);
    std::uint32_t change = (feasible ^ before) & ((std::uint32_t{1} << nb) - 1);
    while (change != 0) {
      const int k = __builtin_ctz(change);
      change &= change - 1;
      if ((feasible >> k) & 1u) {
        in_run = true;
        ++out.pieces;
        run_lo = (i0 + k == 0)
                     ? ts[k]
                     : refine_active(hc, sample(k), sample(k - 1), tol, out.evaluations, nullptr);
      } else {
        int arg = -1;
        const double run_hi = refine_active(hc, sample(k - 1), sample(k), tol, out.evaluations,
                                            &arg, interpolated_root(ts, all, nb, k, args[k]));
        close_run(run_hi, arg);
      }
    }
    if (i0 + nb == N && in_run) close_run(ts[nb - 1], -1);  // feasible up to the end of the scan
    if (i0 + B < N) last = sample(nb - 1);
  }
  if (out.pieces == 0) {
    // No sample is feasible, yet a piece narrower than the spacing may lie between two samples
    // (seen with f_min close to f_max: a piece 0.6 N wide in a 10 N range). Search the highest
    // local maxima of the sampled h for a feasible point: h is a minimum of smooth constraints,
    // unimodal between the neighbours of a sampled peak, so a golden-section search converges to
    // its maximum. Stop at the first feasible point (then refine the piece's two ends against the
    // neighbours, infeasible samples), or when the bracket is below 1e-7 of the range: a piece
    // narrower than that (1e-6 N on the case study) is reported missed (docs/wrench.md).
    const double resolution = std::max(tol, 1e-7 * (hi - lo));
    for (const Peak& pk : peaks) {
      if (!(pk.h > -model::kInf) || !(pk.right > pk.left)) continue;
      constexpr double g = 0.6180339887498949;  // (sqrt(5) - 1) / 2
      double a = pk.left, b = pk.right;
      Sample x1, x2, found;
      bool feasible = false;
      const auto eval = [&](Sample& smp, double t) {
        smp.t = t;
        smp.h = hc.slacks(t, smp.s, smp.arg);
        ++out.evaluations;
        if (smp.h >= 0.0 && !feasible) {
          feasible = true;
          found = smp;
        }
      };
      eval(x1, b - g * (b - a));
      eval(x2, a + g * (b - a));
      while (!feasible && b - a > resolution) {
        if (x1.h >= x2.h) {
          b = x2.t;
          x2 = x1;
          eval(x1, b - g * (b - a));
        } else {
          a = x1.t;
          x1 = x2;
          eval(x2, a + g * (b - a));
        }
      }
      if (!feasible) continue;
      Sample left, right;
      left.t = pk.left;
      left.h = hc.slacks(left.t, left.s, left.arg);
      right.t = pk.right;
      right.h = hc.slacks(right.t, right.s, right.arg);
      out.evaluations += 2;
      // The neighbours are samples, infeasible; except at the ends of the range, where the peak's
      // own sample (also infeasible) is its neighbour.
      int arg = -1;
      out.lo = refine_active(hc, found, left, tol, out.evaluations, nullptr);
      out.hi = refine_active(hc, found, right, tol, out.evaluations, &arg);
      out.pieces = 1;
      out.limit = is_winch_constraint(arg) ? Limit::winch_torque : Limit::propeller;
      return out;
    }
    return out;
  }
  out.lo = best_lo;
  out.hi = best_hi;
  if (best_arg < 0) {
    // Feasible up to the end of the scan: the cable rating, or the total thrust with every
    // propeller at f_max (m_b = 0).
    out.limit = capped ? Limit::cap : Limit::propeller;
  } else {
    out.limit = is_winch_constraint(best_arg) ? Limit::winch_torque : Limit::propeller;
  }
  return out;
}

void convex_hull_2d(std::vector<Vec2>& pts, std::vector<Vec2>& hull) {
  hull.clear();
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  const size_t n = pts.size();
  if (n < 3) {
    hull = pts;
    return;
  }
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  hull.resize(2 * n);
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0)
      --k;
    hull[k++] = pts[i];
  }
  for (size_t i = n - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0)
      --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
}

TensionPolygon tension_polygon(const QuadStaticsModel& q, const Options& options,
                               std::vector<Vec2>& poly, PolygonScratch& scratch) {
  TensionPolygon out;
  poly.clear();
  const double W = q.mass * q.g0, F = 4.0 * q.f_max;
  const CableStaticsT<double>& ca = q.cable[0];
  const CableStaticsT<double>& cb = q.cable[1];
  // Box containing T: |t_a v_a + t_b v_b| <= F + W (total thrust). With c = v_a . v_b, the
  // quadratic form is >= t_a^2 for c >= 0 (t_b >= 0) and >= (1 - c^2) t_a^2 otherwise.
  const double cab = ca.v.dot(cb.v);
  const double reach = (F + W) / (cab >= 0 ? 1.0 : std::sqrt(std::max(1.0 - cab * cab, 1e-12)));
  const Vec2 lo(ca.tension_min, cb.tension_min);
  const Vec2 hi(std::min(ca.tension_cap, reach), std::min(cb.tension_cap, reach));
  if (!(hi.x() >= lo.x() && hi.y() >= lo.y())) return out;
  const double tol = options.tension_tolerance > 0 ? options.tension_tolerance : 1e-9;
  // h2 adds the tension bounds (scaled by F, like the propeller slacks scaled by f_max) to the
  // statics constraints, so that its maximum on the grid is an interior point.
  auto h2 = [&](const Vec2& t) {
    double v = feasibility(q, t.data());
    v = std::min(v, (t.x() - lo.x()) / F);
    v = std::min(v, (t.y() - lo.y()) / F);
    if (std::isfinite(ca.tension_cap)) v = std::min(v, (ca.tension_cap - t.x()) / F);
    if (std::isfinite(cb.tension_cap)) v = std::min(v, (cb.tension_cap - t.y()) / F);
    return v;
  };
  // Interior point: the best of a 9 x 9 grid of the box, then a compass search around it (step
  // halved when no neighbour improves) to the most interior point within 1/128 of the box.
  constexpr int G = 9;
  Vec2 p0 = lo;
  double best = -model::kInf;
  for (int i = 0; i < G; ++i) {
    for (int k = 0; k < G; ++k) {
      const Vec2 t(lo.x() + (hi.x() - lo.x()) * i / (G - 1),
                   lo.y() + (hi.y() - lo.y()) * k / (G - 1));
      const double v = h2(t);
      ++out.evaluations;
      if (v > best) {
        best = v;
        p0 = t;
      }
    }
  }
  if (!(best >= 0.0)) return out;
  {
    Vec2 step = (hi - lo) / (2.0 * (G - 1));
    const Vec2 stop = (hi - lo) / 128.0;
    while (step.x() > stop.x() || step.y() > stop.y()) {
      bool moved = false;
      const Vec2 dirs[4] = {{step.x(), 0}, {-step.x(), 0}, {0, step.y()}, {0, -step.y()}};
      for (const Vec2& dv : dirs) {
        const Vec2 t = (p0 + dv).cwiseMax(lo).cwiseMin(hi);
        const double v = h2(t);
        ++out.evaluations;
        if (v > best) {
          best = v;
          p0 = t;
          moved = true;
        }
      }
      if (!moved) step *= 0.5;
    }
  }
  const int K = std::max(8, options.polygon_rays);
  scratch.points.clear();
  scratch.points.reserve(static_cast<size_t>(K));
  constexpr int marching = 16;
  double r_prev = -1.0;  // boundary distance of the previous ray (m); < 0: none yet
  for (int r = 0; r < K; ++r) {
    const double ang = 2.0 * M_PI * r / K;
    const Vec2 dir(std::cos(ang), std::sin(ang));
    double smax = model::kInf;
    for (int a = 0; a < 2; ++a) {
      if (dir[a] > 1e-15) smax = std::min(smax, (hi[a] - p0[a]) / dir[a]);
      if (dir[a] < -1e-15) smax = std::min(smax, (lo[a] - p0[a]) / dir[a]);
    }
    smax = std::max(0.0, smax);
    auto hs = [&](double s) { return h2(p0 + s * dir); };
    double s_hit = smax;
    bool done = false;
    if (r_prev > 0.0) {
      // Neighbouring rays end at similar distances: feasible at 0.5 and 0.9 of the previous
      // distance and infeasible at 1.1 of it brackets the boundary tightly (about 6 refinement
      // steps instead of a 16-point march); otherwise the march below decides.
      const double s1 = std::min(0.5 * r_prev, smax), s2 = std::min(0.9 * r_prev, smax);
      const double s3 = std::min(1.1 * r_prev, smax);
      const double h1 = hs(s1), hv2 = hs(s2), h3 = hs(s3);
      out.evaluations += 3;
      if (h1 >= 0.0 && hv2 >= 0.0) {
        if (h3 < 0.0) {
          s_hit = refine_boundary(hs, s2, hv2, s3, h3, tol, out.evaluations);
          done = true;
        } else if (s3 >= smax) {
          s_hit = smax;
          done = true;
        }
      }
    }
    if (!done) {
      double s_prev = 0.0, h_prev = best;
      for (int i = 1; i <= marching; ++i) {
        const double s = (i == marching) ? smax : smax * i / marching;
        const double v = hs(s);
        ++out.evaluations;
        if (v < 0.0) {
          s_hit = refine_boundary(hs, s_prev, h_prev, s, v, tol, out.evaluations);
          break;
        }
        s_prev = s;
        h_prev = v;
      }
    }
    r_prev = s_hit;
    scratch.points.push_back(p0 + s_hit * dir);
  }
  convex_hull_2d(scratch.points, poly);
  out.empty = poly.empty();
  return out;
}

}  // namespace vacts::wrench
