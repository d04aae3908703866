// Plant, integrator and control scheduler of the closed-loop simulation; see simulation.hpp.
#include "vacts/sim/simulation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "vacts/model/frames.hpp"

namespace vacts::sim {
namespace {

constexpr int kPayload = 6;  // x_p, v_p
constexpr int kQuad = 13;    // x, v, q, omega
constexpr int kWinch = 3;    // l_w, omega_r, integral of the servo's speed error

int quad_offset(int j) {
  return kPayload + kQuad * j;
}

Mat3 rotation_of(const VectorXd& x, int off) {
  // Normalised on the fly: inside an RK4 stage the quaternion drifts from unit norm by O(h).
  return Eigen::Quaterniond(x[off], x[off + 1], x[off + 2], x[off + 3])
      .normalized()
      .toRotationMatrix();
}

// Steps per period of a loop at `rate` Hz; the rates must divide the integrator rate.
int steps_per(double rate, double h, const char* what) {
  const double k = 1.0 / (rate * h);
  const long r = std::lround(k);
  if (r < 1 || std::abs(k - static_cast<double>(r)) > 1e-6 * k) {
    throw std::invalid_argument(std::string(what) + " rate " + std::to_string(rate) +
                                " Hz is not an integer fraction of the integrator rate " +
                                std::to_string(1.0 / h) + " Hz");
  }
  return static_cast<int>(r);
}

}  // namespace

Simulation::Simulation(const model::System& sys, Options options)
    : sys_(sys), opt_(std::move(options)) {
  if (sys_.payload.type != model::PayloadType::point) {
    throw std::invalid_argument(
        "simulate supports a point-mass payload only (system.payload.type)");
  }
  n_ = sys_.n();
  m_ = sys_.m();
  if (n_ < 1 || m_ < 1)
    throw std::invalid_argument("simulate needs at least one quadrotor and one cable");
  for (int j = 0; j < n_; ++j) {
    if (model::cables_on(sys_, j) < 1)
      throw std::invalid_argument("quadrotor " + std::to_string(j) + " carries no cable");
  }
  if (!(std::isfinite(opt_.step) && opt_.step > 0.0))
    throw std::invalid_argument("step must be > 0");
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
  sys_.payload.orientation = Mat3::Identity();
  dyn_ = dynamics::make_model(sys_);
  const kinematics::Model& km = dyn_.kin;

  // Hover equilibrium at the start: static tensions t = W^+ c, thrust vectors by eq:quadforce with
  // zero accelerations, attitudes by docs/model.md §1, positions by eq:GM.
  kinematics::Configuration cfg(m_);
  cfg.x_p = opt_.start;
  for (int i = 0; i < m_; ++i) {
    cfg.phi[i] = sys_.cables[static_cast<size_t>(i)].azimuth;
    cfg.theta[i] = sys_.cables[static_cast<size_t>(i)].inclination;
    cfg.l[i] = sys_.cables[static_cast<size_t>(i)].length;
  }
  dynamics::Data dd(dyn_);
  if (!dynamics::payload_terms(dyn_, cfg, Vec3::Zero(), dd)) {
    throw std::invalid_argument(
        "the cables cannot hold the payload (the wrench matrix W is rank deficient)");
  }
  VectorXd t0;
  dynamics::tensions(dd, VectorXd::Zero(3), t0);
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
  std::vector<Vec3> moments(static_cast<size_t>(n_),
                            Vec3::Zero());  // about J, F_0, from cables and gravity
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
    const Vec3 tip = cfg.x_p + cfg.l[i] * model::cable_unit(cfg.phi[i], cfg.theta[i]);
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
    moments[static_cast<size_t>(j)] = M;
    Eigen::Vector4d delivered;
    dynamics::allocate(q, f.norm(), -(R.transpose() * M), hover_fp_[static_cast<size_t>(j)],
                       delivered);
  }
  f_p_ = hover_fp_;
  omega_cmd_ = VectorXd::Zero(m_);
  l_start_ = cfg.l;

  const int N = kPayload + kQuad * n_ + kWinch * m_;
  x_ = VectorXd::Zero(N);
  x_.head<3>() = cfg.x_p;
  for (int j = 0; j < n_; ++j) {
    const int o = quad_offset(j);
    x_.segment<3>(o) = quads.x[static_cast<size_t>(j)];
    const Eigen::Quaterniond qa(quads.R[static_cast<size_t>(j)]);
    x_.segment<4>(o + 6) << qa.w(), qa.x(), qa.y(), qa.z();
  }
  for (int i = 0; i < m_; ++i)  // unstretched length: the spring carries exactly t0
  {
    x_[quad_offset(n_) + kWinch * i] = cfg.l[i] - t0[i] / opt_.cable_stiffness;
    // The servo's integral already holds the static tension (zero speed error at rest).
    if (dyn_.has_winch && opt_.servo_integral > 0.0) {
      x_[quad_offset(n_) + kWinch * i + 2] =
          -dyn_.winches[static_cast<size_t>(i)].lever * t0[i] / opt_.servo_integral;
    }
  }
  k1_ = k2_ = k3_ = k4_ = tmp_ = VectorXd::Zero(N);
}

void Simulation::derivative(const VectorXd& x, VectorXd& dx, VectorXd* tension) const {
  const kinematics::Model& km = dyn_.kin;
  const Vec3 g(0.0, 0.0, -dyn_.g0);
  const Vec3 xp = x.segment<3>(0), vp = x.segment<3>(3);
  Vec3 Fp = dyn_.m_p * g + dyn_.f_e;
  dx.segment<3>(0) = vp;
  // Quadrotor forces and moments (about J, F_0) are accumulated in the dx slots of v and omega.
  for (int j = 0; j < n_; ++j) {
    const int o = quad_offset(j);
    const Mat3 R = rotation_of(x, o + 6);
    const dynamics::QuadrotorModel& q = dyn_.quads[static_cast<size_t>(j)];
    const Eigen::Vector4d w = q.alloc * f_p_[static_cast<size_t>(j)];  // [f_z; m_b]
    dx.segment<3>(o + 3) = R.col(2) * w[0] + q.mass * g;
    dx.segment<3>(o + 10) = R * w.tail<3>() + (R * q.com).cross(q.mass * g);
  }
  const int wo = quad_offset(n_);
  for (int i = 0; i < m_; ++i) {
    const int j = km.quad_of[static_cast<size_t>(i)];
    const int o = quad_offset(j);
    const Mat3 R = rotation_of(x, o + 6);
    const Vec3 xI = R * km.x_I[static_cast<size_t>(i)];
    const Vec3 r = x.segment<3>(o) + xI - xp;
    const double d = r.norm();
    const Vec3 nh = r / d;
    const Vec3 vI = x.segment<3>(o + 3) + x.segment<3>(o + 10).cross(xI);
    const double ddot = nh.dot(vI - vp);
    const double lw = x[wo + kWinch * i];
    const double omega_r = x[wo + kWinch * i + 1];
    const dynamics::WinchModel& wm = dyn_.winches[static_cast<size_t>(i)];
    const double lwdot = dyn_.has_winch ? wm.drum_radius * omega_r : 0.0;
    // Unilateral spring-damper: pushes never, pulls only when stretched.
    double t = 0.0;
    if (d > lw)
      t = std::max(0.0, opt_.cable_stiffness * (d - lw) + opt_.cable_damping * (ddot - lwdot));
    if (tension) (*tension)[i] = t;
    Fp += t * nh;
    dx.segment<3>(o + 3) -= t * nh;
    dx.segment<3>(o + 10) += xI.cross(-t * nh);
    dx[wo + kWinch * i] = lwdot;
    if (dyn_.has_winch) {
      // Servo: proportional speed loop, torque limited by the linear speed-torque line.
      // Servo: PI speed loop; its torque is limited by the linear speed-torque line, and the
      // integral stops while the torque is limited (anti-windup by conditional integration).
      const double err = omega_cmd_[i] - omega_r;
      const double raw = opt_.servo_gain * err + opt_.servo_integral * x[wo + kWinch * i + 2];
      const double lim = dynamics::available_torque(wm, omega_r, raw);
      const double tau = std::clamp(raw, -lim, lim);
      dx[wo + kWinch * i + 1] = dynamics::drum_acceleration(wm, tau, t);
      dx[wo + kWinch * i + 2] = (tau == raw || raw * err < 0.0) ? err : 0.0;
    } else {
      dx[wo + kWinch * i + 1] = 0.0;
      dx[wo + kWinch * i + 2] = 0.0;
    }
  }
  dx.segment<3>(3) = Fp / dyn_.m_p;
  for (int j = 0; j < n_; ++j) {
    const int o = quad_offset(j);
    const Mat3 R = rotation_of(x, o + 6);
    const Vec3 F = dx.segment<3>(o + 3), M = dx.segment<3>(o + 10), w = x.segment<3>(o + 10);
    Vec3 acc, alpha;
    dynamics::quadrotor_accelerations(dyn_.quads[static_cast<size_t>(j)], R, w, F, M, acc, alpha);
    dx.segment<3>(o) = x.segment<3>(o + 3);
    dx.segment<3>(o + 3) = acc;
    // qdot = 1/2 [0, omega] (x) q with omega in F_0.
    const Eigen::Quaterniond q(x[o + 6], x[o + 7], x[o + 8], x[o + 9]);
    const Eigen::Quaterniond qd = Eigen::Quaterniond(0.0, w.x(), w.y(), w.z()) * q;
    dx.segment<4>(o + 6) << 0.5 * qd.w(), 0.5 * qd.x(), 0.5 * qd.y(), 0.5 * qd.z();
    dx.segment<3>(o + 10) = alpha;
  }
}

double Simulation::energy(const VectorXd& x) const {
  const kinematics::Model& km = dyn_.kin;
  double E = 0.5 * dyn_.m_p * x.segment<3>(3).squaredNorm() + dyn_.m_p * dyn_.g0 * x[2];
  for (int j = 0; j < n_; ++j) {
    const int o = quad_offset(j);
    const dynamics::QuadrotorModel& q = dyn_.quads[static_cast<size_t>(j)];
    const Mat3 R = rotation_of(x, o + 6);
    const Vec3 v = x.segment<3>(o + 3), w = x.segment<3>(o + 10), r = R * q.com;
    E += 0.5 * q.mass * v.squaredNorm() + q.mass * v.dot(w.cross(r)) +
         0.5 * w.dot(R * q.inertia * R.transpose() * w) + q.mass * dyn_.g0 * (x[o + 2] + r.z());
  }
  const int wo = quad_offset(n_);
  for (int i = 0; i < m_; ++i) {
    const int o = quad_offset(km.quad_of[static_cast<size_t>(i)]);
    const Mat3 R = rotation_of(x, o + 6);
    const double d = (x.segment<3>(o) + R * km.x_I[static_cast<size_t>(i)] - x.head<3>()).norm();
    const double s = d - x[wo + kWinch * i];
    if (s > 0.0) E += 0.5 * opt_.cable_stiffness * s * s;
    if (dyn_.has_winch) {
      E += 0.5 * dyn_.winches[static_cast<size_t>(i)].drum_inertia *
           std::pow(x[wo + kWinch * i + 1], 2);
    }
  }
  return E;
}

void Simulation::step_plant(VectorXd* tension) {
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
    for (int j = 0; j < n_; ++j) {
      const int o = quad_offset(j);
      x_.segment<3>(o + 3) += h * k1_.segment<3>(o + 3);
      x_.segment<3>(o + 10) += h * k1_.segment<3>(o + 10);
      x_.segment<3>(o) += h * x_.segment<3>(o + 3);
      const Vec3 w = x_.segment<3>(o + 10);
      const Eigen::Quaterniond q(x_[o + 6], x_[o + 7], x_[o + 8], x_[o + 9]);
      const Eigen::Quaterniond qd = Eigen::Quaterniond(0.0, w.x(), w.y(), w.z()) * q;
      x_.segment<4>(o + 6) += 0.5 * h * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
    }
    const int wo = quad_offset(n_);
    for (int i = 0; i < m_; ++i) {
      x_[wo + kWinch * i + 1] += h * k1_[wo + kWinch * i + 1];
      x_[wo + kWinch * i + 2] += h * k1_[wo + kWinch * i + 2];
      if (dyn_.has_winch) {
        x_[wo + kWinch * i] +=
            h * dyn_.winches[static_cast<size_t>(i)].drum_radius * x_[wo + kWinch * i + 1];
      }
    }
  }
  for (int j = 0; j < n_; ++j)
    x_.segment<4>(quad_offset(j) + 6).normalize();
}

Summary Simulation::run(const std::function<void(const Row&)>& on_row) {
  const auto wall0 = std::chrono::steady_clock::now();
  const kinematics::Model& km = dyn_.kin;
  const double h = opt_.step;
  const int main_every = steps_per(opt_.main_rate, h, "main loop");
  const int att_every = steps_per(opt_.attitude_rate, h, "attitude loop");
  const int out_every = std::max(1, opt_.output_every);
  const long latency = std::lround(opt_.latency / h);
  double T = opt_.duration;
  if (!(T > 0.0)) T = opt_.waypoints.empty() ? 0.0 : opt_.waypoints.back().time;
  const long N = std::lround(T / h);

  // Reference segments: waypoint k-1 -> k along a quintic, for [x_p, phi, theta, l].
  const int nr = 3 + 3 * m_;
  std::vector<control::Quintic> segs;
  {
    VectorXd p(nr);
    p.head<3>() = opt_.start;  // the reference starts at the equilibrium, not at a perturbed state
    for (int i = 0; i < m_; ++i) {
      p[3 + i] = sys_.cables[static_cast<size_t>(i)].azimuth;
      p[3 + m_ + i] = sys_.cables[static_cast<size_t>(i)].inclination;
      p[3 + 2 * m_ + i] = l_start_[i];
    }
    double t_prev = 0.0;
    for (const Waypoint& w : opt_.waypoints) {
      VectorXd q = p;
      if (w.payload) q.head<3>() = *w.payload;
      if (w.azimuth) q.segment(3, m_) = *w.azimuth;
      if (w.inclination) q.segment(3 + m_, m_) = *w.inclination;
      if (w.lengths) q.segment(3 + 2 * m_, m_) = *w.lengths;
      segs.push_back({t_prev, std::max(w.time - t_prev, 1e-9), p, q});
      p = q;
      t_prev = w.time;
    }
    if (segs.empty()) segs.push_back({0.0, 1.0, p, p});
  }
  VectorXd rp(nr), rv(nr), ra(nr);
  control::TaskReference ref(km);
  auto eval_ref = [&](double t) {
    size_t s = 0;
    while (s + 1 < segs.size() && t >= segs[s].t0 + segs[s].T)
      ++s;
    segs[s].eval(t, rp, rv, ra);
    ref.pose.x_p = rp.head<3>();
    ref.xdot.head<3>() = rv.head<3>();
    ref.xddot.head<3>() = ra.head<3>();
    for (int i = 0; i < m_; ++i) {
      const int k = km.cable_col(i);
      const int idx[3] = {3 + i, 3 + m_ + i, 3 + 2 * m_ + i};
      ref.pose.phi[i] = rp[idx[0]];
      ref.pose.theta[i] = rp[idx[1]];
      ref.pose.l[i] = rp[idx[2]];
      for (int c = 0; c < 3; ++c) {
        ref.xdot[k + c] = rv[idx[c]];
        ref.xddot[k + c] = ra[idx[c]];
      }
    }
  };

  const control::Gains gains = control::Gains::from_cutoff(opt_.cutoff, opt_.damping);
  control::ThrustData td(dyn_);
  kinematics::Configuration cfg(m_), truth(m_);
  kinematics::Quadrotors quads(n_), true_quads(n_);
  VectorXd xdot_t = VectorXd::Zero(km.nt());
  std::vector<Vec3> f_des(static_cast<size_t>(n_));
  for (int j = 0; j < n_; ++j) {
    const Mat3 R = rotation_of(x_, quad_offset(j) + 6);
    f_des[static_cast<size_t>(j)] = R.col(2) * (dyn_.quads[static_cast<size_t>(j)].alloc *
                                                hover_fp_[static_cast<size_t>(j)])[0];
  }
  VectorXd t_expected = VectorXd::Zero(m_), tension = VectorXd::Zero(m_);
  std::vector<Vec3> cable_dir(static_cast<size_t>(m_), Vec3::UnitZ());

  // Latency: a ring of past states (allocated once).
  std::vector<VectorXd> ring(static_cast<size_t>(latency + 1), x_);
  std::mt19937 rng(opt_.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);

  Summary S;
  S.length_error_mean = S.length_error_std = S.length_error_max = VectorXd::Zero(m_);
  S.winch_saturation_time = VectorXd::Zero(m_);
  S.tension_min = VectorXd::Constant(m_, std::numeric_limits<double>::infinity());
  S.tension_max = VectorXd::Constant(m_, -std::numeric_limits<double>::infinity());
  Vec3 sum_p = Vec3::Zero(), sq_p = Vec3::Zero();
  VectorXd sum_l = VectorXd::Zero(m_), sq_l = VectorXd::Zero(m_);
  long samples = 0;

  auto fill_quads = [&](const VectorXd& x, kinematics::Quadrotors& qs) {
    for (int j = 0; j < n_; ++j) {
      const int o = quad_offset(j);
      qs.x[static_cast<size_t>(j)] = x.segment<3>(o);
      qs.v[static_cast<size_t>(j)] = x.segment<3>(o + 3);
      qs.R[static_cast<size_t>(j)] = rotation_of(x, o + 6);
      qs.omega[static_cast<size_t>(j)] = x.segment<3>(o + 10);
    }
  };

  Row row;
  row.x_q.resize(static_cast<size_t>(n_));
  row.v_q.resize(static_cast<size_t>(n_));
  row.q_q.resize(static_cast<size_t>(n_));
  row.l = row.l_desired = row.tension = row.winch_speed = VectorXd::Zero(m_);
  row.thrust = VectorXd::Zero(n_);
  const int wo = quad_offset(n_);

  long k = 0;
  for (; k <= N; ++k) {
    const double t = static_cast<double>(k) * h;
    ring[static_cast<size_t>(k % (latency + 1))] = x_;
    if (k % main_every == 0) {
      // Measurement (MoCap): the state `latency` ago, with noise on positions and velocities.
      // (before `latency` steps have passed, the ring still holds the initial state)
      const VectorXd& xmeas = ring[static_cast<size_t>((k + 1) % (latency + 1))];
      fill_quads(xmeas, quads);
      cfg.x_p = xmeas.head<3>();
      Vec3 vp = xmeas.segment<3>(3);
      if (opt_.noise_position > 0.0 || opt_.noise_velocity > 0.0) {
        for (int c = 0; c < 3; ++c) {
          cfg.x_p[c] += opt_.noise_position * gauss(rng);
          vp[c] += opt_.noise_velocity * gauss(rng);
        }
        for (int j = 0; j < n_; ++j) {
          for (int c = 0; c < 3; ++c) {
            quads.x[static_cast<size_t>(j)][c] += opt_.noise_position * gauss(rng);
            quads.v[static_cast<size_t>(j)][c] += opt_.noise_velocity * gauss(rng);
          }
        }
      }
      kinematics::cable_parameters(km, quads, cfg);
      kinematics::task_velocity(km, cfg, vp, Vec3::Zero(), quads, xdot_t);
      eval_ref(t);
      control::desired_thrust(dyn_, cfg, xdot_t, quads, ref, gains, td);
      for (int j = 0; j < n_; ++j)
        f_des[static_cast<size_t>(j)] = td.f.segment<3>(3 * Eigen::Index{j});
      t_expected = td.t;
      for (int i = 0; i < m_; ++i)
        cable_dir[static_cast<size_t>(i)] = model::cable_unit(cfg.phi[i], cfg.theta[i]);
      if (dyn_.has_winch) {
        for (int i = 0; i < m_; ++i) {
          const dynamics::WinchModel& wm = dyn_.winches[static_cast<size_t>(i)];
          bool sat = false;
          const double ld =
              control::winch_command(wm, ref.xdot[km.cable_col(i) + 2], ref.pose.l[i], cfg.l[i],
                                     opt_.winch_gain, t_expected[i], opt_.speed_fraction, sat);
          omega_cmd_[i] = ld / wm.drum_radius;
          if (sat && k < N) S.winch_saturation_time[i] += main_every * h;
        }
      }
      // Tracking errors from the true state (the simulator is its own perfect MoCap).
      truth.x_p = x_.head<3>();
      fill_quads(x_, true_quads);
      kinematics::cable_parameters(km, true_quads, truth);
      const Vec3 ep = truth.x_p - ref.pose.x_p;
      sum_p += ep;
      sq_p += ep.cwiseAbs2();
      S.payload_error_max = S.payload_error_max.cwiseMax(ep.cwiseAbs());
      for (int i = 0; i < m_; ++i) {
        const double el = truth.l[i] - ref.pose.l[i];
        sum_l[i] += el;
        sq_l[i] += el * el;
        S.length_error_max[i] = std::max(S.length_error_max[i], std::abs(el));
      }
      ++samples;
      if (!(ep.norm() < 10.0)) {
        S.diverged = true;
        break;
      }
    }
    if (k % att_every == 0) {
      bool clipped = false;
      for (int j = 0; j < n_; ++j) {
        const int o = quad_offset(j);
        const dynamics::QuadrotorModel& q = dyn_.quads[static_cast<size_t>(j)];
        const Mat3 R = rotation_of(x_, o + 6);
        const Vec3 wb = R.transpose() * x_.segment<3>(o + 10);
        Vec3 ff = Vec3::Zero();
        if (opt_.moment_feedforward) {
          // Expected moments about J of gravity and of the cables (tensions of eq:DM1).
          Vec3 M = (R * q.com).cross(Vec3(0.0, 0.0, -q.mass * dyn_.g0));
          for (int i = 0; i < m_; ++i) {
            if (km.quad_of[static_cast<size_t>(i)] == j) {
              M += (R * km.x_I[static_cast<size_t>(i)])
                       .cross(-t_expected[i] * cable_dir[static_cast<size_t>(i)]);
            }
          }
          ff = -(R.transpose() * M);
        }
        double fz = 0.0;
        Vec3 mom;
        control::attitude_control(f_des[static_cast<size_t>(j)], q.yaw, R, wb, q.inertia,
                                  opt_.attitude_cutoff, opt_.attitude_damping, ff, fz, mom);
        Eigen::Vector4d delivered;
        clipped =
            dynamics::allocate(q, fz, mom, f_p_[static_cast<size_t>(j)], delivered) || clipped;
      }
      if (clipped && k < N) S.propeller_saturation_time += att_every * h;
    }
    if (k % out_every == 0 && on_row) {
      derivative(x_, tmp_, &tension);
      row.t = t;
      row.x_p = x_.head<3>();
      row.v_p = x_.segment<3>(3);
      row.x_p_desired = ref.pose.x_p;
      for (int j = 0; j < n_; ++j) {
        const int o = quad_offset(j);
        row.x_q[static_cast<size_t>(j)] = x_.segment<3>(o);
        row.v_q[static_cast<size_t>(j)] = x_.segment<3>(o + 3);
        row.q_q[static_cast<size_t>(j)] = x_.segment<4>(o + 6);
        row.thrust[j] =
            (dyn_.quads[static_cast<size_t>(j)].alloc * f_p_[static_cast<size_t>(j)])[0];
      }
      fill_quads(x_, true_quads);
      truth.x_p = x_.head<3>();
      kinematics::cable_parameters(km, true_quads, truth);
      for (int i = 0; i < m_; ++i) {
        row.l[i] = truth.l[i];
        row.l_desired[i] = ref.pose.l[i];
        row.tension[i] = tension[i];
        row.winch_speed[i] = x_[wo + kWinch * i + 1];
      }
      on_row(row);
    }
    if (k == N) break;
    step_plant(&tension);  // tensions at the start of the step (RK4's first stage)
    S.tension_min = S.tension_min.cwiseMin(tension);
    S.tension_max = S.tension_max.cwiseMax(tension);
    if (!x_.allFinite()) {
      S.diverged = true;
      break;
    }
  }
  S.steps = k;
  S.simulated_time = static_cast<double>(k) * h;
  if (samples > 0) {
    const double ns = static_cast<double>(samples);
    S.payload_error_mean = sum_p / ns;
    S.payload_error_rms = (sq_p / ns).cwiseSqrt();
    S.payload_error_std = (sq_p / ns - S.payload_error_mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
    S.length_error_mean = sum_l / ns;
    S.length_error_std = (sq_l / ns - S.length_error_mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  }
  S.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return S;
}

}  // namespace vacts::sim
