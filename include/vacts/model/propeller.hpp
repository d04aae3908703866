#pragma once
// Propeller allocation of a quadrotor (the paper's eq:quad; docs/model.md §2), part of the one
// templated geometry core (model/geometry.hpp): the statics, the thrust space, the dynamics and the
// simulator all use it.
//
// [f_z, m_x, m_y, m_z]^T = M f_p with propellers 1..4 at (+r,0), (0,+r), (-r,0), (0,-r) in F_j and
// kappa = k_m / k_f. M is square and invertible for r > 0, kappa > 0, so the inverse is written out
// by hand: it is on the hot path and must also run with Eigen's AutoDiffScalar.

#include <Eigen/Core>

namespace vacts::model {

/// The allocation matrix M of eq:quad. r: arm length (m); kappa = k_m/k_f (m). Rows: f_z (N),
/// m_x, m_y, m_z (N m) in F_j; columns: propeller forces f_p,1..4 (N).
template <class S>
Eigen::Matrix<S, 4, 4> allocation_matrix(const S& r, const S& kappa) {
  Eigen::Matrix<S, 4, 4> M;
  const S z(0), one(1);
  M << one, one, one, one,  //
      z, r, z, -r,          //
      -r, z, r, z,          //
      -kappa, kappa, -kappa, kappa;
  return M;
}

/// The inverse M^{-1} of eq:quad in closed form (r > 0, kappa > 0; r in m, kappa in m): rows are
/// the propeller forces, columns f_z (N), m_x, m_y, m_z (N m). The same solution as
/// `propeller_forces` written as a matrix: f_1 = f_z/4 - m_y/(2r) - m_z/(4 kappa), ...
template <class S>
Eigen::Matrix<S, 4, 4> allocation_inverse(const S& r, const S& kappa) {
  Eigen::Matrix<S, 4, 4> Mi;
  const S q(0.25), z(0), h = S(1) / (S(2) * r), y = S(1) / (S(4) * kappa);
  Mi << q, z, -h, -y,  //
      q, h, z, y,      //
      q, z, h, -y,     //
      q, -h, z, y;
  return Mi;
}

/// Moment part b(m_b) = M^{-1} [0; m_b] of the propeller forces (N), for a moment demand m_b in F_j
/// (N m). Solving eq:quad by hand: f1+f3 = -m_z/(2 kappa) (+ f_z/2), f2+f4 = m_z/(2 kappa) (+
/// f_z/2), f2-f4 = m_x/r, f3-f1 = m_y/r.
template <class S>
Eigen::Matrix<S, 4, 1> moment_offsets(const Eigen::Matrix<S, 3, 1>& mb, const S& r,
                                      const S& kappa) {
  const S yaw = mb.z() / (S(4) * kappa);
  const S roll = mb.x() / (S(2) * r);
  const S pitch = mb.y() / (S(2) * r);
  Eigen::Matrix<S, 4, 1> b;
  b << -yaw - pitch, yaw + roll, -yaw + pitch, yaw - roll;
  return b;
}

/// Closed-form M^{-1} [f_z; m_b] = (f_z/4) 1 + b(m_b): propeller forces (N) producing the total
/// thrust f_z (N) along z_j and the moment m_b (N m, F_j).
template <class S>
Eigen::Matrix<S, 4, 1> propeller_forces(const S& fz, const Eigen::Matrix<S, 3, 1>& mb, const S& r,
                                        const S& kappa) {
  Eigen::Matrix<S, 4, 1> f = moment_offsets(mb, r, kappa);
  const S q = fz / S(4);
  for (int k = 0; k < 4; ++k)
    f[k] += q;
  return f;
}

}  // namespace vacts::model
