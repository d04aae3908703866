// Centralised controller (paper section 3); see control.hpp.
#include "vacts/control/control.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "vacts/model/frames.hpp"

namespace vacts::control {

void Quintic::eval(double t, VectorXd& p, VectorXd& v, VectorXd& a) const {
  const double tau = std::clamp((t - t0) / T, 0.0, 1.0);
  const double t2 = tau * tau, t3 = t2 * tau;
  const double s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
  // Outside [t0, t0 + T] the derivatives are zero (rest before and after).
  const bool inside = t > t0 && t < t0 + T;
  const double sd = inside ? 30.0 * t2 * (1.0 - 2.0 * tau + t2) / T : 0.0;
  const double sdd = inside ? 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (T * T) : 0.0;
  p = p0 + s * (p1 - p0);
  v = sd * (p1 - p0);
  a = sdd * (p1 - p0);
}

void task_error(const kinematics::Model& model, const kinematics::Configuration& desired,
                const kinematics::Configuration& actual, VectorXd& e) {
  e.head<3>() = desired.x_p - actual.x_p;
  if (model.rigid) {
    const Eigen::AngleAxisd aa(desired.R_p * actual.R_p.transpose());
    e.segment<3>(3) = aa.angle() * aa.axis();
  }
  for (int i = 0; i < model.m; ++i) {
    const int k = model.cable_col(i);
    e[k] = std::remainder(desired.phi[i] - actual.phi[i], 2.0 * std::numbers::pi);
    e[k + 1] = desired.theta[i] - actual.theta[i];
    e[k + 2] = desired.l[i] - actual.l[i];
  }
}

bool desired_thrust(const dynamics::Model& model, const kinematics::Configuration& cfg,
                    const VectorXd& xdot_t, const kinematics::Quadrotors& quads,
                    const TaskReference& ref, const Gains& gains, ThrustData& data) {
  const bool ok = dynamics::inverse_dynamics(model, cfg, xdot_t, quads, data.dyn);
  task_error(model.kin, ref.pose, cfg, data.e);
  data.acc = ref.xddot + gains.kd * (ref.xdot - xdot_t) + gains.kp * data.e;
  data.f.noalias() = data.dyn.Dq * data.acc;
  data.f += data.dyn.Gq;
  dynamics::tensions(data.dyn, data.acc.head(model.kin.payload_dofs()), data.t);
  return ok;
}

double winch_command(const dynamics::WinchModel& w, double ldot_d, double l_d, double l, double kc,
                     double tension, double fraction, bool& saturated) {
  const double cmd = ldot_d + kc * (l_d - l);
  saturated = false;
  if (!(w.speed_max > 0.0)) return cmd;
  const double load = w.torque_max > 0.0 ? std::max(0.0, w.lever * tension) / w.torque_max : 0.0;
  const double limit = fraction * w.drum_radius * w.speed_max * std::max(0.0, 1.0 - load);
  if (std::abs(cmd) > limit) {
    saturated = true;
    return std::copysign(limit, cmd);
  }
  return cmd;
}

bool attitude_control(const Vec3& f_desired, double yaw, const Mat3& R, const Vec3& w,
                      const Mat3& I, double omega_a, double zeta, const Vec3& feedforward,
                      double& fz, Vec3& moment) {
  Mat3 Rd;
  const Vec3 damping = -2.0 * zeta * omega_a * (I * w) + w.cross(I * w);
  if (!model::attitude_from_thrust(f_desired, yaw, Rd)) {
    fz = 0.0;
    moment = damping;
    return false;
  }
  const Mat3 E = 0.5 * (Rd.transpose() * R - R.transpose() * Rd);
  const Vec3 eR(E(2, 1), E(0, 2), E(1, 0));  // vee map
  fz = f_desired.dot(R.col(2));
  moment = -omega_a * omega_a * (I * eR) + damping + feedforward;
  return true;
}

}  // namespace vacts::control
