// The interval enclosures of certified tension intervals (docs/model.md §11): the kernel's steps on
// intervals (SingleCableFeasibility::slacks_of<T>) and their batches of 2, 4 and 8 lanes. This file
// is compiled with -frounding-math -ffp-contract=off: the interval operations run with the
// rounding mode set upward, and the compiler must neither fold nor reorder them under the
// assumption of round-to-nearest, nor contract a * b + c into one rounding (AVX-512F has FMAs).
#include <algorithm>
#include <cfenv>
#include <cmath>
#include <cstddef>

#include "certify_batch.hpp"
#include "certify_interval.hpp"
#include "vacts/model/system.hpp"
#include "vacts/wrench/tension_certify.hpp"

namespace vacts::wrench {

using namespace certify;  // the interval types (src/wrench/certify_interval.hpp)

namespace {

/// |f| = sqrt(n2) and b3 = f / |f| from the components (fx, fy, fzc) of f and n2 = |f|^2, as
/// the kernel computes them.
template <class T>
[[gnu::always_inline]] inline void direction_of(const T& fx, const T& fy, const T& fzc, const T& n2,
                                                T* b3, T& fz) {
  using std::sqrt;
  fz = sqrt(n2);
  const T inv_fz = 1.0 / fz;
  b3[0] = mul_pos(fx, inv_fz);
  b3[1] = mul_pos(fy, inv_fz);
  b3[2] = mul_pos(fzc, inv_fz);
}

/// The thrust f = t v + W e3 (W = m_j g0, v the cable's unit direction), its direction b3 = f / |f|
/// and its length |f| at the tensions t, step by step as the kernel computes them: 1 done, 0
/// refused (|f| not above 1e-24 N^2 for every t).
template <class T>
[[gnu::always_inline]] inline int thrust_by_steps(const T& t, double vx, double vy, double vz,
                                                  double W, T* b3, T& fz) {
  const T fx = t * vx, fy = t * vy, fzc = t * vz + W;
  const T n2 = sq(fx) + sq(fy) + sq(fzc);
  if (above(n2, 1e-24) != 1) return 0;
  direction_of(fx, fy, fzc, n2, b3, fz);
  return 1;
}

/// The thrust at points, and over segments without derivatives: step by step.
template <class T>
[[gnu::always_inline]] inline int thrust_of(const T& t, double vx, double vy, double vz, double W,
                                            T* b3, T& fz) {
  return thrust_by_steps(t, vx, vy, vz, W, b3, fz);
}

/// The same over segments with derivatives, enclosed from the geometry of f rather than step by
/// step (docs/model.md §11 "The thrust's direction"): as t runs over [a, b], f moves along a line
/// in the plane of e3 and v, so b3 turns monotonically, in that plane, from b3(a) to b3(b) by an
/// angle phi from e3 that grows with t (tan phi = t |v_h| / (W + t v_z), whose derivative is
/// |v_h| W / (W + t v_z)^2 >= 0). While the thrust stays above the horizontal (W + t v_z > 1e-12 N
/// at a and b, hence on [a, b]), |phi| < 90 deg, so each component of b3, sin(phi) times a
/// component of v_h / |v_h| or cos(phi), is monotone in t (cos(phi) on either side of t = 0,
/// where phi = 0: across it, its upper bound is 1): its range is the hull of its values at a and
/// b,
/// enclosed as points. |f|^2 = s t^2 + 2 W v_z t + W^2 (s = |v|^2) is convex in t: its largest
/// value at a or b, its smallest there too where the derivative 2 (s t + W v_z) has one sign on
/// [a, b], else W^2 (s - v_z^2) / s (its minimum over every t). The derivatives are b3' = (v -
/// (b3 . v) b3) / |f| and |f|' = b3 . v over those ranges. The step-by-step enclosures lose
/// nearly every dependency over wide segments (docs/sweep.md "Figures", Session 13: on the case
/// study's first cable the binding slack's derivative over [0, 3.73] N is [-0.0912, -0.0877], its
/// step-by-step enclosure [-0.43, +0.28], with these [-0.138, -0.025]). Below the horizontal at
/// an end (in every lane), the step-by-step enclosure (1); lanes that differ: refused (-1), the
/// caller evaluates them apart; from the geometry: 2. At a point (a = b) the value parts are
/// bitwise those of thrust_of on the point.
template <Interval J>
[[gnu::always_inline]] inline int thrust_of(const DT<J>& t, double vx, double vy, double vz,
                                            double W, DT<J>* b3, DT<J>& fz) {
  using O = Ops<J>;
  using S = typename O::S;
  const S a = -t.v.nlo, b = t.v.hi;
  const J ta = J::raw(-a, a), tb = J::raw(-b, b);
  const J fza = ta * vz + W, fzb = tb * vz + W;
  // Above the horizontal by more than 1e-12 N: |f|^2 >= f_z^2 > 1e-24, so that the ends need no
  // test of their own (thrust_of on a point would pass it).
  const int up_a = above(fza, 1e-12), up_b = above(fzb, 1e-12);
  if (up_a == -1 || up_b == -1) return -1;
  if (up_a != 1 || up_b != 1)  // below the horizontal at an end
    return thrust_by_steps(t, vx, vy, vz, W, b3, fz);
  // The ends, as thrust_of on points computes them (the same operations, hence the same bits).
  J ea[3], eb[3], na, nb;
  const auto ends = [&](const J& tt, const J& fzc, J* e, J& n) {
    const J fx = tt * vx, fy = tt * vy;
    direction_of(fx, fy, fzc, sq(fx) + sq(fy) + sq(fzc), e, n);
  };
  ends(ta, fza, ea, na);
  ends(tb, fzb, eb, nb);
  J bv[3] = {hull(ea[0], eb[0]), hull(ea[1], eb[1]), hull(ea[2], eb[2])};
  // Across t = 0 (never a tension, but the enclosure holds for any t) phi passes 0, where
  // b3_z = cos(phi) = 1 is its largest value: the upper bound 1 there (|b3| = 1 everywhere).
  const S zero = O::zero();
  bv[2].hi = ((a < zero) & (b > zero)) ? O::max(bv[2].hi, zero + 1.0) : bv[2].hi;
  // |f| above: the larger end's. Below: the smaller end's where |f| is monotone on [a, b] (the
  // sign of f . v = |f| (b3 . v), which grows with t, the same at both ends; or a point), else
  // |f|'s smallest value over every t, W sqrt((vx^2 + vy^2) / s); and, but at a point, never
  // below f_z's smaller end (|f| >= f_z, linear in t): the larger of two lower bounds is one.
  const J dot_a = ea[0] * vx + ea[1] * vy + ea[2] * vz;
  const J dot_b = eb[0] * vx + eb[1] * vy + eb[2] * vz;
  const auto mono = (-dot_a.nlo >= zero) | (dot_b.hi <= zero) | (a == b);
  const I vv = sq(I(vx)) + sq(I(vy)), m2 = (sq(I(W)) * vv) * reciprocal(vv + sq(I(vz)));
  const double low = std::sqrt(std::max(m2.lower(), 0.0)) * (1.0 - 0x1p-51);
  // -min(lower ends), and the global minimum where |f| is not monotone.
  const S n_any = O::max(O::max(na.nlo, nb.nlo), mono ? zero - HUGE_VAL : zero - low);
  const S n_fz = O::max(fza.nlo, fzb.nlo);  // -min(f_z at the ends) < 0
  // -max(lower bounds); at a point the end's alone, as thrust_of on it (at t = 0, f_z = |f|
  // exactly, and the two lower bounds differ in their rounding).
  const S n_norm = (a == b) ? n_any : -O::max(-n_any, -n_fz);
  const J norm = J::raw(n_norm, O::max(na.hi, nb.hi));
  const J dot = bv[0] * vx + bv[1] * vy + bv[2] * vz;  // |f|' = b3 . v
  const J inv = reciprocal(norm);
  const double vr[3] = {vx, vy, vz};
  for (int r = 0; r < 3; ++r)
    b3[r] = DT<J>(bv[r], mul_pos(vr[r] - dot * bv[r], inv));
  fz = DT<J>(norm, dot);
  return 2;
}

/// d . v = cos(yaw) vx + sin(yaw) vy (the constants' real value): as a double on doubles, else
/// an enclosure (upward rounding: the caller's mode).
struct DotDv {
  double cy, sy, vx, vy;
};
/// c - x for the constant c = d . v: on doubles rounded as the kernel rounds; on intervals
/// c's enclosure minus x (lower: c.lower() - x.upper(), upper: c.upper() - x.lower()).
inline double minus(const DotDv& c, double x) {
  return (c.cy * c.vx + c.sy * c.vy) - x;
}
template <Interval J>
[[gnu::always_inline]] inline J minus(const DotDv& c, const J& x) {
  const I e = I(c.cy) * c.vx + I(c.sy) * c.vy;
  return J::raw(x.hi + e.nlo, x.nlo + e.hi);
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> minus(const DotDv& c, const DT<J>& x) {
  return {minus(c, x.v), -x.d};
}
}  // namespace

template <class T>
bool SingleCableFeasibility::slacks_of(const T& t, T* out) const {
  // The steps of `kernel` (docs/model.md §4, attitude as attitude_from_thrust_t, tangent exit as
  // §3) in the same order, on T (the thrust's direction over a segment with derivatives from its
  // geometry: thrust_of). A select the kernel makes per point is made here only where it holds
  // over the whole interval; where it does not, the enclosure is refused (returns false).
  using std::sqrt;
  const double vx = v_.x(), vy = v_.y(), vz = v_.z();
  T b3[3], fz;
  if (thrust_of(t, vx, vy, vz, W_, b3, fz) < 1) return false;
  const double cyaw = cy_, syaw = sy_;
  const T cx = -(b3[2] * syaw), cy = b3[2] * cyaw, cz = b3[0] * syaw - b3[1] * cyaw;
  const T c2 = sq(cx) + sq(cy) + sq(cz);
  if (above(c2, 1e-24) != 1) return false;
  const T inv_nc = 1.0 / sqrt(c2);
  // b2 = c / |c|: only b2 . v = (c . v) / |c| and b2_z enter (one product by 1/|c| for the dot
  // product, not one per component).
  // b1 = b2 x b3 = (b3 x d) x b3 / |c| = (d - (b3 . d) b3) / |c| with d = (cos yaw, sin yaw, 0),
  // as |b3| = 1 (exactly, in the reals the enclosures bound): of b1 only b1 . v and b1_z enter.
  // Two products and two by 1/|c| >= 0 where b2 x b3 took six (and b1 . v three more), with less
  // dependency between the factors. d . v as an enclosure of its real value.
  const T bd = b3[0] * cyaw + b3[1] * syaw;  // b3 . d
  const T vb2 = b3[0] * vx + b3[1] * vy + b3[2] * vz;
  const T vb[3] = {mul_pos(minus(DotDv{cyaw, syaw, vx, vy}, bd * vb2), inv_nc),
                   mul_pos(cx * vx + cy * vy + cz * vz, inv_nc), vb2};
  const T ex = -mul_pos(bd * b3[2], inv_nc);
  const T ey = mul_pos(cz, inv_nc);
  const T& ez = b3[2];
  const double gx = WxG_.x(), gy = WxG_.y(), gz = WxG_.z();
  const T mb[3] = {gy * ez - gz * ey, gz * ex - gx * ez, gx * ey - gy * ex};
  T xI[3], tau;
  if (exit_ == ExitKind::tangent) {
    const T dy = -(Rw_(0, 1) * vb[0] + Rw_(1, 1) * vb[1] + Rw_(2, 1) * vb[2]);
    const T dz = -(Rw_(0, 2) * vb[0] + Rw_(1, 2) * vb[1] + Rw_(2, 2) * vb[2]);
    const T dp2 = sq(dy) + sq(dz);
    const int exits = above(dp2, 1e-18);
    if (exits < 0) return false;
    T wy(0.0), wz(0.0);
    tau = T(0.0);
    if (exits == 1) {
      const T dp = sqrt(dp2);
      const T k = side_rd_ / dp;
      wy = -(k * dz);
      wz = k * dy;
      tau = mul_pos(t * rd_, dp);
    }
    for (int r = 0; r < 3; ++r)
      xI[r] = xw_[r] + (T(Rw_(r, 0)) * a_ + Rw_(r, 1) * wy + Rw_(r, 2) * wz);
  } else {
    tau = t * (exit_ == ExitKind::fixed ? rd_ : 0.0);
    for (int r = 0; r < 3; ++r)
      xI[r] = T(point_[r]);
  }
  // t * (...): with t >= 0 (always, on ranges from tension_min >= 0) a product with a
  // non-negative factor, and for the derivative (t x)' = x + t x' (T is seeded with t' = 1).
  const bool t_nonneg = nonneg(t);
  const auto times = [&](const T& x) { return t_nonneg ? times_t(t, x) : t * x; };
  const T mx = mb[0] + times(xI[1] * vb[2] - xI[2] * vb[1]);
  const T my = mb[1] + times(xI[2] * vb[0] - xI[0] * vb[2]);
  const T mz = mb[2] + times(xI[0] * vb[1] - xI[1] * vb[0]);
  const T yaw = mz * inv4k_, roll = mx * inv2r_, pitch = my * inv2r_;
  const T q = 0.25 * fz;
  const T fp[4] = {q - yaw - pitch, q + yaw + roll, q - yaw + pitch, q + yaw - roll};
  const double inv_f = inv_f_, f_min = f_min_, f_max = f_max_;
  for (int k = 0; k < 4; ++k) {
    out[k] = (fp[k] - f_min) * inv_f;
    out[4 + k] = (f_max - fp[k]) * inv_f;
  }
  if (count() == 9) out[8] = (tau_max_ - tau) * inv_tau_;
  return true;
}

template bool SingleCableFeasibility::slacks_of<double>(const double&, double*) const;

ThrustEnclosure enclose_thrust(const Vec3& v, double W, double a, double b) {
  ThrustEnclosure out;
  if (!(std::isfinite(a) && std::isfinite(b) && a <= b && std::isfinite(W) && W > 0.0 &&
        model::all_finite(v)))
    return out;
  const RoundingGuard guard;
  D b3[3], fz;
  const int r = thrust_of(D(I(a, b), I(1.0)), v.x(), v.y(), v.z(), W, b3, fz);
  if (r < 1) return out;
  out.ok = true;
  out.geometric = r == 2;
  for (int k = 0; k < 3; ++k) {
    out.b3_lower[k] = b3[k].v.lower();
    out.b3_upper[k] = b3[k].v.upper();
    out.db3_lower[k] = b3[k].d.lower();
    out.db3_upper[k] = b3[k].d.upper();
  }
  out.norm_lower = fz.v.lower();
  out.norm_upper = fz.v.upper();
  out.dnorm_lower = fz.d.lower();
  out.dnorm_upper = fz.d.upper();
  return out;
}

bool enclose_slacks(const SingleCableFeasibility& hc, double a, double b, SlackEnclosure* out) {
  const RoundingGuard guard;
  D g[9];
  if (!hc.slacks_of(D(I(a, b), I(1.0)), g)) return false;
  for (int k = 0; k < hc.count(); ++k)
    out[k] = {g[k].v.lower(), g[k].v.upper(), g[k].d.lower(), g[k].d.upper()};
  return true;
}

namespace certify {

/// The slacks at one tension, enclosed (no derivative: plain intervals).
bool point_enclosure(const SingleCableFeasibility& hc, double t, I* g) {
  return hc.slacks_of(I(t), g);
}

/// One segment [a, b] with derivatives, one by one.
bool segment_enclosure(const SingleCableFeasibility& hc, double a, double b, D* g) {
  return hc.slacks_of(D(I(a, b), I(1.0)), g);
}

// The halves of a refused batch, out of line (noinline: `flatten` would otherwise copy every
// narrower batch and the one-by-one fallback into each batch function, and the rare fallback would
// crowd the instruction cache of the common path).
[[gnu::noinline]] void points2(const SingleCableFeasibility& hc, const double* t, bool* ok, I* out);
[[gnu::noinline]] void points4(const SingleCableFeasibility& hc, const double* t, bool* ok, I* out);
template <int H>
inline void point_halves(const SingleCableFeasibility& hc, const double* t, bool* ok, I* out) {
  if constexpr (H == 4) {
    points4(hc, t, ok, out);
  } else {
    points2(hc, t, ok, out);
  }
}
template <int H>
inline void segment_halves(const SingleCableFeasibility& hc, const double* a, const double* b,
                           bool* ok, D* out) {
  if constexpr (H == 4) {
    segments4(hc, a, b, ok, out);
  } else {
    segments2(hc, a, b, ok, out);
  }
}

/// The slacks of W tensions (points) or W segments [a[l], b[l]] at once, lane by lane the same
/// bounds as one evaluation each (certify_interval.hpp); when the batch is refused (the kernel's
/// selects disagree between lanes), its two halves are evaluated as batches of W / 2, down to one
/// by one. ok[l]: lane l could be
/// enclosed; out[l * 9 + k]: slack k of lane l.
template <int W>
[[gnu::always_inline]] inline void point_enclosures(const SingleCableFeasibility& hc,
                                                    const double* t, bool* ok, I* out) {
  const int nc = hc.count();
  typename IV<W>::V tv;
  for (int l = 0; l < W; ++l)
    tv[l] = t[l];
  IV<W> g[9];
  if (hc.slacks_of(IV<W>::of(tv, tv), g)) {
    for (int l = 0; l < W; ++l) {
      ok[l] = true;
      for (int k = 0; k < nc; ++k)
        out[l * 9 + k] = g[k].lane(l);
    }
    return;
  }
  if constexpr (W > 2) {  // the halves, which may agree (each lane the same bounds either way)
    point_halves<W / 2>(hc, t, ok, out);
    point_halves<W / 2>(hc, t + W / 2, ok + W / 2, out + static_cast<std::ptrdiff_t>(W / 2) * 9);
  } else {
    for (int l = 0; l < W; ++l)
      ok[l] = point_enclosure(hc, t[l], out + static_cast<std::ptrdiff_t>(l) * 9);
  }
}
template <int W>
[[gnu::always_inline]] inline void segment_enclosures(const SingleCableFeasibility& hc,
                                                      const double* a, const double* b, bool* ok,
                                                      D* out) {
  const int nc = hc.count();
  typename IV<W>::V av, bv;
  for (int l = 0; l < W; ++l) {
    av[l] = a[l];
    bv[l] = b[l];
  }
  DV<W> g[9];
  if (hc.slacks_of(DV<W>(IV<W>::of(av, bv), IV<W>(1.0)), g)) {
    for (int l = 0; l < W; ++l) {
      ok[l] = true;
      for (int k = 0; k < nc; ++k)
        out[l * 9 + k] = D(g[k].v.lane(l), g[k].d.lane(l));
    }
    return;
  }
  if constexpr (W > 2) {
    segment_halves<W / 2>(hc, a, b, ok, out);
    segment_halves<W / 2>(hc, a + W / 2, b + W / 2, ok + W / 2,
                          out + static_cast<std::ptrdiff_t>(W / 2) * 9);
  } else {
    for (int l = 0; l < W; ++l)
      ok[l] = hc.slacks_of(D(I(a[l], b[l]), I(1.0)), out + static_cast<std::ptrdiff_t>(l) * 9);
  }
}

// Four lanes where the processor has AVX2 (one instruction per operation), else two (SSE2, the
// x86-64 baseline). Neither enables FMA: the bounds are the same either way, and the same as one
// interval at a time, so a certified table does not depend on the machine.
void points2(const SingleCableFeasibility& hc, const double* t, bool* ok, I* out) {
  point_enclosures<2>(hc, t, ok, out);
}
void segments2(const SingleCableFeasibility& hc, const double* a, const double* b, bool* ok,
               D* out) {
  segment_enclosures<2>(hc, a, b, ok, out);
}
#if defined(__GNUC__) && defined(__x86_64__)
// flatten: the kernel and every interval operation are inlined here, compiled for AVX2; nothing
// of it is emitted out of line for AVX2 (no other function could pick such a copy up).
[[gnu::target("avx2"), gnu::flatten]] void points4(const SingleCableFeasibility& hc,
                                                   const double* t, bool* ok, I* out) {
  point_enclosures<4>(hc, t, ok, out);
}
[[gnu::target("avx2"), gnu::flatten]] void segments4(const SingleCableFeasibility& hc,
                                                     const double* a, const double* b, bool* ok,
                                                     D* out) {
  segment_enclosures<4>(hc, a, b, ok, out);
}
bool has_avx2() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}
// Eight lanes where the processor has AVX-512 (F, DQ, VL, as the statics kernel's variant): one
// 512-bit instruction per operation (even where the processor executes it as two 256-bit halves,
// as AMD Zen 4 does, a batch of 8 hides the latency of the kernel's chain of square roots and
// divisions that a batch of 4 waits on). this file is compiled with -ffp-contract=off: AVX-512F has
// fused multiply-adds, and a contraction would round once where the other variants round twice.
[[gnu::target("avx512f,avx512dq,avx512vl"), gnu::flatten]] void points8(
    const SingleCableFeasibility& hc, const double* t, bool* ok, I* out) {
  point_enclosures<8>(hc, t, ok, out);
}
[[gnu::target("avx512f,avx512dq,avx512vl"), gnu::flatten]] void segments8(
    const SingleCableFeasibility& hc, const double* a, const double* b, bool* ok, D* out) {
  segment_enclosures<8>(hc, a, b, ok, out);
}
bool has_avx512() {
  static const bool avx512 = __builtin_cpu_supports("avx512f") &&
                             __builtin_cpu_supports("avx512dq") &&
                             __builtin_cpu_supports("avx512vl");
  return avx512;
}
#else
bool has_avx2() {
  return false;
}
bool has_avx512() {
  return false;
}
void points8(const SingleCableFeasibility&, const double*, bool*, I*) {}
void segments8(const SingleCableFeasibility&, const double*, const double*, bool*, D*) {}
void points4(const SingleCableFeasibility& hc, const double* t, bool* ok, I* out) {
  points2(hc, t, ok, out);
  points2(hc, t + 2, ok + 2, out + 18);
}
void segments4(const SingleCableFeasibility& hc, const double* a, const double* b, bool* ok,
               D* out) {
  segments2(hc, a, b, ok, out);
  segments2(hc, a + 2, b + 2, ok + 2, out + 18);
}
#endif

/// The widest batch the processor runs: 8 (AVX-512), 4 (AVX2) or 2 lanes (SSE2).
int batch_lanes() {
  return has_avx512() ? 8 : (has_avx2() ? 4 : 2);
}
/// `lanes` (2, 4 or 8) points or segments at once, in batches the processor has: 8 lanes without
/// AVX-512 as two of 4, 4 without AVX2 as two of 2 (every lane the same bounds either way).
void points_batch(int lanes, const SingleCableFeasibility& hc, const double* t, bool* ok, I* out) {
  if (lanes == 8 && has_avx512()) return points8(hc, t, ok, out);
  if (lanes >= 4 && has_avx2()) {
    for (int l = 0; l < lanes; l += 4)
      points4(hc, t + l, ok + l, out + static_cast<std::ptrdiff_t>(l) * 9);
    return;
  }
  for (int l = 0; l < lanes; l += 2)
    points2(hc, t + l, ok + l, out + static_cast<std::ptrdiff_t>(l) * 9);
}
void segments_batch(int lanes, const SingleCableFeasibility& hc, const double* a, const double* b,
                    bool* ok, D* out) {
  if (lanes == 8 && has_avx512()) return segments8(hc, a, b, ok, out);
  if (lanes >= 4 && has_avx2()) {
    for (int l = 0; l < lanes; l += 4)
      segments4(hc, a + l, b + l, ok + l, out + static_cast<std::ptrdiff_t>(l) * 9);
    return;
  }
  for (int l = 0; l < lanes; l += 2)
    segments2(hc, a + l, b + l, ok + l, out + static_cast<std::ptrdiff_t>(l) * 9);
}

}  // namespace certify

void enclose_slacks_batch(const SingleCableFeasibility& hc, const double* a, const double* b, int n,
                          int lanes, bool derivative, bool* ok, SlackEnclosure* out) {
  const RoundingGuard guard;
  const int nc = hc.count();
  double ta[8], tb[8];
  for (int l = 0; l < 8; ++l) {
    ta[l] = a[std::min(l, n - 1)];
    tb[l] = b[std::min(l, n - 1)];
  }
  I gp[8 * 9];
  D gd[8 * 9];
  bool okl[8];
  for (int l0 = 0; l0 < n; l0 += lanes) {
    if (lanes == 1) {
      okl[l0] = derivative ? hc.slacks_of(D(I(ta[l0], tb[l0]), I(1.0)),
                                          gd + static_cast<std::ptrdiff_t>(l0) * 9)
                           : point_enclosure(hc, ta[l0], gp + static_cast<std::ptrdiff_t>(l0) * 9);
    } else {
      derivative
          ? segments_batch(lanes, hc, ta + l0, tb + l0, okl + l0,
                           gd + static_cast<std::ptrdiff_t>(l0) * 9)
          : points_batch(lanes, hc, ta + l0, okl + l0, gp + static_cast<std::ptrdiff_t>(l0) * 9);
    }
  }
  for (int l = 0; l < n; ++l) {
    ok[l] = okl[l];
    for (int k = 0; k < nc && okl[l]; ++k) {
      const int i = l * 9 + k;
      out[i] = derivative ? SlackEnclosure{gd[i].v.lower(), gd[i].v.upper(), gd[i].d.lower(),
                                           gd[i].d.upper()}
                          : SlackEnclosure{gp[i].lower(), gp[i].upper(), 0.0, 0.0};
    }
  }
}

}  // namespace vacts::wrench
