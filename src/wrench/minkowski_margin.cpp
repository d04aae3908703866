// The capacity margin of a Minkowski sum of segments and polygons by branch and bound over the
// facet enumeration's choices (docs/model.md §10c, docs/wrench.md): the same depth-first walk as
// minkowski_facets, in the same order, which skips every branch and candidate whose lower bound of
// the margin exceeds the best margin found so far (or the seed), so the limiting facet is the one
// the full enumeration followed by capacity_margin finds.
#include <algorithm>
#include <array>
#include <cmath>

#include "minkowski_enumerator.hpp"
#include "vacts/wrench/minkowski.hpp"

namespace vacts::wrench {

namespace detail {

namespace {

/// The point of polygon p with local coordinates v, in R^d.
Vec6 polygon_point(const Summand& p, const Vec2& v) {
  return p.origin + v.x() * p.e1 + v.y() * p.e2;
}

/// An orthonormal basis of the orthogonal complement of sp (d - rank vectors): the columns of the
/// projector I - Q Q^T taken greedily by largest norm and orthonormalised (one projector instead
/// of Span::complement's Gram-Schmidt of every axis; the bound needs any accurate basis).
int fast_complement(const Span& sp, std::array<Vec6, 6>& out) {
  const int d = sum_dimension(sp.d);
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Identity();
  for (int i = 0; i < sp.rank; ++i) {
    const Vec6& q = sp.q[static_cast<size_t>(i)];
    M.topLeftCorner(d, d).noalias() -= q.head(d) * q.head(d).transpose();
  }
  const int D = d - sp.rank;
  for (int t = 0; t < D; ++t) {
    int best = 0;
    double bn = -1;
    for (int a = 0; a < d; ++a) {
      const double nn = M.col(a).head(d).squaredNorm();
      if (nn > bn) {
        bn = nn;
        best = a;
      }
    }
    Vec6 b = M.col(best);
    // Re-orthogonalise against the span and the basis so far (rounding of the projector).
    for (int i = 0; i < sp.rank; ++i) {
      b.head(d) -= sp.q[static_cast<size_t>(i)].head(d).dot(b.head(d)) *
                   sp.q[static_cast<size_t>(i)].head(d);
    }
    for (int i = 0; i < t; ++i) {
      b.head(d) -=
          out[static_cast<size_t>(i)].head(d).dot(b.head(d)) * out[static_cast<size_t>(i)].head(d);
    }
    b.head(d).normalize();
    out[static_cast<size_t>(t)] = b;
    // Deflate: M <- (I - b b^T) M.
    const Eigen::Matrix<double, 1, 6> bm = b.transpose() * M;
    M.noalias() -= b * bm;
  }
  return D;
}

}  // namespace

double Enumerator::quick_margin(const Vec6& n) const {
  double v = 0.0;
  for (int j = 0; j < N; ++j) {
    const Summand& sm = s.summands[static_cast<size_t>(j)];
    const int c = s.choice[static_cast<size_t>(j)];
    if (sm.dim == 2 && c != -2) {
      // The chosen edge's start vertex, or any vertex of a whole plane: a point of the polygon,
      // whose value is at most the support (equal when n is in the face's normal cone).
      const Vec2& p = s.local[static_cast<size_t>(sm.first) + static_cast<size_t>(c >= 0 ? c : 0)];
      v += sm.origin.head(d).dot(n.head(d)) + p.x() * sm.e1.head(d).dot(n.head(d)) +
           p.y() * sm.e2.head(d).dot(n.head(d));
    } else {
      v += face_of(s, sm, n).value;
    }
  }
  for (int c = 0; c < d; ++c)
    v -= n[c] * bnb->center[c] + std::abs(n[c]) * bnb->half[c];
  return v;
}

void Enumerator::complement_basis(const Span& sp, std::array<Vec6, 6>& out) const {
  fast_complement(sp, out);
}

bool Enumerator::cut_basis(const std::array<Vec6, 6>& B, int D, const Vec6& e,
                           std::array<Vec6, 6>& out) {
  // c = B e; the reflection H = I - 2 v v^T / (v . v), v = c + sign(c_D) |c| e_D, maps c to a
  // multiple of the last axis, so its first D - 1 columns are orthonormal and orthogonal to c:
  // out_t = sum_i H_it B_i = B_t - (2 v_t / (v . v)) sum_i v_i B_i.
  std::array<double, 6> v{};
  double cc = 0.0;
  for (int i = 0; i < D; ++i) {
    v[static_cast<size_t>(i)] = B[static_cast<size_t>(i)].dot(e);
    cc += v[static_cast<size_t>(i)] * v[static_cast<size_t>(i)];
  }
  const double len = std::sqrt(cc);
  if (!(len > kMinkowskiRankTol)) return false;
  const auto last = static_cast<size_t>(D - 1);
  v[last] += v[last] >= 0 ? len : -len;
  double vv = 0.0;
  Vec6 z = Vec6::Zero();
  for (int i = 0; i < D; ++i) {
    vv += v[static_cast<size_t>(i)] * v[static_cast<size_t>(i)];
    z += v[static_cast<size_t>(i)] * B[static_cast<size_t>(i)];
  }
  for (int t = 0; t + 1 < D; ++t) {
    out[static_cast<size_t>(t)] =
        B[static_cast<size_t>(t)] - (2.0 * v[static_cast<size_t>(t)] / vv) * z;
  }
  return true;
}

bool Enumerator::region_exceeds(const Span& sp, Vec6* rays_out, int& nr_out,
                                const std::array<Vec6, 6>* given_basis) const {
  nr_out = -1;
  const int D = d - sp.rank;
  if (D < 2 || D > 3) return false;
  // The chosen edges' cone conditions n . w_i >= 0 (w_i: the edge's outward normal in R^d).
  std::array<Vec6, 6> w;
  int r = 0;
  for (int i = 0; i < N && r < 6; ++i) {
    const int k = s.choice[static_cast<size_t>(i)];
    if (k < 0) continue;
    const Summand& q = s.summands[static_cast<size_t>(i)];
    const Vec2& nu = s.normal2[static_cast<size_t>(q.first) + static_cast<size_t>(k)];
    w[static_cast<size_t>(r++)] = nu.x() * q.e1 + nu.y() * q.e2;
  }
  // Fewer conditions than dimensions: the allowed cone holds a line, on which a linear bound
  // takes both signs; no bound prunes.
  if (r < D) return false;
  std::array<Vec6, 6> basis;
  if (given_basis != nullptr) {
    basis = *given_basis;
  } else {
    fast_complement(sp, basis);
  }
  std::array<Vec3, 6> a;  // conditions in the coordinates of the complement
  for (int i = 0; i < r; ++i) {
    Vec3 x = Vec3::Zero();
    for (int t = 0; t < D; ++t)
      x[t] = w[static_cast<size_t>(i)].head(d).dot(basis[static_cast<size_t>(t)].head(d));
    a[static_cast<size_t>(i)] = x;
  }
  // Candidate extreme rays: where D-1 conditions are tight (their normal's perpendiculars in 2-D,
  // pairwise cross products in 3-D), both orientations, kept if they meet every condition to
  // 1e-9. Every extreme ray of a pointed cone is among them; a kept ray that is not extreme only
  // makes the bound smaller.
  std::array<Vec6, 60> rays;  // at most 2 C(6, 2) candidates
  int nr = 0;
  auto consider = [&](const Vec3& x) {
    const double len = x.norm();
    if (!(len > 1e-9)) return;
    const Vec3 y = x / len;
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      bool ok = true;
      for (int l = 0; l < r && ok; ++l)
        ok = sgn * a[static_cast<size_t>(l)].dot(y) >= -1e-9 * a[static_cast<size_t>(l)].norm();
      if (!ok || nr >= 60) continue;
      Vec6 ray = Vec6::Zero();
      for (int t = 0; t < D; ++t)
        ray.head(d) += sgn * y[t] * basis[static_cast<size_t>(t)].head(d);
      rays[static_cast<size_t>(nr++)] = ray;
    }
  };
  for (int i = 0; i < r; ++i) {
    const Vec3& ai = a[static_cast<size_t>(i)];
    if (D == 2) {
      consider(Vec3(-ai.y(), ai.x(), 0.0));
    } else {
      for (int k = i + 1; k < r; ++k)
        consider(ai.cross(a[static_cast<size_t>(k)]));
    }
  }
  if (D == 3) {
    nr_out = nr;
    std::copy(rays.begin(), rays.begin() + nr, rays_out);
  }
  return cone_exceeds(rays.data(), nr, kSplitDepth);
}

int Enumerator::cut_cone(const Vec6* r, int nr, const Vec6& e, const Vec6& w, Vec6* out) const {
  // One double-description step twice (all vectors have zero components beyond d): the rays on
  // the hyperplane and the positive combinations (r_a . e) r_b - (r_b . e) r_a of rays on
  // opposite sides generate the cone's intersection with it; the same with n . w >= 0 keeps the
  // rays on the positive side and combines opposite ones. Every extreme ray of the result is
  // among them (a redundant one lies in the cone and only lowers the bound).
  constexpr double kGraze = 1e-9;
  if (nr > 6) return -1;
  std::array<double, 6> se;
  bool pos = false, neg = false, graze = false;
  for (int i = 0; i < nr; ++i) {
    se[static_cast<size_t>(i)] = r[i].dot(e);
    pos = pos || se[static_cast<size_t>(i)] > kGraze;
    neg = neg || se[static_cast<size_t>(i)] < -kGraze;
    graze = graze || std::abs(se[static_cast<size_t>(i)]) <= kGraze;
  }
  if (!(pos && neg)) return graze ? -1 : 0;  // the hyperplane misses the cone, or only touches
  std::array<Vec6, kMaxCutRays> h;
  int nh = 0;
  for (int a = 0; a < nr; ++a) {
    const double sa = se[static_cast<size_t>(a)];
    if (sa == 0.0) {
      h[static_cast<size_t>(nh++)] = r[a];
      continue;
    }
    if (!(sa > 0)) continue;
    for (int b = 0; b < nr; ++b) {
      const double sb = se[static_cast<size_t>(b)];
      if (!(sb < 0)) continue;
      if (nh >= kMaxCutRays) return -1;
      Vec6 q = sa * r[b] - sb * r[a];
      q.normalize();
      h[static_cast<size_t>(nh++)] = q;
    }
  }
  const double wn = w.norm();
  std::array<double, kMaxCutRays> sw;
  bool wpos = false, wgraze = false;
  for (int i = 0; i < nh; ++i) {
    sw[static_cast<size_t>(i)] = h[static_cast<size_t>(i)].dot(w);
    wpos = wpos || sw[static_cast<size_t>(i)] >= 0;
    wgraze = wgraze || sw[static_cast<size_t>(i)] >= -kGraze * wn;
  }
  if (!wpos) return wgraze ? -1 : 0;
  int no = 0;
  for (int a = 0; a < nh; ++a) {
    const double sa = sw[static_cast<size_t>(a)];
    if (!(sa >= 0)) continue;
    if (no >= kMaxCutRays) return -1;
    out[no++] = h[static_cast<size_t>(a)];
    if (sa == 0.0) continue;
    for (int b = 0; b < nh; ++b) {
      const double sb = sw[static_cast<size_t>(b)];
      if (!(sb < 0)) continue;
      if (no >= kMaxCutRays) return -1;
      Vec6 q = sa * h[static_cast<size_t>(b)] - sb * h[static_cast<size_t>(a)];
      q.normalize();
      out[no++] = q;
    }
  }
  return no;
}

Vec6 Enumerator::fixed_point() const {
  // w_r subtracted, plus a point of every summand that the bound does not look up per cone: the
  // chosen edges' start vertices, a vertex of every whole polygon, the start of every segment
  // that is whole and every point summand.
  Vec6 u = -bnb->center;
  for (int j = 0; j < N; ++j) {
    const Summand& sm = s.summands[static_cast<size_t>(j)];
    const int c = s.choice[static_cast<size_t>(j)];
    if (sm.dim == 2 && c != -2) {
      u += s.point[static_cast<size_t>(sm.first) + static_cast<size_t>(c >= 0 ? c : 0)];
    } else if (sm.dim == 0 || c != -2) {
      u += sm.origin;
    }
  }
  return u;
}

int Enumerator::support_vertex(int j, const Summand& sm, const Vec6& n) const {
  // A linear function's values on a convex polygon's vertices are unimodal around it, so
  // climbing from the last vertex found for this polygon (the cones bounded in turn are close)
  // reaches a maximiser, usually in a step or two and without an atan2.
  const double x = sm.e1.dot(n), y = sm.e2.dot(n);
  const Vec2* v = s.local.data() + sm.first;
  const int K = sm.count;
  int k = j < kHints ? hint[static_cast<size_t>(j)] : 0;
  if (k >= K) k = 0;
  auto val = [&](int i) { return v[i].x() * x + v[i].y() * y; };
  double best = val(k);
  int step = 1;
  double next = val((k + 1) % K);
  if (!(next > best)) {
    step = K - 1;
    next = val((k + K - 1) % K);
  }
  for (int it = 0; it < K && next > best; ++it) {
    k = (k + step) % K;
    best = next;
    next = val((k + step) % K);
  }
  if (j < kHints) hint[static_cast<size_t>(j)] = k;
  return k;
}

bool Enumerator::cone_exceeds(const Vec6* r, int nr, int depth) const {
  return cone_exceeds(r, nr, depth, fixed_point());
}

bool Enumerator::cone_exceeds(const Vec6* r, int nr, int depth, const Vec6& ufix) const {
  if (rays_exceed(r, nr, ufix)) return true;
  if (depth == 0 || nr < 2 || nr > 3) return false;
  // The cone of 2 or 3 rays is the union of the cones of its halves (2) or of the 4 triangles
  // through its edges' midpoints (3): the support points at each piece's centre fit it better.
  auto mid = [](const Vec6& a, const Vec6& b) {
    Vec6 m = a + b;
    m.normalize();  // components beyond d are zero
    return m;
  };
  if (nr == 2) {
    const Vec6 m = mid(r[0], r[1]);
    const Vec6 h0[2] = {r[0], m}, h1[2] = {m, r[1]};
    return cone_exceeds(h0, 2, depth - 1, ufix) && cone_exceeds(h1, 2, depth - 1, ufix);
  }
  const Vec6 m01 = mid(r[0], r[1]), m12 = mid(r[1], r[2]), m20 = mid(r[2], r[0]);
  const Vec6 t0[3] = {r[0], m01, m20}, t1[3] = {m01, r[1], m12}, t2[3] = {m20, m12, r[2]},
             t3[3] = {m01, m12, m20};
  return cone_exceeds(t0, 3, depth - 1, ufix) && cone_exceeds(t1, 3, depth - 1, ufix) &&
         cone_exceeds(t2, 3, depth - 1, ufix) && cone_exceeds(t3, 3, depth - 1, ufix);
}

bool Enumerator::rays_exceed(const Vec6* rays_in, int nr, const Vec6& ufix) const {
  const auto rays = [rays_in](int i) -> const Vec6& { return rays_in[i]; };
  if (nr == 0) return false;
  Vec6 n0 = Vec6::Zero();
  for (int i = 0; i < nr; ++i)
    n0 += rays(i);
  // (The support points do not depend on n0's length: it is not normalised.)
  if (!(n0.squaredNorm() > 1e-12)) return false;
  // u = sum of one point per summand - w_r: the chosen faces' points (ufix), the free
  // summands' support points at the cone's centre direction n0 (h_j(n) >= n . p_j for every n).
  Vec6 u = ufix;
  for (int j = 0; j < N; ++j) {
    const Summand& sm = s.summands[static_cast<size_t>(j)];
    if (s.choice[static_cast<size_t>(j)] != -2 || sm.dim == 0) continue;
    if (sm.dim == 2) {
      u += s.point[static_cast<size_t>(sm.first) + static_cast<size_t>(support_vertex(j, sm, n0))];
    } else {
      u += sm.u.dot(n0) > 0 ? Vec6(sm.origin + sm.u) : sm.origin;
    }
  }
  // h_B(n) = n . w_r + sum_c |n_c| half_c: linear on the cone in the components whose sign the
  // rays fix; the others (mixed) take both signs, one box vertex b per sign pattern.
  std::array<int, 6> mixed{};
  int nm = 0;
  Vec6 fixed = Vec6::Zero();
  for (int c = 0; c < d; ++c) {
    if (!(bnb->half[c] > 0)) continue;
    bool pos = true, neg = true;
    for (int i = 0; i < nr; ++i) {
      pos = pos && rays(i)[c] >= -1e-12;
      neg = neg && rays(i)[c] <= 1e-12;
    }
    if (pos) {
      fixed[c] = bnb->half[c];
    } else if (neg) {
      fixed[c] = -bnb->half[c];
    } else {
      mixed[static_cast<size_t>(nm++)] = c;
    }
  }
  const double limit = bnb->threshold + bnb->tolerance;
  for (unsigned mask = 0; mask < (1u << nm); ++mask) {
    Vec6 b = fixed;
    for (int m = 0; m < nm; ++m) {
      const int c = mixed[static_cast<size_t>(m)];
      b[c] = ((mask >> m) & 1u) ? bnb->half[c] : -bnb->half[c];
    }
    const Vec6 ub = u - b;
    // On the cone, n . ub >= (min over the rays of ray . ub) |n| when that minimum is >= 0
    // (docs/model.md §10c): the bound for this sign pattern.
    for (int i = 0; i < nr; ++i) {
      const double v = rays(i).dot(ub);
      if (!(v > limit) || !(v > 0)) return false;
    }
  }
  return true;
}

void Enumerator::emit_block(int j, const int* k, const Vec6* n, int count) {
  // (The ends less than 120 deg apart: the candidates, in order along an arc of at most
  // pi + 2e-7, then lie on the short arc between them.)
  if (count >= 3 && n[0].head(d).dot(n[count - 1].head(d)) > -0.5) {
    // The block's normals lie, in order, on an arc shorter than pi: in the cone of its first and
    // last. Polygon j's face varies over the block: its support point at the centre bounds it.
    s.choice[static_cast<size_t>(j)] = -2;
    const Vec6 ends[2] = {n[0], n[count - 1]};
    if (rays_exceed(ends, 2, fixed_point())) {
      bnb->pruned_candidates += static_cast<std::uint64_t>(count);
      return;
    }
  }
  for (int i = 0; i < count; ++i) {
    s.choice[static_cast<size_t>(j)] = k[i];
    emit(n[i]);
  }
}

void Enumerator::seed_at(const Vec6& n) {
  double g = support(s, n);
  for (int c = 0; c < d; ++c)
    g -= n[c] * bnb->center[c] + std::abs(n[c]) * bnb->half[c];
  bnb->threshold = std::min(bnb->threshold, std::max(0.0, g));
}

void Enumerator::offer(const Facet& fc) {
  // Exactly capacity_margin's arithmetic, so that the margin and the tie-breaking (the first
  // facet in the enumeration's order with the smallest margin) are those of the full listing.
  double g = fc.offset;
  for (int c = 0; c < d; ++c)
    g -= fc.normal[c] * bnb->center[c] + std::abs(fc.normal[c]) * bnb->half[c];
  if (g < bnb->best || !bnb->found) {
    bnb->best = g;
    bnb->facet = fc;
    bnb->found = true;
    bnb->threshold = std::min(bnb->threshold, g);
  }
}

}  // namespace detail

MinkowskiMargin minkowski_margin(MinkowskiScratch& s, const Vec6& center, const Vec6& half,
                                 double long_walk) {
  MinkowskiMargin out;
  const int d = detail::sum_dimension(s.d);
  detail::Span all;
  all.d = d;
  double size = 1.0;
  for (const Summand& g : s.summands) {
    if (g.dim == 1) all.add(g.unit);
    if (g.dim == 2) {
      all.add(g.e1);
      all.add(g.e2);
    }
    double big = g.origin.head(d).norm();
    if (g.dim == 1) big = std::max(big, (g.origin + g.u).head(d).norm());
    for (int k = 0; g.dim == 2 && k < g.count; ++k) {
      big = std::max(big, detail::polygon_point(
                              g, s.local[static_cast<size_t>(g.first) + static_cast<size_t>(k)])
                              .head(d)
                              .norm());
    }
    size += big;
  }
  if (all.rank < d) {
    out.status = MinkowskiStatus::flat;
    return out;
  }
  // The polygons' vertices in R^d, for the bound's points (within the reserve: no allocation).
  s.point.resize(s.local.size());
  for (const Summand& g : s.summands) {
    for (int k = 0; g.dim == 2 && k < g.count; ++k) {
      s.point[static_cast<size_t>(g.first) + static_cast<size_t>(k)] =
          detail::polygon_point(g, s.local[static_cast<size_t>(g.first) + static_cast<size_t>(k)]);
    }
  }
  detail::MarginSearch m;
  m.center.head(d) = center.head(d);
  m.half.head(d) = half.head(d);
  m.tolerance = 1e-8 * (size + center.head(d).lpNorm<1>() + half.head(d).lpNorm<1>());
  // Seed: h_W(n) - h_B(n) >= gamma for every unit n when gamma >= 0, and a negative value means
  // gamma < 0 (docs/model.md §10c), so max(0, min over the unit directions tried) bounds gamma
  // from above: the 2d unit axes and the 2^d sign diagonals, a compass search from the best of
  // them, then the candidate normals of a walk restricted to the edges next to that direction.
  auto g_at = [&](const Vec6& n) {
    double v = support(s, n);
    for (int c = 0; c < d; ++c)
      v -= n[c] * center[c] + std::abs(n[c]) * half[c];
    return v;
  };
  double seed = model::kInf;
  Vec6 nbest = Vec6::Zero();
  auto try_start = [&](const Vec6& n) {
    const double v = g_at(n);
    if (v < seed) {
      seed = v;
      nbest = n;
    }
  };
  for (int c = 0; c < d; ++c) {
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      Vec6 n = Vec6::Zero();
      n[c] = sgn;
      try_start(n);
    }
  }
  // The diagonals and the restricted walk below cost a few hundred support values and a small
  // walk: worth it only when the full walk is long (docs/model.md §10c), judged by the
  // enumeration's size estimate (vacts check's).
  int segments = 0, polygons = 0, kmax = 0;
  for (const Summand& g : s.summands) {
    segments += g.dim == 1 ? 1 : 0;
    polygons += g.dim == 2 ? 1 : 0;
    kmax = std::max(kmax, g.dim == 2 ? g.count : 0);
  }
  const bool wide = !(estimate_work(d, segments, polygons, kmax).candidate_faces <= long_walk);
  const double diag = 1.0 / std::sqrt(static_cast<double>(d));
  for (unsigned mask = 0; wide && mask < (1u << d); ++mask) {
    Vec6 n = Vec6::Zero();
    for (int c = 0; c < d; ++c)
      n[c] = ((mask >> c) & 1u) ? diag : -diag;
    try_start(n);
  }
  // A compass search on the sphere from the best start (at most 24 d evaluations): any unit
  // direction's value bounds gamma the same way, and one near the limiting normal prunes most.
  for (double step = 0.5; step > 2e-3 && seed > 0; step *= 0.5) {
    bool moved = true;
    for (int round = 0; moved && round < 2; ++round) {
      moved = false;
      for (int c = 0; c < d; ++c) {
        for (int sgn = -1; sgn <= 1; sgn += 2) {
          Vec6 n = nbest;
          n[c] += sgn * step;
          n.normalize();  // components beyond d are zero
          const double v = g_at(n);
          if (v < seed) {
            seed = v;
            nbest = n;
            moved = true;
          }
        }
      }
    }
  }
  m.threshold = std::max(0.0, seed);
  if (seed > 0 && wide) {
    // The facet normals near nbest are found by the same walk restricted, in every polygon, to
    // the two edges whose outward normals bracket the projection of nbest (their common vertex
    // is the support point there); each candidate's g (by support, any unit normal will do)
    // lowers the threshold. The region bound prunes this walk too; nothing is recorded.
    s.window.assign(s.edge.size(), 0);
    for (const Summand& g : s.summands) {
      if (g.dim != 2) continue;
      const double x = g.e1.dot(nbest), y = g.e2.dot(nbest);  // zero beyond d
      const int i = detail::lower_angle(s, g, std::atan2(y, x));
      for (int o = -1; o <= 0; ++o) {
        const int ii = (i + o + g.count) % g.count;
        s.window[static_cast<size_t>(g.first) +
                 static_cast<size_t>(
                     s.sorted_edge[static_cast<size_t>(g.first) + static_cast<size_t>(ii)])] = 1;
      }
    }
    s.choice.assign(s.summands.size(), -2);
    std::vector<Facet> none;
    detail::Enumerator pre(s, none);
    pre.bnb = &m;
    pre.seeding = true;
    detail::Span sp;
    sp.d = d;
    pre.wholes(sp, 0);
    m.pruned_branches = m.pruned_candidates = 0;
  }
  out.seed = m.threshold;
  s.choice.assign(s.summands.size(), -2);
  std::vector<Facet> none;
  detail::Enumerator e(s, none);
  e.bnb = &m;
  detail::Span sp;
  sp.d = d;
  e.wholes(sp, 0);
  out.status = MinkowskiStatus::ok;
  out.found = m.found;
  out.facet = m.facet;
  out.candidates = e.candidates;
  out.pruned_branches = m.pruned_branches;
  out.pruned_candidates = m.pruned_candidates;
  return out;
}

}  // namespace vacts::wrench
