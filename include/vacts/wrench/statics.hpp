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
#include <type_traits>

#include "vacts/model/geometry.hpp"
#include "vacts/model/propeller.hpp"
#include "vacts/model/system.hpp"

namespace vacts::wrench {

/// How the cable leaves the quadrotor: ACTS attachment point, tangent drum exit, or guide hole.
enum class ExitKind : std::uint8_t { attach, tangent, fixed };

using model::Mat3T;
using model::Vec3T;
using model::Vec4T;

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

using model::attitude_from_thrust_t;

// quad_statics in its three steps (each waits on the one before), so that quad_statics_each can
// take every quadrotor through one step before the next: the thrust f and |f|; the attitude (or,
// where none exists, a level frame and zero forces); the moments, propeller forces and winch
// torques at that attitude.
// `cables`: q.s when 0, else that count known to the compiler (quad_statics_each: 1).
template <class S, int cables = 0>
[[gnu::always_inline]] inline void statics_thrust_t(const QuadStaticsModelT<S>& q, const S* t,
                                                    QuadStaticsStateT<S>& st) {
  using std::sqrt;
  const int s = cables > 0 ? cables : q.s;
  Vec3T<S> f(S(0), S(0), q.mass * q.g0);
  for (int k = 0; k < s; ++k)
    f += t[k] * q.cable[static_cast<size_t>(k)].v;
  st.f = f;
  st.fz = sqrt(f.squaredNorm());
}
template <class S>
[[gnu::always_inline]] inline bool statics_attitude_t(const QuadStaticsModelT<S>& q,
                                                      QuadStaticsStateT<S>& st) {
  st.attitude_ok = attitude_from_thrust_t(st.f, q.cos_yaw, q.sin_yaw, st.R);
  if (!st.attitude_ok) {
    // No attitude exists (zero or heading-aligned horizontal thrust): report a level frame and
    // zero forces; the caller treats the point as infeasible.
    st.R.setIdentity();
    st.mb.setZero();
    st.fp.setZero();
    st.tau = {S(0), S(0)};
  }
  return st.attitude_ok;
}
template <class S, int cables = 0>
[[gnu::always_inline]] inline void statics_moments_t(const QuadStaticsModelT<S>& q, const S* t,
                                                     QuadStaticsStateT<S>& st) {
  const Vec3T<S> e3b = st.R.row(2).transpose();  // R_j^T e3
  Vec3T<S> mb = (q.mass * q.g0) * q.xG.cross(e3b);
  const int s = cables > 0 ? cables : q.s;
  for (int k = 0; k < s; ++k) {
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
        S dp;  // |d_perp|, 0 when the cable runs along the drum axis (docs/model.md §3)
        xI = model::tangent_exit_point(c.Rw, c.xw, vb, q.axial_offset, q.drum_radius, q.side, dp);
        if (dp > S(0)) tau = t[k] * q.drum_radius * dp;
        break;
      }
    }
    st.xI[static_cast<size_t>(k)] = xI;
    st.tau[static_cast<size_t>(k)] = tau;
    mb += t[k] * xI.cross(vb);
  }
  st.mb = mb;
  st.fp = model::propeller_forces(st.fz, mb, q.r, q.kappa);
}

/// Equilibrium of quadrotor j at tensions t[0..s-1] (N) of its cables (docs/model.md §4):
/// f = sum t_k v_k + m_j g0 e3, f_z = |f|, R_j = attitude(f, psi_j),
/// m_b = m_j g0 (x_G x R_j^T e3) + sum t_k (x_I,k x R_j^T v_k), f_p = M^{-1}[f_z; m_b].
/// Tangent exit (docs/model.md §3): d = -(R_w^T R_j^T v), d_perp = d - (d.x)x; if |d_perp| > 1e-9,
/// x_I^w = a x + side r_d (x cross d_perp/|d_perp|) and tau = t r_d |d_perp|; else x_I^w = a x,
/// tau = 0. Fixed exit: x_I given, tau = t r_d. ACTS: x_I = attach, tau = 0.
template <class S>
void quad_statics(const QuadStaticsModelT<S>& q, const S* t, QuadStaticsStateT<S>& st) {
  statics_thrust_t(q, t, st);
  if (statics_attitude_t(q, st)) statics_moments_t(q, t, st);
}

/// quad_statics of n quadrotors with one cable each (q[j]->s == 1) at tensions t[j] (N) into
/// st[j]: bitwise what quad_statics gives each, by its three steps, each done for every quadrotor
/// before the next, so that the chains of square roots and divisions of different quadrotors
/// overlap instead of each waiting on itself (a sweep row's report at t_max, one quadrotor after
/// the other, was 12 % of its time).
inline void quad_statics_each(const QuadStaticsModel* const* q, const double* t,
                              QuadStaticsState* st, int n) {
  for (int j = 0; j < n; ++j)
    statics_thrust_t<double, 1>(*q[j], t + j, st[j]);
  for (int j = 0; j < n; ++j)
    statics_attitude_t(*q[j], st[j]);
  for (int j = 0; j < n; ++j)
    if (st[j].attitude_ok) statics_moments_t<double, 1>(*q[j], t + j, st[j]);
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

// ---- the statics model from flat parameters (for derivatives) ---------------------------------
// Every continuous System parameter the statics of one cable and its quadrotor reads, in one flat
// array indexed by `StaticsParam` (SI units, angles in rad, vectors in F_j or F_w). Study setters
// are affine in the file values, so the derivative of these parameters with respect to design
// variables is a constant matrix: the optimiser seeds AutoDiff directions with it and
// `statics_model_t` carries them into the derived quantities (cable direction, R_w, x_G, kappa).
// `build_statics_model` (double) is the same function after its input checks: one code path.

/// Indices into StaticsParams.
enum StaticsParam : int {
  kAzimuth,             ///< phi_i (rad), in F_p
  kInclination,         ///< theta_i (rad)
  kLength,              ///< l_i (m) (not read by the statics; eq:GM of the optimiser)
  kTensionMin,          ///< lower tension bound (N)
  kTensionCap,          ///< optional tension cap (N), may be +inf
  kMassQ,               ///< m_q (kg)
  kMassW,               ///< m_w (kg), 0 for an ACTS
  kComQ,                ///< x_Q (3, m, F_j)
  kComW = kComQ + 3,    ///< x_A (3, m, F_w)
  kArm = kComW + 3,     ///< r (m)
  kKf,                  ///< k_f
  kKm,                  ///< k_m
  kThrustMin,           ///< f_min (N)
  kThrustMax,           ///< f_max (N)
  kYaw,                 ///< psi_j (rad)
  kOffset,              ///< x_w (3, m, F_j)
  kRotZ = kOffset + 3,  ///< winch mount rotations (rad)
  kRotY,
  kRotX,
  kDrumRadius,             ///< r_d (m)
  kAxialOffset,            ///< a (m)
  kTorqueMax,              ///< tau_max (N m)
  kPoint,                  ///< fixed exit x_I (3, m, F_j)
  kAttach = kPoint + 3,    ///< ACTS attachment x_I (3, m, F_j)
  kGravity = kAttach + 3,  ///< g0 (m/s^2)
  kStaticsParamCount
};

template <class S>
using StaticsParams = std::array<S, kStaticsParamCount>;

/// The discrete, non-differentiable data of a quadrotor's statics.
struct StaticsShape {
  bool has_winch = false;
  bool fixed_exit = false;
  int side = 1;
};

/// Flattens cable `i` of `sys` and quadrotor `j` (the one it ends on) into `p` (no checks:
/// build_statics_model checks).
/// Parameters the statics does not read for this shape are zeroed, so that a design variable
/// acting only on them is seen to have no effect.
void extract_statics_params(const model::System& sys, int j, int i, StaticsParams<double>& p,
                            StaticsShape& shape);

/// The 3-vector stored at p[at], p[at + 1], p[at + 2].
template <class S>
Vec3T<S> param3(const StaticsParams<S>& p, int at) {
  return Vec3T<S>(p[at], p[at + 1], p[at + 2]);
}

/// The parameters of the cable itself in p (its direction and tension bounds; kLength is not read):
/// every other one concerns its quadrotor or its winch mount. They come first in StaticsParams,
/// so the rest is the range [kCableParamEnd, kStaticsParamCount).
inline constexpr int kCableParamEnd = kTensionCap + 1;
static_assert(kAzimuth == 0 && kInclination < kCableParamEnd && kLength < kCableParamEnd &&
              kTensionMin < kCableParamEnd);

/// The cable's part of its statics model from its parameters pk: direction v = R_p u(phi, theta)
/// in F_0 (docs/model.md §1) and tension bounds (N); Rp: payload orientation R_p (F_p in F_0).
template <class S>
void cable_statics_t(const StaticsParams<S>& pk, const model::Mat3& Rp, CableStaticsT<S>& c) {
  if constexpr (std::is_same_v<S, double>) {
    c.v = Rp * model::cable_unit_t(pk[kAzimuth], pk[kInclination]);
  } else {
    c.v = Rp.cast<S>() * model::cable_unit_t(pk[kAzimuth], pk[kInclination]);
  }
  c.tension_min = pk[kTensionMin];
  c.tension_cap = pk[kTensionCap];
}

/// The statics model of a quadrotor with s = 1 or 2 cables from their parameters p[0..s) (the
/// quadrotor's own parameters are read from p[0]); Rp: payload orientation R_p (F_p in F_0).
/// v_k = R_p u(phi_k, theta_k) (docs/model.md §1), R_w = RotZ RotY RotX of each mount (§3),
/// m_j and x_G by model::quadrotor_com_t (§2), kappa = k_m / k_f.
template <class S>
void statics_model_t(const StaticsParams<S>* p, int s, const StaticsShape& shape,
                     const model::Mat3& Rp, QuadStaticsModelT<S>& q) {
  const StaticsParams<S>& b = p[0];
  q.s = s;
  q.g0 = b[kGravity];
  q.r = b[kArm];
  q.kappa = b[kKm] / b[kKf];
  q.f_min = b[kThrustMin];
  q.f_max = b[kThrustMax];
  model::sin_cos_t(b[kYaw], q.sin_yaw, q.cos_yaw);
  std::array<Vec3T<S>, 2> xw;
  std::array<Mat3T<S>, 2> Rw;
  for (int k = 0; k < s; ++k) {
    CableStaticsT<S>& c = q.cable[static_cast<size_t>(k)];
    const StaticsParams<S>& pk = p[k];
    cable_statics_t(pk, Rp, c);
    if (shape.has_winch) {
      Rw[static_cast<size_t>(k)] = model::mount_rotation_t(pk[kRotZ], pk[kRotY], pk[kRotX]);
      xw[static_cast<size_t>(k)] = param3(pk, kOffset);
      c.Rw = Rw[static_cast<size_t>(k)];
      c.xw = xw[static_cast<size_t>(k)];
      c.point = param3(pk, kPoint);
    } else {
      c.Rw.setIdentity();
      c.xw.setZero();
      c.point = param3(pk, kAttach);
    }
  }
  if (!shape.has_winch) {  // ACTS: the cable ends at the attachment point, no winch
    q.exit = ExitKind::attach;
    q.mass = b[kMassQ];
    q.xG = param3(b, kComQ);
    q.drum_radius = S(0);
    q.axial_offset = S(0);
    q.side = S(1);
    q.tau_max = S(0);
    return;
  }
  q.exit = shape.fixed_exit ? ExitKind::fixed : ExitKind::tangent;
  q.drum_radius = b[kDrumRadius];
  q.axial_offset = b[kAxialOffset];
  q.side = S(static_cast<double>(shape.side));
  q.tau_max = b[kTorqueMax];
  q.xG = model::quadrotor_com_t(b[kMassQ], param3(b, kComQ), b[kMassW], param3(b, kComW), xw.data(),
                                Rw.data(), s, q.mass);
}

/// Builds the statics model of quadrotor j of `sys` whose cables are cable_idx[0..s) (s = 1 or 2).
/// Returns false (model unusable) when a parameter is non-finite or out of range: r, kappa, f_max,
/// mass, g0 > 0, f_min >= 0 (<= f_max), and with a winch r_d >= 0, tau_max > 0.
bool build_statics_model(const model::System& sys, int j, const int* cable_idx, int s,
                         QuadStaticsModel& out);

/// The parameters build_statics_model last built a model from, with this memo. A sweep's next row
/// usually changes a cable's direction alone (its inclination, the fastest axis): when every
/// parameter but the cables' own (p[k][kCableParamEnd..)) and the shape are bitwise those of the
/// last build, the model's quadrotor part (yaw's sine and cosine, R_w, m_j, x_G, kappa) is left as
/// it is instead of derived again (its sines and cosines), and only cable_statics_t runs: the same
/// doubles in, the same model out.
struct StaticsModelMemo {
  std::array<StaticsParams<double>, 2> p{};
  StaticsShape shape;
  int s = 0;  ///< 0: nothing built yet (the next build derives everything)
};

/// build_statics_model with a memo of the last build (see StaticsModelMemo), the same result.
/// `out` must be the model the last call with `memo` built (or left, returning false), unchanged
/// since: the Workspace of an analysis keeps the pair.
bool build_statics_model(const model::System& sys, int j, const int* cable_idx, int s,
                         QuadStaticsModel& out, StaticsModelMemo& memo);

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
