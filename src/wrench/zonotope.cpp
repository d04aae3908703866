// Hyperplane shifting for zonotope facets (Bouchard, Gosselin, Moore 2010), d = 3 and 6.
#include "vacts/wrench/zonotope.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace vacts::wrench {

std::uint64_t binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  k = std::min(k, n - k);
  // r * (n - k + i) is divisible by i at every step (it is i * C(n - k + i, i)).
  std::uint64_t r = 1;
  for (int i = 1; i <= k; ++i) {
    const std::uint64_t f = static_cast<std::uint64_t>(n - k) + static_cast<std::uint64_t>(i);
    if (r > UINT64_MAX / f) return UINT64_MAX;
    r = r * f / static_cast<std::uint64_t>(i);
  }
  return r;
}

void ZonotopeScratch::reserve(int m) {
  const auto n = static_cast<size_t>(std::max(m, 0));
  unit.reserve(n);
  weight.reserve(n);
  index.reserve(n);
  dots.reserve(n);
  in_plane.reserve(n);
}

namespace {

template <int D>
using VecD = Eigen::Matrix<double, D, 1>;

/// True when `subset` (sorted, d-1 entries) is the greedy basis of the sorted `plane` generators.
template <int D>
bool is_canonical(const std::vector<Vec6>& unit, const std::vector<int>& plane, const int* subset) {
  VecD<D> basis[D];
  int chosen = 0;
  for (int i : plane) {
    VecD<D> r = unit[static_cast<size_t>(i)].template head<D>();
    for (int b = 0; b < chosen; ++b)
      r -= basis[b].dot(r) * basis[b];
    const double n = r.norm();
    if (n > kRankTol) {
      if (i != subset[chosen]) return false;
      basis[chosen++] = r / n;
      if (chosen == D - 1) return true;
    }
  }
  return false;
}

template <int D>
ZonotopeStatus hsm(const Vec6* g, const double* h, int m, const Vec6& c, std::vector<Facet>& facets,
                   std::uint64_t& candidates, ZonotopeScratch& s) {
  facets.clear();
  candidates = 0;
  s.unit.clear();
  s.weight.clear();
  s.index.clear();
  double wmax = 0.0;
  for (int i = 0; i < m; ++i)
    wmax = std::max(wmax, std::abs(h[i]) * g[i].template head<D>().norm());
  // Generators with a negligible extent (h_i = 0, or g_i = 0) do not change Z: drop them.
  for (int i = 0; i < m; ++i) {
    Vec6 u = Vec6::Zero();
    double w = 0.0;
    const double gn = unit_generator_t<D>(g[i], h[i], u, w);
    if (!(w > 1e-14 * wmax) || !(gn > 0)) continue;
    s.unit.push_back(u);
    s.weight.push_back(w);
    s.index.push_back(i);
  }
  const int n = static_cast<int>(s.unit.size());
  if (n < D) return ZonotopeStatus::flat;
  // Rank of the generator set: smallest / largest singular value of the unit generators > 1e-7
  // (eigenvalue ratio 1e-14 of their Gram matrix, above the eigen solver's ~1e-16 resolution).
  Eigen::Matrix<double, D, D> gram = Eigen::Matrix<double, D, D>::Zero();
  for (int i = 0; i < n; ++i)
    gram.noalias() += s.unit[i].template head<D>() * s.unit[i].template head<D>().transpose();
  // 3-D: a determinant well above the threshold decides it without the eigen solver (a third of
  // hsm<3>'s time). The eigenvalues l0 <= l1 <= l2 of G have l2 <= trace G = n (unit generators),
  // so l0 / l2 >= det G / (l1 l2^2) >= det G / n^3: det G > 1e-10 n^3 puts the ratio at 1e-10,
  // four orders above the threshold, where neither det's rounding (~1e-15 n^3) nor the solver's
  // (~1e-15 n) can flip the test; below it, the solver decides as before (the same outcome).
  bool full_rank = false;
  if constexpr (D == 3) full_rank = gram.determinant() > 1e-10 * n * n * n;
  if (!full_rank) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> eig(gram, Eigen::EigenvaluesOnly);
    if (!(eig.eigenvalues()[0] > 1e-14 * eig.eigenvalues()[D - 1])) return ZonotopeStatus::flat;
  }

  s.dots.resize(static_cast<size_t>(n));
  constexpr int Q = D - 2;
  int comb[D];  // comb[0..Q) the (d-2)-subset, comb[Q] the last generator
  for (int i = 0; i < Q; ++i)
    comb[i] = i;
  const VecD<D> center = c.template head<D>();
  while (true) {
    // Orthogonal complement of span(comb[0..Q)).
    Eigen::Matrix<double, D, Q> A;
    for (int i = 0; i < Q; ++i)
      A.col(i) = s.unit[static_cast<size_t>(comb[i])].template head<D>();
    // 3-D: the normal of the plane of two unit generators is their cross product, no QR needed
    // (|u_i x g_k| is the norm of g_k's projection on span(u_i)^perp, the same rank test).
    // d-D: an orthonormal basis (e1, e2) of span(comb)^perp from a Householder QR.
    bool full = true;
    VecD<D> e1 = VecD<D>::Zero(), e2 = VecD<D>::Zero();
    if constexpr (D != 3) {
      Eigen::HouseholderQR<Eigen::Matrix<double, D, Q>> qr(A);
      for (int i = 0; i < Q; ++i)
        full = full && std::abs(qr.matrixQR()(i, i)) > kRankTol;
      if (full) {
        const Eigen::Matrix<double, D, D> Qm = qr.householderQ();
        e1 = Qm.col(D - 2);
        e2 = Qm.col(D - 1);
      }
    }
    const int first_k = comb[Q - 1] + 1;
    if (!full) {
      candidates += static_cast<std::uint64_t>(n - first_k);
    } else {
      for (int k = first_k; k < n; ++k) {
        ++candidates;
        const VecD<D> gk = s.unit[static_cast<size_t>(k)].template head<D>();
        VecD<D> nrm;
        if constexpr (D == 3) {
          const VecD<3> cr = pair_normal_t<double>(A.col(0), gk);
          const double pn = cr.norm();
          if (!(pn > kRankTol)) continue;
          nrm = cr / pn;
        } else {
          const double p1 = gk.dot(e1), p2 = gk.dot(e2);
          const double pn = std::hypot(p1, p2);
          if (!(pn > kRankTol)) continue;
          nrm = (p2 * e1 - p1 * e2) / pn;
        }
        // The per-facet arithmetic is the shared kernel's (the optimiser's too); this loop only
        // enumerates: one QR per (d-2)-subset serves all its later generators, and degenerate
        // hyperplanes are kept once (is_canonical), which the optimiser's fixed rows do not need.
        int plane = 0;
        const double support = facet_support_t<D>(nrm, s.unit.data(), s.weight.data(), n, kRankTol,
                                                  s.dots.data(), plane);
        if (plane > D - 1) {
          // Degenerate: several subsets span this hyperplane; keep only the canonical one.
          s.in_plane.clear();
          for (int i = 0; i < n; ++i)
            if (std::abs(s.dots[static_cast<size_t>(i)]) <= kRankTol) s.in_plane.push_back(i);
          comb[Q] = k;
          if (!is_canonical<D>(s.unit, s.in_plane, comb)) continue;
        }
        const double nc = nrm.dot(center);
        Facet f;
        f.normal.template head<D>() = nrm;
        f.offset = nc + support;
        facets.push_back(f);
        f.normal.template head<D>() = -nrm;
        f.offset = -nc + support;
        facets.push_back(f);
      }
    }
    // Next (d-2)-subset of 0..n-2 (the last generator index must stay below n).
    if (!next_combination(comb, Q, n - 1)) break;
  }
  return facets.empty() ? ZonotopeStatus::flat : ZonotopeStatus::ok;
}

}  // namespace

ZonotopeStatus hyperplane_shifting(int d, const Vec6* g, const double* h, int m, const Vec6& c,
                                   std::vector<Facet>& facets, std::uint64_t& candidates,
                                   ZonotopeScratch& scratch) {
  if (d == 3) return hsm<3>(g, h, m, c, facets, candidates, scratch);
  return hsm<6>(g, h, m, c, facets, candidates, scratch);
}

int zonotope_vertices(int d, const Vec6* g, const double* h, int m, const Vec6& c,
                      const std::vector<Facet>& facets, std::vector<Vec6>& out) {
  out.clear();
  // A vertex is identified by its sign vector over the generators (bit i set: +h_i g_i).
  std::vector<std::uint64_t> masks;
  if (m > 64) return -1;
  bool degenerate = false;
  std::vector<int> plane;
  for (const Facet& f : facets) {
    std::uint64_t base = 0;
    plane.clear();
    for (int i = 0; i < m; ++i) {
      const double gn = g[i].head(d).norm();
      const double di = gn > 0 ? f.normal.head(d).dot(g[i].head(d)) / gn : 0.0;
      if (!(std::abs(h[i]) * gn > 0)) continue;  // zero generator: sign irrelevant, keep bit 0
      if (std::abs(di) <= kRankTol) {
        plane.push_back(i);
      } else if (di > 0) {
        base |= std::uint64_t{1} << i;
      }
    }
    if (plane.size() > 16) return -1;
    if (static_cast<int>(plane.size()) > d - 1) degenerate = true;
    const std::uint64_t combos = std::uint64_t{1} << plane.size();
    for (std::uint64_t b = 0; b < combos; ++b) {
      std::uint64_t mask = base;
      for (size_t p = 0; p < plane.size(); ++p)
        if (b >> p & 1u) mask |= std::uint64_t{1} << plane[p];
      masks.push_back(mask);
    }
  }
  std::sort(masks.begin(), masks.end());
  masks.erase(std::unique(masks.begin(), masks.end()), masks.end());
  out.reserve(masks.size());
  for (std::uint64_t mask : masks) {
    Vec6 v = Vec6::Zero();
    v.head(d) = c.head(d);
    for (int i = 0; i < m; ++i)
      v.head(d) += ((mask >> i & 1u) ? h[i] : -h[i]) * g[i].head(d);
    out.push_back(v);
  }
  return degenerate ? 1 : 0;
}

}  // namespace vacts::wrench
