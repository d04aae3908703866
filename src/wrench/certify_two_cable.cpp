// The two-cable slack kernel of the certified rays of tension polygons (docs/model.md §11
// "Polygons"): TwoCableFeasibility::slacks_of on doubles and on intervals, the thrust along a
// ray tightened from its geometry, and the rays' batches of 4 and 8 lanes. Compiled with
// -frounding-math -ffp-contract=off, as certify_kernel.cpp.
#include <algorithm>
#include <cfenv>
#include <cmath>
#include <cstddef>

#include "certify_batch.hpp"
#include "certify_interval.hpp"
#include "certify_steps.hpp"
#include "vacts/model/system.hpp"
#include "vacts/wrench/polygon_certify.hpp"

namespace vacts::wrench {

using namespace certify;  // the interval types (src/wrench/certify_interval.hpp)
using detail::direction_of;
using detail::fill;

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
/// On lanes (J = IV<W>) the ray's direction (dx, dy) and the segment's ends [a, b] are per lane,
/// each lane the same operations as I on its own (the selects made per lane). False where the
/// thrust at an end could not be enclosed (for I: nothing tightened, both enclosures hold as
/// they are; on lanes: some lane's, which the caller then evaluates one by one).
template <Interval J>
[[gnu::always_inline]] inline bool tighten_thrust(const TwoCableFeasibility& hc, const Vec3& va,
                                                  const Vec3& vb, const Vec2& p0,
                                                  typename Ops<J>::S dx, typename Ops<J>::S dy,
                                                  typename Ops<J>::S a, typename Ops<J>::S b,
                                                  DT<J>* b3, DT<J>& fz) {
  using O = Ops<J>;
  using S = typename O::S;
  const S zero = O::zero();
  const auto point = [](S c) { return J::raw(-c, c); };  // as I(c)
  // x c with c per lane: J * double lane by lane.
  const auto scale = [&](const J& x, S c) {
    const auto pos = c >= zero;
    return J::raw(pos ? x.nlo * c : x.hi * -c, pos ? x.hi * c : x.nlo * -c);
  };
  const J V[3] = {point(dx) * va.x() + point(dy) * vb.x(), point(dx) * va.y() + point(dy) * vb.y(),
                  point(dx) * va.z() + point(dy) * vb.z()};
  J e[2][3], n[2], along[2][3], fv[2];
  for (int k = 0; k < 2; ++k) {
    const S sk = k == 0 ? a : b;
    const J t[2] = {scale(point(sk), dx) + p0.x(), scale(point(sk), dy) + p0.y()};
    if (!hc.thrust_of(t, e[k], n[k])) return false;
    const J dot = e[k][0] * V[0] + e[k][1] * V[1] + e[k][2] * V[2];
    for (int r = 0; r < 3; ++r)
      along[k][r] = V[r] - dot * e[k][r];  // |f| b3' at the end
    fv[k] = mul_pos(dot, n[k]);            // f . V = |f| (b3 . V)
  }
  // x = x intersected with `range` where `take` holds and the intersection is not empty (as
  // intersect and empty of I: min as std::min writes it).
  const auto tighten = [](J& x, const J& range, auto take) {
    const S nlo = (range.nlo < x.nlo) ? range.nlo : x.nlo;
    const S hi = (range.hi < x.hi) ? range.hi : x.hi;
    const auto keep = take & ((-nlo > hi) == 0);
    x = J::raw(sel(keep, nlo, x.nlo), sel(keep, hi, x.hi));
  };
  const auto always = zero == zero;
  for (int r = 0; r < 3; ++r) {
    const auto rising = (-along[0][r].nlo >= zero) & (-along[1][r].nlo >= zero);
    const auto falling = (along[0][r].hi <= zero) & (along[1][r].hi <= zero);
    tighten(b3[r].v, hull(e[0][r], e[1][r]), rising | falling);
  }
  const auto monotone = (-fv[0].nlo >= zero) | (fv[1].hi <= zero);
  const J h = hull(n[0], n[1]);  // or, where |f| is not monotone, (-inf, the larger top]
  tighten(fz.v, J::raw(sel(monotone, h.nlo, zero + HUGE_VAL), h.hi), always);
  const J dot = b3[0].v * V[0] + b3[1].v * V[1] + b3[2].v * V[2];
  const J inv = reciprocal(fz.v);
  for (int r = 0; r < 3; ++r)
    tighten(b3[r].d, mul_pos(V[r] - dot * b3[r].v, inv), always);
  tighten(fz.d, dot, always);
  return true;
}
}  // namespace

namespace certify {
namespace {
/// The tensions t_k = p0_k + s dir_k (N) at the point s of the ray p0 + s dir, enclosed: one
/// ray alone and the lanes of a batch take them from here, so that both enclose the same real
/// numbers in the same bits.
void ray_tensions(const Vec2& p0, const Vec2& dir, double s, I* t) {
  t[0] = I(s) * dir.x() + p0.x();
  t[1] = I(s) * dir.y() + p0.y();
}
/// The same over s in [a, b], with their derivatives dir_k in s.
void ray_tensions(const Vec2& p0, const Vec2& dir, double a, double b, D* t) {
  const I s(a, b);
  t[0] = D(s * dir.x() + p0.x(), I(dir.x()));
  t[1] = D(s * dir.y() + p0.y(), I(dir.y()));
}
/// The tensions over s in [a, b] (ray_tensions), and the thrust's direction b3 and length |f|
/// over them, tightened from its geometry (tighten_thrust); false where the thrust cannot be
/// enclosed.
bool ray_thrust(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double a, double b,
                D* t, D* b3, D& fz) {
  ray_tensions(p0, dir, a, b, t);
  if (!hc.thrust_of(t, b3, fz)) return false;
  tighten_thrust<I>(hc, hc.cable_direction(0), hc.cable_direction(1), p0, dir.x(), dir.y(), a, b,
                    b3, fz);
  return true;
}
}  // namespace
}  // namespace certify

ThrustEnclosure enclose_ray_thrust(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir,
                                   double a, double b) {
  ThrustEnclosure out;
  if (!(std::isfinite(a) && std::isfinite(b) && a <= b && model::all_finite(p0) &&
        model::all_finite(dir)))
    return out;
  const RoundingGuard guard;
  D t[2], b3[3], fz;
  if (!certify::ray_thrust(hc, p0, dir, a, b, t, b3, fz)) return out;
  out.ok = true;
  fill(b3, fz, out);
  return out;
}

namespace certify {

/// The slacks at the point p0 + s dir of a ray (N, dir a unit direction in the (t_a, t_b)
/// plane), enclosed: the tensions are the enclosures of the real p0_k + s dir_k.
bool ray_point_enclosure(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double s,
                         I* g) {
  I t[2];
  ray_tensions(p0, dir, s, t);
  return hc.slacks_of(t, g);
}

/// The slacks over the points p0 + s dir, s in [a, b], with their derivatives in s (per N).
bool ray_segment_enclosure(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double a,
                           double b, D* g) {
  D t[2], b3[3], fz;
  return ray_thrust(hc, p0, dir, a, b, t, b3, fz) && hc.slacks_from_thrust(t, b3, fz, g);
}

// ---- batches of rays (two cables, docs/model.md §11 "Polygons") --------------------------------
//
// The rays of one polygon share the quadrotor's constants and differ in their direction, which
// enters only the tensions t_k = p0_k + s dir_k and their derivatives dir_k: each lane's tensions
// are enclosed by ray_tensions, as one ray alone encloses them (scalar, then packed),
// and the thrust's geometric tightening takes its direction V and ends per lane (tighten_thrust
// on lanes); the rest of the kernel runs on the lanes with the quadrotor's constants. Each lane
// is bitwise its one-by-one enclosure (tests compare them with memcmp).

/// The slacks at W pairs of tensions (t_a, t_b) = (ta[l], tb[l]), plain intervals (the points of
/// rays, or boxes of tensions): ok[l], out[l * 10 + k], each lane bitwise hc.slacks_of on its own
/// pair.
template <int W>
[[gnu::always_inline]] inline void tension_lanes(const TwoCableFeasibility& hc, const I* ta,
                                                 const I* tb, bool* ok, I* out) {
  constexpr int K = kRaySlacks;
  typename IV<W>::V nlo[2], hi[2];
  for (int l = 0; l < W; ++l) {
    nlo[0][l] = ta[l].nlo;
    hi[0][l] = ta[l].hi;
    nlo[1][l] = tb[l].nlo;
    hi[1][l] = tb[l].hi;
  }
  const IV<W> t[2] = {IV<W>::raw(nlo[0], hi[0]), IV<W>::raw(nlo[1], hi[1])};
  IV<W> g[K];
  if (hc.slacks_of(t, g)) {
    for (int l = 0; l < W; ++l) {
      ok[l] = true;
      for (int k = 0; k < hc.count(); ++k)
        out[l * K + k] = g[k].lane(l);
    }
    return;
  }
  for (int l = 0; l < W; ++l) {  // the kernel's selects disagree between lanes: one by one
    const I t1[2] = {ta[l], tb[l]};
    ok[l] = hc.slacks_of(t1, out + static_cast<std::ptrdiff_t>(l) * K);
  }
}

/// W segments s in [a[l], b[l]] of the rays p0 + s dir[l], with derivatives in s.
template <int W>
[[gnu::always_inline]] inline void ray_segment_lanes(const TwoCableFeasibility& hc, const Vec2& p0,
                                                     const Vec2* dir, const double* a,
                                                     const double* b, bool* ok, D* out) {
  constexpr int K = kRaySlacks;
  using V = typename IV<W>::V;
  V nlo[2], hi[2], dnlo[2], dhi[2], dx, dy, av, bv;
  for (int l = 0; l < W; ++l) {
    D tl[2];
    ray_tensions(p0, dir[l], a[l], b[l], tl);
    for (int k = 0; k < 2; ++k) {
      nlo[k][l] = tl[k].v.nlo;
      hi[k][l] = tl[k].v.hi;
      dnlo[k][l] = tl[k].d.nlo;
      dhi[k][l] = tl[k].d.hi;
    }
    dx[l] = dir[l].x();
    dy[l] = dir[l].y();
    av[l] = a[l];
    bv[l] = b[l];
  }
  const DV<W> t[2] = {DV<W>(IV<W>::raw(nlo[0], hi[0]), IV<W>::raw(dnlo[0], dhi[0])),
                      DV<W>(IV<W>::raw(nlo[1], hi[1]), IV<W>::raw(dnlo[1], dhi[1]))};
  DV<W> b3[3], fz, g[K];
  if (hc.thrust_of(t, b3, fz) &&
      tighten_thrust<IV<W>>(hc, hc.cable_direction(0), hc.cable_direction(1), p0, dx, dy, av, bv,
                            b3, fz) &&
      hc.slacks_from_thrust(t, b3, fz, g)) {
    for (int l = 0; l < W; ++l) {
      ok[l] = true;
      for (int k = 0; k < hc.count(); ++k)
        out[l * K + k] = D(g[k].v.lane(l), g[k].d.lane(l));
    }
    return;
  }
  for (int l = 0; l < W; ++l) {
    ok[l] =
        ray_segment_enclosure(hc, p0, dir[l], a[l], b[l], out + static_cast<std::ptrdiff_t>(l) * K);
  }
}

#if defined(__GNUC__) && defined(__x86_64__)
[[gnu::target("avx2"), gnu::flatten]] void tensions4(const TwoCableFeasibility& hc, const I* ta,
                                                     const I* tb, bool* ok, I* out) {
  tension_lanes<4>(hc, ta, tb, ok, out);
}
[[gnu::target("avx2"), gnu::flatten]] void ray_segments4(const TwoCableFeasibility& hc,
                                                         const Vec2& p0, const Vec2* dir,
                                                         const double* a, const double* b, bool* ok,
                                                         D* out) {
  ray_segment_lanes<4>(hc, p0, dir, a, b, ok, out);
}
[[gnu::target("avx512f,avx512dq,avx512vl"), gnu::flatten]] void tensions8(
    const TwoCableFeasibility& hc, const I* ta, const I* tb, bool* ok, I* out) {
  tension_lanes<8>(hc, ta, tb, ok, out);
}
[[gnu::target("avx512f,avx512dq,avx512vl"), gnu::flatten]] void ray_segments8(
    const TwoCableFeasibility& hc, const Vec2& p0, const Vec2* dir, const double* a,
    const double* b, bool* ok, D* out) {
  ray_segment_lanes<8>(hc, p0, dir, a, b, ok, out);
}
#endif

namespace {
/// n items `lanes` at a time (8 or 4; 1: one by one): pack(l, j) puts item j in lane l of a
/// batch (the lanes past the last item repeat it: their results are dropped, and a repeated lane
/// agrees with its item at every select, so it never splits a batch), run(ok, g) evaluates the
/// batch into 8 x kRaySlacks results, whose lanes are copied to ok[j], out[j * kRaySlacks + k];
/// one(j, out) evaluates item j alone.
template <class E, class Pack, class Run, class One>
void in_batches(const TwoCableFeasibility& hc, int n, int lanes, bool* ok, E* out, Pack&& pack,
                Run&& run, One&& one) {
  constexpr int K = kRaySlacks;
  bool okv[8];
  E g[8 * K];
  for (int i = 0; i < n; i += lanes) {
    const int m = std::min(lanes, n - i);
#if defined(__GNUC__) && defined(__x86_64__)
    if (lanes > 1) {
      for (int l = 0; l < lanes; ++l)
        pack(l, i + std::min(l, m - 1));
      run(okv, g);
      for (int l = 0; l < m; ++l) {
        ok[i + l] = okv[l];
        const std::ptrdiff_t from = static_cast<std::ptrdiff_t>(l) * K;
        std::copy(g + from, g + from + hc.count(), out + static_cast<std::ptrdiff_t>(i + l) * K);
      }
      continue;
    }
#endif
    for (int l = 0; l < m; ++l)
      ok[i + l] = one(i + l, out + static_cast<std::ptrdiff_t>(i + l) * K);
  }
}
}  // namespace

void tensions_batch(const TwoCableFeasibility& hc, const I* ta, const I* tb, int n, int lanes,
                    bool* ok, I* out) {
  I av[8], bv[8];
  in_batches(
      hc, n, lanes, ok, out,
      [&](int l, int j) {
        av[l] = ta[j];
        bv[l] = tb[j];
      },
      [&]([[maybe_unused]] bool* okv, [[maybe_unused]] I* g) {
#if defined(__GNUC__) && defined(__x86_64__)
        lanes == 8 ? tensions8(hc, av, bv, okv, g) : tensions4(hc, av, bv, okv, g);
#endif
      },
      [&](int j, I* o) {
        const I t[2] = {ta[j], tb[j]};
        return hc.slacks_of(t, o);
      });
}

void ray_points_batch(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2* dir,
                      const double* s, int n, int lanes, bool* ok, I* out) {
  // The tensions as ray_point_enclosure encloses them.
  I ta[8], tb[8];
  for (int i = 0; i < n; i += 8) {
    const int m = std::min(8, n - i);
    for (int l = 0; l < m; ++l) {
      I t[2];
      ray_tensions(p0, dir[i + l], s[i + l], t);
      ta[l] = t[0];
      tb[l] = t[1];
    }
    tensions_batch(hc, ta, tb, m, lanes, ok + i, out + static_cast<std::ptrdiff_t>(i) * kRaySlacks);
  }
}

void ray_segments_batch(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2* dir,
                        const double* a, const double* b, int n, int lanes, bool* ok, D* out) {
  Vec2 dv[8];
  double av[8], bv[8];
  in_batches(
      hc, n, lanes, ok, out,
      [&](int l, int j) {
        dv[l] = dir[j];
        av[l] = a[j];
        bv[l] = b[j];
      },
      [&]([[maybe_unused]] bool* okv, [[maybe_unused]] D* g) {
#if defined(__GNUC__) && defined(__x86_64__)
        lanes == 8 ? ray_segments8(hc, p0, dv, av, bv, okv, g)
                   : ray_segments4(hc, p0, dv, av, bv, okv, g);
#endif
      },
      [&](int j, D* o) { return ray_segment_enclosure(hc, p0, dir[j], a[j], b[j], o); });
}

int ray_batch_lanes() {
  return has_avx512() ? 8 : (has_avx2() ? 4 : 1);
}

}  // namespace certify

}  // namespace vacts::wrench
