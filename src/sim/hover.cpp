// The start of a run: checks, the payload body, and the hover equilibrium of plant and
// controller (docs/simulation.md, docs/model.md §13); see simulation.hpp.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "state.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/sim/reference.hpp"
#include "vacts/sim/simulation.hpp"

namespace vacts::sim {

Simulation::Simulation(const model::System& sys, Options options)
    : sys_(sys), opt_(std::move(options)) {
  rigid_ = sys_.payload.type == model::PayloadType::rigid;
  np_ = rigid_ ? 13 : 6;
  n_ = sys_.n();
  m_ = sys_.m();
  if (n_ < 1 || m_ < 1)
    throw std::invalid_argument("simulate needs at least one quadrotor and one cable");
  if (m_ > control::kMaxTensionCables)
    throw std::invalid_argument("simulate supports at most 24 cables");
  for (int j = 0; j < n_; ++j) {
    if (model::cables_on(sys_, j) < 1)
      throw std::invalid_argument("quadrotor " + std::to_string(j) + " carries no cable");
  }
  if (!(std::isfinite(opt_.step) && opt_.step > 0.0))
    throw std::invalid_argument("step must be > 0");
  if (!(std::isfinite(opt_.tension_min) && opt_.tension_min >= 0.0))
    throw std::invalid_argument("tension_min must be >= 0");
  if (sys_.has_winch) {
    for (model::QuadrotorSlot& q : sys_.quadrotors) {
      if (!(q.winch.drum_inertia > 0.0)) q.winch.drum_inertia = opt_.drum_inertia;
      if (!(q.winch.speed_max > 0.0)) q.winch.speed_max = opt_.speed_max;
      if (!(q.winch.drum_radius > 0.0 && q.winch.torque_max > 0.0)) {
        throw std::invalid_argument(
            "simulate needs winch.drum_radius > 0 and winch.torque_max > 0");
      }
    }
  }
  sys_.payload.orientation = rigid_ ? attitude_matrix(opt_.start_attitude) : Mat3::Identity();
  dyn_ = dynamics::make_model(sys_);
  const kinematics::Model& km = dyn_.kin;
  if (rigid_) {
    if (!(dyn_.m_p > 0.0 && dyn_.I_p.diagonal().minCoeff() > 0.0)) {
      throw std::invalid_argument(
          "a rigid payload needs a mass > 0 and a positive principal inertia (payload.inertia)");
    }
    // The plant integrates the payload about P with the exact COM coupling (the same rigid-body
    // equations as a quadrotor about J): inertia about P by the parallel-axis theorem.
    payload_body_.mass = dyn_.m_p;
    payload_body_.com = dyn_.x_C;
    payload_body_.inertia = dyn_.I_p + dyn_.m_p * (dyn_.x_C.squaredNorm() * Mat3::Identity() -
                                                   dyn_.x_C * dyn_.x_C.transpose());
  }
  t_floor_ = VectorXd::Zero(m_);
  for (int i = 0; i < m_; ++i)
    t_floor_[i] = std::max(opt_.tension_min, sys_.cables[static_cast<size_t>(i)].tension_min);

  // Hover equilibrium at the start: static tensions (t = W^+ c for a point mass; the tension
  // distribution of docs/model.md §13 for a rigid payload, as the controller will compute them),
  // thrust vectors by eq:quadforce with zero accelerations, attitudes by docs/model.md §1,
  // positions by eq:GM.
  kinematics::Configuration cfg(m_);
  cfg.x_p = opt_.start;
  cfg.R_p = sys_.payload.orientation;
  for (int i = 0; i < m_; ++i) {
    cfg.phi[i] = sys_.cables[static_cast<size_t>(i)].azimuth;
    cfg.theta[i] = sys_.cables[static_cast<size_t>(i)].inclination;
    cfg.l[i] = sys_.cables[static_cast<size_t>(i)].length;
  }
  dynamics::Data dd(dyn_);
  if (!dynamics::payload_terms(dyn_, cfg, Vec3::Zero(), dd)) {
    throw std::invalid_argument(
        rigid_ ? "the cables cannot hold the rigid payload (the wrench matrix W has rank < 6)"
               : "the cables cannot hold the payload (the wrench matrix W is rank deficient)");
  }
  VectorXd t0;
  if (rigid_) {
    const control::TensionResult r = control::distribute_tensions(dd.W, dd.c, t_floor_, qp_, t0);
    if (r.status != control::TensionStatus::optimal) {
      throw std::invalid_argument(
          "no cable tensions >= tension_min hold the rigid payload at the start configuration");
    }
  } else {
    dynamics::tensions(dd, VectorXd::Zero(3), t0);
  }
  if (!((dd.W * t0 - dd.c).norm() <= 1e-9 * (1.0 + dd.c.norm())))
    throw std::invalid_argument("the cables cannot hold the payload at the start configuration");
  for (int i = 0; i < m_; ++i) {
    if (!(t0[i] > 0.0)) {
      throw std::invalid_argument("cable " + std::to_string(i) +
                                  " would be slack in hover (tension " + std::to_string(t0[i]) +
                                  " N)");
    }
  }
  kinematics::Quadrotors quads(n_);
  for (int j = 0; j < n_; ++j) {
    const dynamics::QuadrotorModel& q = dyn_.quads[static_cast<size_t>(j)];
    Vec3 f(0.0, 0.0, q.mass * dyn_.g0);
    for (int i = 0; i < m_; ++i)
      if (km.quad_of[static_cast<size_t>(i)] == j) f += t0[i] * dd.W.col(i).head<3>();
    if (!model::attitude_from_thrust(f, q.yaw, quads.R[static_cast<size_t>(j)]))
      throw std::invalid_argument("no hover attitude for quadrotor " + std::to_string(j));
  }
  kinematics::quadrotor_positions(km, cfg, quads);
  // Every cable must close its loop (two cables on one quadrotor must agree).
  for (int i = 0; i < m_; ++i) {
    const auto j = static_cast<size_t>(km.quad_of[static_cast<size_t>(i)]);
    const Vec3 u = model::cable_unit(cfg.phi[i], cfg.theta[i]);
    const Vec3 tip = rigid_
                         ? Vec3(cfg.x_p + cfg.R_p * (km.x_B[static_cast<size_t>(i)] + cfg.l[i] * u))
                         : Vec3(cfg.x_p + cfg.l[i] * u);
    if (!((quads.x[j] + quads.R[j] * km.x_I[static_cast<size_t>(i)] - tip).norm() < 1e-6)) {
      throw std::invalid_argument("cable " + std::to_string(i) +
                                  " does not close the loop of its quadrotor at the start");
    }
  }
  hover_fp_.assign(static_cast<size_t>(n_), Eigen::Vector4d::Zero());
  for (int j = 0; j < n_; ++j) {
    const dynamics::QuadrotorModel& q = dyn_.quads[static_cast<size_t>(j)];
    const Mat3& R = quads.R[static_cast<size_t>(j)];
    Vec3 M = (R * q.com).cross(Vec3(0.0, 0.0, -q.mass * dyn_.g0));
    Vec3 f(0.0, 0.0, q.mass * dyn_.g0);
    for (int i = 0; i < m_; ++i) {
      if (km.quad_of[static_cast<size_t>(i)] != j) continue;
      const Vec3 v = dd.W.col(i).head<3>();
      M += (R * km.x_I[static_cast<size_t>(i)]).cross(-t0[i] * v);
      f += t0[i] * v;
    }
    Eigen::Vector4d delivered;
    dynamics::allocate(q, f.norm(), -(R.transpose() * M), hover_fp_[static_cast<size_t>(j)],
                       delivered);
  }
  f_p_ = hover_fp_;
  omega_cmd_ = VectorXd::Zero(m_);
  l_start_ = cfg.l;

  const int N = np_ + 13 * n_ + 3 * m_;
  x_ = VectorXd::Zero(N);
  x_.head<3>() = cfg.x_p;
  if (rigid_) {
    const Eigen::Quaterniond qp(cfg.R_p);
    x_.segment<4>(6) << qp.w(), qp.x(), qp.y(), qp.z();
  }
  for (int j = 0; j < n_; ++j) {
    const int o = quad_offset(j);
    x_.segment<3>(o) = quads.x[static_cast<size_t>(j)];
    const Eigen::Quaterniond qa(quads.R[static_cast<size_t>(j)]);
    x_.segment<4>(o + 6) << qa.w(), qa.x(), qa.y(), qa.z();
  }
  for (int i = 0; i < m_; ++i)  // unstretched length: the spring carries exactly t0
  {
    x_[winch_offset(i)] = cfg.l[i] - t0[i] / opt_.cable_stiffness;
    // The servo's integral already holds the static tension (zero speed error at rest).
    if (dyn_.has_winch && opt_.servo_integral > 0.0) {
      x_[winch_offset(i) + 2] =
          -dyn_.winches[static_cast<size_t>(i)].lever * t0[i] / opt_.servo_integral;
    }
  }
  k1_ = k2_ = k3_ = k4_ = tmp_ = VectorXd::Zero(N);
}

}  // namespace vacts::sim
