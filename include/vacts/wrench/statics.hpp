#pragma once
// Quasi-static equilibrium of one quadrotor (the paper's eq:quadforce and eq:quadmoment with zero
// rates; docs/model.md §3-§4), written once as a template on the scalar type S so that it runs
// both as the hot double path and with Eigen's AutoDiffScalar (exact derivatives of the constraint
// functions with respect to tensions and design parameters, for the optimiser).
//
// Everything the evaluation needs is copied from the System into a QuadStaticsModelT<S> once per
// configuration (fixed-size members, no allocation); `quad_statics` then maps the tensions of the
// quadrotor's s_j cables to thrust, attitude, propeller moment demand, propeller forces and winch
// torques.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>

#include "vacts/model/system.hpp"
#include "vacts/wrench/propeller.hpp"

namespace vacts::wrench {

/// How the cable leaves the quadrotor: ACTS attachment point, tangent drum exit, or guide hole.
enum class ExitKind : std::uint8_t { attach, tangent, fixed };

template <class S>
using Vec3T = Eigen::Matrix<S, 3, 1>;
template <class S>
using Vec4T = Eigen::Matrix<S, 4, 1>;
template <class S>
using Mat3T = Eigen::Matrix<S, 3, 3>;

/// One cable as seen by its quadrotor.
template <class S>
struct CableStaticsT {
  Vec3T<S> v = Vec3T<S>::UnitZ();      ///< world direction R_p u_i, payload -> quadrotor (unit)
  Mat3T<S> Rw = Mat3T<S>::Identity();  ///< winch frame F_w in F_j (tangent exit)
  Vec3T<S> xw = Vec3T<S>::Zero();      ///< winch origin x_w in F_j (m) (tangent exit)
  Vec3T<S> point = Vec3T<S>::Zero();   ///< x_I in F_j (m): guide hole (fixed) or ACTS attachment
  S tension_min = S(0);                ///< lower tension bound (N)
  S tension_cap = S(model::kInf);      ///< cable rating (N), +inf when none
};

/// Everything `quad_statics` needs about quadrotor j (SI units).
template <class S>
struct QuadStaticsModelT {
  int s = 1;  ///< number of cables s_j (1 or 2)
  ExitKind exit = ExitKind::attach;
  S mass = S(0);                     ///< m_j = m_q + s_j m_w (kg)
  S g0 = S(9.81);                    ///< gravity (m/s^2)
  Vec3T<S> xG = Vec3T<S>::Zero();    ///< COM x_G in F_j (m)
  S r = S(0);                        ///< arm length (m)
  S kappa = S(0);                    ///< k_m / k_f (m)
  S f_min = S(0), f_max = S(0);      ///< propeller bounds (N)
  S cos_yaw = S(1), sin_yaw = S(0);  ///< heading psi_j
  S drum_radius = S(0);              ///< r_d (m)
  S axial_offset = S(0);             ///< a (m)
  S side = S(1);                     ///< +1 or -1 (tangent exit)
  S tau_max = S(0);                  ///< winch stall torque (N m); unused for ACTS
  std::array<CableStaticsT<S>, 2> cable{};
};

/// The equilibrium at given tensions (world frame F_0 unless stated).
template <class S>
struct QuadStaticsStateT {
  bool attitude_ok = false;           ///< false when |f| ~ 0 or f is horizontal along the heading
  Vec3T<S> f = Vec3T<S>::Zero();      ///< thrust vector f_j (N)
  S fz = S(0);                        ///< |f_j| (N)
  Mat3T<S> R = Mat3T<S>::Identity();  ///< attitude R_j (Lee et al. 2010)
  Vec3T<S> mb = Vec3T<S>::Zero();     ///< moment the propellers must give, in F_j (N m)
  Vec4T<S> fp = Vec4T<S>::Zero();     ///< propeller forces M^{-1}[f_z; m_b] (N)
  std::array<S, 2> tau{S(0), S(0)};   ///< winch torques (N m)
  std::array<Vec3T<S>, 2> xI{Vec3T<S>::Zero(), Vec3T<S>::Zero()};  ///< coincident points in F_j (m)
};

using QuadStaticsModel = QuadStaticsModelT<double>;
using QuadStaticsState = QuadStaticsStateT<double>;

/// Attitude R = [b1 b2 b3] from a thrust vector f (N, F_0) and heading (cos psi, sin psi), as
/// model::attitude_from_thrust but templated. Returns false when |f| or |b3 x b1d| <= 1e-12.
template <class S>
bool attitude_from_thrust_t(const Vec3T<S>& f, const S& cos_yaw, const S& sin_yaw, Mat3T<S>& R) {
  using std::sqrt;
  const S n2 = f.squaredNorm();
  if (!(n2 > S(1e-24))) return false;
  const Vec3T<S> b3 = f / sqrt(n2);
  const Vec3T<S> b1d(cos_yaw, sin_yaw, S(0));
  const Vec3T<S> c = b3.cross(b1d);
  const S c2 = c.squaredNorm();
  if (!(c2 > S(1e-24))) return false;
  const Vec3T<S> b2 = c / sqrt(c2);
  R.col(0) = b2.cross(b3);
  R.col(1) = b2;
  R.col(2) = b3;
  return true;
}

/// Equilibrium of quadrotor j at tensions t[0..s-1] (N) of its cables (docs/model.md §4):
/// f = sum t_k v_k + m_j g0 e3, f_z = |f|, R_j = attitude(f, psi_j),
/// m_b = m_j g0 (x_G x R_j^T e3) + sum t_k (x_I,k x R_j^T v_k), f_p = M^{-1}[f_z; m_b].
/// Tangent exit (docs/model.md §3): d = -(R_w^T R_j^T v), d_perp = d - (d.x)x; if |d_perp| > 1e-9,
/// x_I^w = a x + side r_d (x cross d_perp/|d_perp|) and tau = t r_d |d_perp|; else x_I^w = a x,
/// tau = 0. Fixed exit: x_I given, tau = t r_d. ACTS: x_I = attach, tau = 0.
template <class S>
void quad_statics(const QuadStaticsModelT<S>& q, const S* t, QuadStaticsStateT<S>& st) {
  using std::sqrt;
  Vec3T<S> f(S(0), S(0), q.mass * q.g0);
  for (int k = 0; k < q.s; ++k)
    f += t[k] * q.cable[static_cast<size_t>(k)].v;
  st.f = f;
  st.fz = sqrt(f.squaredNorm());
  st.attitude_ok = attitude_from_thrust_t(f, q.cos_yaw, q.sin_yaw, st.R);
  if (!st.attitude_ok) {
    // No attitude exists (zero or heading-aligned horizontal thrust): report a level frame and
    // zero forces; the caller treats the point as infeasible.
    st.R.setIdentity();
    st.mb.setZero();
    st.fp.setZero();
    st.tau = {S(0), S(0)};
    return;
  }
  const Vec3T<S> e3b = st.R.row(2).transpose();  // R_j^T e3
  Vec3T<S> mb = (q.mass * q.g0) * q.xG.cross(e3b);
  for (int k = 0; k < q.s; ++k) {
    const CableStaticsT<S>& c = q.cable[static_cast<size_t>(k)];
    const Vec3T<S> vb = st.R.transpose() * c.v;  // cable direction in F_j
    Vec3T<S> xI = c.point;
    S tau(0);
    switch (q.exit) {
      case ExitKind::attach:
        break;
      case ExitKind::fixed:
        tau = t[k] * q.drum_radius;
        break;
      case ExitKind::tangent: {
        const Vec3T<S> d = -(c.Rw.transpose() * vb);  // towards the payload, in F_w
        const S dp2 = d.y() * d.y() + d.z() * d.z();  // |d_perp|^2, d_perp = (0, d_y, d_z)
        Vec3T<S> xIw(q.axial_offset, S(0), S(0));
        if (dp2 > S(1e-18)) {
          const S dp = sqrt(dp2);
          // x cross e with e = (0, d_y, d_z)/|d_perp| is (0, -e_z, e_y).
          const S k_side = q.side * q.drum_radius / dp;
          xIw.y() = -k_side * d.z();
          xIw.z() = k_side * d.y();
          tau = t[k] * q.drum_radius * dp;
        }
        xI = c.xw + c.Rw * xIw;
        break;
      }
    }
    st.xI[static_cast<size_t>(k)] = xI;
    st.tau[static_cast<size_t>(k)] = tau;
    mb += t[k] * xI.cross(vb);
  }
  st.mb = mb;
  st.fp = propeller_forces(st.fz, mb, q.r, q.kappa);
}

/// Number of constraint functions of `constraint_slacks`: 8 propeller bounds + s winch torques
/// (VACTS only).
template <class S>
int constraint_count(const QuadStaticsModelT<S>& q) {
  return 8 + (q.exit == ExitKind::attach ? 0 : q.s);
}

/// Normalised slacks (>= 0 feasible) of the constraints at a state, written to out[0..count):
/// out[k] = (f_p,k - f_min)/f_max, out[4+k] = (f_max - f_p,k)/f_max (k = 0..3), then
/// out[8+i] = (tau_max - tau_i)/tau_max for the winches. Normalising by f_max and tau_max makes the
/// slacks dimensionless so their minimum is a meaningful feasibility measure. When no attitude
/// exists every slack is -1.
template <class S>
int constraint_slacks(const QuadStaticsModelT<S>& q, const QuadStaticsStateT<S>& st, S* out) {
  const int n = constraint_count(q);
  if (!st.attitude_ok) {
    for (int i = 0; i < n; ++i)
      out[i] = S(-1);
    return n;
  }
  const S inv_f = S(1) / q.f_max;
  for (int k = 0; k < 4; ++k) {
    out[k] = (st.fp[k] - q.f_min) * inv_f;
    out[4 + k] = (q.f_max - st.fp[k]) * inv_f;
  }
  if (q.exit != ExitKind::attach) {
    const S inv_t = S(1) / q.tau_max;
    for (int i = 0; i < q.s; ++i)
      out[8 + i] = (q.tau_max - st.tau[static_cast<size_t>(i)]) * inv_t;
  }
  return n;
}

/// Index of a constraint of `constraint_slacks` -> what kind of limit it is.
inline bool is_winch_constraint(int index) {
  return index >= 8;
}

/// Builds the statics model of quadrotor j of `sys` whose cables are cable_idx[0..s) (s = 1 or 2).
/// Returns false (model unusable) when a parameter is non-finite or out of range: r, kappa, f_max,
/// mass, g0 > 0, f_min >= 0 (<= f_max), and with a winch r_d >= 0, tau_max > 0.
bool build_statics_model(const model::System& sys, int j, const int* cable_idx, int s,
                         QuadStaticsModel& out);

/// Converts a double model to another scalar type (e.g. AutoDiffScalar): values copied,
/// derivatives zero; the caller then seeds the derivatives of the parameters of interest.
template <class T>
QuadStaticsModelT<T> cast_model(const QuadStaticsModel& q) {
  QuadStaticsModelT<T> o;
  o.s = q.s;
  o.exit = q.exit;
  o.mass = T(q.mass);
  o.g0 = T(q.g0);
  o.xG = q.xG.cast<T>();
  o.r = T(q.r);
  o.kappa = T(q.kappa);
  o.f_min = T(q.f_min);
  o.f_max = T(q.f_max);
  o.cos_yaw = T(q.cos_yaw);
  o.sin_yaw = T(q.sin_yaw);
  o.drum_radius = T(q.drum_radius);
  o.axial_offset = T(q.axial_offset);
  o.side = T(q.side);
  o.tau_max = T(q.tau_max);
  for (size_t k = 0; k < 2; ++k) {
    o.cable[k].v = q.cable[k].v.cast<T>();
    o.cable[k].Rw = q.cable[k].Rw.cast<T>();
    o.cable[k].xw = q.cable[k].xw.cast<T>();
    o.cable[k].point = q.cable[k].point.cast<T>();
    o.cable[k].tension_min = T(q.cable[k].tension_min);
    o.cable[k].tension_cap = T(q.cable[k].tension_cap);
  }
  return o;
}

}  // namespace vacts::wrench
