// The tension kernel (docs/model.md §4-§5): the slacks of one cable's leg constraints at a
// tension, scalar and vectorised over batches of tensions.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "vacts/wrench/tension_bracketing.hpp"
#include "vacts/wrench/tension_space.hpp"

namespace vacts::wrench {

using detail::copy_point;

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

[[gnu::target("avx512f,avx512dq,avx512vl,prefer-vector-width=512")]] void
SingleCableFeasibility::full_batch_avx512(const double* t, double* out, double* h, int* arg) const {
  kernel<kBatch>(t, out, h, arg);
}

void SingleCableFeasibility::full_batch(const double* t, double* out, double* h, int* arg) const {
  static const bool avx512 = __builtin_cpu_supports("avx512f") &&
                             __builtin_cpu_supports("avx512dq") &&
                             __builtin_cpu_supports("avx512vl");
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx512) {
    full_batch_avx512(t, out, h, arg);
    return;
  }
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

namespace {

/// 4 doubles as one GCC vector (slack_kernel's minimum): one AVX2 register, one AVX-512VL
/// register, two SSE2 ones. 8 doubles would fill an AVX-512 register, but GCC lowers them
/// element by element on AVX2 (callgrind: twice the kernel's instructions there); the minimum is
/// a small part of the kernel, whose loops the AVX-512 variant vectorises 8 wide anyway.
typedef double Lanes4 __attribute__((vector_size(32)));  // NOLINT(modernize-use-using)

/// A constant of the kernel: the same value for every point (one configuration), or one per point
/// (FeasibilityLanes: several configurations evaluated together).
inline double at(double v, int) {
  return v;
}
inline double at(const double (&v)[FeasibilityLanes::kPoints], int i) {
  return v[i];
}
inline void put(double& dst, int, double v) {
  dst = v;
}
inline void put(double (&dst)[FeasibilityLanes::kPoints], int i, double v) {
  dst[i] = v;
}

}  // namespace

/// The slacks of points t[0..n) (model.md section 4; attitude as attitude_from_thrust_t; tangent
/// exit as section 3), one step of the scalar form per loop over the points (structure of arrays).
/// Output slack k of point i at out[k * kBatch + i]. `K` holds the constants, per configuration or
/// per point: the operations and their order are the same either way, hence the same bits.
template <int n, class K>
[[gnu::always_inline]] inline void slack_kernel(const K& c, ExitKind exit, int nc, const double* t,
                                                double* out, double* h, int* arg) {
  constexpr int B = SingleCableFeasibility::kBatch;
  double fx[B], fy[B], fzc[B], fz[B], ok[B];
  double b1[3][B], b2[3][B], b3[3][B], vb[3][B], mb[3][B], xI[3][B], tau[B];
  for (int i = 0; i < n; ++i) {
    const double vx = at(c.vx, i), vy = at(c.vy, i), vz = at(c.vz, i);
    fx[i] = t[i] * vx;
    fy[i] = t[i] * vy;
    fzc[i] = t[i] * vz + at(c.W, i);
    const double n2 = fx[i] * fx[i] + fy[i] * fy[i] + fzc[i] * fzc[i];
    ok[i] = n2 > 1e-24 ? 1.0 : 0.0;
    fz[i] = std::sqrt(n2 > 1e-24 ? n2 : 1.0);
  }
  for (int i = 0; i < n; ++i) {
    const double cyaw = at(c.cyaw, i), syaw = at(c.syaw, i);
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
    const double vx = at(c.vx, i), vy = at(c.vy, i), vz = at(c.vz, i);
    const double gx = at(c.gx, i), gy = at(c.gy, i), gz = at(c.gz, i);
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
  if (exit == ExitKind::tangent) {
    for (int i = 0; i < n; ++i) {
      const auto Rw = [&](int r, int col) { return at(c.Rw[3 * r + col], i); };
      // d = -(R_w^T v_b) in F_w; d_perp = (0, d_y, d_z); x_I^w = a x + side r_d (x cross e).
      const double dy = -(Rw(0, 1) * vb[0][i] + Rw(1, 1) * vb[1][i] + Rw(2, 1) * vb[2][i]);
      const double dz = -(Rw(0, 2) * vb[0][i] + Rw(1, 2) * vb[1][i] + Rw(2, 2) * vb[2][i]);
      const double dp2 = dy * dy + dz * dz;
      const bool exits = dp2 > 1e-18;
      const double dp = std::sqrt(exits ? dp2 : 1.0);
      const double k = at(c.side_rd, i) / dp;
      // Every operation runs unconditionally and the results are selected: GCC does not
      // if-convert a floating-point operation that only one branch evaluates (it could trap), and
      // the loop would stay scalar. Same values as the branches.
      const double kdz = -k * dz, kdy = k * dy, tau_i = t[i] * at(c.rd, i) * dp;
      const double wy = exits ? kdz : 0.0, wz = exits ? kdy : 0.0;
      tau[i] = exits ? tau_i : 0.0;
      const double a = at(c.a, i);
      for (int r = 0; r < 3; ++r)
        xI[r][i] = at(c.xw[r], i) + (Rw(r, 0) * a + Rw(r, 1) * wy + Rw(r, 2) * wz);
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const double per_newton = exit == ExitKind::fixed ? at(c.rd, i) : 0.0;
      tau[i] = t[i] * per_newton;
      for (int r = 0; r < 3; ++r)
        xI[r][i] = at(c.p[r], i);
    }
  }
  for (int i = 0; i < n; ++i) {
    const double inv4k = at(c.inv4k, i), inv2r = at(c.inv2r, i);
    const double f_min = at(c.f_min, i), f_max = at(c.f_max, i), inv_f = at(c.inv_f, i);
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
      const double winch = (at(c.tau_max, i) - tau[i]) * at(c.inv_tau, i);
      out[8 * B + i] = ok[i] != 0.0 ? winch : -1.0;
    }
  }
  // Minimum over the constraints, first index kept on ties (a strict <, as the scalar form), in
  // GCC vectors of 4 doubles, the groups of 4 points of a batch side by side. Written as two
  // loops over constraints and points, GCC unrolled the points' loop completely and left the
  // constraints' loop scalar: 512 compares and selects per batch of 16, half of the scan
  // kernel's instructions (callgrind).
  if constexpr (n % 4 == 0) {
    constexpr std::ptrdiff_t G = n / 4;
    Lanes4 best[G], which[G], kv = {};
    for (std::ptrdiff_t g = 0; g < G; ++g) {
      std::memcpy(&best[g], out + 4 * g, sizeof(Lanes4));
      which[g] = Lanes4{};
    }
    for (int k = 1; k < nc; ++k) {
      kv += 1.0;  // k, exactly (a small integer)
      for (std::ptrdiff_t g = 0; g < G; ++g) {
        Lanes4 sk;
        std::memcpy(&sk, out + static_cast<std::ptrdiff_t>(k) * B + 4 * g, sizeof sk);
        const auto lower = sk < best[g];
        best[g] = lower ? sk : best[g];
        which[g] = lower ? kv : which[g];
      }
    }
    for (std::ptrdiff_t g = 0; g < G; ++g) {
      std::memcpy(h + 4 * g, &best[g], sizeof(Lanes4));
      for (std::ptrdiff_t i = 0; i < 4; ++i)
        arg[4 * g + i] = static_cast<int>(which[g][i]);
    }
  } else {  // one or two points (slacks, slacks2): the same comparisons, one by one
    for (int i = 0; i < n; ++i) {
      double best = out[i];
      int which = 0;
      for (int k = 1; k < nc; ++k) {
        const double sk = out[k * B + i];
        if (sk < best) {
          best = sk;
          which = k;
        }
      }
      h[i] = best;
      arg[i] = which;
    }
  }
}

template <int n>
inline void SingleCableFeasibility::kernel(const double* t, double* out, double* h,
                                           int* arg) const {
  // Members copied to a local: `out` could alias *this as far as the compiler knows, which would
  // force a reload of every constant in every iteration and block vectorisation.
  detail::KernelConstants<double> c;
  constants(c, 0);
  slack_kernel<n>(c, exit_, count(), t, out, h, arg);
}

template <class V>
inline void SingleCableFeasibility::constants(detail::KernelConstants<V>& c, int i) const {
  put(c.vx, i, v_.x());
  put(c.vy, i, v_.y());
  put(c.vz, i, v_.z());
  put(c.W, i, W_);
  put(c.cyaw, i, cy_);
  put(c.syaw, i, sy_);
  put(c.gx, i, WxG_.x());
  put(c.gy, i, WxG_.y());
  put(c.gz, i, WxG_.z());
  put(c.inv2r, i, inv2r_);
  put(c.inv4k, i, inv4k_);
  put(c.f_min, i, f_min_);
  put(c.f_max, i, f_max_);
  put(c.inv_f, i, inv_f_);
  put(c.rd, i, rd_);
  put(c.tau_max, i, tau_max_);
  put(c.inv_tau, i, inv_tau_);
  put(c.a, i, a_);
  put(c.side_rd, i, side_rd_);
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col)
      put(c.Rw[3 * r + col], i, Rw_(r, col));
    put(c.xw[r], i, xw_[r]);
    put(c.p[r], i, point_[r]);
  }
}

bool FeasibilityLanes::set(const SingleCableFeasibility* const* hc, int n) {
  if (n < 1 || n > kConfigs) return false;
  for (int j = 1; j < n; ++j)
    if (hc[j]->exit_ != hc[0]->exit_) return false;
  exit_ = hc[0]->exit_;
  nc_ = hc[0]->count();
  // Points 2j and 2j + 1 belong to configuration j. The lanes of missing configurations keep
  // what they held (zeros, or an earlier configuration: finite either way); their values are
  // computed and ignored.
  for (int i = 0; i < 2 * n; ++i)
    hc[i / 2]->constants(c_, i);
  n_ = n;
  return true;
}

// Two widths, each for AVX-512, AVX2 and the baseline: the narrow one (kNarrow configurations, a
// row of the case study) costs what it did before the wide one existed; the wide one is two
// vectors of points whose evaluations overlap.
#if defined(__GNUC__) && defined(__x86_64__)
[[gnu::target("avx2")]] void FeasibilityLanes::evaluate_avx2(const double* t, double* out,
                                                             double* h, int* arg) const {
  slack_kernel<2 * kNarrow>(c_, exit_, nc_, t, out, h, arg);
}

[[gnu::target("avx512f,avx512dq,avx512vl,prefer-vector-width=512")]] void
FeasibilityLanes::evaluate_avx512(const double* t, double* out, double* h, int* arg) const {
  slack_kernel<2 * kNarrow>(c_, exit_, nc_, t, out, h, arg);
}

[[gnu::target("avx2")]] void FeasibilityLanes::evaluate_wide_avx2(const double* t, double* out,
                                                                  double* h, int* arg) const {
  slack_kernel<kPoints>(c_, exit_, nc_, t, out, h, arg);
}

[[gnu::target("avx512f,avx512dq,avx512vl,prefer-vector-width=512")]] void
FeasibilityLanes::evaluate_wide_avx512(const double* t, double* out, double* h, int* arg) const {
  slack_kernel<kPoints>(c_, exit_, nc_, t, out, h, arg);
}

void FeasibilityLanes::evaluate(const double* t, double* out, double* h, int* arg) const {
  static const bool avx512 = __builtin_cpu_supports("avx512f") &&
                             __builtin_cpu_supports("avx512dq") &&
                             __builtin_cpu_supports("avx512vl");
  static const bool avx2 = __builtin_cpu_supports("avx2");
  const bool wide = points() == kPoints;
  if (avx512) {
    wide ? evaluate_wide_avx512(t, out, h, arg) : evaluate_avx512(t, out, h, arg);
    return;
  }
  if (avx2) {
    wide ? evaluate_wide_avx2(t, out, h, arg) : evaluate_avx2(t, out, h, arg);
    return;
  }
  if (wide) {
    slack_kernel<kPoints>(c_, exit_, nc_, t, out, h, arg);
  } else {
    slack_kernel<2 * kNarrow>(c_, exit_, nc_, t, out, h, arg);
  }
}
#else
void FeasibilityLanes::evaluate(const double* t, double* out, double* h, int* arg) const {
  if (points() == kPoints) {
    slack_kernel<kPoints>(c_, exit_, nc_, t, out, h, arg);
  } else {
    slack_kernel<2 * kNarrow>(c_, exit_, nc_, t, out, h, arg);
  }
}
#endif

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

}  // namespace vacts::wrench
