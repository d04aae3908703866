// Tension space T (model.md section 5): intervals (s_j = 1) and polygons (s_j = 2).
#include "vacts/wrench/tension_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vacts::wrench {

double feasibility(const QuadStaticsModel& q, const double* t, int* argmin) {
  QuadStaticsState st;
  quad_statics(q, t, st);
  double slack[10] = {};
  const int n = constraint_slacks(q, st, slack);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (slack[i] < slack[best]) best = i;
  if (argmin) *argmin = best;
  return slack[best];
}

double thrust_tension_bound(const QuadStaticsModel& q) {
  const double W = q.mass * q.g0, F = 4.0 * q.f_max, vz = q.cable[0].v.z();
  const double disc = F * F - W * W * (1.0 - vz * vz);
  if (!(disc >= 0.0)) return -model::kInf;
  return -W * vz + std::sqrt(disc);
}

namespace {

/// Safeguarded Illinois iteration on a bracket [a feasible (fa >= 0), b infeasible (fb < 0)] of a
/// scalar function h; returns the feasible end once |b - a| <= tol. Regula falsi alone can keep one
/// end fixed for ever, so (i) the Illinois rule halves the stale end's value, (ii) every step keeps
/// at least tol/2 from both ends (so the far end moves once the root is found), and (iii) a
/// bisection is forced when three steps did not halve the bracket.
template <class H>
double refine_boundary(H&& h, double a, double fa, double b, double fb, double tol, int& evals,
                       double* b_out = nullptr) {
  int side = 0, since = 0;
  double width_ref = std::abs(b - a);
  for (int iter = 0; iter < 200 && std::abs(b - a) > tol; ++iter) {
    const double lo = std::min(a, b), hi = std::max(a, b);
    double c;
    if (since >= 3) {
      c = 0.5 * (a + b);
      since = 0;
      width_ref = std::abs(b - a);
    } else {
      c = (a * fb - b * fa) / (fb - fa);
      if (!(c > lo && c < hi)) c = 0.5 * (a + b);
    }
    c = std::clamp(c, lo + 0.5 * tol, hi - 0.5 * tol);
    const double fc = h(c);
    ++evals;
    if (fc >= 0.0) {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    } else {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    }
    if (std::abs(b - a) <= 0.5 * width_ref) {
      since = 0;
      width_ref = std::abs(b - a);
    } else {
      ++since;
    }
  }
  if (b_out) *b_out = b;
  return a;
}

}  // namespace

Limit limit_beyond(const QuadStaticsModel& q, const double* t_outside) {
  int arg = 0;
  feasibility(q, t_outside, &arg);
  return is_winch_constraint(arg) ? Limit::winch_torque : Limit::propeller;
}

TensionInterval tension_interval(const QuadStaticsModel& q, const Options& options) {
  TensionInterval out;
  const CableStaticsT<double>& c = q.cable[0];
  const double t_thrust = thrust_tension_bound(q);
  const bool capped = c.tension_cap < t_thrust;
  const double lo = c.tension_min, hi = capped ? c.tension_cap : t_thrust;
  if (!(hi >= lo)) return out;  // empty (also when t_thrust is -inf)
  const double tol = options.tension_tolerance > 0 ? options.tension_tolerance : 1e-9;
  auto h = [&q](double t) { return feasibility(q, &t); };
  const int N = std::max(2, options.scan_points);

  // Scan, tracking the runs of feasible samples; only the longest run is kept, and each run's ends
  // are refined (they decide which run is the longest).
  double best_lo = 0.0, best_hi = -1.0, best_b = hi;
  bool best_at_end = false;
  double prev_t = lo, prev_h = 0.0;
  double run_lo = 0.0;
  bool in_run = false;
  const double step = (hi - lo) / (N - 1);
  for (int i = 0; i < N; ++i) {
    const double t = (i == N - 1) ? hi : lo + step * i;
    const double ht = h(t);
    ++out.evaluations;
    const bool ok = ht >= 0.0;
    if (ok && !in_run) {
      in_run = true;
      ++out.pieces;
      run_lo = (i == 0) ? t : refine_boundary(h, t, ht, prev_t, prev_h, tol, out.evaluations);
    }
    double run_hi = 0.0, b_out = hi;
    bool closes = false, at_end = false;
    if (!ok && in_run) {
      run_hi = refine_boundary(h, prev_t, prev_h, t, ht, tol, out.evaluations, &b_out);
      closes = true;
    } else if (ok && i == N - 1) {
      run_hi = t;
      closes = true;
      at_end = true;
    }
    if (closes) {
      in_run = false;
      if (run_hi - run_lo > best_hi - best_lo) {
        best_lo = run_lo;
        best_hi = run_hi;
        best_b = b_out;
        best_at_end = at_end;
      }
    }
    prev_t = t;
    prev_h = ht;
  }
  if (out.pieces == 0) return out;
  out.lo = best_lo;
  out.hi = best_hi;
  if (best_at_end) {
    // Feasible up to the end of the scan: the cable rating, or the total thrust with every
    // propeller at f_max (m_b = 0).
    out.limit = capped ? Limit::cap : Limit::propeller;
  } else {
    out.limit = limit_beyond(q, &best_b);
  }
  return out;
}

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
  if (!(hi.x() >= lo.x() && hi.y() >= lo.y())) return out;
  const double tol = options.tension_tolerance > 0 ? options.tension_tolerance : 1e-9;
  // h2 adds the tension bounds (scaled by F, like the propeller slacks scaled by f_max) to the
  // statics constraints, so that its maximum on the grid is an interior point.
  auto h2 = [&](const Vec2& t) {
    double v = feasibility(q, t.data());
    v = std::min(v, (t.x() - lo.x()) / F);
    v = std::min(v, (t.y() - lo.y()) / F);
    if (std::isfinite(ca.tension_cap)) v = std::min(v, (ca.tension_cap - t.x()) / F);
    if (std::isfinite(cb.tension_cap)) v = std::min(v, (cb.tension_cap - t.y()) / F);
    return v;
  };
  constexpr int G = 17;
  Vec2 p0 = lo;
  double best = -model::kInf;
  for (int i = 0; i < G; ++i) {
    for (int k = 0; k < G; ++k) {
      const Vec2 t(lo.x() + (hi.x() - lo.x()) * i / (G - 1),
                   lo.y() + (hi.y() - lo.y()) * k / (G - 1));
      const double v = h2(t);
      ++out.evaluations;
      if (v > best) {
        best = v;
        p0 = t;
      }
    }
  }
  if (!(best >= 0.0)) return out;
  const int K = std::max(8, options.polygon_rays);
  scratch.points.clear();
  scratch.points.reserve(static_cast<size_t>(K));
  constexpr int marching = 16;
  for (int r = 0; r < K; ++r) {
    const double ang = 2.0 * M_PI * r / K;
    const Vec2 dir(std::cos(ang), std::sin(ang));
    double smax = model::kInf;
    for (int a = 0; a < 2; ++a) {
      if (dir[a] > 1e-15) smax = std::min(smax, (hi[a] - p0[a]) / dir[a]);
      if (dir[a] < -1e-15) smax = std::min(smax, (lo[a] - p0[a]) / dir[a]);
    }
    smax = std::max(0.0, smax);
    auto hs = [&](double s) { return h2(p0 + s * dir); };
    double s_prev = 0.0, h_prev = best, s_hit = smax;
    for (int i = 1; i <= marching; ++i) {
      const double s = (i == marching) ? smax : smax * i / marching;
      const double v = hs(s);
      ++out.evaluations;
      if (v < 0.0) {
        s_hit = refine_boundary(hs, s_prev, h_prev, s, v, tol, out.evaluations);
        break;
      }
      s_prev = s;
      h_prev = v;
    }
    scratch.points.push_back(p0 + s_hit * dir);
  }
  convex_hull_2d(scratch.points, poly);
  out.empty = poly.empty();
  return out;
}

}  // namespace vacts::wrench
