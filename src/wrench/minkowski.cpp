// Facets of Minkowski sums of segments and planar polygons (docs/model.md §10a, docs/wrench.md).
#include "vacts/wrench/minkowski.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "minkowski_enumerator.hpp"
#include "vacts/wrench/capacity_margin.hpp"
#include "vacts/wrench/tension_space.hpp"
#include "vacts/wrench/zonotope.hpp"

namespace vacts::wrench {

using detail::Enumerator;
using detail::face_of;
using detail::Span;

void MinkowskiScratch::reserve(int n, int max_vertices) {
  summands.reserve(static_cast<size_t>(n));
  const auto total = static_cast<size_t>(n) * static_cast<size_t>(max_vertices + 8);
  local.reserve(total);
  normal2.reserve(total);
  angle.reserve(total);
  sorted_edge.reserve(total);
  edge.reserve(total);
  point.reserve(total);
  hull_in.reserve(static_cast<size_t>(max_vertices) + 8);
  hull_out.reserve(2 * static_cast<size_t>(max_vertices + 8));
  choice.reserve(static_cast<size_t>(n));
  window.reserve(total);
}

void MinkowskiScratch::clear(int dim) {
  d = dim;
  summands.clear();
  local.clear();
  normal2.clear();
  angle.clear();
  sorted_edge.clear();
  edge.clear();
}

void add_segment(MinkowskiScratch& s, const Vec6& g, double lo, double hi, int source) {
  Summand sm;
  sm.source = source;
  sm.origin.head(s.d) = lo * g.head(s.d);
  sm.u.head(s.d) = (hi - lo) * g.head(s.d);
  const double len = sm.u.head(s.d).norm();
  // A segment shorter than the rank tolerance relative to its position is a point.
  const double scale = std::max(1.0, sm.origin.head(s.d).norm());
  if (len > kMinkowskiRankTol * scale) {
    sm.dim = 1;
    sm.unit.head(s.d) = sm.u.head(s.d) / len;
  } else {
    sm.dim = 0;
  }
  s.summands.push_back(sm);
}

void add_polygon(MinkowskiScratch& s, const Vec6& ga, const Vec6& gb, const Vec2* t, int count,
                 int source) {
  const int d = detail::sum_dimension(s.d);
  const double la = ga.head(d).norm(), lb = gb.head(d).norm();
  Summand sm;
  sm.source = source;
  Vec6 e1 = Vec6::Zero(), e2 = Vec6::Zero();
  bool plane = false;
  if (la > 0 && lb > 0) {
    e1.head(d) = ga.head(d) / la;
    Vec6 r = gb / lb;
    r -= e1.dot(r) * e1;
    r -= e1.dot(r) * e1;
    const double lr = r.head(d).norm();
    if (lr > kMinkowskiRankTol) {
      e2.head(d) = r.head(d) / lr;
      plane = true;
    }
  } else if (la > 0 || lb > 0) {
    e1.head(d) = (la > 0 ? ga : gb).head(d) / std::max(la, lb);
  }
  // Wrench points of the vertices, in local coordinates of (e1, e2): exact images, since the
  // points lie in span(g_a, g_b).
  s.hull_in.clear();
  double xmin = model::kInf, xmax = -model::kInf;
  for (int k = 0; k < count; ++k) {
    const Vec6 w = t[k].x() * ga + t[k].y() * gb;
    const double x = e1.head(d).dot(w.head(d)), y = e2.head(d).dot(w.head(d));
    s.hull_in.emplace_back(x, y);
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
  }
  if (plane) {
    convex_hull_2d(s.hull_in, s.hull_out);
    // Vertices where the boundary turns by less than kMinkowskiAngleTol (rad) are dropped: the
    // hull keeps points that are collinear only up to rounding (a tension polygon's rays that end
    // on one straight constraint), and their edges would give facets whose normals differ by
    // less than the tolerance that identifies normals (hull.hpp's kFacetMergeTol).
    bool removed = true;
    while (removed && s.hull_out.size() > 3) {
      removed = false;
      const size_t m = s.hull_out.size();
      for (size_t k = 0; k < m; ++k) {
        const Vec2& a = s.hull_out[(k + m - 1) % m];
        const Vec2& b = s.hull_out[k];
        const Vec2& c = s.hull_out[(k + 1) % m];
        const Vec2 u = (b - a).normalized(), v = (c - b).normalized();
        if (u.x() * v.y() - u.y() * v.x() <= kMinkowskiAngleTol) {
          s.hull_out.erase(s.hull_out.begin() + static_cast<std::ptrdiff_t>(k));
          removed = true;
          break;
        }
      }
    }
  }
  if (plane && s.hull_out.size() >= 3) {
    sm.dim = 2;
    sm.e1 = e1;
    sm.e2 = e2;
    sm.first = static_cast<int>(s.local.size());
    sm.count = static_cast<int>(s.hull_out.size());
    const int K = sm.count;
    for (int k = 0; k < K; ++k) {
      const Vec2& a = s.hull_out[static_cast<size_t>(k)];
      const Vec2& b = s.hull_out[static_cast<size_t>((k + 1) % K)];
      const Vec2 dl = b - a;
      const double len = dl.norm();
      s.local.push_back(a);
      s.normal2.emplace_back(dl.y() / len, -dl.x() / len);
      Vec6 e = Vec6::Zero();
      e.head(d) = (dl.x() * e1.head(d) + dl.y() * e2.head(d)) / len;
      s.edge.push_back(e);
    }
    // Outward normals of a counter-clockwise polygon turn counter-clockwise: sorted from the one
    // with the smallest angle.
    int rot = 0;
    double amin = model::kInf;
    for (int k = 0; k < K; ++k) {
      const Vec2& nu = s.normal2[static_cast<size_t>(sm.first) + static_cast<size_t>(k)];
      const double a = std::atan2(nu.y(), nu.x());
      if (a < amin) {
        amin = a;
        rot = k;
      }
    }
    sm.rot = rot;
    for (int i = 0; i < K; ++i) {
      const int k = (rot + i) % K;
      const Vec2& nu = s.normal2[static_cast<size_t>(sm.first) + static_cast<size_t>(k)];
      s.angle.push_back(std::atan2(nu.y(), nu.x()));
      s.sorted_edge.push_back(k);
    }
  } else if (plane && s.hull_out.size() == 2) {
    // The tension polygon is (numerically) a segment: a segment of the wrench space.
    const Vec2 a = s.hull_out[0], b = s.hull_out[1];
    sm.origin.head(d) = a.x() * e1.head(d) + a.y() * e2.head(d);
    sm.u.head(d) = (b.x() - a.x()) * e1.head(d) + (b.y() - a.y()) * e2.head(d);
    sm.dim = 1;
    sm.unit.head(d) = sm.u.head(d) / sm.u.head(d).norm();
  } else if (!plane && xmax > xmin) {
    // Parallel wrench columns: the image is the segment [xmin, xmax] e1.
    sm.origin.head(d) = xmin * e1.head(d);
    sm.u.head(d) = (xmax - xmin) * e1.head(d);
    const double len = sm.u.head(d).norm();
    const double scale = std::max(1.0, sm.origin.head(d).norm());
    sm.dim = len > kMinkowskiRankTol * scale ? 1 : 0;
    if (sm.dim == 1) sm.unit.head(d) = sm.u.head(d) / len;
  } else {
    sm.dim = 0;
    if (count > 0) sm.origin.head(d) = t[0].x() * ga.head(d) + t[0].y() * gb.head(d);
  }
  s.summands.push_back(sm);
}

double support(const MinkowskiScratch& s, const Vec6& n) {
  double h = 0.0;
  for (const Summand& g : s.summands)
    h += face_of(s, g, n).value;
  return h;
}

double support_brute_force(const MinkowskiScratch& s, const Vec6& n) {
  const int d = detail::sum_dimension(s.d);
  double h = 0.0;
  for (const Summand& g : s.summands) {
    double best = g.origin.head(d).dot(n.head(d));
    if (g.dim == 1) best = std::max(best, (g.origin + g.u).head(d).dot(n.head(d)));
    if (g.dim == 2) {
      best = -model::kInf;
      for (int k = 0; k < g.count; ++k) {
        const Vec2& v = s.local[static_cast<size_t>(g.first) + static_cast<size_t>(k)];
        const Vec6 w = g.origin + v.x() * g.e1 + v.y() * g.e2;
        best = std::max(best, w.head(d).dot(n.head(d)));
      }
    }
    h += best;
  }
  return h;
}

MinkowskiStatus minkowski_facets(MinkowskiScratch& s, std::vector<Facet>& facets,
                                 std::uint64_t& candidates) {
  facets.clear();
  candidates = 0;
  const int d = detail::sum_dimension(s.d);
  // Flat: the directions of every summand do not span R^d.
  Span all;
  all.d = d;
  for (const Summand& g : s.summands) {
    if (g.dim == 1) all.add(g.unit);
    if (g.dim == 2) {
      all.add(g.e1);
      all.add(g.e2);
    }
  }
  if (all.rank < d) return MinkowskiStatus::flat;
  s.choice.assign(s.summands.size(), -2);
  Enumerator e(s, facets);
  Span sp;
  sp.d = d;
  e.wholes(sp, 0);
  candidates = e.candidates;
  return MinkowskiStatus::ok;
}

WorkEstimate estimate_work(int d, int segments, int polygons, int K) {
  WorkEstimate w;
  w.dimension = d;
  w.segments = segments;
  w.polygons = polygons;
  w.polygon_vertices = polygons > 0 ? K : 0;
  if (polygons == 0) {
    // The hyperplane shifting's (d-1)-subsets (zonotope.hpp), two facets each.
    w.candidate_faces = static_cast<double>(binomial(segments, d - 1));
    return w;
  }
  auto choose = [](int n, int k) {
    if (k < 0 || k > n) return 0.0;
    double r = 1;
    for (int i = 0; i < k; ++i)
      r = r * (n - i) / (i + 1);
    return r;
  };
  double total = 0;
  for (int a = 0; a <= segments; ++a) {
    for (int b = 0; b <= polygons; ++b) {
      const int r = a + 2 * b;
      if (r > d - 1) continue;
      const int e = d - 1 - r;
      const double ways = choose(segments, a) * choose(polygons, b) * choose(polygons - b, e);
      if (ways == 0) continue;
      double per = 2;  // e = 0: the two orientations of the normal line
      if (e == 1) per = K;
      if (e >= 2) per = std::pow(static_cast<double>(K), e - 1) * 0.5 * K;
      total += ways * per;
    }
  }
  w.candidate_faces = total;
  return w;
}

WorkEstimate estimate_work(const model::System& sys, const Options& options) {
  const int d = wrench_dimension(sys);
  std::vector<int> s(static_cast<size_t>(sys.n()), 0);
  for (const model::Cable& c : sys.cables)
    if (c.quadrotor >= 0 && c.quadrotor < sys.n()) ++s[static_cast<size_t>(c.quadrotor)];
  int seg = 0, poly = 0;
  for (int v : s) {
    if (v == 1) ++seg;
    if (v == 2) ++poly;
  }
  return estimate_work(d, seg, poly, std::max(8, options.polygon_rays));
}

}  // namespace vacts::wrench
