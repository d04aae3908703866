// Certified rays of a tension polygon (docs/model.md §11 "Polygons"): the classification of the
// segments of one ray, left to right, by the interval enclosures of certify_kernel.cpp. Compiled
// with -frounding-math -ffp-contract=off, as tension_certify.cpp: the enclosures' bounds are
// combined under the upward rounding mode.
#include "vacts/wrench/polygon_certify.hpp"

#include <algorithm>
#include <cmath>

#include "certify_batch.hpp"
#include "certify_interval.hpp"

namespace vacts::wrench {

using namespace certify;  // the interval types (src/wrench/certify_interval.hpp)

namespace {

constexpr int kSlacks = 10;  // TwoCableFeasibility::count() at most
constexpr int kDepth = 96;   // pending points: one per bisection level and cut

/// A point of the ray (N along it) with the enclosures of the slacks there.
struct RayPoint {
  double s;
  bool ok;
  I g[kSlacks];
};

enum class Verdict { feasible, exit, undecided, refused };

/// What the enclosures over [a, b] (with those at its ends) prove: every slack >= 0 (feasible);
/// the feasible part of the segment a prefix of it, possibly empty, and not all of it (exit: an
/// infeasible point in it, and every slack that is not proven >= 0 falling); or nothing.
Verdict classify_segment(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir,
                         const RayPoint& pa, const RayPoint& pb) {
  if (!(pa.ok && pb.ok)) return Verdict::refused;
  D g[kSlacks];
  if (!ray_segment_enclosure(hc, p0, dir, pa.s, pb.s, g)) return Verdict::refused;
  const I w(0.0, pb.s - pa.s);  // x - a and b - x over the segment (upward: encloses b - a)
  bool all_positive = true, all_falling = true, crosses = false;
  for (int k = 0; k < hc.count(); ++k) {
    // The natural enclosure first: every tighter range lies inside it (§11).
    if (g[k].v.lower() >= 0.0) continue;
    if (g[k].v.upper() < 0.0) return Verdict::exit;  // infeasible over all of it
    const I& d = g[k].d;
    const bool monotone = d.lower() > 0.0 || d.upper() < 0.0;
    I range;
    if (monotone) {
      range = hull(pa.g[k], pb.g[k]);
    } else {
      range = g[k].v;
      I r = intersect(range, pa.g[k] + d * w);
      r = empty(r) ? range : r;
      I r2 = intersect(r, pb.g[k] - d * w);
      r2 = empty(r2) ? r : r2;
      I r3 = intersect(r2, two_sided(pa.g[k], pb.g[k], d, w.upper()));
      range = empty(r3) ? r2 : r3;
    }
    if (range.upper() < 0.0) return Verdict::exit;
    if (range.lower() >= 0.0) continue;
    all_positive = false;
    // Falling (g' < 0 over the segment): once below 0 it stays below, so its feasible part is a
    // prefix; it crosses when it is below 0 at b.
    if (!(d.upper() < 0.0)) all_falling = false;
    if (pb.g[k].upper() < 0.0) crosses = true;
  }
  if (all_positive) return Verdict::feasible;
  if (all_falling && crosses) return Verdict::exit;
  return Verdict::undecided;
}

}  // namespace

bool enclose_ray_slacks(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double a,
                        double b, SlackEnclosure* out) {
  if (!(a <= b) || hc.count() > kSlacks) return false;
  const RoundingGuard guard;
  D g[kSlacks];
  if (!ray_segment_enclosure(hc, p0, dir, a, b, g)) return false;
  for (int k = 0; k < hc.count(); ++k)
    out[k] = {g[k].v.lower(), g[k].v.upper(), g[k].d.lower(), g[k].d.upper()};
  return true;
}

int classify_ray(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double s_end,
                 double s_out, double min_width, double* exit_a, double* exit_b, int& enclosures) {
  if (!(std::isfinite(s_end) && std::isfinite(s_out) && s_end >= 0.0 && s_out >= s_end &&
        model::all_finite(p0) && model::all_finite(dir) && hc.count() <= kSlacks))
    return 0;
  const RoundingGuard guard;
  const auto point = [&](double s, RayPoint& p) {
    p.s = s;
    p.ok = ray_point_enclosure(hc, p0, dir, s, p.g);
    ++enclosures;
  };
  // Pending right ends, nearest on top. First cuts: towards the end, where the binding slack
  // approaches 0 (its enclosures tighten with the segment's width), one end accuracy before it
  // the segment that holds the boundary (certify_ray's test of the end: the same double).
  RayPoint stack[kDepth];
  int top = 0;
  const double cuts[] = {s_out, s_end - min_width, 0.99 * s_end, 0.9 * s_end, 0.5 * s_end};
  double last = HUGE_VAL;
  for (const double c : cuts) {
    if ((c > 0.0 || top == 0) && c < last) {  // s_out always (a ray of length 0: p0 alone)
      point(c, stack[top++]);
      last = c;
    }
  }
  RayPoint a;
  point(0.0, a);
  while (top > 0) {
    RayPoint& b = stack[top - 1];
    const Verdict v = classify_segment(hc, p0, dir, a, b);
    ++enclosures;
    if (v == Verdict::feasible) {
      a = b;
      --top;
      continue;
    }
    if (v == Verdict::exit) {
      *exit_a = a.s;
      *exit_b = b.s;
      return 2;
    }
    const double m = 0.5 * a.s + 0.5 * b.s;
    if (!(b.s - a.s > min_width && m > a.s && m < b.s) || top == kDepth) return 0;
    point(m, stack[top++]);
  }
  return 1;
}

}  // namespace vacts::wrench
