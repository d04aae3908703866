// The interval enclosures of certified tension intervals (docs/model.md §11): the kernel's steps on
// intervals (SingleCableFeasibility::slacks_of<T>, its steps in certify_steps.hpp) and their
// batches of 2, 4 and 8 lanes; the two-cable kernel of the polygons' rays is
// certify_two_cable.cpp. This file
// is compiled with -frounding-math -ffp-contract=off: the interval operations run with the
// rounding mode set upward, and the compiler must neither fold nor reorder them under the
// assumption of round-to-nearest, nor contract a * b + c into one rounding (AVX-512F has FMAs).
#include <algorithm>
#include <cfenv>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "certify_batch.hpp"
#include "certify_interval.hpp"
#include "certify_steps.hpp"
#include "vacts/model/system.hpp"
#include "vacts/wrench/tension_certify.hpp"
#if __has_include(<valgrind/valgrind.h>)
#include <valgrind/valgrind.h>
#endif

namespace vacts::wrench {

using namespace certify;  // the interval types (src/wrench/certify_interval.hpp)
using detail::fill;
using detail::thrust_of;

template <class T>
bool SingleCableFeasibility::slacks_of(const T& t, T* out) const {
  return detail::CertifySteps::one_cable(*this, t, out);
}

template bool SingleCableFeasibility::slacks_of<double>(const double&, double*) const;

ThrustEnclosure enclose_thrust(const Vec3& v, double W, double a, double b) {
  ThrustEnclosure out;
  if (!(std::isfinite(a) && std::isfinite(b) && a <= b && std::isfinite(W) && W > 0.0 &&
        model::all_finite(v)))
    return out;
  const RoundingGuard guard;
  D b3[3], fz, along;
  const int r =
      thrust_of(D(I(a, b), I(1.0)), v.x(), v.y(), v.z(), W, b3, fz, detail::ComputeLow{}, &along);
  if (r < 1) return out;
  out.ok = true;
  out.geometric = r == 2;
  fill(b3, fz, out);
  out.along_lower = along.v.lower();
  out.along_upper = along.v.upper();
  out.dalong_lower = along.d.lower();
  out.dalong_upper = along.d.upper();
  return out;
}

UnitEnclosure enclose_exit_direction(double y0, double y1, double z0, double z1, double a,
                                     double b) {
  UnitEnclosure out;
  if (!(std::isfinite(y0) && std::isfinite(y1) && std::isfinite(z0) && std::isfinite(z1) &&
        std::isfinite(a) && std::isfinite(b) && a <= b))
    return out;
  const RoundingGuard guard;
  const D t(I(a, b), I(1.0));
  const D y = t * y1 + y0, z = t * z1 + z0;
  const D n2 = sq(y) + sq(z);
  if (above(n2, 1e-18) != 1) return out;
  D u[2];
  detail::CertifySteps::unit(t, y, z, sqrt(n2), u[0], u[1]);
  out.ok = true;
  out.form = dominant(y.v, z.v);
  for (int i = 0; i < 2; ++i) {
    out.lower[i] = u[i].v.lower();
    out.upper[i] = u[i].v.upper();
    out.dlower[i] = u[i].d.lower();
    out.dupper[i] = u[i].d.upper();
  }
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

/// The bounds of 8 intervals x as (-lower, upper) pairs, lanes 0-3 in `lo`, lanes 4-7 in `hi`
/// (store_lanes).
[[gnu::always_inline]] inline void bound_pairs(const IV<8>& x, IV<8>::V& lo, IV<8>::V& hi) {
  lo = __builtin_shufflevector(x.nlo, x.hi, 0, 8, 1, 9, 2, 10, 3, 11);
  hi = __builtin_shufflevector(x.nlo, x.hi, 4, 12, 5, 13, 6, 14, 7, 15);
}
/// Lanes 0..W) of W intervals x (plain, or with derivatives) into out[l * 9], l = 0..W) (a
/// lane's 9 slacks are adjacent): for 8 lanes by shuffles, a 16- or 32-byte store per lane, where
/// a loop over the lanes read each bound back from the vectors spilled to the stack (perf: with
/// the gathers of the lanes' constants, most of the batches' scalar work). Moves only: the same
/// bits.
template <int W>
[[gnu::always_inline]] inline void store_lanes(const IV<W>& x, I* out) {
  if constexpr (W == 8) {
    using V2 = double __attribute__((vector_size(16)));
    IV<8>::V p, q;
    bound_pairs(x, p, q);
    const V2 r[8] = {__builtin_shufflevector(p, p, 0, 1), __builtin_shufflevector(p, p, 2, 3),
                     __builtin_shufflevector(p, p, 4, 5), __builtin_shufflevector(p, p, 6, 7),
                     __builtin_shufflevector(q, q, 0, 1), __builtin_shufflevector(q, q, 2, 3),
                     __builtin_shufflevector(q, q, 4, 5), __builtin_shufflevector(q, q, 6, 7)};
    for (int l = 0; l < 8; ++l)
      std::memcpy(out + static_cast<std::ptrdiff_t>(l) * 9, &r[l], sizeof(I));
  } else {
    for (int l = 0; l < W; ++l)
      out[static_cast<std::ptrdiff_t>(l) * 9] = x.lane(l);
  }
}
template <int W>
[[gnu::always_inline]] inline void store_lanes(const DV<W>& x, D* out) {
  static_assert(sizeof(D) == 4 * sizeof(double), "a D is its value's bounds, then its slope's");
  if constexpr (W == 8) {
    using V4 = double __attribute__((vector_size(32)));
    IV<8>::V vp, vq, dp, dq;
    bound_pairs(x.v, vp, vq);
    bound_pairs(x.d, dp, dq);
    const V4 r[8] = {__builtin_shufflevector(vp, dp, 0, 1, 8, 9),
                     __builtin_shufflevector(vp, dp, 2, 3, 10, 11),
                     __builtin_shufflevector(vp, dp, 4, 5, 12, 13),
                     __builtin_shufflevector(vp, dp, 6, 7, 14, 15),
                     __builtin_shufflevector(vq, dq, 0, 1, 8, 9),
                     __builtin_shufflevector(vq, dq, 2, 3, 10, 11),
                     __builtin_shufflevector(vq, dq, 4, 5, 12, 13),
                     __builtin_shufflevector(vq, dq, 6, 7, 14, 15)};
    for (int l = 0; l < 8; ++l)
      std::memcpy(out + static_cast<std::ptrdiff_t>(l) * 9, &r[l], sizeof(D));
  } else {
    for (int l = 0; l < W; ++l)
      out[static_cast<std::ptrdiff_t>(l) * 9] = D(x.v.lane(l), x.d.lane(l));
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
    for (int l = 0; l < W; ++l)
      ok[l] = true;
    for (int k = 0; k < nc; ++k)
      store_lanes(g[k], out + k);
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
    for (int l = 0; l < W; ++l)
      ok[l] = true;
    for (int k = 0; k < nc; ++k)
      store_lanes(g[k], out + k);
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
namespace {
/// Whether the program runs under Valgrind (its client request RUNNING_ON_VALGRIND, from the
/// valgrind package's header at build time; false without it).
bool running_on_valgrind() {
#ifdef RUNNING_ON_VALGRIND
  return RUNNING_ON_VALGRIND != 0;
#else
  return false;
#endif
}
}  // namespace
// Under Valgrind (which reports no AVX-512) the SSE2 batches: Valgrind 3.19 does not decode the
// VEX form of vmovq xmm, xmm (66 0F D6) that GCC 12 emits in places of the AVX2 batches (which
// ones depends on register allocation: docs/reliability.md); the bounds are the same bit for bit
// at every width.
bool has_avx2() {
  static const bool avx2 = __builtin_cpu_supports("avx2") && !running_on_valgrind();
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

/// W points t[l] or segments [a[l], b[l]] of the cables hc[l] at once, each lane its own cable's
/// constants (c, loaded from hc): lane by lane the one-by-one enclosure. A batch the kernel
/// refuses (its selects disagree between lanes) is evaluated lane by lane.
template <int W>
[[gnu::always_inline]] inline void cable_point_enclosures(const detail::LaneCables<W>& c,
                                                          const SingleCableFeasibility* const* hc,
                                                          const double* t, bool* ok, I* out) {
  const int nc = c.count();
  typename IV<W>::V tv;
  for (int l = 0; l < W; ++l)
    tv[l] = t[l];
  IV<W> g[9];
  if (detail::CertifySteps::one_cable(c, IV<W>::of(tv, tv), g)) {
    for (int l = 0; l < W; ++l)
      ok[l] = true;
    for (int k = 0; k < nc; ++k)
      store_lanes(g[k], out + k);
    return;
  }
  for (int l = 0; l < W; ++l)
    ok[l] = point_enclosure(*hc[l], t[l], out + static_cast<std::ptrdiff_t>(l) * 9);
}
template <int W>
[[gnu::always_inline]] inline void cable_segment_enclosures(const detail::LaneCables<W>& c,
                                                            const SingleCableFeasibility* const* hc,
                                                            const double* a, const double* b,
                                                            bool* ok, D* out) {
  const int nc = c.count();
  typename IV<W>::V av, bv;
  for (int l = 0; l < W; ++l) {
    av[l] = a[l];
    bv[l] = b[l];
  }
  DV<W> g[9];
  if (detail::CertifySteps::one_cable(c, DV<W>(IV<W>::of(av, bv), IV<W>(1.0)), g)) {
    for (int l = 0; l < W; ++l)
      ok[l] = true;
    for (int k = 0; k < nc; ++k)
      store_lanes(g[k], out + k);
    return;
  }
  for (int l = 0; l < W; ++l)
    ok[l] = segment_enclosure(*hc[l], a[l], b[l], out + static_cast<std::ptrdiff_t>(l) * 9);
}

/// One batch of W lanes of CableBatch from lane i: its points (if i < np, the points it evaluates
/// as points) and its segments (if i < ns, with the points moved into them), the lanes' constants
/// loaded once where both have the same cables.
template <int W>
[[gnu::always_inline]] inline void cable_batch(CableBatch& e, int i, int np, int ns) {
  const bool points = i < np, segments = i < ns;
  const bool same = points && segments && std::equal(e.ph + i, e.ph + i + W, e.sh + i);
  detail::LaneCables<W> c;
  if (points) {
    detail::CertifySteps::load<W>(e.ph + i, c, same);
    cable_point_enclosures<W>(c, e.ph + i, e.pt + i, e.okp + i,
                              e.gp + static_cast<std::ptrdiff_t>(i) * 9);
  }
  if (segments) {
    if (!same) detail::CertifySteps::load<W>(e.sh + i, c, true);
    cable_segment_enclosures<W>(c, e.sh + i, e.sa + i, e.sb + i, e.oks + i,
                                e.gs + static_cast<std::ptrdiff_t>(i) * 9);
  }
}
[[gnu::noinline]] void cable_batch2(CableBatch& e, int i, int np, int ns) {
  cable_batch<2>(e, i, np, ns);
}
#if defined(__GNUC__) && defined(__x86_64__)
[[gnu::target("avx2"), gnu::flatten, gnu::noinline]] void cable_batch4(CableBatch& e, int i, int np,
                                                                       int ns) {
  cable_batch<4>(e, i, np, ns);
}
[[gnu::target("avx512f,avx512dq,avx512vl"), gnu::flatten, gnu::noinline]] void cable_batch8(
    CableBatch& e, int i, int np, int ns) {
  cable_batch<8>(e, i, np, ns);
}
#else
void cable_batch4(CableBatch& e, int i, int np, int ns) {
  cable_batch2(e, i, np, ns);
  cable_batch2(e, i + 2, np, ns);
}
void cable_batch8(CableBatch& e, int i, int np, int ns) {
  cable_batch4(e, i, np, ns);
  cable_batch4(e, i + 4, np, ns);
}
#endif

void CableBatch::evaluate() {
  if (np == 0 && ns == 0) return;
  const int width = batch_lanes();
  // One exit kind for every lane (a select of the kernel), else one by one.
  bool together = true;
  const SingleCableFeasibility* first = np > 0 ? ph[0] : sh[0];
  const auto same_kind = [first](const SingleCableFeasibility* h) {
    return h->count() == first->count() &&
           detail::CertifySteps::exit_of(*h) == detail::CertifySteps::exit_of(*first);
  };
  for (int l = 0; l < np; ++l)
    together = together && same_kind(ph[l]);
  for (int l = 0; l < ns; ++l)
    together = together && same_kind(sh[l]);
  if (!together) {
    for (int l = 0; l < np; ++l)
      okp[l] = point_enclosure(*ph[l], pt[l], gp + static_cast<std::ptrdiff_t>(l) * 9);
    for (int l = 0; l < ns; ++l)
      oks[l] = segment_enclosure(*sh[l], sa[l], sb[l], gs + static_cast<std::ptrdiff_t>(l) * 9);
    return;
  }
  // The points past the last whole batch of points go into the segments' last batch where it has
  // room for them, as segments [t, t], whose value part is bitwise the point's plain enclosure
  // (no derivative enters a value): one batch fewer (a row of the case study: 9 points and 6
  // segments in two batches of 8).
  const int rem = np % width, spare = ns % width == 0 ? 0 : width - ns % width;
  const int moved = rem > 0 && rem <= spare ? rem : 0;
  const int n_points = np - moved, n_segments = ns + moved;
  for (int i = 0; i < moved; ++i) {
    sh[ns + i] = ph[n_points + i];
    sa[ns + i] = sb[ns + i] = pt[n_points + i];
  }
  // Pad to whole batches, the last item repeated.
  const auto pad = [width](const SingleCableFeasibility** h, double* x, double* y, int n) {
    const int padded = (n + width - 1) / width * width;
    for (int l = n; l < padded && n > 0; ++l) {
      h[l] = h[n - 1];
      x[l] = x[n - 1];
      if (y != nullptr) y[l] = y[n - 1];
    }
  };
  pad(ph, pt, nullptr, n_points);
  pad(sh, sa, sb, n_segments);
  for (int i = 0; i < std::max(n_points, n_segments); i += width) {
    width == 8 ? cable_batch8(*this, i, n_points, n_segments)
               : (width == 4 ? cable_batch4(*this, i, n_points, n_segments)
                             : cable_batch2(*this, i, n_points, n_segments));
  }
  for (int i = 0; i < moved; ++i) {
    const int p = n_points + i, q = ns + i;
    okp[p] = oks[q];
    for (int k = 0; k < ph[p]->count(); ++k)
      gp[p * 9 + k] = gs[q * 9 + k].v;
  }
}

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

void enclose_cables_batch(const SingleCableFeasibility* const* hc, const double* a, const double* b,
                          int n, int n_points, bool* ok, SlackEnclosure* out) {
  const RoundingGuard guard;
  CableBatch e;
  for (int l = 0; l < n; ++l) {
    if (l < n_points) {
      e.point(hc[l], a[l]);
    } else {
      e.segment(hc[l], a[l], b[l]);
    }
  }
  e.evaluate();
  for (int l = 0; l < n; ++l) {
    const bool point = l < n_points;
    const int i0 = point ? l : l - n_points;
    ok[l] = point ? e.okp[i0] : e.oks[i0];
    for (int k = 0; k < hc[l]->count() && ok[l]; ++k) {
      const int i = i0 * 9 + k;
      out[l * 9 + k] = point ? SlackEnclosure{e.gp[i].lower(), e.gp[i].upper(), 0.0, 0.0}
                             : SlackEnclosure{e.gs[i].v.lower(), e.gs[i].v.upper(),
                                              e.gs[i].d.lower(), e.gs[i].d.upper()};
    }
  }
}

}  // namespace vacts::wrench
