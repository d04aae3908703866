// The plant of the closed-loop simulation: state derivative, mechanical energy and the
// integrator steps (docs/simulation.md, docs/model.md §13); see simulation.hpp.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "state.hpp"
#include "vacts/sim/simulation.hpp"

namespace vacts::sim {

using detail::quaternion_rate;
using detail::rotation_of;

void Simulation::derivative(const VectorXd& x, VectorXd& dx, VectorXd* tension) const {
  const kinematics::Model& km = dyn_.kin;
  const Vec3 g(0.0, 0.0, -dyn_.g0);
  const Vec3 xp = x.segment<3>(0), vp = x.segment<3>(3);
  Vec3 Fp = dyn_.m_p * g + dyn_.f_e;
  dx.segment<3>(0) = vp;
  // Rigid payload: its attitude, angular velocity (F_0) and the moment about P of gravity (at the
  // COM x_C), the external moment and, below, the cables at B_i.
  Mat3 Rp = Mat3::Identity();
  Vec3 wp = Vec3::Zero(), Mp = Vec3::Zero();
  if (rigid_) {
    Rp = rotation_of(x, 6);
    wp = x.segment<3>(10);
    Mp = (Rp * dyn_.x_C).cross(dyn_.m_p * g) + dyn_.m_e;
  }
  // Quadrotor forces and moments (about J, F_0) are accumulated in the dx slots of v and omega.
  for (int j = 0; j < n_; ++j) {
    const int o = quad_offset(j);
    const Mat3 R = rotation_of(x, o + 6);
    const dynamics::QuadrotorModel& q = dyn_.quads[static_cast<size_t>(j)];
    const Eigen::Vector4d w = q.alloc * f_p_[static_cast<size_t>(j)];  // [f_z; m_b]
    dx.segment<3>(o + 3) = R.col(2) * w[0] + q.mass * g;
    dx.segment<3>(o + 10) = R * w.tail<3>() + (R * q.com).cross(q.mass * g);
  }
  for (int i = 0; i < m_; ++i) {
    const int j = km.quad_of[static_cast<size_t>(i)];
    const int o = quad_offset(j);
    const int wo = winch_offset(i);
    const Mat3 R = rotation_of(x, o + 6);
    const Vec3 xI = R * km.x_I[static_cast<size_t>(i)];
    Vec3 r = x.segment<3>(o) + xI - xp;
    Vec3 vB = vp;
    Vec3 xB = Vec3::Zero();  // B_i - P in F_0 (rigid only)
    if (rigid_) {
      xB = Rp * km.x_B[static_cast<size_t>(i)];
      r -= xB;
      vB += wp.cross(xB);
    }
    const double d = r.norm();
    const Vec3 nh = r / d;
    const Vec3 vI = x.segment<3>(o + 3) + x.segment<3>(o + 10).cross(xI);
    const double ddot = nh.dot(vI - vB);
    const double lw = x[wo];
    const double omega_r = x[wo + 1];
    const dynamics::WinchModel& wm = dyn_.winches[static_cast<size_t>(i)];
    const double lwdot = dyn_.has_winch ? wm.drum_radius * omega_r : 0.0;
    // Unilateral spring-damper: pushes never, pulls only when stretched.
    double t = 0.0;
    if (d > lw)
      t = std::max(0.0, opt_.cable_stiffness * (d - lw) + opt_.cable_damping * (ddot - lwdot));
    if (tension) (*tension)[i] = t;
    Fp += t * nh;
    if (rigid_) Mp += xB.cross(t * nh);
    dx.segment<3>(o + 3) -= t * nh;
    dx.segment<3>(o + 10) += xI.cross(-t * nh);
    dx[wo] = lwdot;
    if (dyn_.has_winch) {
      // Servo: PI speed loop; its torque is limited by the linear speed-torque line, and the
      // integral stops while the torque is limited (anti-windup by conditional integration).
      const double err = omega_cmd_[i] - omega_r;
      const double raw = opt_.servo_gain * err + opt_.servo_integral * x[wo + 2];
      const double lim = dynamics::available_torque(wm, omega_r, raw);
      const double tau = std::clamp(raw, -lim, lim);
      dx[wo + 1] = dynamics::drum_acceleration(wm, tau, t);
      dx[wo + 2] = (tau == raw || raw * err < 0.0) ? err : 0.0;
    } else {
      dx[wo + 1] = 0.0;
      dx[wo + 2] = 0.0;
    }
  }
  if (rigid_) {
    // The payload about P with its COM offset: the same rigid-body equations as a quadrotor.
    Vec3 acc, alpha;
    dynamics::quadrotor_accelerations(payload_body_, Rp, wp, Fp, Mp, acc, alpha);
    dx.segment<3>(3) = acc;
    dx.segment<4>(6) = quaternion_rate(x, 6, wp);
    dx.segment<3>(10) = alpha;
  } else {
    dx.segment<3>(3) = Fp / dyn_.m_p;
  }
  for (int j = 0; j < n_; ++j) {
    const int o = quad_offset(j);
    const Mat3 R = rotation_of(x, o + 6);
    const Vec3 F = dx.segment<3>(o + 3), M = dx.segment<3>(o + 10), w = x.segment<3>(o + 10);
    Vec3 acc, alpha;
    dynamics::quadrotor_accelerations(dyn_.quads[static_cast<size_t>(j)], R, w, F, M, acc, alpha);
    dx.segment<3>(o) = x.segment<3>(o + 3);
    dx.segment<3>(o + 3) = acc;
    dx.segment<4>(o + 6) = quaternion_rate(x, o + 6, w);
    dx.segment<3>(o + 10) = alpha;
  }
}

namespace {

// Kinetic and gravitational energy (J) of a rigid body whose reference point (J or P) is at x
// with velocity v, attitude R and angular velocity w (F_0); COM and inertia about the point in
// q (body frame).
double body_energy(const dynamics::QuadrotorModel& q, double g0, const Vec3& x, const Vec3& v,
                   const Mat3& R, const Vec3& w) {
  const Vec3 r = R * q.com;
  return 0.5 * q.mass * v.squaredNorm() + q.mass * v.dot(w.cross(r)) +
         0.5 * w.dot(R * q.inertia * R.transpose() * w) + q.mass * g0 * (x.z() + r.z());
}

}  // namespace

double Simulation::energy(const VectorXd& x) const {
  const kinematics::Model& km = dyn_.kin;
  double E = 0.0;
  Mat3 Rp = Mat3::Identity();
  if (rigid_) {
    Rp = rotation_of(x, 6);
    E = body_energy(payload_body_, dyn_.g0, x.head<3>(), x.segment<3>(3), Rp, x.segment<3>(10));
  } else {
    E = 0.5 * dyn_.m_p * x.segment<3>(3).squaredNorm() + dyn_.m_p * dyn_.g0 * x[2];
  }
  for (int j = 0; j < n_; ++j) {
    const int o = quad_offset(j);
    E += body_energy(dyn_.quads[static_cast<size_t>(j)], dyn_.g0, x.segment<3>(o),
                     x.segment<3>(o + 3), rotation_of(x, o + 6), x.segment<3>(o + 10));
  }
  for (int i = 0; i < m_; ++i) {
    const int o = quad_offset(km.quad_of[static_cast<size_t>(i)]);
    const Mat3 R = rotation_of(x, o + 6);
    Vec3 r = x.segment<3>(o) + R * km.x_I[static_cast<size_t>(i)] - x.head<3>();
    if (rigid_) r -= Rp * km.x_B[static_cast<size_t>(i)];
    const double s = r.norm() - x[winch_offset(i)];
    if (s > 0.0) E += 0.5 * opt_.cable_stiffness * s * s;
    if (dyn_.has_winch) {
      E += 0.5 * dyn_.winches[static_cast<size_t>(i)].drum_inertia *
           std::pow(x[winch_offset(i) + 1], 2);
    }
  }
  return E;
}

void Simulation::step_plant(VectorXd* tension) {
  if (opt_.integrator == Integrator::implicit_midpoint) {
    step_implicit(tension);
    return;
  }
  const double h = opt_.step;
  derivative(x_, k1_, tension);
  if (opt_.integrator == Integrator::rk4) {
    tmp_ = x_ + 0.5 * h * k1_;
    derivative(tmp_, k2_);
    tmp_ = x_ + 0.5 * h * k2_;
    derivative(tmp_, k3_);
    tmp_ = x_ + h * k3_;
    derivative(tmp_, k4_);
    x_ += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  } else {
    // Semi-implicit (symplectic) Euler: velocities first, then positions and attitudes with the
    // new velocities.
    x_.segment<3>(3) += h * k1_.segment<3>(3);
    x_.head<3>() += h * x_.segment<3>(3);
    if (rigid_) {
      x_.segment<3>(10) += h * k1_.segment<3>(10);
      x_.segment<4>(6) += h * quaternion_rate(x_, 6, x_.segment<3>(10));
    }
    for (int j = 0; j < n_; ++j) {
      const int o = quad_offset(j);
      x_.segment<3>(o + 3) += h * k1_.segment<3>(o + 3);
      x_.segment<3>(o + 10) += h * k1_.segment<3>(o + 10);
      x_.segment<3>(o) += h * x_.segment<3>(o + 3);
      x_.segment<4>(o + 6) += h * quaternion_rate(x_, o + 6, x_.segment<3>(o + 10));
    }
    for (int i = 0; i < m_; ++i) {
      const int wo = winch_offset(i);
      x_[wo + 1] += h * k1_[wo + 1];
      x_[wo + 2] += h * k1_[wo + 2];
      if (dyn_.has_winch)
        x_[wo] += h * dyn_.winches[static_cast<size_t>(i)].drum_radius * x_[wo + 1];
    }
  }
  if (rigid_) x_.segment<4>(6).normalize();
  for (int j = 0; j < n_; ++j)
    x_.segment<4>(quad_offset(j) + 6).normalize();
}

}  // namespace vacts::sim
