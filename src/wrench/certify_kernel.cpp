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
#include "vacts/wrench/polygon_certify.hpp"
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

namespace detail {
/// The steps of the slack kernels that do not depend on how many cables a quadrotor holds, on
/// the constants of one leg (SingleCableFeasibility): written once, inlined into each kernel.
struct CertifySteps {
  using C = SingleCableFeasibility;
  /// The body frame of b3: c = b3 x d (d = (cos yaw, sin yaw, 0)), 1 / |c|, b3 . d and R^T e3 =
  /// (b1_z, b2_z, b3_z).
  template <class T>
  struct Body {
    T cx, cy, cz, inv_nc, bd, e[3];
  };
  /// False where |c|^2 is not above 1e-24 over all of T (no attitude, or not proven).
  template <class T>
  [[gnu::always_inline]] static bool body(const C& c, const T* b3, Body<T>& o) {
    using std::sqrt;
    const double cyaw = c.cy_, syaw = c.sy_;
    o.cx = -(b3[2] * syaw);
    o.cy = b3[2] * cyaw;
    o.cz = b3[0] * syaw - b3[1] * cyaw;
    const T c2 = sq(o.cx) + sq(o.cy) + sq(o.cz);
    if (above(c2, 1e-24) != 1) return false;
    o.inv_nc = 1.0 / sqrt(c2);
    o.bd = b3[0] * cyaw + b3[1] * syaw;  // b3 . d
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
  template <class T>
  [[gnu::always_inline]] static void in_body(const C& c, const Body<T>& o, const T* b3, T* vb) {
    const double vx = c.v_.x(), vy = c.v_.y(), vz = c.v_.z();
    const T vb2 = b3[0] * vx + b3[1] * vy + b3[2] * vz;
    vb[0] = mul_pos(minus(DotDv{c.cy_, c.sy_, vx, vy}, o.bd * vb2), o.inv_nc);
    vb[1] = mul_pos(o.cx * vx + o.cy * vy + o.cz * vz, o.inv_nc);
    vb[2] = vb2;
  }
  /// The weight's moment about the body origin, m_j g0 x_G x R^T e3 (N m).
  template <class T>
  [[gnu::always_inline]] static void weight_moment(const C& c, const Body<T>& o, T* m) {
    const double gx = c.WxG_.x(), gy = c.WxG_.y(), gz = c.WxG_.z();
    m[0] = gy * o.e[2] - gz * o.e[1];
    m[1] = gz * o.e[0] - gx * o.e[2];
    m[2] = gx * o.e[1] - gy * o.e[0];
  }
  /// The leg's coincident point x_I (F_j, m) and winch torque tau (N m) at tension t, its cable
  /// in the body frame vb (tangent exit as §3, fixed exit t r_d, attachment 0); false where the
  /// tangent exit's direction degenerates for some t and not others.
  template <class T>
  [[gnu::always_inline]] static bool exit_point(const C& c, const T& t, const T* vb, T* xI,
                                                T& tau) {
    using std::sqrt;
    if (c.exit_ == ExitKind::tangent) {
      const Mat3& Rw = c.Rw_;
      const T dy = -(Rw(0, 1) * vb[0] + Rw(1, 1) * vb[1] + Rw(2, 1) * vb[2]);
      const T dz = -(Rw(0, 2) * vb[0] + Rw(1, 2) * vb[1] + Rw(2, 2) * vb[2]);
      const T dp2 = sq(dy) + sq(dz);
      const int exits = above(dp2, 1e-18);
      if (exits < 0) return false;
      T wy(0.0), wz(0.0);
      tau = T(0.0);
      if (exits == 1) {
        const T dp = sqrt(dp2);
        const T k = c.side_rd_ / dp;
        wy = -(k * dz);
        wz = k * dy;
        tau = mul_pos(t * c.rd_, dp);
      }
      for (int r = 0; r < 3; ++r)
        xI[r] = c.xw_[r] + (T(Rw(r, 0)) * c.a_ + Rw(r, 1) * wy + Rw(r, 2) * wz);
    } else {
      tau = t * (c.exit_ == ExitKind::fixed ? c.rd_ : 0.0);
      for (int r = 0; r < 3; ++r)
        xI[r] = T(c.point_[r]);
    }
    return true;
  }
  /// The 8 propeller slacks from |f| (N) and the body moment m (N m): the forces M^-1 [|f|; m].
  template <class T>
  [[gnu::always_inline]] static void propeller_slacks(const C& c, const T& fz, const T* m, T* out) {
    const T yaw = m[2] * c.inv4k_, roll = m[0] * c.inv2r_, pitch = m[1] * c.inv2r_;
    const T q = 0.25 * fz;
    const T fp[4] = {q - yaw - pitch, q + yaw + roll, q - yaw + pitch, q + yaw - roll};
    const double inv_f = c.inv_f_, f_min = c.f_min_, f_max = c.f_max_;
    for (int k = 0; k < 4; ++k) {
      out[k] = (fp[k] - f_min) * inv_f;
      out[4 + k] = (f_max - fp[k]) * inv_f;
    }
  }
  /// The winch slack of torque tau (N m).
  template <class T>
  [[gnu::always_inline]] static T winch_slack(const C& c, const T& tau) {
    return (c.tau_max_ - tau) * c.inv_tau_;
  }
};
}  // namespace detail

template <class T>
bool SingleCableFeasibility::slacks_of(const T& t, T* out) const {
  // The steps of `kernel` (docs/model.md §4, attitude as attitude_from_thrust_t, tangent exit as
  // §3) in the same order, on T (the thrust's direction over a segment with derivatives from its
  // geometry: thrust_of). A select the kernel makes per point is made here only where it holds
  // over the whole interval; where it does not, the enclosure is refused (returns false).
  using St = detail::CertifySteps;
  T b3[3], fz;
  if (thrust_of(t, v_.x(), v_.y(), v_.z(), W_, b3, fz) < 1) return false;
  St::Body<T> o;
  if (!St::body(*this, b3, o)) return false;
  T vb[3], mb[3], xI[3], tau;
  St::in_body(*this, o, b3, vb);
  St::weight_moment(*this, o, mb);
  if (!St::exit_point(*this, t, vb, xI, tau)) return false;
  // t * (...): with t >= 0 (always, on ranges from tension_min >= 0) a product with a
  // non-negative factor, and for the derivative (t x)' = x + t x' (T is seeded with t' = 1).
  const bool t_nonneg = nonneg(t);
  const auto times = [&](const T& x) { return t_nonneg ? times_t(t, x) : t * x; };
  const T m[3] = {mb[0] + times(xI[1] * vb[2] - xI[2] * vb[1]),
                  mb[1] + times(xI[2] * vb[0] - xI[0] * vb[2]),
                  mb[2] + times(xI[0] * vb[1] - xI[1] * vb[0])};
  St::propeller_slacks(*this, fz, m, out);
  if (count() == 9) out[8] = St::winch_slack(*this, tau);
  return true;
}

template bool SingleCableFeasibility::slacks_of<double>(const double&, double*) const;

// ---- two cables on one quadrotor (the rays of a tension polygon, docs/model.md §11) -----------

namespace {
/// Quadrotor q with its cable k alone in the first slot (the constants of that leg).
QuadStaticsModel one_cable(const QuadStaticsModel& q, int k) {
  QuadStaticsModel o = q;
  o.s = 1;
  o.cable[0] = q.cable[static_cast<size_t>(k)];
  return o;
}
}  // namespace

TwoCableFeasibility::TwoCableFeasibility(const QuadStaticsModel& q)
    : leg_{SingleCableFeasibility(one_cable(q, 0)), SingleCableFeasibility(one_cable(q, 1))} {}

template <class T>
bool TwoCableFeasibility::slacks_of(const T* t, T* out) const {
  // quad_statics (docs/model.md §4) with two cables, the steps of SingleCableFeasibility::slacks_of
  // for each cable, the thrust step by step: f = W e3 + t_a v_a + t_b v_b, b3 = f / |f|; m_b = W
  // x_G x R^T e3 + sum_k t_k (x_I,k x R^T v_k); the propeller forces M^-1 [|f|; m_b]; the winch
  // torques. A select the double evaluation makes per point is made here only where it holds
  // over the whole interval; where it does not, the enclosure is refused (returns false).
  T b3[3], fz;
  if (!thrust_of(t, b3, fz)) return false;
  return slacks_from_thrust(t, b3, fz, out);
}

template <class T>
bool TwoCableFeasibility::thrust_of(const T* t, T* b3, T& fz) const {
  const Vec3 &va = leg_[0].v_, &vb = leg_[1].v_;
  const T fx = t[0] * va.x() + t[1] * vb.x();
  const T fy = t[0] * va.y() + t[1] * vb.y();
  const T fzc = (t[0] * va.z() + t[1] * vb.z()) + leg_[0].W_;
  const T n2 = sq(fx) + sq(fy) + sq(fzc);
  if (above(n2, 1e-24) != 1) return false;
  direction_of(fx, fy, fzc, n2, b3, fz);
  return true;
}

template <class T>
bool TwoCableFeasibility::slacks_from_thrust(const T* t, const T* b3, const T& fz, T* out) const {
  using St = detail::CertifySteps;
  const SingleCableFeasibility& a = leg_[0];
  St::Body<T> o;
  if (!St::body(a, b3, o)) return false;
  T m[3], tau[2];
  St::weight_moment(a, o, m);
  for (int k = 0; k < 2; ++k) {
    T vb[3], xI[3];
    St::in_body(leg_[k], o, b3, vb);
    if (!St::exit_point(leg_[k], t[k], vb, xI, tau[k])) return false;
    // t_k (x_I x v_b): the tensions vary along a ray together (t_k' = its direction's
    // component), so the general product.
    m[0] = m[0] + t[k] * (xI[1] * vb[2] - xI[2] * vb[1]);
    m[1] = m[1] + t[k] * (xI[2] * vb[0] - xI[0] * vb[2]);
    m[2] = m[2] + t[k] * (xI[0] * vb[1] - xI[1] * vb[0]);
  }
  St::propeller_slacks(a, fz, m, out);
  if (count() == 10) {
    out[8] = St::winch_slack(leg_[0], tau[0]);
    out[9] = St::winch_slack(leg_[1], tau[1]);
  }
  return true;
}

template bool TwoCableFeasibility::slacks_of<double>(const double*, double*) const;
// Plain intervals over boxes of tensions (polygon_certify.cpp's emptiness proof).
template bool TwoCableFeasibility::slacks_of<I>(const I*, I*) const;

namespace {
/// The thrust's direction b3 and length |f| over the segment s in [a, b] of a ray p0 + s dir of
/// the (t_a, t_b) plane, tightened from its geometry (docs/model.md §11 "Polygons"): f(s) = W e3
/// + t_a(s) v_a + t_b(s) v_b moves along a line, f(a) + (s - a) V with V = dir_a v_a + dir_b
/// v_b, so b3 turns monotonically in one plane by an angle below pi (|f| > 0 on the segment).
/// A component b3_e is then a sinusoid of that angle whose derivative's zeros are pi apart: where
/// the derivative, (V - (b3 . V) b3)_e / |f|, has one sign at both ends (enclosed there as
/// points), the component is monotone and its range is the hull of its end values. |f|^2 is
/// convex in s: its top is an end's, and its bottom too where f . V (increasing in s) has one
/// sign. The derivatives are b3' = (V - (b3 . V) b3) / |f| and |f|' = b3 . V over those ranges.
/// Each range is intersected with the step-by-step enclosure `b3`, `fz` (both hold).
void tighten_thrust(const TwoCableFeasibility& hc, const Vec3& va, const Vec3& vb, const Vec2& p0,
                    const Vec2& dir, double a, double b, D* b3, D& fz) {
  const I V[3] = {I(dir.x()) * va.x() + I(dir.y()) * vb.x(),
                  I(dir.x()) * va.y() + I(dir.y()) * vb.y(),
                  I(dir.x()) * va.z() + I(dir.y()) * vb.z()};
  I e[2][3], n[2], along[2][3], fv[2];
  for (int k = 0; k < 2; ++k) {
    const double sk = k == 0 ? a : b;
    const I t[2] = {I(sk) * dir.x() + p0.x(), I(sk) * dir.y() + p0.y()};
    if (!hc.thrust_of(t, e[k], n[k])) return;
    const I dot = e[k][0] * V[0] + e[k][1] * V[1] + e[k][2] * V[2];
    for (int r = 0; r < 3; ++r)
      along[k][r] = V[r] - dot * e[k][r];  // |f| b3' at the end
    fv[k] = mul_pos(dot, n[k]);            // f . V = |f| (b3 . V)
  }
  const auto tighten = [](I& x, const I& range) {
    const I y = intersect(x, range);
    if (!empty(y)) x = y;
  };
  for (int r = 0; r < 3; ++r) {
    const bool rising = along[0][r].lower() >= 0.0 && along[1][r].lower() >= 0.0;
    const bool falling = along[0][r].upper() <= 0.0 && along[1][r].upper() <= 0.0;
    if (rising || falling) tighten(b3[r].v, hull(e[0][r], e[1][r]));
  }
  const bool monotone = fv[0].lower() >= 0.0 || fv[1].upper() <= 0.0;
  tighten(fz.v, monotone ? hull(n[0], n[1]) : I(-HUGE_VAL, std::max(n[0].upper(), n[1].upper())));
  const I dot = b3[0].v * V[0] + b3[1].v * V[1] + b3[2].v * V[2];
  const I inv = reciprocal(fz.v);
  for (int r = 0; r < 3; ++r)
    tighten(b3[r].d, mul_pos(V[r] - dot * b3[r].v, inv));
  tighten(fz.d, dot);
}
}  // namespace

namespace {
/// A thrust's enclosures (direction b3 and length, each with its derivative) into `out`.
void fill(const D* b3, const D& fz, ThrustEnclosure& out) {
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
}  // namespace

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
  fill(b3, fz, out);
  return out;
}

ThrustEnclosure enclose_ray_thrust(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir,
                                   double a, double b) {
  ThrustEnclosure out;
  if (!(std::isfinite(a) && std::isfinite(b) && a <= b && model::all_finite(p0) &&
        model::all_finite(dir)))
    return out;
  const RoundingGuard guard;
  const I s(a, b);
  const D t[2] = {D(s * dir.x() + p0.x(), I(dir.x())), D(s * dir.y() + p0.y(), I(dir.y()))};
  D b3[3], fz;
  if (!hc.thrust_of(t, b3, fz)) return out;
  tighten_thrust(hc, hc.cable_direction(0), hc.cable_direction(1), p0, dir, a, b, b3, fz);
  out.ok = true;
  fill(b3, fz, out);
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

/// The slacks at the point p0 + s dir of a ray (N, dir a unit direction in the (t_a, t_b)
/// plane), enclosed: the tensions are the enclosures of the real p0_k + s dir_k.
bool ray_point_enclosure(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double s,
                         I* g) {
  const I t[2] = {I(s) * dir.x() + p0.x(), I(s) * dir.y() + p0.y()};
  return hc.slacks_of(t, g);
}

/// The slacks over the points p0 + s dir, s in [a, b], with their derivatives in s (per N).
bool ray_segment_enclosure(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double a,
                           double b, D* g) {
  const I s(a, b);
  const D t[2] = {D(s * dir.x() + p0.x(), I(dir.x())), D(s * dir.y() + p0.y(), I(dir.y()))};
  D b3[3], fz;
  if (!hc.thrust_of(t, b3, fz)) return false;
  tighten_thrust(hc, hc.cable_direction(0), hc.cable_direction(1), p0, dir, a, b, b3, fz);
  return hc.slacks_from_thrust(t, b3, fz, g);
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
