#pragma once
// The steps of the certification's slack kernels (docs/model.md §11), internal to src/wrench: the
// thrust's direction and length over an interval of tension (step by step, or from its geometry
// over a segment), and the steps that do not depend on how many cables a quadrotor holds
// (CertifySteps), written once for the one-cable kernel (certify_kernel.cpp) and the two-cable
// one (certify_two_cable.cpp). Only for files compiled with -frounding-math -ffp-contract=off,
// run under the upward rounding mode (certify::RoundingGuard).
#include <algorithm>
#include <cmath>

#include "certify_interval.hpp"
#include "vacts/wrench/tension_certify.hpp"

namespace vacts::wrench::detail {

using namespace certify;  // the interval types (certify_interval.hpp)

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

/// |f|'s smallest value over every t, W sqrt((vx^2 + vy^2) / s) (s = |v|^2), from below, for
/// thrust_of over segments: computed from the constants where the caller passes ComputeLow (one
/// cable), or given per lane (LaneCables, computed there by low_norm on the lanes' constants).
struct ComputeLow {};
/// The formula, on the interval type J: I for one cable's doubles, IV<W> for the lanes of
/// LaneCables::load (each lane the same IEEE operations as I on its cable's doubles, hence the
/// same bits; one vector chain with one square root where the lanes' cables took one scalar chain
/// each).
template <class J, class S>
[[gnu::always_inline]] inline S low_norm_on(S vx, S vy, S vz, S W) {
  using O = Ops<J>;
  const J vv = sq(J(vx)) + sq(J(vy)), m2 = (sq(J(W)) * vv) * reciprocal(vv + sq(J(vz)));
  return O::sqrt(O::max(-m2.nlo, O::zero())) * (1.0 - 0x1p-51);
}
[[gnu::always_inline]] inline double low_norm(ComputeLow, double vx, double vy, double vz,
                                              double W) {
  return low_norm_on<I>(vx, vy, vz, W);
}
template <class V, class C>
[[gnu::always_inline]] inline V low_norm(const V& given, C, C, C, C) {
  return given;
}
/// low_norm of every lane's constants at once (LaneCables::load).
template <class V>
[[gnu::always_inline]] inline V low_norm(V vx, V vy, V vz, V W) {
  return low_norm_on<IV<sizeof(V) / sizeof(double)>>(vx, vy, vz, W);
}

/// The thrust f = t v + W e3 (W = m_j g0, v the cable's unit direction), its direction b3 = f / |f|
/// and its length |f| at the tensions t, step by step as the kernel computes them: 1 done, 0
/// refused (|f| not above 1e-24 N^2 for every t).
template <class T, class C>
[[gnu::always_inline]] inline int thrust_by_steps(const T& t, C vx, C vy, C vz, C W, T* b3, T& fz) {
  const T fx = t * vx, fy = t * vy, fzc = t * vz + W;
  const T n2 = sq(fx) + sq(fy) + sq(fzc);
  if (above(n2, 1e-24) != 1) return 0;
  direction_of(fx, fy, fzc, n2, b3, fz);
  return 1;
}

/// The thrust at points, and over segments without derivatives: step by step.
template <class T, class C, class L = ComputeLow>
[[gnu::always_inline]] inline int thrust_of(const T& t, C vx, C vy, C vz, C W, T* b3, T& fz,
                                            const L& = {}) {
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
/// bitwise those of thrust_of on the point. `along` (optional): b3 . v over T with its
/// derivative (the body frame's vb_z, CertifySteps::in_body), from the geometry (2) or, step by
/// step (1), as the product of b3 with v.
template <Interval J, class C, class L = ComputeLow>
[[gnu::always_inline]] inline int thrust_of(const DT<J>& t, C vx, C vy, C vz, C W, DT<J>* b3,
                                            DT<J>& fz, const L& low_given = {},
                                            DT<J>* along = nullptr) {
  using O = Ops<J>;
  using S = typename O::S;
  const S a = -t.v.nlo, b = t.v.hi;
  const J ta = J::raw(-a, a), tb = J::raw(-b, b);
  const J fza = ta * vz + W, fzb = tb * vz + W;
  // Above the horizontal by more than 1e-12 N: |f|^2 >= f_z^2 > 1e-24, so that the ends need no
  // test of their own (thrust_of on a point would pass it).
  const int up_a = above(fza, 1e-12), up_b = above(fzb, 1e-12);
  if (up_a == -1 || up_b == -1) return -1;
  if (up_a != 1 || up_b != 1) {  // below the horizontal at an end
    const int r = thrust_by_steps(t, vx, vy, vz, W, b3, fz);
    if (r == 1 && along != nullptr) *along = b3[0] * vx + b3[1] * vy + b3[2] * vz;
    return r;
  }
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
  bv[2].hi = sel((a < zero) & (b > zero), O::max(bv[2].hi, zero + 1.0), bv[2].hi);
  // |f| above: the larger end's. Below: the smaller end's where |f| is monotone on [a, b] (the
  // sign of f . v = |f| (b3 . v), which grows with t, the same at both ends; or a point), else
  // |f|'s smallest value over every t, W sqrt((vx^2 + vy^2) / s); and, but at a point, never
  // below f_z's smaller end (|f| >= f_z, linear in t): the larger of two lower bounds is one.
  const J dot_a = ea[0] * vx + ea[1] * vy + ea[2] * vz;
  const J dot_b = eb[0] * vx + eb[1] * vy + eb[2] * vz;
  const auto mono = (-dot_a.nlo >= zero) | (dot_b.hi <= zero) | (a == b);
  const auto low = low_norm(low_given, vx, vy, vz, W);
  // -min(lower ends), and the global minimum where |f| is not monotone.
  const S n_any = O::max(O::max(na.nlo, nb.nlo), sel(mono, zero - HUGE_VAL, zero - low));
  const S n_fz = O::max(fza.nlo, fzb.nlo);  // -min(f_z at the ends) < 0
  // -max(lower bounds); at a point the end's alone, as thrust_of on it (at t = 0, f_z = |f|
  // exactly, and the two lower bounds differ in their rounding).
  const S n_norm = sel(a == b, n_any, -O::max(-n_any, -n_fz));
  const J norm = J::raw(n_norm, O::max(na.hi, nb.hi));
  // |f|' = b3 . v = (s t + W v_z) / |f| is non-decreasing in t (its derivative is (s |f|^2 - (f .
  // v)^2) / |f|^3 >= 0, Cauchy-Schwarz): its range is the hull of its ends, where the product of
  // the hulled b3 with v took the components as independent.
  const J dot = hull(dot_a, dot_b);
  const J inv = reciprocal(norm);
  const C vr[3] = {vx, vy, vz};
  for (int r = 0; r < 3; ++r)
    b3[r] = DT<J>(bv[r], mul_pos(vr[r] - dot * bv[r], inv));
  fz = DT<J>(norm, dot);
  // b3_z' in closed form: d/dt (f_z / |f|) = -W (v_x^2 + v_y^2) u with u = t / |f|^3, for any v
  // (not only a unit one). For t >= 0, u is increasing while h(t) = W^2 - W v_z t - 2 s t^2 > 0
  // and decreasing after (u' = h / |f|^5; h concave with h(0) = W^2 > 0: one root t* > 0), so
  // its least value over [a, b] (a >= 0) is at an end, and where h keeps one sign on [a, b] its
  // largest too. Intersected with the step-by-step form above, whose b3_z and b3 . v are
  // independent factors (on the case study at 70 degrees over [3.79, 10.17] N: [-0.0338,
  // -0.0063] where the range is [-0.0191, -0.0158]). Lanes with a < 0 keep that form.
  {
    const J ia = reciprocal(na), ib = reciprocal(nb);
    const J ua = mul_pos(ta, mul_pos(sq(ia), ia)), ub = mul_pos(tb, mul_pos(sq(ib), ib));
    const J vh2 = sq(J(vx)) + sq(J(vy));  // |v_h|^2
    const J s = vh2 + sq(J(vz)), kh = vh2 * W;
    const J wj = J(W);
    const J w2 = sq(wj), wvz = wj * vz, s2 = s * 2.0;
    const J ha = w2 - wvz * ta - s2 * sq(ta);
    const J hb = w2 - wvz * tb - s2 * sq(tb);
    const auto nonneg = a >= zero;
    const auto mono = (-hb.nlo > zero) | (ha.hi < zero);
    const S inf = zero + HUGE_VAL;
    // -(least value of b3_z') <= K_max u_max; largest <= -K_min u_min (K = W |v_h|^2 >= 0).
    const S umin = -O::max(ua.nlo, ub.nlo), umax = O::max(ua.hi, ub.hi);
    const S nlo = sel(nonneg & mono, kh.hi * umax, inf);
    const S hi = sel(nonneg, kh.nlo * umin, inf);
    J& d = b3[2].d;
    d = J::raw(-O::max(-d.nlo, -nlo), -O::max(-d.hi, -hi));
    // b3 . v (the cable along the thrust, R^T v's z component) over [a, b]: its range `dot`,
    // and its derivative W^2 (v_x^2 + v_y^2) / |f|^3 >= 0 (|f|'s derivative above).
    if (along != nullptr) {
      const J inv3 = mul_pos(sq(inv), inv);
      *along = DT<J>(dot, mul_pos(kh * W, inv3));
    }
  }
  return 2;
}

/// d . v = cos(yaw) vx + sin(yaw) vy (the constants' real value): as a double on doubles, else
/// an enclosure (upward rounding: the caller's mode).
/// (C: double, or one value per lane, LaneCables.)
template <class C>
struct DotDv {
  C cy, sy, vx, vy;
};
/// c - x for the constant c = d . v: on doubles rounded as the kernel rounds; on intervals
/// c's enclosure minus x (lower: c.lower() - x.upper(), upper: c.upper() - x.lower()), lane by
/// lane the same operations where c is per lane.
inline double minus(const DotDv<double>& c, double x) {
  return (c.cy * c.vx + c.sy * c.vy) - x;
}
template <Interval J>
[[gnu::always_inline]] inline J minus(const DotDv<double>& c, const J& x) {
  const I e = I(c.cy) * c.vx + I(c.sy) * c.vy;
  return J::raw(x.hi + e.nlo, x.nlo + e.hi);
}
template <int W>
[[gnu::always_inline]] inline IV<W> minus(const DotDv<typename IV<W>::V>& c, const IV<W>& x) {
  const IV<W> e = IV<W>(c.cy) * c.vx + IV<W>(c.sy) * c.vy;
  return IV<W>::raw(x.hi + e.nlo, x.nlo + e.hi);
}
template <Interval J, class C>
[[gnu::always_inline]] inline DT<J> minus(const DotDv<C>& c, const DT<J>& x) {
  return {minus(c, x.v), -x.d};
}
/// The constants of W one-cable quadrotors (SingleCableFeasibility), lane l those of cable l,
/// under the same names, so that the steps below run on them unchanged (docs/model.md §11
/// "Batches"): the cables of a row certified in shared batches. Every lane's exit kind must be
/// the same (`exit_`, a select of the kernel); `low_` is |f|'s smallest value over every t
/// (low_norm on the lanes' constants, each lane the bits of its cable alone).
template <int W>
struct LaneCables {
  using V = typename Lanes<W>::V;
  struct V3 {
    V c[3];
    [[nodiscard]] V x() const { return c[0]; }
    [[nodiscard]] V y() const { return c[1]; }
    [[nodiscard]] V z() const { return c[2]; }
    V operator[](int i) const { return c[i]; }
  };
  struct M3 {
    V m[9];
    V operator()(int r, int k) const { return m[3 * r + k]; }
  };
  ExitKind exit_ = ExitKind::tangent;
  int count_ = 9;
  V3 v_, WxG_, xw_, point_;
  M3 Rw_;
  V W_, cy_, sy_, inv2r_, inv4k_, f_min_, f_max_, inv_f_, rd_, tau_max_, inv_tau_, a_, side_rd_;
  V low_;
  [[nodiscard]] int count() const { return count_; }
};

/// The steps of the slack kernels that do not depend on how many cables a quadrotor holds, on
/// the constants of one leg (SingleCableFeasibility): written once, inlined into each kernel.
struct CertifySteps {
  /// The body frame of b3: c = b3 x d (d = (cos yaw, sin yaw, 0)), 1 / |c|, b3 . d and R^T e3 =
  /// (b1_z, b2_z, b3_z).
  template <class T>
  struct Body {
    T cx, cy, cz, inv_nc, bd, e[3];
  };
  /// False where |c|^2 is not above 1e-24 over all of T (no attitude, or not proven).
  template <class C, class T>
  [[gnu::always_inline]] static bool body(const C& c, const T* b3, Body<T>& o) {
    using std::sqrt;
    const auto cyaw = c.cy_, syaw = c.sy_;
    o.cx = -(b3[2] * syaw);
    o.cy = b3[2] * cyaw;
    o.cz = b3[0] * syaw - b3[1] * cyaw;
    o.bd = b3[0] * cyaw + b3[1] * syaw;  // b3 . d
    // |c|^2 = |d|^2 - (b3 . d)^2 (Lagrange's identity, |b3| = 1 in the reals; |d|^2 of the
    // doubles cos yaw, sin yaw): one interval where the sum of the three squares took the
    // components as independent (on the case study's third cable at 51 degrees, drum radius
    // 0.05 m, RotZ 135 deg, over [3.61, 8.11] N: 1 / |c|'s derivative enclosure [-0.0039,
    // 0.0127] where its range is [0.0022, 0.0025]).
    const T c2 = (sq(T(cyaw)) + sq(T(syaw))) - sq(o.bd);
    if (above(c2, 1e-24) != 1) return false;
    o.inv_nc = 1.0 / sqrt(c2);
    // b1 = b2 x b3 = (d - (b3 . d) b3) / |c| (|b3| = 1 in the reals), so b1_z = -(b3 . d) b3_z
    // / |c|; b2_z = c_z / |c|.
    o.e[0] = -mul_pos(o.bd * b3[2], o.inv_nc);
    o.e[1] = mul_pos(o.cz, o.inv_nc);
    o.e[2] = b3[2];
    return true;
  }
  /// The leg's cable direction in the body frame, R^T v: b2 . v = (c . v) / |c| and b1 . v = (d
  /// . v - (b3 . d) (b3 . v)) / |c| (two products and two by 1/|c| >= 0 where b2 x b3 took six,
  /// with less dependency between the factors; d . v as an enclosure of its real value).
  /// `along` (optional): b3 . v over a segment as thrust_of enclosed it.
  template <class C, class T>
  [[gnu::always_inline]] static void in_body(const C& c, const Body<T>& o, const T* b3, T* vb,
                                             const T* along = nullptr) {
    const auto vx = c.v_.x(), vy = c.v_.y(), vz = c.v_.z();
    const T vb2 = along != nullptr ? *along : b3[0] * vx + b3[1] * vy + b3[2] * vz;
    using K = std::remove_const_t<decltype(vx)>;
    vb[0] = mul_pos(minus(DotDv<K>{c.cy_, c.sy_, vx, vy}, o.bd * vb2), o.inv_nc);
    vb[1] = mul_pos(o.cx * vx + o.cy * vy + o.cz * vz, o.inv_nc);
    vb[2] = vb2;
  }
  /// The weight's moment about the body origin, m_j g0 x_G x R^T e3 (N m).
  template <class C, class T>
  [[gnu::always_inline]] static void weight_moment(const C& c, const Body<T>& o, T* m) {
    const auto gx = c.WxG_.x(), gy = c.WxG_.y(), gz = c.WxG_.z();
    m[0] = gy * o.e[2] - gz * o.e[1];
    m[1] = gz * o.e[0] - gx * o.e[2];
    m[2] = gx * o.e[1] - gy * o.e[0];
  }
  /// The unit vector (y, z) / n of the plane vector (y, z), n = |(y, z)| > 0 (the tangent exit's
  /// direction in the drum's plane, §3): (y, z) / n, and where one component, say z, is the
  /// larger in magnitude over all of T and keeps its sign s, that one from the other as s sqrt(1 -
  /// u_y^2) (|u| = 1: the same real vector). Why: y / n and z / n take y, z and n as independent
  /// intervals, and over a segment the ratio of two nearly equal ones is far from 1 (on the case
  /// study at 57 degrees over [0, 3.79] N, z / n in [-1.2, -0.83] where it is -1: the exit point
  /// off by a quarter of the drum's radius, the yaw moment's derivative enclosure 7 times its
  /// range, the propeller slacks' 100 times theirs); the root of 1 - u_y^2 is tight where u_y is
  /// small. Over segments (with derivatives) of positive width, chosen lane by lane (the cables
  /// of a batch differ), each lane the operations of one interval alone; a lane whose 1 - u_y^2
  /// is not above 1/4 keeps its quotient (a root whose derivative could not be bounded).
  template <class T>
  [[gnu::always_inline]] static void unit(const T& t, const T& y, const T& z, const T& n, T& uy,
                                          T& uz) {
    using std::sqrt;
    const T k = 1.0 / n;
    uy = y * k;
    uz = z * k;
    // Over segments only: at a point the quotients are as tight (and the doubles of the kernel
    // and the points' enclosures need no more); a segment [t, t] keeps them too, so that its
    // value part stays bitwise the point's plain enclosure.
    if constexpr (requires { t.d; }) {
      const auto& yv = y.v;
      const auto& zv = z.v;
      using O = Ops<std::remove_cvref_t<decltype(yv)>>;
      // z the larger: |z|'s least value positive and >= |y|'s largest (z keeps its sign); y the
      // larger: |y|'s least value > |z|'s largest (so never both). Each mask one comparison, made
      // where it is used: GCC 12 moves combined vector masks through general registers lane by
      // lane in the kernel (the AVX-512 batch 20 % slower for this function's four selects).
      const auto zl = least_magnitude(zv);
      const auto yl = least_magnitude(yv);
      const auto ym = magnitude(yv);
      const auto zm = magnitude(zv);
      const auto z_floor = O::max(ym, O::zero() + 0x1p-1074);  // |z| >= it: z the larger
      // 1 - (the smaller component)^2 (0 at a point), and its root where it is above 1/4 (else
      // 1: such a lane keeps its quotients).
      const T c = pick(-t.v.nlo < t.v.hi, 1.0 - sq(pick(zl >= z_floor, uy, uz)), T(0.0));
      const auto usable = -c.v.nlo > 0.25;
      const T root = sqrt(pick(usable, c, T(1.0)));
      const T from_z = pick(uz.v.hi < O::zero(), -root, root);
      const T from_y = pick(uy.v.hi < O::zero(), -root, root);
      uz = pick(zl >= z_floor, pick(usable, from_z, uz), uz);
      uy = pick(yl > zm, pick(usable, from_y, uy), uy);
    }
  }
  /// The leg's coincident point x_I (F_j, m) and winch torque tau (N m) at tension t, its cable
  /// in the body frame vb (tangent exit as §3, fixed exit t r_d, attachment 0); false where the
  /// tangent exit's direction degenerates for some t and not others.
  template <class C, class T>
  [[gnu::always_inline]] static bool exit_point(const C& c, const T& t, const T* vb, T* xI,
                                                T& tau) {
    using std::sqrt;
    if (c.exit_ == ExitKind::tangent) {
      const auto& Rw = c.Rw_;
      const T dy = -(Rw(0, 1) * vb[0] + Rw(1, 1) * vb[1] + Rw(2, 1) * vb[2]);
      const T dz = -(Rw(0, 2) * vb[0] + Rw(1, 2) * vb[1] + Rw(2, 2) * vb[2]);
      const T dp2 = sq(dy) + sq(dz);
      const int exits = above(dp2, 1e-18);
      if (exits < 0) return false;
      T wy(0.0), wz(0.0);
      tau = T(0.0);
      if (exits == 1) {
        const T dp = sqrt(dp2);
        T uy, uz;  // (dy, dz) / |(dy, dz)|
        unit(t, dy, dz, dp, uy, uz);
        wy = -(c.side_rd_ * uz);
        wz = c.side_rd_ * uy;
        tau = mul_pos(t * c.rd_, dp);
      }
      for (int r = 0; r < 3; ++r)
        xI[r] = c.xw_[r] + (T(Rw(r, 0)) * c.a_ + Rw(r, 1) * wy + Rw(r, 2) * wz);
    } else {
      if (c.exit_ == ExitKind::fixed) {
        tau = t * c.rd_;
      } else {
        tau = t * 0.0;
      }
      for (int r = 0; r < 3; ++r)
        xI[r] = T(c.point_[r]);
    }
    return true;
  }
  /// The 8 propeller slacks from |f| (N) and the body moment m (N m): the forces M^-1 [|f|; m].
  template <class C, class T>
  [[gnu::always_inline]] static void propeller_slacks(const C& c, const T& fz, const T* m, T* out) {
    const T yaw = m[2] * c.inv4k_, roll = m[0] * c.inv2r_, pitch = m[1] * c.inv2r_;
    const T q = 0.25 * fz;
    const T fp[4] = {q - yaw - pitch, q + yaw + roll, q - yaw + pitch, q + yaw - roll};
    const auto inv_f = c.inv_f_, f_min = c.f_min_, f_max = c.f_max_;
    for (int k = 0; k < 4; ++k) {
      out[k] = (fp[k] - f_min) * inv_f;
      out[4 + k] = (f_max - fp[k]) * inv_f;
    }
  }
  /// The winch slack of torque tau (N m).
  template <class C, class T>
  [[gnu::always_inline]] static T winch_slack(const C& c, const T& tau) {
    return (c.tau_max_ - tau) * c.inv_tau_;
  }
  /// The body moment (N m) of the weight and the cable, m = WxG x e + t (x_I x vb) (the kernel's,
  /// WxG = m_j g0 x_G, e = R^T e3), written from the force balance: the thrust f = t v + W e3 is
  /// |f| b3 (W = m_j g0), so t vb = R^T (t v) = |f| e_z - W e in the reals, and m = e x (W x_I -
  /// WxG) + |f| (x_I,y, -x_I,x, 0). The same real function of t (tests/wrench_certify_test.cpp
  /// holds this kernel on doubles to the scan's within 1e-13), without the product of t by vb,
  /// which intervals take as independent factors though vb turns as t grows. On the case study
  /// at 70 degrees over [3.79, 10.17] N: the binding propeller slack's derivative enclosure
  /// [-0.146, -0.030] (true [-0.085, -0.081]) where t (x_I x vb) gave [-0.155, +0.004], the
  /// yaw moment's 4.5 times its range (docs/sweep.md "Figures", Session 20); and fewer
  /// operations: 3 products by constants and 8 of enclosures, where the weight moment and t (x_I x
  /// vb) took 6 and 9.
  template <class C, class T, class B>
  [[gnu::always_inline]] static void balanced_moment(const C& c, const T& fz, const B& o,
                                                     const T* xI, T* m) {
    const auto W = c.W_;
    const T q[3] = {xI[0] * W - c.WxG_.x(), xI[1] * W - c.WxG_.y(), xI[2] * W - c.WxG_.z()};
    const T* e = o.e;
    m[0] = e[1] * q[2] - e[2] * q[1] + fz * xI[1];
    m[1] = e[2] * q[0] - e[0] * q[2] - fz * xI[0];
    m[2] = e[0] * q[1] - e[1] * q[0];
  }
  /// The slacks of a quadrotor with one cable at the tensions t: SingleCableFeasibility::slacks_of
  /// (c a SingleCableFeasibility), or on LaneCables each lane its own cable's (the same steps).
  template <class C, class T>
  [[gnu::always_inline]] static bool one_cable(const C& c, const T& t, T* out) {
    // The steps of `kernel` (docs/model.md §4, attitude as attitude_from_thrust_t, tangent exit
    // as §3) in the same order, on T (the thrust's direction over a segment with derivatives
    // from its geometry: thrust_of; the body moment in its force-balance form, balanced_moment). A
    // select the kernel makes per point is made here only where it holds over the whole interval;
    // where it does not, the enclosure is refused (false).
    T b3[3], fz, along;  // along: b3 . v, set by thrust_of over segments
    int r;
    if constexpr (requires { t.d; }) {
      if constexpr (requires { c.low_; }) {
        r = thrust_of(t, c.v_.x(), c.v_.y(), c.v_.z(), c.W_, b3, fz, c.low_, &along);
      } else {
        r = thrust_of(t, c.v_.x(), c.v_.y(), c.v_.z(), c.W_, b3, fz, ComputeLow{}, &along);
      }
    } else {
      r = thrust_of(t, c.v_.x(), c.v_.y(), c.v_.z(), c.W_, b3, fz);
    }
    if (r < 1) return false;
    Body<T> o;
    if (!body(c, b3, o)) return false;
    T vb[3], xI[3], tau, m[3];
    if constexpr (requires { t.d; }) {
      in_body(c, o, b3, vb, &along);
    } else {
      in_body(c, o, b3, vb);
    }
    if (!exit_point(c, t, vb, xI, tau)) return false;
    balanced_moment(c, fz, o, xI, m);
    propeller_slacks(c, fz, m, out);
    if (c.count() == 9) out[8] = winch_slack(c, tau);
    return true;
  }
  /// The exit kind of a cable (a select of the kernel, shared by the lanes of a batch).
  static ExitKind exit_of(const SingleCableFeasibility& c) { return c.exit_; }
  /// Lanes 0..W) of `out` from the cables hc[0..W) (equal exit kinds: the caller checks);
  /// `low_` only `with_low` (segments use it, points do not). Each
  /// vector is built from the lanes' doubles and stored whole (stored lane by lane, its first
  /// load would wait for the 8 stores to retire: a store-forwarding stall per constant).
  template <int W>
  [[gnu::always_inline]] static void load(const SingleCableFeasibility* const* hc,
                                          LaneCables<W>& out, bool with_low) {
    using V = typename LaneCables<W>::V;
    // Into `to` through a local vector (a lambda that returned one would pass a vector by value,
    // which GCC's link-time optimisation warns changes the ABI where the caller lacks AVX).
    const auto lanes = [hc](V& to, auto get) {
      V v;
      for (int l = 0; l < W; ++l)
        v[l] = get(*hc[l]);
      to = v;
    };
    using F = SingleCableFeasibility;
    out.exit_ = hc[0]->exit_;
    out.count_ = hc[0]->count();
    for (int r = 0; r < 3; ++r) {
      lanes(out.v_.c[r], [r](const F& c) { return c.v_[r]; });
      lanes(out.WxG_.c[r], [r](const F& c) { return c.WxG_[r]; });
      lanes(out.xw_.c[r], [r](const F& c) { return c.xw_[r]; });
      lanes(out.point_.c[r], [r](const F& c) { return c.point_[r]; });
      for (int k = 0; k < 3; ++k)
        lanes(out.Rw_.m[3 * r + k], [r, k](const F& c) { return c.Rw_(r, k); });
    }
    lanes(out.W_, [](const F& c) { return c.W_; });
    lanes(out.cy_, [](const F& c) { return c.cy_; });
    lanes(out.sy_, [](const F& c) { return c.sy_; });
    lanes(out.inv2r_, [](const F& c) { return c.inv2r_; });
    lanes(out.inv4k_, [](const F& c) { return c.inv4k_; });
    lanes(out.f_min_, [](const F& c) { return c.f_min_; });
    lanes(out.f_max_, [](const F& c) { return c.f_max_; });
    lanes(out.inv_f_, [](const F& c) { return c.inv_f_; });
    lanes(out.rd_, [](const F& c) { return c.rd_; });
    lanes(out.tau_max_, [](const F& c) { return c.tau_max_; });
    lanes(out.inv_tau_, [](const F& c) { return c.inv_tau_; });
    lanes(out.a_, [](const F& c) { return c.a_; });
    lanes(out.side_rd_, [](const F& c) { return c.side_rd_; });
    if (with_low) out.low_ = low_norm(out.v_.x(), out.v_.y(), out.v_.z(), out.W_);
  }
};
/// A thrust's enclosures (direction b3 and length, each with its derivative) into `out`.
inline void fill(const D* b3, const D& fz, ThrustEnclosure& out) {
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
}

}  // namespace vacts::wrench::detail
