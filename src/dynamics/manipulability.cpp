// Manipulability index w_s (eq:manipulability, eq:normJ) and the counts of comparison (iv).
//
// What is computed, exactly (point-mass payload, R_p = I, one cable per quadrotor, so n = m):
//   task x_t = [x_p, phi_1, theta_1, ..., phi_m, theta_m]           (3 + 2m)
//   loop closure (eq:GM) x_j + R_j x_I = x_p + l_i u_i; its time derivative with frozen quadrotor
//   attitudes (the rotation terms are the drift `a` of eq:1KM, not part of J) gives
//     A xdot_t = xdot_q - U ldot,  A rows i = [I_3, ..., l_i C_i (eq:C), ...]   (3m x (3 + 2m))
//   ACTS  (lengths constant):  J = A^+                             ((3 + 2m) x 3m)
//   VACTS (lengths are joints, q_a = [x_1..x_n, l_1..l_m]): J = A^+ [I, -U]   ((3 + 2m) x (3n + m))
//   J_norm = diag(1, 1, 1, l_1, l_1, ..., l_m, l_m) J   (angular rates scaled to m/s)
//   w_s = product of the r = min(3m, 3 + 2m) largest singular values of J_norm.
// For m = 3, A is square and invertible away from singularities: A^+ = A^{-1} and w_s is exactly
// sqrt(det(J_norm J_norm^T)) (docs/model.md §6). For m > 3, A is tall (the quadrotor velocities
// are over-determined), A^+ is the least-squares inverse of eq:1KM, J_norm has full row rank
// 3 + 2m and again w_s = sqrt(det(J_norm J_norm^T)). For m < 3, A is wide (the payload can swing
// without the quadrotors moving), A^+ is the minimum-norm inverse of eq:1KM, J_norm has rank
// 3m < 3 + 2m, det(J_norm J_norm^T) is identically 0, and the product of the 3m non-zero singular
// values (the second form of eq:manipulability) is returned instead.
// Singular configurations (rank A < min(3m, 3 + 2m), e.g. a vertical cable where phi is undefined):
// the pseudo-inverse drops the null direction and the index is 0 by definition. Close to a
// singularity w_s grows like 1 / sigma_min(A), so 1 / w_s (the paper's Fig. invw) tends to 0.
#include "vacts/dynamics/manipulability.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "vacts/model/frames.hpp"

namespace vacts::dynamics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Relative rank threshold on the singular values of A: columns of A are O(1) or O(l), so 1e-10
// separates true rank loss (round-off ~1e-16) from badly conditioned but regular configurations.
constexpr double kRankTol = 1e-10;

// Per-thread workspace: a sweep calls manipulability() once per row with the same sizes, so after
// the first call the decompositions reuse their storage and no heap allocation happens.
struct Workspace {
  Eigen::MatrixXd A, rhs, Jn;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd;
};

bool applicable(const model::System& sys) {
  if (sys.payload.type != model::PayloadType::point) return false;
  if (sys.m() < 1 || sys.n() != sys.m()) return false;
  for (int j = 0; j < sys.n(); ++j)
    if (model::cables_on(sys, j) != 1) return false;
  for (const model::Cable& c : sys.cables) {
    if (!(std::isfinite(c.length) && c.length > 0.0 && std::isfinite(c.azimuth) &&
          std::isfinite(c.inclination)))
      return false;
  }
  return true;
}

// m = 3 (the case study, and every sweep row of it): A is square 9x9 and
//   det(J_norm J_norm^T) = det(D)^2 det(R R^T) / det(A)^2,
// with D = diag(1,1,1,l_1,l_1,...), R = [I] (ACTS, a permutation) or [I, -U] (VACTS, for which
// R R^T = I + blockdiag(v_i v_i^T) has determinant prod(1 + |v_i|^2) = 2^m). det A itself has a
// closed form: multiplying the rows of cable i by B_i^{-1}, B_i = [C_i, u_i] (C_i's columns are
// orthogonal to the unit u_i, so the last row of B_i^{-1} is u_i^T), turns them into
// [B_i^{-1}; l_i I_2 | u_i^T; 0], and expanding along the l_i I_2 blocks gives
//   |det A| = prod_i (l_i^2 |det B_i|) |det [u_1 u_2 u_3]|,
// so w_s = 2^(m/2 if VACTS) / (prod_i |det B_i| |det[u_1 u_2 u_3]|): the lengths cancel. This is
// a sweep column (one call per row); the general path (decomposition + SVD) ran at ~20 us per row
// and a 9x9 LU at ~1 us. Rank: A is singular exactly when a factor vanishes; a factor below
// kRankTol (relative to its column norms, which are 1 for u_i and |c_1||c_2| for B_i) counts as
// zero, the same relative threshold as the general path. Tests hold this against the SVD path.
double manipulability_square(const model::System& sys, bool variable_lengths) {
  double det_b = 1.0;
  model::Mat3 U;
  for (int i = 0; i < 3; ++i) {
    const model::Cable& c = sys.cables[static_cast<size_t>(i)];
    Eigen::Matrix<double, 3, 2> C;
    model::Vec3 u;
    model::cable_unit_and_jacobian(c.azimuth, c.inclination, u, C);
    const model::Vec3 n = C.col(0).cross(C.col(1));
    const double bi = std::abs(n.dot(u));
    if (!(bi > kRankTol * C.col(0).norm() * C.col(1).norm())) return 0.0;
    det_b *= bi;
    U.col(i) = u;
  }
  const double det_u = std::abs(U.determinant());
  if (!(det_u > kRankTol)) return 0.0;
  return (variable_lengths ? std::sqrt(8.0) : 1.0) / (det_b * det_u);
}

}  // namespace

double manipulability(const model::System& sys, bool variable_lengths) {
  if (!applicable(sys)) return kNaN;
  if (sys.m() == 3) return manipulability_square(sys, variable_lengths);
  const Eigen::Index m = sys.m();
  const Eigen::Index nt = 3 + 2 * m;                           // task dimension
  const Eigen::Index nq = 3 * m + (variable_lengths ? m : 0);  // joint dimension (n = m)
  thread_local Workspace ws;
  ws.A.setZero(3 * m, nt);
  ws.rhs.setZero(3 * m, nq);
  for (Eigen::Index i = 0; i < m; ++i) {
    const model::Cable& c = sys.cables[static_cast<size_t>(i)];
    const Eigen::Index j = c.quadrotor;
    ws.A.block<3, 3>(3 * i, 0).setIdentity();
    ws.A.block<3, 2>(3 * i, 3 + 2 * i) =
        c.length * model::cable_unit_jacobian(c.azimuth, c.inclination);
    // [I, -U]: the quadrotor j's velocity enters the rows of its (only) cable i.
    ws.rhs.block<3, 3>(3 * i, 3 * j).setIdentity();
    if (variable_lengths)
      ws.rhs.block<3, 1>(3 * i, 3 * m + i) = -model::cable_unit(c.azimuth, c.inclination);
  }
  ws.cod.setThreshold(kRankTol);
  ws.cod.compute(ws.A);
  const Eigen::Index r = std::min(3 * m, nt);
  if (ws.cod.rank() < r) return 0.0;
  ws.Jn.noalias() = ws.cod.solve(ws.rhs);  // A^+ rhs (minimum-norm least squares)
  for (Eigen::Index i = 0; i < m; ++i)
    ws.Jn.middleRows(3 + 2 * i, 2) *= sys.cables[static_cast<size_t>(i)].length;
  ws.svd.compute(ws.Jn);  // singular values only
  const auto& s = ws.svd.singularValues();
  double w = 1.0;
  for (Eigen::Index k = 0; k < r; ++k)
    w *= s[k];
  return w;
}

int control_complexity(const model::System& sys, bool variable_lengths) {
  return 4 * sys.n() + (variable_lengths ? sys.m() : 0);
}

int reconfigurable_variables(const model::System& sys, bool variable_lengths) {
  return (variable_lengths ? 4 : 3) * sys.n() - sys.m();
}

}  // namespace vacts::dynamics
