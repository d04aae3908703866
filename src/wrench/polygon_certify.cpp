// Certified rays of a tension polygon (docs/model.md §11 "Polygons"): the classification of the
// segments of one ray, left to right, by the interval enclosures of certify_kernel.cpp. Compiled
// with -frounding-math -ffp-contract=off, as tension_certify.cpp: the enclosures' bounds are
// combined under the upward rounding mode.
#include "vacts/wrench/polygon_certify.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

enum class Verdict { feasible, exit, undecided };

/// What the enclosures over [a, b] (with those at its ends) prove: every slack >= 0 (feasible);
/// the feasible part of the segment a prefix of it, possibly empty, and not all of it (exit: an
/// infeasible point in it, and every slack that is not proven >= 0 falling); or nothing (also
/// where it cannot be enclosed: a degenerate attitude somewhere in it, bisected as undecided).
Verdict classify_segment(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir,
                         const RayPoint& pa, const RayPoint& pb) {
  if (!(pa.ok && pb.ok)) return Verdict::undecided;
  D g[kSlacks];
  if (!ray_segment_enclosure(hc, p0, dir, pa.s, pb.s, g)) return Verdict::undecided;
  const I w(0.0, pb.s - pa.s);  // x - a and b - x over the segment (upward: encloses b - a)
  bool all_positive = true, all_falling = true, crosses = false;
  for (int k = 0; k < hc.count(); ++k) {
    // The natural enclosure first: every tighter range lies inside it (§11).
    if (g[k].v.lower() >= 0.0) continue;
    if (g[k].v.upper() < 0.0) return Verdict::exit;  // infeasible over all of it
    const I& d = g[k].d;
    const I range = slack_range(g[k].v, d, pa.g[k], pb.g[k], w);  // as the intervals' (§11)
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

int certify_empty(const TwoCableFeasibility& hc, const Vec2& lo, const Vec2& hi, int max_boxes,
                  double min_width, int& enclosures, Vec2* feasible) {
  if (!(model::all_finite(lo) && model::all_finite(hi) && lo.x() <= hi.x() && lo.y() <= hi.y() &&
        hc.count() <= kSlacks))
    return 0;
  const RoundingGuard guard;
  struct Box {
    double x0, x1, y0, y1;
    double h_max;  // an upper bound of h = min_k g_k over the box (its parent's)
    bool operator<(const Box& o) const { return h_max < o.h_max; }
  };
  // Best first, by the parent's upper bound of h: where T is not empty the search reaches its
  // inside (a feasible centre) before it refines T's boundary, where boxes narrower than the end
  // accuracy can stay undecided; where T is empty every box must be proven infeasible anyway.
  thread_local std::vector<Box> heap;
  heap.clear();
  heap.push_back({lo.x(), hi.x(), lo.y(), hi.y(), HUGE_VAL});
  bool unknown = false;
  for (int used = 0; !heap.empty(); ++used) {
    if (used == max_boxes) return 0;
    std::pop_heap(heap.begin(), heap.end());
    const Box b = heap.back();
    heap.pop_back();
    ++enclosures;
    const I t[2] = {I(b.x0, b.x1), I(b.y0, b.y1)};
    I g[kSlacks];
    double h_max = HUGE_VAL;
    const double c[2] = {0.5 * b.x0 + 0.5 * b.x1, 0.5 * b.y0 + 0.5 * b.y1};  // its centre
    if (hc.slacks_of(t, g)) {  // else a degenerate attitude somewhere in it: halved
      bool infeasible = false, all_feasible = true;
      for (int k = 0; k < hc.count(); ++k) {
        infeasible = infeasible || g[k].upper() < 0.0;
        all_feasible = all_feasible && g[k].lower() >= 0.0;
        h_max = std::min(h_max, g[k].upper());
      }
      if (infeasible) continue;
      if (all_feasible) {
        *feasible = Vec2(c[0], c[1]);
        return 2;
      }
      // Undecided: its centre, in doubles, may already be feasible (a small T is found long
      // before a whole sub-box of it is proven); the caller checks it in its own rounding.
      double gc[kSlacks];
      if (hc.slacks_of(c, gc)) {
        bool ok = true;
        for (int k = 0; k < hc.count(); ++k)
          ok = ok && gc[k] >= 0.0;
        if (ok) {
          *feasible = Vec2(c[0], c[1]);
          return 2;
        }
      }
    }
    // Undecided below the end accuracy (no slack below 0 over it, none deciding: T's boundary,
    // or a T thinner than that): not proven, unless a feasible point turns up elsewhere.
    if (!(std::max(b.x1 - b.x0, b.y1 - b.y0) > min_width)) {
      unknown = true;
      continue;
    }
    const bool across_x = b.x1 - b.x0 >= b.y1 - b.y0;
    const double m = across_x ? c[0] : c[1];
    heap.push_back(across_x ? Box{b.x0, m, b.y0, b.y1, h_max} : Box{b.x0, b.x1, b.y0, m, h_max});
    std::push_heap(heap.begin(), heap.end());
    heap.push_back(across_x ? Box{m, b.x1, b.y0, b.y1, h_max} : Box{b.x0, b.x1, m, b.y1, h_max});
    std::push_heap(heap.begin(), heap.end());
  }
  return unknown ? 0 : 1;
}

RayOrigin ray_origin(const TwoCableFeasibility& hc, const Vec2& p0) {
  RayOrigin o;
  o.p0 = p0;
  if (!model::all_finite(p0) || hc.count() > kSlacks) return o;
  const RoundingGuard guard;
  I g[kSlacks];
  o.ok = ray_point_enclosure(hc, p0, Vec2(0.0, 0.0), 0.0, g);
  o.feasible = o.ok;
  for (int k = 0; k < hc.count() && o.ok; ++k) {
    o.lower[static_cast<std::size_t>(k)] = g[k].lower();
    o.upper[static_cast<std::size_t>(k)] = g[k].upper();
    o.feasible = o.feasible && g[k].lower() >= 0.0;
  }
  return o;
}

int classify_ray(const TwoCableFeasibility& hc, const RayOrigin& origin, const Vec2& dir,
                 double s_end, double s_out, double min_width, double* exit_a, double* exit_b,
                 int& enclosures) {
  if (!(std::isfinite(s_end) && std::isfinite(s_out) && s_end >= 0.0 && s_out >= s_end &&
        model::all_finite(origin.p0) && model::all_finite(dir) && hc.count() <= kSlacks))
    return 0;
  // A ray of length 0 (the interior point on the box's edge in its direction): p0 alone, whose
  // enclosures the polygon's rays share.
  if (s_out == 0.0) return origin.ok && origin.feasible ? 1 : 0;
  const Vec2& p0 = origin.p0;
  const RoundingGuard guard;
  const auto point = [&](double s, RayPoint& p) {
    p.s = s;
    p.ok = ray_point_enclosure(hc, p0, dir, s, p.g);
    ++enclosures;
  };
  // Pending right ends, nearest on top. One first cut, an end accuracy before the end: the
  // segment that holds the boundary (certify_ray's test of the end: the same double); the rest
  // is bisected where it is undecided (fewer enclosures than fixed cuts at 0.5, 0.9 and 0.99 of
  // the end as well: 557 against 740 for a FlyCrane polygon of 64 rays).
  RayPoint stack[kDepth];
  int top = 0;
  const double cuts[] = {s_out, s_end - min_width};
  double last = HUGE_VAL;
  for (const double c : cuts) {
    if (c > 0.0 && c < last) {
      point(c, stack[top++]);
      last = c;
    }
  }
  RayPoint a;  // s = 0: the origin's enclosures (the tensions p0 exactly)
  a.s = 0.0;
  a.ok = origin.ok;
  for (int k = 0; k < hc.count(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    a.g[k] = I(origin.lower[ku], origin.upper[ku]);
  }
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
