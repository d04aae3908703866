#pragma once
// Dynamic models (paper section 2.C): payload (eqn:platform_translation_dynamics,
// eqn:platform_rotation_dynamics, eq:DM1, eq:W, eq:c), winches (eq:lengthrate and the drum
// equation), quadrotors (eq:quadforce, eq:quadmoment, eq:DM3, eq:d) and the inverse dynamic model
// eq:IDM, f = D_q xddot_t + G_q. Vector layouts are those of kinematics.hpp.
//
// Sign note: eq:quadforce gives f_j = m_j xddot_j + sum t_k v_k - m_j g, so the gravity term of
// eq:DM3 is d_j = -m_j g = m_j g0 e3 (the paper's eq:d prints "m_j g"; we use the sign that
// satisfies eq:quadforce, and test it against the forward dynamics).

#include <Eigen/Core>
#include <Eigen/QR>
#include <vector>

#include "vacts/kinematics/kinematics.hpp"
#include "vacts/model/system.hpp"

namespace vacts::dynamics {

using kinematics::Mat3;
using kinematics::MatrixXd;
using kinematics::Vec3;
using kinematics::VectorXd;
using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

/// One quadrotor's rigid body and propellers.
struct QuadrotorModel {
  double mass = 0.0;              ///< m_j = m_q + s_j m_w (kg)
  Vec3 com = Vec3::Zero();        ///< x_G in F_j (m)
  Mat3 inertia = Mat3::Zero();    ///< I_j about J (not G), in F_j (kg m^2), parallel-axis theorem
  Mat4 alloc = Mat4::Identity();  ///< M of eq:quad: [f_z; m] = M f_p
  Mat4 alloc_inv = Mat4::Identity();  ///< M^{-1}
  double f_min = 0.0, f_max = 0.0;    ///< propeller bounds P (N)
  double yaw = 0.0;                   ///< psi_j (rad)
};

/// One winch (VACTS only).
struct WinchModel {
  double drum_radius = 0.0;   ///< r_d (m)
  double lever = 0.0;         ///< torque per newton of tension (m): r_d (fixed exit) or
                              ///< r_d |d_perp| (tangent, at the Model's configuration)
  double drum_inertia = 0.0;  ///< I_xx (kg m^2)
  double torque_max = 0.0;    ///< stall torque tau_max (N m)
  double speed_max = 0.0;     ///< no-load speed omega_r,max (rad/s); 0: unlimited
};

/// Immutable dynamic description of a System.
struct Model {
  kinematics::Model kin;
  double g0 = 9.81;                             ///< gravity is -g0 e3 (m/s^2)
  double m_p = 0.0;                             ///< payload mass (kg)
  Vec3 x_C = Vec3::Zero();                      ///< payload COM in F_p (m), rigid only
  Mat3 I_p = Mat3::Zero();                      ///< payload inertia in F_p (kg m^2), rigid only
  Vec3 f_e = Vec3::Zero(), m_e = Vec3::Zero();  ///< external wrench on the payload, F_0
  bool has_winch = false;
  std::vector<QuadrotorModel> quads;  ///< n
  std::vector<WinchModel> winches;    ///< m (zeros for an ACTS)
};

/// Builds the Model. Quadrotor inertia about J: body inertia (principal, about x_Q) shifted by
/// m_q x_Q, plus each winch as a point mass m_w at x_w + R_w x_A (its own inertia is the drum's).
Model make_model(const model::System& sys);

/// Workspace of the dynamic models, sized once.
struct Data {
  kinematics::Data kin;
  MatrixXd W;      ///< wrench matrix eq:W (3 x m point mass, 6 x m rigid)
  MatrixXd Wpinv;  ///< W^+ (m x 3 or m x 6)
  MatrixXd Mp;     ///< payload mass matrix (3x3 or 6x6)
  VectorXd c;      ///< eq:c (3 or 6)
  MatrixXd U;      ///< 3n x m, column i = R_p u_i in the rows of cable i's quadrotor
  MatrixXd Mq;     ///< 3n x 3n, diag(m_j I_3)
  VectorXd d;      ///< 3n, m_j g0 e3 (see the sign note)
  MatrixXd Dq;     ///< eq:IDM, 3n x nt
  VectorXd Gq;     ///< eq:IDM, 3n
  MatrixXd WpMp;   ///< scratch: W^+ [M_p 0], m x nt
  Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod;  ///< of W
  explicit Data(const Model& model);
};

/// W (eq:W), W^+, M_p and c (eq:c) at the configuration, with the payload angular velocity
/// omega_p (rad/s, F_0; ignored for a point mass). Returns false when W is rank deficient.
bool payload_terms(const Model& model, const kinematics::Configuration& cfg, const Vec3& omega_p,
                   Data& data);

/// Cable tensions (N) of eq:DM1 without the null-space term: t = W^+ (M_p acc + c), where acc is
/// [xddot_p; omegadot_p] (3 or 6). Needs payload_terms first.
void tensions(const Data& data, const VectorXd& acc, VectorXd& t);

/// Inverse dynamic model eq:IDM: fills data.kin (A, B, J, a, b), the payload terms, U, M_q, d,
/// D_q = M_q B^+ A + U W^+ [M_p 0] and G_q = M_q B^+ b + U W^+ c + d, at the configuration, task
/// velocity xdot_t (nt) and quadrotor rates (`quads`: R, omega, alpha). Returns false when A or W
/// is rank deficient.
bool inverse_dynamics(const Model& model, const kinematics::Configuration& cfg,
                      const VectorXd& xdot_t, const kinematics::Quadrotors& quads, Data& data);

/// Winch drum equation, drum speed omega_r = ldot / r_d (eq:lengthrate; positive pays cable out):
/// I_xx omegadot_r = tau + lever t, with tau the motor torque (N m) and t the tension (N).
/// Returns omegadot_r (rad/s^2).
double drum_acceleration(const WinchModel& w, double motor_torque, double tension);

/// Largest motor torque magnitude available at drum speed omega (rad/s) when the torque drives in
/// the direction of motion: the linear speed-torque line tau_max (1 - |omega| / omega_max)
/// (braking, or speed_max = 0: tau_max).
double available_torque(const WinchModel& w, double omega, double torque);

/// Rigid-body accelerations of quadrotor j about its frame origin J (not its COM, so the COM
/// offset couples translation and rotation, which the paper's eq:quadforce and eq:quadmoment
/// neglect): solves
///   m (xddot + alpha x r + omega x (omega x r)) = F,   I_J alpha + omega x I_J omega + m r x xddot
///   = M
/// with r = R x_G, I_J = R I_j R^T, F the total force (N) and M the total moment about J (N m),
/// both in F_0, omega in F_0 (rad/s). Outputs xddot (m/s^2) and alpha (rad/s^2) in F_0.
void quadrotor_accelerations(const QuadrotorModel& q, const Mat3& R, const Vec3& omega,
                             const Vec3& F, const Vec3& M, Vec3& xddot, Vec3& alpha);

/// Propeller forces for a demand (f_z along z_j in N, moment m in F_j in N m): f_p = M^{-1}[f_z; m]
/// clipped to P = [f_min, f_max]^4, and the delivered [f_z; m] = M f_p. Returns true if clipped.
bool allocate(const QuadrotorModel& q, double fz, const Vec3& moment, Vec4& f_p, Vec4& delivered);

}  // namespace vacts::dynamics
