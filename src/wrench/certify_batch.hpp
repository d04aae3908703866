#pragma once
// The batches of interval enclosures of certified tension intervals (docs/model.md §11), internal
// to src/wrench: defined in certify_kernel.cpp (one cable) and certify_two_cable.cpp (the rays of
// a polygon), used by tension_certify.cpp's and polygon_certify.cpp's classifications.
// Every function runs under the upward rounding mode (certify::RoundingGuard, set by the caller).
// ok[l]: lane l could be enclosed (SingleCableFeasibility::slacks_of); out[l * 9 + k]: slack k of
// lane l; each lane bitwise the one-by-one enclosure, whatever the batch width.
#include "certify_interval.hpp"
#include "vacts/wrench/polygon_certify.hpp"
#include "vacts/wrench/tension_space.hpp"

namespace vacts::wrench::certify {

/// The slacks at one tension t (N), plain intervals.
bool point_enclosure(const SingleCableFeasibility& hc, double t, I* g);
/// The slacks over one segment [a, b] (N), with derivatives (1/N).
bool segment_enclosure(const SingleCableFeasibility& hc, double a, double b, D* g);

/// The slacks of a quadrotor with two cables at the point p0 + s dir of a ray in the (t_a, t_b)
/// plane (N; dir a unit direction), plain intervals, and over the points of s in [a, b] with
/// their derivatives in s (1/N): the rays of a tension polygon (polygon_certify.cpp).
bool ray_point_enclosure(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double s,
                         I* g);
bool ray_segment_enclosure(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double a,
                           double b, D* g);

/// The slacks per lane of the rays' batches (TwoCableFeasibility::count() at most).
constexpr int kRaySlacks = 10;

/// n points p0 + s[i] dir[i] of the rays of one polygon, plain intervals, or n segments s in
/// [a[i], b[i]] with derivatives in s: ok[i], out[i * kRaySlacks + k], each bitwise
/// ray_point_enclosure / ray_segment_enclosure of that ray, evaluated `lanes` at a time (8 with
/// AVX-512, 4 with AVX2, 1: one by one; ray_batch_lanes()).
void ray_points_batch(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2* dir,
                      const double* s, int n, int lanes, bool* ok, I* out);
/// The slacks at n pairs of tensions (t_a, t_b) = (ta[i], tb[i]) (N, plain intervals: the points
/// of rays, or boxes of the emptiness proof), `lanes` at a time: ok[i], out[i * kRaySlacks + k],
/// each bitwise hc.slacks_of on its own pair.
void tensions_batch(const TwoCableFeasibility& hc, const I* ta, const I* tb, int n, int lanes,
                    bool* ok, I* out);
void ray_segments_batch(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2* dir,
                        const double* a, const double* b, int n, int lanes, bool* ok, D* out);
/// The widest batch of rays the processor runs: 8 (AVX-512 F, DQ and VL), 4 (AVX2), else 1.
int ray_batch_lanes();

/// Whether the processor runs 4 lanes (AVX2; not under Valgrind) or 8 (AVX-512 F, DQ and VL), and
/// the widest batch it runs: 8, 4 or 2 (SSE2).
bool has_avx2();
bool has_avx512();
int batch_lanes();

/// 2 or 4 segments [a[l], b[l]] at once (4: AVX2 only, has_avx2()).
[[gnu::noinline]] void segments2(const SingleCableFeasibility& hc, const double* a, const double* b,
                                 bool* ok, D* out);
[[gnu::noinline]] void segments4(const SingleCableFeasibility& hc, const double* a, const double* b,
                                 bool* ok, D* out);

/// `lanes` (2, 4 or 8) points t[l] or segments [a[l], b[l]] at once, in the batches the processor
/// has (8 without AVX-512 as two of 4, 4 without AVX2 as two of 2).
void points_batch(int lanes, const SingleCableFeasibility& hc, const double* t, bool* ok, I* out);
void segments_batch(int lanes, const SingleCableFeasibility& hc, const double* a, const double* b,
                    bool* ok, D* out);

/// Points (plain intervals) and segments (with derivatives) of several one-cable quadrotors
/// (the cables of a row: certify_tension_intervals' tight certificates), evaluated in batches of
/// batch_lanes() with each lane's own cable's constants (LaneCables, certify_steps.hpp): okp[i],
/// gp[i * 9 + k] (point i) and oks[i], gs[i * 9 + k] (segment i), each bitwise point_enclosure /
/// segment_enclosure of its cable alone. Cables of different exit kinds: one by one. A batch's
/// points and segments of the same cables share one load of the constants.
struct CableBatch {
  // Multiples of the widest batch (8), the segments with room for the points evaluate() moves.
  static constexpr int kPoints = 64, kSegments = 64;
  const SingleCableFeasibility* ph[kPoints];
  const SingleCableFeasibility* sh[kSegments];
  double pt[kPoints], sa[kSegments], sb[kSegments];
  bool okp[kPoints], oks[kSegments];
  I gp[kPoints * 9];
  D gs[kSegments * 9];
  int np = 0, ns = 0;
  /// Adds point t (N) of cable hc, or segment [a, b]: its index (room: the caller's, at most
  /// kPoints and kSegments).
  int point(const SingleCableFeasibility* hc, double t) {
    ph[np] = hc;
    pt[np] = t;
    return np++;
  }
  int segment(const SingleCableFeasibility* hc, double a, double b) {
    sh[ns] = hc;
    sa[ns] = a;
    sb[ns] = b;
    return ns++;
  }
  /// Every point and segment added (under the upward rounding mode).
  void evaluate();
};

}  // namespace vacts::wrench::certify
