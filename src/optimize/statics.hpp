#pragma once
// Private to the optimize area: the quasi-static equilibrium of one quadrotor carrying one cable
// (model.md sections 2-4; the paper's eq:quadforce, eq:quadmoment at zero rates, eq:quad,
// eq:propellerspace), templated on the scalar so that Eigen's AutoDiffScalar gives the exact
// partial derivatives that the implicit differentiation of the tension bounds needs.
//
// Every continuous parameter the statics reads sits in one flat array (`LegParams`), indexed by
// `LP`, so that the derivative of the parameters with respect to the design variables (a constant
// matrix: study setters are affine in the file values) seeds the AutoDiff directions directly.

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "vacts/model/frames.hpp"
#include "vacts/model/system.hpp"

namespace vacts::optimize::detail {

/// Indices of the continuous parameters of one leg (cable i and its quadrotor j), SI units,
/// angles in radians, vectors in F_j (quadrotor body) or F_w (winch frame) as in model.md.
enum LP : int {
  kAzimuth,             ///< phi_i (rad), in F_p
  kInclination,         ///< theta_i (rad)
  kLength,              ///< l_i (m)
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
  kLegCount
};

/// Payload-level parameters: what the required wrench depends on (model.md section 5).
enum PP : int {
  kPayloadMass,                ///< m_p (kg)
  kPGravity,                   ///< g0 (m/s^2)
  kForceExt,                   ///< f_e (3, N, F_0)
  kDistForce = kForceExt + 3,  ///< disturbance half-widths (3, N)
  kPayloadCount = kDistForce + 3
};

/// Discrete, non-differentiable data of one leg.
struct LegShape {
  bool has_winch = false;
  bool fixed_exit = false;
  int side = 1;
};

template <class T>
using LegParams = std::array<T, kLegCount>;

/// Flattens cable `i` of `sys` and its quadrotor into the parameter array (doubles).
void extract_leg(const model::System& sys, int i, LegParams<double>& p, LegShape& shape);
/// Flattens the payload-level parameters.
void extract_payload(const model::System& sys, std::array<double, kPayloadCount>& q);

template <class T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using M3 = Eigen::Matrix<T, 3, 3>;

template <class T>
M3<T> rotz(const T& a) {
  using std::cos;
  using std::sin;
  M3<T> R;
  R << cos(a), -sin(a), T(0.0), sin(a), cos(a), T(0.0), T(0.0), T(0.0), T(1.0);
  return R;
}
template <class T>
M3<T> roty(const T& a) {
  using std::cos;
  using std::sin;
  M3<T> R;
  R << cos(a), T(0.0), sin(a), T(0.0), T(1.0), T(0.0), -sin(a), T(0.0), cos(a);
  return R;
}
template <class T>
M3<T> rotx(const T& a) {
  using std::cos;
  using std::sin;
  M3<T> R;
  R << T(1.0), T(0.0), T(0.0), T(0.0), cos(a), -sin(a), T(0.0), sin(a), cos(a);
  return R;
}

template <class T>
T norm3(const V3<T>& v) {
  using std::sqrt;
  return sqrt(v.dot(v));
}

/// World direction v_i = R_p u_i of the cable (unit, from payload towards quadrotor).
template <class T>
V3<T> cable_direction(const LegParams<T>& p, const model::Mat3& Rp) {
  using std::cos;
  using std::sin;
  const T st = sin(p[kInclination]);
  V3<T> u(cos(p[kAzimuth]) * st, sin(p[kAzimuth]) * st, cos(p[kInclination]));
  return Rp.cast<T>() * u;
}

/// Everything the statics of one leg gives at tension t (N).
template <class T>
struct LegState {
  bool ok = false;       ///< false: no attitude exists (|f| ~ 0 or f parallel to b1d)
  V3<T> thrust;          ///< f_j (N, F_0)
  M3<T> R;               ///< R_j
  V3<T> x_I;             ///< coincident point in F_j (m)
  std::array<T, 4> f_p;  ///< propeller forces (N)
  T tau;                 ///< winch torque demand (N m); 0 for an ACTS
  T fz_hi;               ///< max f_z for this moment demand (N): the thrust space H (eq:optimf)
};

/// Lee et al. attitude from a thrust vector (model.md section 1). Returns false when undefined.
template <class T>
bool attitude(const V3<T>& f, const T& yaw, M3<T>& R) {
  using std::cos;
  using std::sin;
  const T nf = norm3(f);
  if (!(nf > 1e-12)) return false;
  const V3<T> b3 = f / nf;
  const V3<T> b1d(cos(yaw), sin(yaw), T(0.0));
  V3<T> b2 = b3.cross(b1d);
  const T n2 = norm3(b2);
  if (!(n2 > 1e-12)) return false;
  b2 /= n2;
  const V3<T> b1 = b2.cross(b3);
  R.col(0) = b1;
  R.col(1) = b2;
  R.col(2) = b3;
  return true;
}

/// Quasi-static equilibrium of one leg at tension t (model.md section 4):
/// f_j = t v + m_j g0 e3, R_j = attitude(f_j), x_I from the exit model (section 3),
/// m_b = m_j g0 (x_G x R_j^T e3) + t (x_I x R_j^T v), f_p = M^{-1} [|f_j|; m_b] (eq:quad inverted).
template <class T>
LegState<T> leg_state(const LegParams<T>& p, const LegShape& shape, const V3<T>& v, const T& t) {
  LegState<T> s;
  const T mj = p[kMassQ] + (shape.has_winch ? p[kMassW] : T(0.0));
  const T g0 = p[kGravity];
  const V3<T> e3(T(0.0), T(0.0), T(1.0));
  s.thrust = t * v + mj * g0 * e3;
  if (!attitude(s.thrust, p[kYaw], s.R)) return s;
  const T fz = norm3(s.thrust);
  const V3<T> vb = s.R.transpose() * v;    // cable direction in F_j
  const V3<T> e3b = s.R.transpose() * e3;  // world up in F_j
  const V3<T> xQ(p[kComQ], p[kComQ + 1], p[kComQ + 2]);
  V3<T> xG = xQ;
  s.tau = T(0.0);
  if (shape.has_winch) {
    const M3<T> Rw = rotz(p[kRotZ]) * roty(p[kRotY]) * rotx(p[kRotX]);
    const V3<T> xw(p[kOffset], p[kOffset + 1], p[kOffset + 2]);
    const V3<T> xA(p[kComW], p[kComW + 1], p[kComW + 2]);
    xG = (p[kMassQ] * xQ + p[kMassW] * (xw + Rw * xA)) / mj;
    if (shape.fixed_exit) {
      s.x_I = V3<T>(p[kPoint], p[kPoint + 1], p[kPoint + 2]);
      s.tau = t * p[kDrumRadius];
    } else {
      // Tangent exit: d points from I towards the payload, in F_w; its part normal to the drum
      // axis x_w sets where the cable leaves the drum and the torque arm (model.md section 3).
      const V3<T> d = -(Rw.transpose() * vb);
      V3<T> dperp = d;
      dperp[0] = T(0.0);
      const T nperp = norm3(dperp);
      V3<T> xIw(p[kAxialOffset], T(0.0), T(0.0));
      if (nperp > 1e-9) {
        const V3<T> e = dperp / nperp;
        const V3<T> xe(T(0.0), -e[2], e[1]);  // x cross e with x = [1,0,0]
        xIw += T(static_cast<double>(shape.side)) * p[kDrumRadius] * xe;
        s.tau = t * p[kDrumRadius] * nperp;
      }
      s.x_I = xw + Rw * xIw;
    }
  } else {
    s.x_I = V3<T>(p[kAttach], p[kAttach + 1], p[kAttach + 2]);
  }
  const V3<T> mb = mj * g0 * xG.cross(e3b) + t * s.x_I.cross(vb);
  // M^{-1} in closed form (propellers at (+r,0), (0,+r), (-r,0), (0,-r); kappa = k_m/k_f):
  const T kappa = p[kKm] / p[kKf];
  const T r = p[kArm];
  const T a = -mb[2] / kappa / 4.0, b = mb[2] / kappa / 4.0;
  const T hy = mb[1] / (2.0 * r), hx = mb[0] / (2.0 * r);
  // f_p = fz/4 + delta_k, with delta_k the moment part only:
  const std::array<T, 4> delta = {a - hy, b + hx, a + hy, b - hx};
  T hi = T(0.0);
  for (int k = 0; k < 4; ++k) {
    s.f_p[k] = fz / 4.0 + delta[k];
    const T cap = 4.0 * (p[kThrustMax] - delta[k]);  // f_p,k <= f_max  <=>  fz <= cap
    if (k == 0 || cap < hi) hi = cap;
  }
  s.fz_hi = hi;
  s.ok = true;
  return s;
}

/// Number of inequality functions c_k(t) <= 0 that bound a leg's tension interval.
inline constexpr int kLegConstraints = 10;

/// What each constraint index means (model.md section 9 `limit_<i>`): 0-3 propeller at f_max,
/// 4-7 propeller at f_min, 8 winch torque, 9 tension cap.
enum class LegLimit : int { propeller_max, propeller_min, winch_torque, cap };
inline LegLimit leg_limit_kind(int k) {
  if (k < 4) return LegLimit::propeller_max;
  if (k < 8) return LegLimit::propeller_min;
  return k == 8 ? LegLimit::winch_torque : LegLimit::cap;
}

/// Constraint k of the leg at tension t (<= 0 when satisfied), in N for forces and N for the winch
/// (torque divided by the drum radius, so that all ten share one unit and one tolerance).
template <class T>
T leg_constraint(const LegParams<T>& p, const LegShape& shape, const LegState<T>& s, const T& t,
                 int k) {
  if (k < 4) return s.f_p[k] - p[kThrustMax];
  if (k < 8) return p[kThrustMin] - s.f_p[k - 4];
  if (k == 8) {
    if (!shape.has_winch) return T(-1.0);  // never active
    return (s.tau - p[kTorqueMax]) / p[kDrumRadius];
  }
  if (!(p[kTensionCap] < model::kInf)) return T(-1.0);
  return t - p[kTensionCap];
}

}  // namespace vacts::optimize::detail
