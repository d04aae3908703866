// Tension space T (model.md section 5): polygons (s_j = 2). The intervals (s_j = 1) are in
// tension_interval.cpp, their kernel in tension_kernel.cpp, the root searches in
// tension_bracketing.cpp.
#include "vacts/wrench/tension_space.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include "vacts/wrench/polygon_certify.hpp"
#include "vacts/wrench/tension_bracketing.hpp"

namespace vacts::wrench {

using detail::refine_boundary;

void convex_hull_2d(std::vector<Vec2>& pts, std::vector<Vec2>& hull) {
  hull.clear();
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  const size_t n = pts.size();
  if (n < 3) {
    hull = pts;
    return;
  }
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  hull.resize(2 * n);
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0)
      --k;
    hull[k++] = pts[i];
  }
  for (size_t i = n - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0)
      --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
}

namespace {
// The budget of enclosures of an emptiness proof (docs/model.md §11 "Polygons"): 7x the most
// the tests need (2,215, a T shrinking to nothing as f_min rises).
constexpr int kEmptyBoxes = 16384;
}  // namespace

void feasibility_each(const QuadStaticsModel& q, const double* t, int n, double* h) {
  QuadStaticsState st[kFeasibilityEach];
  n = std::min(n, kFeasibilityEach);
  const std::ptrdiff_t s = q.s;
  for (int i = 0; i < n; ++i)
    statics_thrust_t(q, t + i * s, st[i]);
  for (int i = 0; i < n; ++i)
    statics_attitude_t(q, st[i]);
  for (int i = 0; i < n; ++i) {
    if (st[i].attitude_ok) statics_moments_t(q, t + i * s, st[i]);
  }
  for (int i = 0; i < n; ++i) {
    double slack[10] = {};
    const int m = constraint_slacks(q, st[i], slack);
    int best = 0;
    for (int k = 1; k < m; ++k)
      if (slack[k] < slack[best]) best = k;
    h[i] = slack[best];
  }
}

TensionPolygon tension_polygon(const QuadStaticsModel& q, const Options& options,
                               std::vector<Vec2>& poly, PolygonScratch& scratch) {
  TensionPolygon out;
  poly.clear();
  const double W = q.mass * q.g0, F = 4.0 * q.f_max;
  const CableStaticsT<double>& ca = q.cable[0];
  const CableStaticsT<double>& cb = q.cable[1];
  // Box containing T: |t_a v_a + t_b v_b| <= F + W (total thrust). With c = v_a . v_b, the
  // quadratic form is >= t_a^2 for c >= 0 (t_b >= 0) and >= (1 - c^2) t_a^2 otherwise.
  const double cab = ca.v.dot(cb.v);
  const double reach = (F + W) / (cab >= 0 ? 1.0 : std::sqrt(std::max(1.0 - cab * cab, 1e-12)));
  const Vec2 lo(ca.tension_min, cb.tension_min);
  const Vec2 hi(std::min(ca.tension_cap, reach), std::min(cb.tension_cap, reach));
  if (!(hi.x() >= lo.x() && hi.y() >= lo.y())) {
    out.certified = options.certify;  // empty in closed form
    return out;
  }
  const double tol = options.tension_tolerance > 0 ? options.tension_tolerance : 1e-9;
  // h2 adds the tension bounds (scaled by F, like the propeller slacks scaled by f_max) to the
  // statics constraints, so that its maximum on the grid is an interior point.
  const auto bounds = [&](const Vec2& t, double v) {
    v = std::min(v, (t.x() - lo.x()) / F);
    v = std::min(v, (t.y() - lo.y()) / F);
    if (std::isfinite(ca.tension_cap)) v = std::min(v, (ca.tension_cap - t.x()) / F);
    if (std::isfinite(cb.tension_cap)) v = std::min(v, (cb.tension_cap - t.y()) / F);
    return v;
  };
  auto h2 = [&](const Vec2& t) { return bounds(t, feasibility(q, t.data())); };
  // h2 at n <= kFeasibilityEach independent points at once (feasibility_each: the same values).
  const auto h2_each = [&](const Vec2* t, int n, double* v) {
    double tt[2 * kFeasibilityEach];
    double* p = tt;
    for (int i = 0; i < n; ++i) {
      *p++ = t[i].x();
      *p++ = t[i].y();
    }
    feasibility_each(q, tt, n, v);
    for (int i = 0; i < n; ++i)
      v[i] = bounds(t[i], v[i]);
  };
  // The certification's slack kernel (docs/model.md §11 "Polygons"), built once when needed.
  std::optional<TwoCableFeasibility> hc;
  // Interior point: the best of a 9 x 9 grid of the box, then a compass search around it (step
  // halved when no neighbour improves) to the most interior point within 1/128 of the box.
  constexpr int G = 9;
  static_assert(G % 3 == 0, "the grid's columns are evaluated three points at a time");
  Vec2 p0 = lo;
  double best = -model::kInf;
  for (int i = 0; i < G; ++i) {
    for (int k0 = 0; k0 < G; k0 += 3) {  // three points of the column at once (G = 9)
      Vec2 t[3];
      double v[3];
      for (int k = 0; k < 3; ++k) {
        t[k] = Vec2(lo.x() + (hi.x() - lo.x()) * i / (G - 1),
                    lo.y() + (hi.y() - lo.y()) * (k0 + k) / (G - 1));
      }
      h2_each(t, 3, v);
      for (int k = 0; k < 3; ++k) {
        ++out.evaluations;
        if (v[k] > best) {
          best = v[k];
          p0 = t[k];
        }
      }
    }
  }
  if (!(best >= 0.0)) {
    // No feasible point on the grid. Certifying (docs/model.md §11 "Polygons"): empty, proven
    // over the box (widened by 1e-12 of itself for the rounding of `reach`); or a feasible
    // sub-box the grid missed, whose centre is then the interior point (the row corrected).
    if (!options.certify) return out;
    hc.emplace(q);
    const Vec2 wide = hi + 1e-12 * (hi - lo).cwiseAbs() + Vec2::Constant(1e-12);
    Vec2 found;
    const int e = certify_empty(*hc, lo, wide, kEmptyBoxes, 4.0 * tol, out.enclosures, &found);
    out.certified = e == 1;
    if (e != 2) return out;
    found = found.cwiseMin(hi);
    best = h2(found);
    ++out.evaluations;
    if (!(best >= 0.0)) return out;
    p0 = found;
    out.corrected = true;
  }
  {
    Vec2 step = (hi - lo) / (2.0 * (G - 1));
    const Vec2 stop = (hi - lo) / 128.0;
    while (step.x() > stop.x() || step.y() > stop.y()) {
      bool moved = false;
      const Vec2 dirs[4] = {{step.x(), 0}, {-step.x(), 0}, {0, step.y()}, {0, -step.y()}};
      for (const Vec2& dv : dirs) {
        const Vec2 t = (p0 + dv).cwiseMax(lo).cwiseMin(hi);
        const double v = h2(t);
        ++out.evaluations;
        if (v > best) {
          best = v;
          p0 = t;
          moved = true;
        }
      }
      if (!moved) step *= 0.5;
    }
  }
  // Certification (docs/model.md §11 "Polygons"): the slacks' enclosures along each ray.
  RayOrigin origin;
  if (options.certify) {
    if (!hc) hc.emplace(q);
    origin = ray_origin(*hc, p0);
  }
  out.certified = options.certify;  // until a ray is not
  const int K = std::max(8, options.polygon_rays);
  scratch.points.clear();
  scratch.points.reserve(static_cast<size_t>(K));
  constexpr int marching = 16;
  // Ray r's march from p0 given the boundary distance r_prev of the previous ray (< 0: none yet).
  const auto march = [&](int r, double r_prev) {
    const double ang = 2.0 * M_PI * r / K;
    RayMarch m;
    m.dir = Vec2(std::cos(ang), std::sin(ang));
    const Vec2 dir = m.dir;
    double smax = model::kInf;
    for (int a = 0; a < 2; ++a) {
      if (dir[a] > 1e-15) smax = std::min(smax, (hi[a] - p0[a]) / dir[a]);
      if (dir[a] < -1e-15) smax = std::min(smax, (lo[a] - p0[a]) / dir[a]);
    }
    smax = std::max(0.0, smax);
    auto hs = [&](double s) { return h2(p0 + s * dir); };
    double s_hit = smax, s_out = smax;  // the feasible end and the infeasible one beyond
    bool done = false;
    if (r_prev > 0.0) {
      // Neighbouring rays end at similar distances: feasible at 0.5 and 0.9 of the previous
      // distance and infeasible at 1.1 of it brackets the boundary tightly (about 6 refinement
      // steps instead of a 16-point march); otherwise the march below decides.
      const double s1 = std::min(0.5 * r_prev, smax), s2 = std::min(0.9 * r_prev, smax);
      const double s3 = std::min(1.1 * r_prev, smax);
      const Vec2 t3[3] = {p0 + s1 * dir, p0 + s2 * dir, p0 + s3 * dir};
      double v3[3];
      h2_each(t3, 3, v3);
      const double h1 = v3[0], hv2 = v3[1], h3 = v3[2];
      m.evaluations += 3;
      if (h1 >= 0.0 && hv2 >= 0.0) {
        if (h3 < 0.0) {
          s_hit = refine_boundary(hs, s2, hv2, s3, h3, tol, m.evaluations, &s_out);
          done = true;
        } else if (s3 >= smax) {
          s_hit = smax;
          done = true;
        }
      }
    }
    if (!done) {
      // Four points of the march at once (those past its first infeasible point are not used).
      constexpr int chunk = kFeasibilityEach;
      static_assert(marching % chunk == 0, "the march is evaluated in whole chunks");
      double s_prev = 0.0, h_prev = best;
      for (int i0 = 1; i0 <= marching && !done; i0 += chunk) {
        double sv[chunk], v[chunk];
        Vec2 tv[chunk];
        for (int k = 0; k < chunk; ++k) {
          const int i = i0 + k;
          sv[k] = (i == marching) ? smax : smax * i / marching;
          tv[k] = p0 + sv[k] * dir;
        }
        h2_each(tv, chunk, v);
        for (int k = 0; k < chunk; ++k) {
          ++m.evaluations;
          if (v[k] < 0.0) {
            s_hit = refine_boundary(hs, s_prev, h_prev, sv[k], v[k], tol, m.evaluations, &s_out);
            done = true;
            break;
          }
          s_prev = sv[k];
          h_prev = v[k];
        }
      }
    }
    m.smax = smax;
    m.s_hit = s_hit;
    m.s_out = s_out;
    return m;
  };
  if (!hc) {
    double r_prev = -1.0;
    for (int r = 0; r < K; ++r) {
      const RayMarch m = march(r, r_prev);
      out.evaluations += m.evaluations;
      r_prev = m.s_hit;
      scratch.points.push_back(p0 + m.s_hit * m.dir);
    }
  } else {
    // Certified (docs/model.md §11 "Polygons"): each ray's end proven, or corrected, the rays'
    // enclosures in batches (certify_rays: the same as one ray after the other).
    const auto along = [&](const Vec2& dir) {
      return [&h2, &p0, dir](double s) { return h2(p0 + s * dir); };
    };
    // Per thread, reused (as certify_empty's heap): PolygonScratch is declared before the
    // certification's types.
    thread_local std::vector<RayMarch> rays;
    thread_local std::vector<RayQuery> queries;
    thread_local std::vector<RayClass> classes;
    const RaysCertificate c =
        certify_rays(*hc, origin, K, tol, march, along, rays, queries, classes);
    out.evaluations += c.evaluations;
    out.enclosures += c.enclosures;
    out.certified = out.certified && c.certified;
    out.corrected = out.corrected || c.corrected;
    for (const RayMarch& m : rays)
      scratch.points.push_back(p0 + m.s_hit * m.dir);
  }
  convex_hull_2d(scratch.points, poly);
  out.empty = poly.empty();
  return out;
}

}  // namespace vacts::wrench