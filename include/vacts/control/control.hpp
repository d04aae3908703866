#pragma once
// Centralised controller of the paper's section 3: quintic reference trajectories, the desired
// thrust of eq:vactscontrollaw1 (feedback linearisation through the inverse dynamic model
// eq:IDM), the winch velocity loop eq:vactscontrollaw2 with the speed-torque saturation, and the
// geometric attitude controller on SO(3) of Lee, Leok and McClamroch (2010) with a fixed yaw.

#include <Eigen/Core>

#include "vacts/dynamics/dynamics.hpp"
#include "vacts/kinematics/kinematics.hpp"

namespace vacts::control {

using kinematics::Mat3;
using kinematics::MatrixXd;
using kinematics::Vec3;
using kinematics::VectorXd;

/// Rest-to-rest fifth-order polynomial from p0 (at t0) to p1 (at t0 + T), componentwise:
/// p(t) = p0 + (p1 - p0) s(tau), s = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = (t - t0)/T clamped to
/// [0, 1]: zero velocity and acceleration at both ends (the paper's "fifth-order polynomial").
/// Units are those of p0, p1 (per second, per second squared for the derivatives).
struct Quintic {
  double t0 = 0.0;  ///< start (s)
  double T = 1.0;   ///< duration (s), > 0
  VectorXd p0, p1;
  void eval(double t, VectorXd& p, VectorXd& v, VectorXd& a) const;
};

/// Second-order error dynamics e'' + k_d e' + k_p e = 0 with a cut-off (natural) frequency omega
/// (rad/s) and damping ratio zeta: k_p = omega^2, k_d = 2 zeta omega.
struct Gains {
  double kp = 0.0;  ///< 1/s^2
  double kd = 0.0;  ///< 1/s
  static Gains from_cutoff(double omega, double zeta) {
    return {omega * omega, 2.0 * zeta * omega};
  }
};

/// Task-space reference at one instant: payload position (m, F_0), orientation (rigid), cable
/// parameters (rad, rad, m); task velocity and acceleration in the layout of kinematics.hpp.
struct TaskReference {
  kinematics::Configuration pose;
  VectorXd xdot, xddot;  ///< nt
  explicit TaskReference(const kinematics::Model& model)
      : pose(model.m), xdot(VectorXd::Zero(model.nt())), xddot(VectorXd::Zero(model.nt())) {}
};

/// Task position error x_t^d - x_t (nt): position difference, orientation error
/// log(R_d R^T) (rad, F_0; rigid only), azimuth difference wrapped to (-pi, pi], inclination and
/// length differences.
void task_error(const kinematics::Model& model, const kinematics::Configuration& desired,
                const kinematics::Configuration& actual, VectorXd& e);

/// Workspace of the desired-thrust law.
struct ThrustData {
  dynamics::Data dyn;
  VectorXd e, acc;  ///< nt
  VectorXd f;       ///< 3n desired thrust vectors (N, F_0)
  VectorXd t;       ///< m tensions the model expects (N), from eq:DM1 at the commanded acceleration
  explicit ThrustData(const dynamics::Model& model)
      : dyn(model),
        e(VectorXd::Zero(model.kin.nt())),
        acc(VectorXd::Zero(model.kin.nt())),
        f(VectorXd::Zero(model.kin.nq())),
        t(VectorXd::Zero(model.kin.m)) {}
};

/// eq:vactscontrollaw1: f^d = D_q (xddot_t^d + k_d (xdot_t^d - xdot_t) + k_p (x_t^d - x_t)) + G_q,
/// at the measured configuration `cfg`, task velocity `xdot_t` and quadrotor rates. Writes data.f
/// (3n, N, F_0) and data.t. Returns false when the models are singular at cfg.
bool desired_thrust(const dynamics::Model& model, const kinematics::Configuration& cfg,
                    const VectorXd& xdot_t, const kinematics::Quadrotors& quads,
                    const TaskReference& ref, const Gains& gains, ThrustData& data);

/// eq:vactscontrollaw2 with saturation: ldot = ldot_d + k_c (l_d - l) (m/s), limited to
/// |ldot| <= fraction * r_d * omega_max * (1 - lever * t / tau_max) (the linear speed-torque line
/// at tension t (N), scaled by the safety fraction, e.g. 0.7; omega_max = 0: no speed limit).
/// Sets `saturated` when the limit was active.
double winch_command(const dynamics::WinchModel& w, double ldot_d, double l_d, double l, double kc,
                     double tension, double fraction, bool& saturated);

/// Geometric attitude controller (Lee, Leok, McClamroch 2010, eq. (15)-(16) there) for one
/// quadrotor: desired attitude R_d = attitude(f^d, yaw) (docs/model.md §1), scalar thrust
/// f_z = f^d . R e3 (N), moment (N m, F_j)
///   M = -k_R e_R - k_w e_w + w x I w,  e_R = vee(R_d^T R - R^T R_d)/2,  e_w = w (w_d = 0, the
/// reference is held over a main-loop period), with k_R = I omega_a^2 and k_w = 2 zeta I omega_a.
/// R: F_j in F_0; w: body angular velocity (rad/s, F_j); I: inertia about J (kg m^2, F_j).
/// `feedforward` (N m, F_j) is added (e.g. the cable and gravity moments). Returns false when f^d
/// gives no attitude (|f^d| ~ 0); outputs are then zero thrust and the damping moment.
bool attitude_control(const Vec3& f_desired, double yaw, const Mat3& R, const Vec3& w,
                      const Mat3& I, double omega_a, double zeta, const Vec3& feedforward,
                      double& fz, Vec3& moment);

}  // namespace vacts::control
