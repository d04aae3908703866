// Convex hulls with CGAL (the only file of the project that includes CGAL: compile time).
// 3-D: CGAL::convex_hull_3 into a Surface_mesh. 6-D: CGAL's dD Triangulation with
// Epick_d<Dimension_tag<6>>; the hull facets are the finite facets of the infinite full cells.
#include "vacts/wrench/hull.hpp"

#include <CGAL/Epick_d.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <exception>

namespace vacts::wrench {

namespace {

using K3 = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K3::Point_3>;
using K6 = CGAL::Epick_d<CGAL::Dimension_tag<6>>;
using T6 = CGAL::Triangulation<K6>;

/// Does the point set span R^d? Smallest / largest singular value of the centred points > 1e-7
/// (eigenvalue ratio 1e-14 of their scatter matrix): the eigen solver resolves eigenvalues only to
/// ~1e-16 of the largest, so a smaller threshold would call rounding noise a dimension.
bool spans(int d, const std::vector<Vec6>& pts, Vec6& centroid) {
  centroid.setZero();
  if (pts.size() < static_cast<size_t>(d) + 1) return false;
  for (const Vec6& p : pts)
    centroid.head(d) += p.head(d);
  centroid.head(d) /= static_cast<double>(pts.size());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(d, d);
  for (const Vec6& p : pts) {
    const Eigen::VectorXd q = p.head(d) - centroid.head(d);
    C.noalias() += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C, Eigen::EigenvaluesOnly);
  const double lmax = eig.eigenvalues()[d - 1];
  return lmax > 0 && eig.eigenvalues()[0] > 1e-14 * lmax;
}

/// Collects the normal of one boundary simplex (null space of its edge vectors, oriented away from
/// the interior point). The exact hull of rounded points has sliver simplices (almost flat in
/// their own facet dimension) whose computed normals mean nothing: a simplex is skipped when the
/// smallest diagonal of its QR factor is below 1e-8 of the largest. The offset is set later.
void add_simplex(int d, const Vec6* v, const Vec6& interior, std::vector<Facet>& out) {
  Eigen::MatrixXd E(d, d - 1);
  for (int i = 1; i < d; ++i)
    E.col(i - 1) = v[i].head(d) - v[0].head(d);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(E);
  const Eigen::VectorXd diag = qr.matrixQR().diagonal().cwiseAbs();
  if (!(diag.minCoeff() > 1e-8 * diag.maxCoeff())) return;
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd n = Q.col(d - 1);
  if (n.dot(interior.head(d) - v[0].head(d)) > 0) n = -n;
  Facet f;
  f.normal.head(d) = n.normalized();
  f.offset = f.normal.head(d).dot(v[0].head(d));
  out.push_back(f);
}

/// Refits every candidate facet on the input points: the points within 1e-9 (1 + scale) of its
/// supporting hyperplane (offset = max n . p) must span a (d-1)-flat, else the candidate was not a
/// facet and is dropped; the normal is then the least-squares normal of those points, which is
/// accurate to rounding whatever the shape of the simplex it came from.
void refit_facets(int d, const std::vector<Vec6>& pts, double scale, std::vector<Facet>& facets) {
  std::vector<Facet> kept;
  kept.reserve(facets.size());
  const double tol = 1e-9 * (1.0 + scale);
  for (Facet f : facets) {
    for (int pass = 0; pass < 2; ++pass) {
      double off = -model::kInf;
      for (const Vec6& p : pts)
        off = std::max(off, f.normal.head(d).dot(p.head(d)));
      Eigen::VectorXd mean = Eigen::VectorXd::Zero(d);
      int count = 0;
      for (const Vec6& p : pts) {
        if (f.normal.head(d).dot(p.head(d)) >= off - tol) {
          mean += p.head(d);
          ++count;
        }
      }
      f.offset = off;
      if (count < d) {
        f.offset = model::kInf;  // marks "not a facet"
        break;
      }
      mean /= count;
      Eigen::MatrixXd C = Eigen::MatrixXd::Zero(d, d);
      for (const Vec6& p : pts) {
        if (f.normal.head(d).dot(p.head(d)) >= off - tol) {
          const Eigen::VectorXd q = p.head(d) - mean;
          C.noalias() += q * q.transpose();
        }
      }
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
      if (!(eig.eigenvalues()[1] > 1e-18 * eig.eigenvalues()[d - 1])) {
        f.offset = model::kInf;
        break;
      }
      Eigen::VectorXd n = eig.eigenvectors().col(0);
      if (n.dot(f.normal.head(d)) < 0) n = -n;
      f.normal.head(d) = n.normalized();
    }
    if (std::isfinite(f.offset)) {
      double off = -model::kInf;
      for (const Vec6& p : pts)
        off = std::max(off, f.normal.head(d).dot(p.head(d)));
      f.offset = off;
      kept.push_back(f);
    }
  }
  facets.swap(kept);
}

/// Merges facets with the same normal (to kFacetMergeTol per component), keeping the largest
/// offset: coplanar triangles / simplices of one facet.
void merge_facets(int d, std::vector<Facet>& facets) {
  std::sort(facets.begin(), facets.end(), [d](const Facet& a, const Facet& b) {
    for (int i = 0; i < d; ++i)
      if (a.normal[i] != b.normal[i]) return a.normal[i] < b.normal[i];
    return a.offset < b.offset;
  });
  std::vector<Facet> kept;
  kept.reserve(facets.size());
  for (const Facet& f : facets) {
    bool merged = false;
    for (size_t k = kept.size(); k-- > 0;) {
      if (kept[k].normal[0] < f.normal[0] - kFacetMergeTol) break;
      if ((kept[k].normal.head(d) - f.normal.head(d)).cwiseAbs().maxCoeff() <= kFacetMergeTol) {
        kept[k].offset = std::max(kept[k].offset, f.offset);
        merged = true;
        break;
      }
    }
    if (!merged) kept.push_back(f);
  }
  facets.swap(kept);
}

/// Keeps the candidates that are extreme points: the unit normals of the facets through a point
/// (n . p within 1e-9 (1 + |offset|) of the offset) span R^d.
void extreme_points(int d, const std::vector<Facet>& facets, const std::vector<Vec6>& cand,
                    std::vector<Vec6>& out) {
  out.clear();
  for (const Vec6& p : cand) {
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(d, d);
    for (const Facet& f : facets) {
      const double s = f.offset - f.normal.head(d).dot(p.head(d));
      if (std::abs(s) <= 1e-9 * (1.0 + std::abs(f.offset)))
        G.noalias() += f.normal.head(d) * f.normal.head(d).transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G, Eigen::EigenvaluesOnly);
    if (eig.eigenvalues()[0] > 1e-12) out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [d](const Vec6& a, const Vec6& b) {
    for (int i = 0; i < d; ++i)
      if (a[i] != b[i]) return a[i] < b[i];
    return false;
  });
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

double scale_of(int d, const std::vector<Vec6>& pts) {
  double s = 0.0;
  for (const Vec6& p : pts)
    s = std::max(s, p.head(d).cwiseAbs().maxCoeff());
  return s;
}

HullStatus hull3(const std::vector<Vec6>& points, const Vec6& interior, std::vector<Facet>& facets,
                 std::vector<Vec6>* vertices) {
  std::vector<K3::Point_3> pts;
  pts.reserve(points.size());
  for (const Vec6& p : points)
    pts.emplace_back(p[0], p[1], p[2]);
  Mesh mesh;
  CGAL::convex_hull_3(pts.begin(), pts.end(), mesh);
  for (Mesh::Face_index f : mesh.faces()) {
    Vec6 v[3];
    int k = 0;
    for (Mesh::Vertex_index vi : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (k == 3) break;
      const K3::Point_3& p = mesh.point(vi);
      v[k] = Vec6::Zero();
      v[k].head<3>() = Vec3(p.x(), p.y(), p.z());
      ++k;
    }
    if (k == 3) add_simplex(3, v, interior, facets);
  }
  merge_facets(3, facets);
  refit_facets(3, points, scale_of(3, points), facets);
  merge_facets(3, facets);
  if (facets.size() < 4) return HullStatus::flat;  // only slivers: numerically flat
  if (vertices) {
    std::vector<Vec6> cand;
    for (Mesh::Vertex_index vi : mesh.vertices()) {
      const K3::Point_3& p = mesh.point(vi);
      Vec6 q = Vec6::Zero();
      q.head<3>() = Vec3(p.x(), p.y(), p.z());
      cand.push_back(q);
    }
    extreme_points(3, facets, cand, *vertices);
  }
  return HullStatus::ok;
}

HullStatus hull6(const std::vector<Vec6>& points, const Vec6& interior, std::vector<Facet>& facets,
                 std::vector<Vec6>* vertices) {
  std::vector<K6::Point_d> pts;
  pts.reserve(points.size());
  for (const Vec6& p : points)
    pts.emplace_back(p.data(), p.data() + 6);
  T6 t(6);
  t.insert(pts.begin(), pts.end());
  if (t.current_dimension() < 6) return HullStatus::flat;
  std::vector<Vec6> cand;
  for (auto c = t.full_cells_begin(); c != t.full_cells_end(); ++c) {
    if (!t.is_infinite(c)) continue;
    Vec6 v[6];
    int k = 0;
    for (int i = 0; i <= 6; ++i) {
      const auto vh = c->vertex(i);
      if (t.is_infinite(vh)) continue;
      if (k == 6) break;
      const K6::Point_d& p = vh->point();
      for (int a = 0; a < 6; ++a)
        v[k][a] = p[a];
      if (vertices) cand.push_back(v[k]);
      ++k;
    }
    if (k == 6) add_simplex(6, v, interior, facets);
  }
  merge_facets(6, facets);
  refit_facets(6, points, scale_of(6, points), facets);
  merge_facets(6, facets);
  if (facets.size() < 7) return HullStatus::flat;  // only slivers: numerically flat
  if (vertices) {
    std::sort(cand.begin(), cand.end(), [](const Vec6& a, const Vec6& b) {
      return std::lexicographical_compare(a.data(), a.data() + 6, b.data(), b.data() + 6);
    });
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    extreme_points(6, facets, cand, *vertices);
  }
  return HullStatus::ok;
}

}  // namespace

HullStatus convex_hull(int d, const std::vector<Vec6>& points, std::vector<Facet>& facets,
                       std::vector<Vec6>* vertices) {
  facets.clear();
  if (vertices) vertices->clear();
  if (d != 3 && d != 6) return HullStatus::failed;
  for (const Vec6& p : points)
    if (!p.head(d).allFinite()) return HullStatus::failed;
  Vec6 interior;
  if (!spans(d, points, interior)) return HullStatus::flat;
  try {
    const HullStatus s = d == 3 ? hull3(points, interior, facets, vertices)
                                : hull6(points, interior, facets, vertices);
    if (s != HullStatus::ok) facets.clear();
    return s;
  } catch (const std::exception&) {
    facets.clear();
    return HullStatus::failed;
  }
}

HullStatus hull_vertices(int d, const std::vector<Vec6>& points, std::vector<Vec6>& vertices) {
  std::vector<Facet> facets;
  const HullStatus s = convex_hull(d, points, facets, &vertices);
  if (s == HullStatus::flat) vertices = points;
  return s;
}

HullStatus minkowski_sum_vertices(int d, const std::vector<std::vector<Vec6>>& sets,
                                  std::vector<Vec6>& vertices) {
  vertices.clear();
  if (sets.empty()) return HullStatus::flat;
  std::vector<Vec6> cur = sets[0], next, pruned;
  HullStatus s = hull_vertices(d, cur, pruned);
  if (s == HullStatus::failed) return s;
  cur.swap(pruned);
  for (size_t k = 1; k < sets.size(); ++k) {
    next.clear();
    next.reserve(cur.size() * sets[k].size());
    for (const Vec6& a : cur) {
      for (const Vec6& b : sets[k])
        next.push_back(a + b);
    }
    s = hull_vertices(d, next, pruned);
    if (s == HullStatus::failed) return s;
    if (s == HullStatus::flat) {
      // Still flat: drop exact duplicates only (they arise from zero-length segments).
      std::sort(pruned.begin(), pruned.end(), [d](const Vec6& x, const Vec6& y) {
        return std::lexicographical_compare(x.data(), x.data() + d, y.data(), y.data() + d);
      });
      pruned.erase(std::unique(pruned.begin(), pruned.end()), pruned.end());
    }
    cur.swap(pruned);
  }
  vertices = cur;
  return s;
}

}  // namespace vacts::wrench
