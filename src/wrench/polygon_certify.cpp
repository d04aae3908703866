// Certified rays of a tension polygon (docs/model.md §11 "Polygons"): the classification of the
// segments of each ray, left to right, by the interval enclosures of certify_two_cable.cpp (all
// rays of a polygon together, their enclosures in batches), and the proof that a polygon is
// empty. Compiled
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

constexpr int kDepth = 96;     // pending points: one per bisection level and cut
constexpr int kRayGroup = 16;  // rays classified together (classify_rays)

/// A point of the ray (N along it) with the enclosures of the slacks there.
struct RayPoint {
  double s;
  bool ok;
  I g[kRaySlacks];
};

enum class Verdict { feasible, exit, undecided };

/// What the enclosures g over [a, b] (with those at its ends) prove: every slack >= 0 (feasible);
/// the feasible part of the segment a prefix of it, possibly empty, and not all of it (exit: an
/// infeasible point in it, and every slack that is not proven >= 0 falling); or nothing (also
/// where it could not be enclosed, `enclosed` false: a degenerate attitude somewhere in it,
/// bisected as undecided).
Verdict judge_segment(const TwoCableFeasibility& hc, bool enclosed, const D* g, const RayPoint& pa,
                      const RayPoint& pb) {
  if (!enclosed) return Verdict::undecided;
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

/// `lanes` as the batches run them: 8, 4 or 1, at most the processor's widest (0: that).
int usable_lanes(int lanes) {
  const int widest = ray_batch_lanes();
  lanes = lanes <= 0 ? widest : std::min(lanes, widest);
  return lanes >= 8 ? 8 : (lanes >= 4 ? 4 : 1);
}

/// One ray's classification in progress: the left end `a` of the next segment, and the pending
/// right ends, nearest on top; `verdict` -1 while it runs, then RayClass::verdict.
struct RayState {
  RayPoint a;
  int top = 0;
  int verdict = -1;
  RayPoint stack[kDepth];
};

/// The point enclosures asked for by the rays (ray index, s), `lanes` at a time, each pushed on
/// its ray's stack in the order asked (a ray asks for at most two at once).
class PointRequests {
 public:
  PointRequests(const TwoCableFeasibility& hc, const RayOrigin& o, const RayQuery* rays,
                RayState* st, RayClass* out, int lanes)
      : hc_(hc), o_(o), rays_(rays), st_(st), out_(out), lanes_(lanes) {}
  void ask(int ray, double s) {
    if (n_ == 8) run();
    id_[n_] = ray;
    s_[n_] = s;
    dir_[n_] = rays_[ray].dir;
    ++n_;
  }
  void run() {
    if (n_ == 0) return;
    bool ok[8];
    I g[8 * kRaySlacks];
    ray_points_batch(hc_, o_.p0, dir_, s_, n_, lanes_, ok, g);
    for (int i = 0; i < n_; ++i) {
      RayState& r = st_[id_[i]];
      RayPoint& p = r.stack[r.top++];
      p.s = s_[i];
      p.ok = ok[i];
      const std::ptrdiff_t from = static_cast<std::ptrdiff_t>(i) * kRaySlacks;
      std::copy(g + from, g + from + hc_.count(), p.g);
      ++out_[id_[i]].enclosures;
    }
    n_ = 0;
  }

 private:
  const TwoCableFeasibility& hc_;
  const RayOrigin& o_;
  const RayQuery* rays_;
  RayState* st_;
  RayClass* out_;
  int lanes_;
  int n_ = 0;
  int id_[8];
  double s_[8];
  Vec2 dir_[8];
};

/// classify_rays on n <= kRayGroup rays, with their states in `st`.
void classify_group(const TwoCableFeasibility& hc, const RayOrigin& origin, const RayQuery* rays,
                    int n, double min_width, RayClass* out, int lanes, RayState* st) {
  const bool usable = model::all_finite(origin.p0) && hc.count() <= kRaySlacks;
  const RoundingGuard guard;
  PointRequests points(hc, origin, rays, st, out, lanes);
  // The cuts: s_out, and an end accuracy before the end (the segment that holds the boundary,
  // certify_ray's test of the end: the same double); the rest is bisected where it is undecided
  // (fewer enclosures than fixed cuts at 0.5, 0.9 and 0.99 of the end as well: 557 against 740
  // for a FlyCrane polygon of 64 rays).
  for (int i = 0; i < n; ++i) {
    const RayQuery& q = rays[i];
    out[i] = RayClass{};
    RayState& r = st[i];
    r.top = 0;
    r.verdict = -1;
    if (!(usable && std::isfinite(q.s_end) && std::isfinite(q.s_out) && q.s_end >= 0.0 &&
          q.s_out >= q.s_end && model::all_finite(q.dir))) {
      r.verdict = 0;
      continue;
    }
    // A ray of length 0 (the interior point on the box's edge in its direction): p0 alone, whose
    // enclosures the polygon's rays share.
    if (q.s_out == 0.0) {
      r.verdict = origin.ok && origin.feasible ? 1 : 0;
      continue;
    }
    r.a.s = 0.0;  // s = 0: the origin's enclosures (the tensions p0 exactly)
    r.a.ok = origin.ok;
    for (int k = 0; k < hc.count(); ++k) {
      const auto ku = static_cast<std::size_t>(k);
      r.a.g[k] = I(origin.lower[ku], origin.upper[ku]);
    }
    const double cuts[] = {q.s_out, q.s_end - min_width};
    double last = HUGE_VAL;
    for (const double c : cuts) {
      if (c > 0.0 && c < last) {
        points.ask(i, c);
        last = c;
      }
    }
  }
  points.run();
  // Then every running ray's next segment, [a, its top], in one round of batches, until each
  // has its verdict: the same segments, in the same order per ray, as one ray alone.
  int id[8], which[8];
  double ea[8], eb[8];
  Vec2 ed[8];
  bool ok[8];
  D g[8 * kRaySlacks];
  for (bool running = true; running;) {
    running = false;
    for (int i0 = 0; i0 < n;) {
      // Up to 8 segments of the running rays from i0 on; only those whose ends were enclosed are
      // enclosed themselves (which[j]: their place in the batch, -1 for the others: undecided).
      int m = 0, e = 0;
      for (; i0 < n && m < 8; ++i0) {
        RayState& r = st[i0];
        if (r.verdict != -1) continue;
        if (r.top == 0) {
          r.verdict = 1;
          continue;
        }
        const RayPoint& b = r.stack[r.top - 1];
        which[m] = -1;
        if (r.a.ok && b.ok) {
          which[m] = e;
          ea[e] = r.a.s;
          eb[e] = b.s;
          ed[e] = rays[i0].dir;
          ++e;
        }
        id[m++] = i0;
      }
      if (m == 0) break;
      running = true;
      ray_segments_batch(hc, origin.p0, ed, ea, eb, e, lanes, ok, g);
      for (int j = 0; j < m; ++j) {
        RayState& r = st[id[j]];
        RayClass& c = out[id[j]];
        RayPoint& b = r.stack[r.top - 1];
        const int w = which[j];
        const Verdict v = judge_segment(
            hc, w >= 0 && ok[w], w >= 0 ? g + static_cast<std::ptrdiff_t>(w) * kRaySlacks : nullptr,
            r.a, b);
        ++c.enclosures;
        if (v == Verdict::feasible) {
          r.a = b;
          --r.top;
          continue;
        }
        if (v == Verdict::exit) {
          c.exit_a = r.a.s;
          c.exit_b = b.s;
          r.verdict = 2;
          continue;
        }
        const double mid = 0.5 * r.a.s + 0.5 * b.s;
        if (!(b.s - r.a.s > min_width && mid > r.a.s && mid < b.s) || r.top == kDepth) {
          r.verdict = 0;
          continue;
        }
        points.ask(id[j], mid);
      }
      points.run();  // before the next segments of these rays (a stack's top may be pending)
    }
  }
  for (int i = 0; i < n; ++i)
    out[i].verdict = st[i].verdict;
}

}  // namespace

void classify_rays(const TwoCableFeasibility& hc, const RayOrigin& origin, const RayQuery* rays,
                   int n, double min_width, RayClass* out, int lanes) {
  lanes = usable_lanes(lanes);
  // Groups of kRayGroup rays: each ray's state holds a stack of kDepth points (17 KB), so the
  // states of a whole polygon (K = 64: 1.1 MB per thread) would cost more memory than batches
  // of up to 32 cut points and 16 segments gain over the bisections of 16 rays at a time.
  thread_local std::vector<RayState> states(kRayGroup);
  for (int i = 0; i < n; i += kRayGroup) {
    classify_group(hc, origin, rays + i, std::min(kRayGroup, n - i), min_width, out + i, lanes,
                   states.data());
  }
}

bool enclose_ray_slacks(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2& dir, double a,
                        double b, SlackEnclosure* out) {
  if (!(a <= b) || hc.count() > kRaySlacks) return false;
  const RoundingGuard guard;
  D g[kRaySlacks];
  if (!ray_segment_enclosure(hc, p0, dir, a, b, g)) return false;
  for (int k = 0; k < hc.count(); ++k)
    out[k] = {g[k].v.lower(), g[k].v.upper(), g[k].d.lower(), g[k].d.upper()};
  return true;
}

int enclose_ray_slacks_batch(const TwoCableFeasibility& hc, const Vec2& p0, const Vec2* dir,
                             const double* a, const double* b, int n, int lanes, bool derivative,
                             bool* ok, SlackEnclosure* out) {
  if (n < 1 || n > 8 || hc.count() > kRaySlacks) return 0;
  lanes = usable_lanes(lanes);
  const RoundingGuard guard;
  I gp[8 * kRaySlacks];
  D gd[8 * kRaySlacks];
  if (derivative) {
    ray_segments_batch(hc, p0, dir, a, b, n, lanes, ok, gd);
  } else {
    ray_points_batch(hc, p0, dir, a, n, lanes, ok, gp);
  }
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < hc.count() && ok[i]; ++k) {
      const int x = i * kRaySlacks + k;
      out[x] = derivative ? SlackEnclosure{gd[x].v.lower(), gd[x].v.upper(), gd[x].d.lower(),
                                           gd[x].d.upper()}
                          : SlackEnclosure{gp[x].lower(), gp[x].upper(), 0.0, 0.0};
    }
  }
  return lanes;
}

int enclose_box_slacks_batch(const TwoCableFeasibility& hc, const Vec2* lo, const Vec2* hi, int n,
                             int lanes, bool* ok, SlackEnclosure* out) {
  if (n < 1 || n > 8 || hc.count() > kRaySlacks) return 0;
  lanes = usable_lanes(lanes);
  const RoundingGuard guard;
  I ta[8], tb[8], g[8 * kRaySlacks];
  for (int i = 0; i < n; ++i) {
    ta[i] = I(lo[i].x(), hi[i].x());
    tb[i] = I(lo[i].y(), hi[i].y());
  }
  tensions_batch(hc, ta, tb, n, lanes, ok, g);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < hc.count() && ok[i]; ++k) {
      const int x = i * kRaySlacks + k;
      out[x] = SlackEnclosure{g[x].lower(), g[x].upper(), 0.0, 0.0};
    }
  }
  return lanes;
}

int certify_empty(const TwoCableFeasibility& hc, const Vec2& lo, const Vec2& hi, int max_boxes,
                  double min_width, int& enclosures, Vec2* feasible) {
  if (!(model::all_finite(lo) && model::all_finite(hi) && lo.x() <= hi.x() && lo.y() <= hi.y() &&
        hc.count() <= kRaySlacks))
    return 0;
  const RoundingGuard guard;
  const int lanes = usable_lanes(0);
  struct Box {
    double x0, x1, y0, y1;
    double h_max;  // an upper bound of h = min_k g_k over the box (its parent's)
    int eval;      // its enclosures in `results`, or -1: not yet evaluated
    bool operator<(const Box& o) const { return h_max < o.h_max; }
  };
  struct Result {
    bool ok;
    I g[kRaySlacks];
  };
  // Best first, by the parent's upper bound of h: where T is not empty the search reaches its
  // inside (a feasible centre) before it refines T's boundary, where boxes narrower than the end
  // accuracy can stay undecided; where T is empty every box must be proven infeasible anyway.
  // The boxes are taken in that order, one after the other; but a box not yet enclosed when it
  // is taken is enclosed together with up to `lanes` - 1 others of the heap (the first found
  // among its top entries, the largest bounds), whose results wait there until they are taken:
  // the same boxes, in the same order, with the same enclosures as one at a time (an enclosure
  // does not depend on when it is computed); those never taken (the search ended first) are
  // not counted.
  thread_local std::vector<Box> heap;
  thread_local std::vector<Result> results;
  heap.clear();
  results.clear();
  heap.push_back({lo.x(), hi.x(), lo.y(), hi.y(), HUGE_VAL, -1});
  bool unknown = false;
  for (int used = 0; !heap.empty(); ++used) {
    if (used == max_boxes) return 0;
    std::pop_heap(heap.begin(), heap.end());
    Box b = heap.back();
    heap.pop_back();
    if (b.eval < 0) {
      constexpr std::size_t kScan = 64;  // how far into the heap's array others are looked for
      I ta[8], tb[8];
      std::size_t where[8];
      int m = 1;
      ta[0] = I(b.x0, b.x1);
      tb[0] = I(b.y0, b.y1);
      for (std::size_t i = 0; i < heap.size() && i < kScan && m < lanes; ++i) {
        if (heap[i].eval >= 0) continue;
        ta[m] = I(heap[i].x0, heap[i].x1);
        tb[m] = I(heap[i].y0, heap[i].y1);
        where[m++] = i;
      }
      bool ok[8];
      I g[8 * kRaySlacks];
      tensions_batch(hc, ta, tb, m, lanes, ok, g);
      for (int j = 0; j < m; ++j) {
        Result r;
        r.ok = ok[j];
        if (ok[j]) {
          const std::ptrdiff_t from = static_cast<std::ptrdiff_t>(j) * kRaySlacks;
          std::copy(g + from, g + from + hc.count(), r.g);
        }
        results.push_back(r);
        const int idx = static_cast<int>(results.size()) - 1;
        (j == 0 ? b.eval : heap[where[j]].eval) = idx;
      }
    }
    ++enclosures;
    const Result& res = results[static_cast<std::size_t>(b.eval)];
    const I* g = res.g;
    double h_max = HUGE_VAL;
    const double c[2] = {0.5 * b.x0 + 0.5 * b.x1, 0.5 * b.y0 + 0.5 * b.y1};  // its centre
    if (res.ok) {  // else a degenerate attitude somewhere in it: halved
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
      double gc[kRaySlacks];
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
    heap.push_back(across_x ? Box{b.x0, m, b.y0, b.y1, h_max, -1}
                            : Box{b.x0, b.x1, b.y0, m, h_max, -1});
    std::push_heap(heap.begin(), heap.end());
    heap.push_back(across_x ? Box{m, b.x1, b.y0, b.y1, h_max, -1}
                            : Box{b.x0, b.x1, m, b.y1, h_max, -1});
    std::push_heap(heap.begin(), heap.end());
  }
  return unknown ? 0 : 1;
}

RayOrigin ray_origin(const TwoCableFeasibility& hc, const Vec2& p0) {
  RayOrigin o;
  o.p0 = p0;
  if (!model::all_finite(p0) || hc.count() > kRaySlacks) return o;
  const RoundingGuard guard;
  I g[kRaySlacks];
  o.ok = ray_point_enclosure(hc, p0, Vec2(0.0, 0.0), 0.0, g);
  o.feasible = o.ok;
  for (int k = 0; k < hc.count() && o.ok; ++k) {
    o.lower[static_cast<std::size_t>(k)] = g[k].lower();
    o.upper[static_cast<std::size_t>(k)] = g[k].upper();
    o.feasible = o.feasible && g[k].lower() >= 0.0;
  }
  return o;
}

}  // namespace vacts::wrench
