#pragma once
// The facet enumeration's internals (docs/model.md §10a), shared by minkowski.cpp (every facet) and
// minkowski_margin.cpp (the capacity margin by branch and bound, docs/model.md §10c): the
// Gram-Schmidt span, the faces of a summand in a direction, and the depth-first walk over the
// choices of whole summands and edges. Private to src/wrench.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "vacts/wrench/minkowski.hpp"

namespace vacts::wrench::detail {

inline constexpr double kTwoPi = 2.0 * M_PI;

/// The sum's dimension, 3 or 6 (MinkowskiScratch::clear's contract), written as a choice of the
/// two so that the compiler sees that head(d) of a Vec6 stays inside it (GCC 12 otherwise
/// reports -Warray-bounds on the vectorised dot products and norms of head(d)).
inline int sum_dimension(int d) {
  return d == 3 ? 3 : 6;
}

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
    for (int pass = 0; pass < 2; ++pass) {
      for (int i = 0; i < rank; ++i)
        r -= q[static_cast<size_t>(i)].dot(r) * q[static_cast<size_t>(i)];
    }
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
        for (int pass = 0; pass < 2; ++pass) {
          for (int i = 0; i < s.rank; ++i)
            r -= s.q[static_cast<size_t>(i)].dot(r) * s.q[static_cast<size_t>(i)];
        }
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
inline double wrap(double a) {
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
inline int lower_angle(const MinkowskiScratch& s, const Summand& p, double phi) {
  const double* a = s.angle.data() + p.first;
  return static_cast<int>(std::lower_bound(a, a + p.count, phi) - a);
}

inline Face polygon_face(const MinkowskiScratch& s, const Summand& p, const Vec6& n, int d) {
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

inline Face segment_face(const Summand& g, const Vec6& n, int d) {
  Face f{-2, 0, 0.0};
  const double base = g.origin.head(d).dot(n.head(d));
  const double along = g.u.head(d).dot(n.head(d));
  f.value = base + std::max(0.0, along);
  f.vertex = along > 0 ? 1 : 0;
  f.kind = std::abs(g.unit.head(d).dot(n.head(d))) <= kMinkowskiRankTol ? -1 : -2;
  return f;
}

inline Face face_of(const MinkowskiScratch& s, const Summand& g, const Vec6& n) {
  if (g.dim == 2) return polygon_face(s, g, n, s.d);
  if (g.dim == 1) return segment_face(g, n, s.d);
  Face f{-2, 0, 0.0};
  f.value = g.origin.head(s.d).dot(n.head(s.d));
  return f;
}

/// The enumeration (one call of minkowski_facets).
/// The branch and bound's state (docs/model.md §10c): the required box, the best facet found so
/// far in the enumeration's order and the threshold above which a branch cannot hold the limiting
/// facet (the smaller of the seed and the best margin found).
struct MarginSearch {
  Vec6 center = Vec6::Zero();  ///< w_r (first d components)
  Vec6 half = Vec6::Zero();    ///< half-widths of the disturbance box (>= 0)
  double threshold = model::kInf;
  /// Rounding allowance of the bounds (N): 1e-8 times the sum's size (the sum over the summands of
  /// their largest point norm, plus |w_r| and the box), far above the bounds' rounding error
  /// (~1e-15 relative) and the enumeration's angle tolerance (1e-9 rad), far below any margin
  /// difference a table prints.
  double tolerance = 0.0;
  bool found = false;
  double best = model::kInf;  ///< margin of `facet`, computed as capacity_margin does
  Facet facet;
  std::uint64_t pruned_branches = 0;    ///< calls of edges() cut by the region bound
  std::uint64_t pruned_candidates = 0;  ///< candidate normals cut by their quick margin
};

struct Enumerator {
  MinkowskiScratch& s;
  std::vector<Facet>& out;
  std::uint64_t candidates = 0;
  int d;
  int N;
  MarginSearch* bnb = nullptr;  ///< set: margin only (minkowski_margin), nothing is listed
  /// Set (with bnb): the seed search of §10c, which walks only the edges marked in s.window and
  /// lowers bnb->threshold to the margin g(n) at every candidate normal n (any unit n bounds
  /// gamma), without the canonical-choice check and without recording a facet.
  bool seeding = false;

  Enumerator(MinkowskiScratch& sc, std::vector<Facet>& o)
      : s(sc), out(o), d(sum_dimension(sc.d)), N(static_cast<int>(sc.summands.size())) {}

  /// The face of summand j at n. A polygon whose edge k the enumeration chose was solved for that
  /// edge, so its projection is checked against edge k's normal by a cross product (the angle
  /// test to first order) before the general binary search (which costs an atan2).
  Face chosen_face(int j, const Summand& sm, const Vec6& n) {
    const int k = s.choice[static_cast<size_t>(j)];
    if (sm.dim == 2 && k >= 0) {
      const double x = sm.e1.head(d).dot(n.head(d)), y = sm.e2.head(d).dot(n.head(d));
      const double len = std::sqrt(x * x + y * y);
      const Vec2& nu = s.normal2[static_cast<size_t>(sm.first) + static_cast<size_t>(k)];
      if (len > kMinkowskiRankTol &&
          std::abs(x * nu.y() - y * nu.x()) <= 0.5 * kMinkowskiAngleTol * len &&
          x * nu.x() + y * nu.y() > 0) {
        const Vec2& v = s.local[static_cast<size_t>(sm.first) + static_cast<size_t>(k)];
        return Face{k, k, sm.origin.head(d).dot(n.head(d)) + v.x() * x + v.y() * y};
      }
    }
    return face_of(s, sm, n);
  }

  /// Keeps the normal n (unit) if the enumeration's current choice is its canonical choice: the
  /// greedy basis of its faces, first the whole segments and planes, then the edges, each in
  /// summand order and kept when it adds a dimension. Then the offset is the sum of the supports.
  void emit(const Vec6& n) {
    if (seeding) {
      seed_at(n);
      return;
    }
    if (bnb != nullptr && quick_margin(n) > bnb->threshold + bnb->tolerance) {
      ++bnb->pruned_candidates;
      return;
    }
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
        const bool added =
            g.add(s.edge[static_cast<size_t>(sm.first) + static_cast<size_t>(f.kind)]);
        if (added ? c != f.kind : c >= 0) return;
      } else if (c >= 0) {
        return;
      }
    }
    if (g.rank != d - 1) return;
    Facet fc;
    fc.normal.head(d) = n.head(d);
    fc.offset = offset;
    if (bnb != nullptr) {
      offer(fc);
    } else {
      out.push_back(fc);
    }
  }

  // Branch and bound (minkowski_margin.cpp, docs/model.md §10c).
  /// A lower bound of the margin at the candidate normal n (unit): the summands whose edge or
  /// whole the choice fixes contribute a point of that face, the others their support value.
  double quick_margin(const Vec6& n) const;
  /// Whether no facet below the current choice can have a margin under bnb->threshold: the lower
  /// bound of §10c over the extreme rays of the normals the choice allows. When the cone is
  /// pointed with d - rank 3 (the last-but-one edge is next), its rays (unit, in R^d, a superset
  /// of the extreme rays) are returned in `rays` (nr of them; nr = -1: none computed).
  bool region_exceeds(const Span& sp, Vec6* rays, int& nr,
                      const std::array<Vec6, 6>* basis = nullptr) const;
  /// An orthonormal basis of the orthogonal complement of sp (d - rank unit vectors).
  void complement_basis(const Span& sp, std::array<Vec6, 6>& out) const;
  /// From the basis B (D vectors) of a complement, that of its part orthogonal to the unit e
  /// (D - 1 vectors, one Householder reflection in the coordinates of B); false when e is
  /// (numerically) in the span already.
  static bool cut_basis(const std::array<Vec6, 6>& B, int D, const Vec6& e,
                        std::array<Vec6, 6>& out);
  /// The cone of the unit rays r (a superset of its extreme rays, all in S-perp) cut by the
  /// hyperplane n . e = 0 and the half-space n . w >= 0 (one more chosen edge): its rays in out
  /// (at most kMaxCutRays), returned count; 0: the cut is empty, no facet below; -1: the cut only
  /// grazes the cone (to 1e-9) or has too many rays, the caller computes the bound afresh.
  int cut_cone(const Vec6* r, int nr, const Vec6& e, const Vec6& w, Vec6* out) const;
  static constexpr int kMaxCutRays = 16;
  /// The same for the cone of the unit rays (its extreme rays or a superset of them); ufix is
  /// fixed_point() (all vectors here have zero components beyond d).
  bool rays_exceed(const Vec6* rays, int nr, const Vec6& ufix) const;
  /// rays_exceed, else the same on the cone's halves (2 rays) or 4 sub-triangles (3 rays), down
  /// to `depth` levels: true when every piece exceeds.
  bool cone_exceeds(const Vec6* rays, int nr, int depth) const;
  bool cone_exceeds(const Vec6* rays, int nr, int depth, const Vec6& ufix) const;
  /// The part of the bound's point u that does not depend on the cone: -w_r plus a point of the
  /// face of every summand the choice fixes (and of every point summand).
  Vec6 fixed_point() const;
  /// A vertex of polygon j (summand sm) maximising n . w (n unit, in R^d).
  int support_vertex(int j, const Summand& sm, const Vec6& n) const;
  static constexpr int kHints = 64;
  mutable std::array<int, kHints> hint{};  ///< support_vertex's last answer per polygon
  static constexpr int kSplitDepth = 4;
  /// Emits the candidates (edge k[i] of polygon j, unit normal n[i], in arc order) unless the
  /// bound over their cone already exceeds the threshold.
  void emit_block(int j, const int* k, const Vec6* n, int count);
  /// The margin of a facet the enumeration found, kept when it is below the best so far.
  void offer(const Facet& fc);
  /// Seed search: lowers the threshold to max(0, g(n)) (docs/model.md §10c).
  void seed_at(const Vec6& n);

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
    const int d = sum_dimension(this->d);  // the member, with its range visible to the compiler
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
      const Vec2& nu = s.normal2[static_cast<size_t>(q.first) + static_cast<size_t>(k)];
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
    constexpr int kBlock = 8;
    std::array<int, kBlock> block_k{};
    std::array<Vec6, kBlock> block_n;
    int nb = 0;
    auto candidate = [&](int k) {
      if (seeding && s.window[static_cast<size_t>(p.first) + static_cast<size_t>(k)] == 0) return;
      const Vec2& nu = nrm[k];
      // x = A^{-1} nu.
      const double x1 = inv * (a22 * nu.x() - a12 * nu.y());
      const double x2 = inv * (-a21 * nu.x() + a11 * nu.y());
      Vec6 n = x1 * c1 + x2 * c2;
      n.head(sum_dimension(d)).normalize();
      if (bnb != nullptr && !full) {
        // Margin only: blocks of consecutive candidates are bounded together (§10c).
        block_k[nb] = k;
        block_n[nb++] = n;
        if (nb == kBlock) {
          emit_block(j, block_k.data(), block_n.data(), nb);
          nb = 0;
        }
        return;
      }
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
        const double a = s.angle[static_cast<size_t>(p.first) + static_cast<size_t>(ii)];
        double off = a - start;
        while (off < 0)
          off += kTwoPi;
        while (off >= kTwoPi)
          off -= kTwoPi;
        if (off > length) break;
        candidate(se[ii]);
      }
      if (nb > 0) emit_block(j, block_k.data(), block_n.data(), nb);
    }
    s.choice[static_cast<size_t>(j)] = -2;
  }

  /// Chooses `left` more edge polygons (index >= from), each adding one dimension.
  /// `given` (with `ngiven` >= 1): the cone's rays, already cut from the parent's (cut_cone), so
  /// the bound is taken on them instead of region_exceeds.
  /// `basis` (when the cone is pointed from this node on): the complement of sp, cut from the
  /// parent's (cut_basis).
  void edges(const Span& sp, int from, int left, const Vec6* given = nullptr, int ngiven = 0,
             const std::array<Vec6, 6>* basis = nullptr) {
    std::array<Vec6, 60> rays;
    int nr = -1;
    if (bnb != nullptr) {
      const bool cut = given != nullptr ? cone_exceeds(given, ngiven, kSplitDepth)
                                        : region_exceeds(sp, rays.data(), nr, basis);
      if (cut) {
        ++bnb->pruned_branches;
        return;
      }
    }
    // Free polygons at index >= j (suffix counts): a branch that cannot find `left` of them is
    // not explored (without this, FlyCrane's 3 polygons would enumerate K^3 edge triples for the
    // 5 edges that no choice can supply).
    int avail = 0;
    for (int j = from; j < N; ++j) {
      if (s.summands[static_cast<size_t>(j)].dim == 2 && s.choice[static_cast<size_t>(j)] == -2)
        ++avail;
    }
    // When the children's cones are the first pointed ones (D - 1 free dimensions, 3 or 2, and
    // at least as many edge conditions), this node's complement basis is computed once and cut
    // for every child (cut_basis) instead of region_exceeds computing each child's afresh.
    const int D = d - sp.rank;
    int conditions = 0;
    for (int i = 0; i < N; ++i)
      conditions += s.choice[static_cast<size_t>(i)] >= 0 ? 1 : 0;
    const bool cut_bases = bnb != nullptr && (D == 4 || D == 3) && conditions >= D - 2 && nr < 1;
    std::array<Vec6, 6> here, child_basis;
    if (cut_bases) complement_basis(sp, here);
    for (int j = from; j < N; ++j) {
      const Summand& p = s.summands[static_cast<size_t>(j)];
      if (p.dim != 2 || s.choice[static_cast<size_t>(j)] != -2) continue;
      if (avail-- < left) break;
      if (left == 1) {
        solve_last(sp, j);
        continue;
      }
      for (int k = 0; k < p.count; ++k) {
        if (seeding && s.window[static_cast<size_t>(p.first) + static_cast<size_t>(k)] == 0)
          continue;
        const Vec6& e = s.edge[static_cast<size_t>(p.first) + static_cast<size_t>(k)];
        // The child's cone from this node's rays (docs/model.md §10c): most children of a narrow
        // cone are empty, and are skipped before the span is even extended.
        std::array<Vec6, kMaxCutRays> child;
        int nc = -1;
        if (nr >= 1 && left == 2) {
          const Vec2& nu = s.normal2[static_cast<size_t>(p.first) + static_cast<size_t>(k)];
          nc = cut_cone(rays.data(), nr, e, nu.x() * p.e1 + nu.y() * p.e2, child.data());
          if (nc == 0) {
            ++bnb->pruned_branches;
            continue;
          }
        }
        Span next = sp;
        if (!next.add(e)) continue;
        s.choice[static_cast<size_t>(j)] = k;
        if (nc > 0) {
          edges(next, j + 1, left - 1, child.data(), nc);
        } else if (cut_bases && cut_basis(here, D, e, child_basis)) {
          edges(next, j + 1, left - 1, nullptr, 0, &child_basis);
        } else {
          edges(next, j + 1, left - 1);
        }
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

}  // namespace vacts::wrench::detail
