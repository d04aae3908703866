// Facets of Minkowski sums of segments and planar polygons (docs/model.md §10a, docs/wrench.md).
#include "vacts/wrench/minkowski.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "vacts/wrench/capacity_margin.hpp"
#include "vacts/wrench/tension_space.hpp"
#include "vacts/wrench/zonotope.hpp"

namespace vacts::wrench {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

/// Orthonormal basis of a growing subspace of R^d (at most 6 vectors), by Gram-Schmidt applied
/// twice (the second pass removes the first one's rounding: residuals are then accurate to
/// ~1e-16, far below kMinkowskiRankTol).
struct Span {
  int d = 3;
  int rank = 0;
  std::array<Vec6, 6> q;
  /// Adds the unit vector v if its residual exceeds the tolerance; returns whether it did.
  bool add(const Vec6& v) {
    if (rank >= d) return false;
    Vec6 r = v;
    for (int pass = 0; pass < 2; ++pass)
      for (int i = 0; i < rank; ++i)
        r -= q[static_cast<size_t>(i)].dot(r) * q[static_cast<size_t>(i)];
    const double len = r.norm();
    if (!(len > kMinkowskiRankTol)) return false;
    q[static_cast<size_t>(rank++)] = r / len;
    return true;
  }
  /// Completes the basis to R^d: the vectors rank..d-1 of q are then an orthonormal basis of the
  /// orthogonal complement (the unit axes with the largest residuals, orthonormalised).
  void complement(std::array<Vec6, 6>& out, int& count) const {
    Span s = *this;
    count = 0;
    while (s.rank < d) {
      int best = -1;
      double best_len = -1;
      Vec6 best_r = Vec6::Zero();
      for (int a = 0; a < d; ++a) {
        Vec6 r = Vec6::Zero();
        r[a] = 1.0;
        for (int pass = 0; pass < 2; ++pass)
          for (int i = 0; i < s.rank; ++i)
            r -= s.q[static_cast<size_t>(i)].dot(r) * s.q[static_cast<size_t>(i)];
        const double len = r.norm();
        if (len > best_len) {
          best_len = len;
          best = a;
          best_r = r;
        }
      }
      (void)best;
      const Vec6 u = best_r / best_len;
      s.q[static_cast<size_t>(s.rank++)] = u;
      out[static_cast<size_t>(count++)] = u;
    }
  }
};

/// Angle difference a - b wrapped to (-pi, pi].
double wrap(double a) {
  while (a > M_PI)
    a -= kTwoPi;
  while (a <= -M_PI)
    a += kTwoPi;
  return a;
}

/// The face of a summand in direction n: kind -1 whole (segment or polygon), -2 vertex, k >= 0
/// edge k of a polygon; `vertex` the index (local) of a maximising vertex, `value` the support.
struct Face {
  int kind;
  int vertex;
  double value;
};

/// Index in the sorted angle array of the first angle >= phi (cyclic: count when phi is above all).
int lower_angle(const MinkowskiScratch& s, const Summand& p, double phi) {
  const double* a = s.angle.data() + p.first;
  return static_cast<int>(std::lower_bound(a, a + p.count, phi) - a);
}

Face polygon_face(const MinkowskiScratch& s, const Summand& p, const Vec6& n, int d) {
  Face f{-2, 0, 0.0};
  const double x = p.e1.head(d).dot(n.head(d)), y = p.e2.head(d).dot(n.head(d));
  const double base = p.origin.head(d).dot(n.head(d));
  const double len = std::sqrt(x * x + y * y);
  const Vec2* v = s.local.data() + p.first;
  if (!(len > kMinkowskiRankTol)) {
    // The plane is orthogonal to n: every vertex is a maximiser (to len times the polygon's size).
    double best = -model::kInf;
    for (int k = 0; k < p.count; ++k) {
      const double val = v[k].x() * x + v[k].y() * y;
      if (val > best) {
        best = val;
        f.vertex = k;
      }
    }
    f.kind = -1;
    f.value = base + best;
    return f;
  }
  const double phi = std::atan2(y, x);
  int i = lower_angle(s, p, phi);
  const int K = p.count;
  const int hi = i == K ? 0 : i;
  const int lo = (i + K - 1) % K;
  const double* a = s.angle.data() + p.first;
  const int* se = s.sorted_edge.data() + p.first;
  // The maximising vertex is the start of edge se[hi] (its normal cone is [angle(lo), angle(hi)]).
  const int k = se[hi];
  f.vertex = k;
  f.value = base + v[k].x() * x + v[k].y() * y;
  if (std::abs(wrap(phi - a[hi])) <= kMinkowskiAngleTol) {
    f.kind = se[hi];
  } else if (std::abs(wrap(phi - a[lo])) <= kMinkowskiAngleTol) {
    f.kind = se[lo];
  }
  return f;
}

Face segment_face(const Summand& g, const Vec6& n, int d) {
  Face f{-2, 0, 0.0};
  const double base = g.origin.head(d).dot(n.head(d));
  const double along = g.u.head(d).dot(n.head(d));
  f.value = base + std::max(0.0, along);
  f.vertex = along > 0 ? 1 : 0;
  f.kind = std::abs(g.unit.head(d).dot(n.head(d))) <= kMinkowskiRankTol ? -1 : -2;
  return f;
}

Face face_of(const MinkowskiScratch& s, const Summand& g, const Vec6& n) {
  if (g.dim == 2) return polygon_face(s, g, n, s.d);
  if (g.dim == 1) return segment_face(g, n, s.d);
  Face f{-2, 0, 0.0};
  f.value = g.origin.head(s.d).dot(n.head(s.d));
  return f;
}

/// The enumeration (one call of minkowski_facets).
struct Enumerator {
  MinkowskiScratch& s;
  std::vector<Facet>& out;
  std::uint64_t candidates = 0;
  int d;
  int N;

  Enumerator(MinkowskiScratch& sc, std::vector<Facet>& o)
      : s(sc), out(o), d(sc.d), N(static_cast<int>(sc.summands.size())) {}

  /// The face of summand j at n. A polygon whose edge k the enumeration chose was solved for that
  /// edge, so its projection is checked against edge k's normal by a cross product (the angle
  /// test to first order) before the general binary search (which costs an atan2).
  Face chosen_face(int j, const Summand& sm, const Vec6& n) {
    const int k = s.choice[static_cast<size_t>(j)];
    if (sm.dim == 2 && k >= 0) {
      const double x = sm.e1.head(d).dot(n.head(d)), y = sm.e2.head(d).dot(n.head(d));
      const double len = std::sqrt(x * x + y * y);
      const Vec2& nu = s.normal2[static_cast<size_t>(sm.first + k)];
      if (len > kMinkowskiRankTol &&
          std::abs(x * nu.y() - y * nu.x()) <= 0.5 * kMinkowskiAngleTol * len &&
          x * nu.x() + y * nu.y() > 0) {
        const Vec2& v = s.local[static_cast<size_t>(sm.first + k)];
        return Face{k, k, sm.origin.head(d).dot(n.head(d)) + v.x() * x + v.y() * y};
      }
    }
    return face_of(s, sm, n);
  }

  /// Keeps the normal n (unit) if the enumeration's current choice is its canonical choice: the
  /// greedy basis of its faces, first the whole segments and planes, then the edges, each in
  /// summand order and kept when it adds a dimension. Then the offset is the sum of the supports.
  void emit(const Vec6& n) {
    ++candidates;
    Face small[64];  // NOLINT: filled before use, j < 64
    Span g;
    g.d = d;
    double offset = 0.0;
    // Pass 1: faces and wholes.
    for (int j = 0; j < N; ++j) {
      const Summand& sm = s.summands[static_cast<size_t>(j)];
      const Face f = chosen_face(j, sm, n);
      if (j < 64) small[j] = f;
      offset += f.value;
      const int c = s.choice[static_cast<size_t>(j)];
      if (f.kind == -1 && sm.dim >= 1) {
        bool added;
        if (sm.dim == 1) {
          added = g.add(sm.unit);
        } else {
          const bool a1 = g.add(sm.e1);
          const bool a2 = g.add(sm.e2);
          added = a1 || a2;
        }
        if (added != (c == -1)) return;
      } else if (c == -1) {
        return;
      }
    }
    // Pass 2: edges.
    for (int j = 0; j < N; ++j) {
      const Summand& sm = s.summands[static_cast<size_t>(j)];
      const int c = s.choice[static_cast<size_t>(j)];
      if (c == -1) continue;
      const Face f = j < 64 ? small[j] : chosen_face(j, sm, n);
      if (sm.dim == 2 && f.kind >= 0) {
        const bool added = g.add(s.edge[static_cast<size_t>(sm.first + f.kind)]);
        if (added ? c != f.kind : c >= 0) return;
      } else if (c >= 0) {
        return;
      }
    }
    if (g.rank != d - 1) return;
    Facet fc;
    fc.normal.head(d) = n.head(d);
    fc.offset = offset;
    out.push_back(fc);
  }

  /// The rank-(d-1) span is complete: its normal line, both orientations.
  void emit_line(const Span& sp) {
    std::array<Vec6, 6> c;
    int cnt = 0;
    sp.complement(c, cnt);
    emit(c[0]);
    emit(-c[0]);
  }

  /// The span has rank d-2 and polygon `j` contributes the last edge: its admissible edges are
  /// those whose outward normals lie in the image, under the projection on its plane, of the arc
  /// of normals allowed by the edge polygons already chosen.
  void solve_last(const Span& sp, int j) {
    std::array<Vec6, 6> c;
    int cnt = 0;
    sp.complement(c, cnt);
    const Vec6& c1 = c[0];
    const Vec6& c2 = c[1];
    const Summand& p = s.summands[static_cast<size_t>(j)];
    // A maps coordinates (x1, x2) of n = x1 c1 + x2 c2 to the projection of n on p's plane.
    const double a11 = p.e1.head(d).dot(c1.head(d)), a12 = p.e1.head(d).dot(c2.head(d));
    const double a21 = p.e2.head(d).dot(c1.head(d)), a22 = p.e2.head(d).dot(c2.head(d));
    const double det = a11 * a22 - a12 * a21;
    // A singular: the plane sees the normals as a line (the edge's direction already lies in the
    // span), no normal is fixed by this polygon; its facets come from another choice.
    if (!(std::abs(det) > kMinkowskiRankTol)) return;
    // Arc of admissible (x1, x2) directions: for every chosen edge polygon i with edge k,
    // nu_k . (E_i^T n) > 0, a half-plane through the origin.
    bool full = true;
    double lo = 0, hi = 0;
    for (int i = 0; i < N; ++i) {
      const int k = s.choice[static_cast<size_t>(i)];
      if (k < 0) continue;
      const Summand& q = s.summands[static_cast<size_t>(i)];
      const Vec2& nu = s.normal2[static_cast<size_t>(q.first + k)];
      const Vec6 w = nu.x() * q.e1 + nu.y() * q.e2;  // n . w > 0
      const double b1 = w.head(d).dot(c1.head(d)), b2 = w.head(d).dot(c2.head(d));
      if (!(b1 * b1 + b2 * b2 > kMinkowskiRankTol * kMinkowskiRankTol))
        return;  // w orthogonal to the 2-D space
      const double psi = std::atan2(b2, b1);
      if (full) {
        lo = psi - M_PI_2;
        hi = psi + M_PI_2;
        full = false;
      } else {
        const double mid = 0.5 * (lo + hi);
        const double ps = mid + wrap(psi - mid);
        lo = std::max(lo, ps - M_PI_2);
        hi = std::min(hi, ps + M_PI_2);
        if (!(hi > lo)) return;
      }
    }
    const Vec2* nrm = s.normal2.data() + p.first;
    const double inv = 1.0 / det;
    auto candidate = [&](int k) {
      const Vec2& nu = nrm[k];
      // x = A^{-1} nu.
      const double x1 = inv * (a22 * nu.x() - a12 * nu.y());
      const double x2 = inv * (-a21 * nu.x() + a11 * nu.y());
      Vec6 n = x1 * c1 + x2 * c2;
      n.head(d).normalize();
      s.choice[static_cast<size_t>(j)] = k;
      emit(n);
    };
    const int K = p.count;
    const int* se = s.sorted_edge.data() + p.first;
    if (full) {
      for (int k = 0; k < K; ++k)
        candidate(k);
    } else {
      // Image of the arc [lo, hi] (length <= pi) by A, counter-clockwise from alo to ahi.
      const double ul1 = std::cos(lo), ul2 = std::sin(lo), uh1 = std::cos(hi), uh2 = std::sin(hi);
      double alo = std::atan2(a21 * ul1 + a22 * ul2, a11 * ul1 + a12 * ul2);
      double ahi = std::atan2(a21 * uh1 + a22 * uh2, a11 * uh1 + a12 * uh2);
      if (det < 0) std::swap(alo, ahi);
      // Edges with angles in [alo - tol, ahi + tol] (cyclic); emit checks the cone conditions.
      const double span_len = wrap(ahi - alo) < 0 ? wrap(ahi - alo) + kTwoPi : wrap(ahi - alo);
      const double start = alo - 1e-7;
      const double length = span_len + 2e-7;
      int i = lower_angle(s, p, start);
      for (int step = 0; step < K; ++step) {
        const int ii = (i + step) % K;
        const double a = s.angle[static_cast<size_t>(p.first + ii)];
        double off = a - start;
        while (off < 0)
          off += kTwoPi;
        while (off >= kTwoPi)
          off -= kTwoPi;
        if (off > length) break;
        candidate(se[ii]);
      }
    }
    s.choice[static_cast<size_t>(j)] = -2;
  }

  /// Chooses `left` more edge polygons (index >= from), each adding one dimension.
  void edges(const Span& sp, int from, int left) {
    // Free polygons at index >= j (suffix counts): a branch that cannot find `left` of them is
    // not explored (without this, FlyCrane's 3 polygons would enumerate K^3 edge triples for the
    // 5 edges that no choice can supply).
    int avail = 0;
    for (int j = from; j < N; ++j)
      if (s.summands[static_cast<size_t>(j)].dim == 2 && s.choice[static_cast<size_t>(j)] == -2)
        ++avail;
    for (int j = from; j < N; ++j) {
      const Summand& p = s.summands[static_cast<size_t>(j)];
      if (p.dim != 2 || s.choice[static_cast<size_t>(j)] != -2) continue;
      if (avail-- < left) break;
      if (left == 1) {
        solve_last(sp, j);
        continue;
      }
      for (int k = 0; k < p.count; ++k) {
        Span next = sp;
        if (!next.add(s.edge[static_cast<size_t>(p.first + k)])) continue;
        s.choice[static_cast<size_t>(j)] = k;
        edges(next, j + 1, left - 1);
      }
      s.choice[static_cast<size_t>(j)] = -2;
    }
  }

  void finish(const Span& sp) {
    const int left = d - 1 - sp.rank;
    if (left == 0) {
      emit_line(sp);
    } else {
      edges(sp, 0, left);
    }
  }

  /// Chooses whole summands (index >= from), each adding at least one dimension, total <= d-1.
  void wholes(const Span& sp, int from) {
    finish(sp);
    for (int j = from; j < N; ++j) {
      const Summand& g = s.summands[static_cast<size_t>(j)];
      if (g.dim == 0) continue;
      Span next = sp;
      bool added;
      if (g.dim == 1) {
        added = next.add(g.unit);
      } else {
        const bool a1 = next.add(g.e1);
        const bool a2 = next.add(g.e2);
        added = a1 || a2;
      }
      if (!added || next.rank > d - 1) continue;
      s.choice[static_cast<size_t>(j)] = -1;
      wholes(next, j + 1);
      s.choice[static_cast<size_t>(j)] = -2;
    }
  }
};

}  // namespace

void MinkowskiScratch::reserve(int n, int max_vertices) {
  summands.reserve(static_cast<size_t>(n));
  const auto total = static_cast<size_t>(n) * static_cast<size_t>(max_vertices + 8);
  local.reserve(total);
  normal2.reserve(total);
  angle.reserve(total);
  sorted_edge.reserve(total);
  edge.reserve(total);
  hull_in.reserve(static_cast<size_t>(max_vertices + 8));
  hull_out.reserve(2 * static_cast<size_t>(max_vertices + 8));
  choice.reserve(static_cast<size_t>(n));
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
  const int d = s.d;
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
      const Vec2& nu = s.normal2[static_cast<size_t>(sm.first + k)];
      const double a = std::atan2(nu.y(), nu.x());
      if (a < amin) {
        amin = a;
        rot = k;
      }
    }
    sm.rot = rot;
    for (int i = 0; i < K; ++i) {
      const int k = (rot + i) % K;
      const Vec2& nu = s.normal2[static_cast<size_t>(sm.first + k)];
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
  const int d = s.d;
  double h = 0.0;
  for (const Summand& g : s.summands) {
    double best = g.origin.head(d).dot(n.head(d));
    if (g.dim == 1) best = std::max(best, (g.origin + g.u).head(d).dot(n.head(d)));
    if (g.dim == 2) {
      best = -model::kInf;
      for (int k = 0; k < g.count; ++k) {
        const Vec2& v = s.local[static_cast<size_t>(g.first + k)];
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
  const int d = s.d;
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
