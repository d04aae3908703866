// The loops of a run: measurement and main loop (reference, eq:vactscontrollaw1 with the tension
// distribution of docs/model.md §13, eq:vactscontrollaw2), the attitude loop, the plant steps,
// the output rows and the summary; see simulation.hpp and docs/simulation.md.
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "state.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/sim/reference.hpp"
#include "vacts/sim/simulation.hpp"

namespace vacts::sim {
namespace {

using detail::rotation_of;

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

// Rotation vector (rad, F_0) of R_actual R_desired^T: the attitude error, actual - desired.
Vec3 attitude_error(const Mat3& actual, const Mat3& desired) {
  const Eigen::AngleAxisd aa(actual * desired.transpose());
  return aa.angle() * aa.axis();
}

}  // namespace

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

  VectorXd phi0(m_), theta0(m_);
  for (int i = 0; i < m_; ++i) {
    phi0[i] = sys_.cables[static_cast<size_t>(i)].azimuth;
    theta0[i] = sys_.cables[static_cast<size_t>(i)].inclination;
  }
  Reference reference(km, opt_.start, opt_.start_attitude, phi0, theta0, l_start_, opt_.waypoints);
  control::TaskReference ref(km);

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
  VectorXd w_des = VectorXd::Zero(km.payload_dofs()), t_dist = VectorXd::Zero(m_);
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
  detail::ErrorStats pos_err, att_err;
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
      Vec3 vp = xmeas.segment<3>(3), wp = Vec3::Zero();
      if (rigid_) {
        cfg.R_p = rotation_of(xmeas, 6);
        wp = xmeas.segment<3>(10);
      }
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
      kinematics::task_velocity(km, cfg, vp, wp, quads, xdot_t);
      reference.eval(t, ref);
      control::desired_thrust(dyn_, cfg, xdot_t, quads, ref, gains, td);
      if (rigid_) {
        // eq:vactscontrollaw1's tensions W^+ (M_p a + c) replaced by the distribution that keeps
        // every cable above its floor (docs/model.md §13): the payload wrench is the same, only
        // the share of the cables changes, and the quadrotors' thrusts follow it through U.
        w_des.noalias() = td.dyn.Mp * td.acc.head(6);
        w_des += td.dyn.c;
        const control::TensionResult tr =
            control::distribute_tensions(td.dyn.W, w_des, t_floor_, qp_, t_dist);
        S.tension_iterations_max = std::max(S.tension_iterations_max, tr.iterations);
        if (tr.status != control::TensionStatus::optimal) {
          if (k < N) S.tension_infeasible_time += main_every * h;
        }
        td.t -= t_dist;
        td.f.noalias() -= td.dyn.U * td.t;
        td.t = t_dist;
      }
      for (int j = 0; j < n_; ++j)
        f_des[static_cast<size_t>(j)] = td.f.segment<3>(3 * Eigen::Index{j});
      t_expected = td.t;
      for (int i = 0; i < m_; ++i) {
        cable_dir[static_cast<size_t>(i)] = model::cable_unit(cfg.phi[i], cfg.theta[i]);
        if (rigid_) cable_dir[static_cast<size_t>(i)] = cfg.R_p * cable_dir[static_cast<size_t>(i)];
      }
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
      if (rigid_) truth.R_p = rotation_of(x_, 6);
      fill_quads(x_, true_quads);
      kinematics::cable_parameters(km, true_quads, truth);
      const Vec3 ep = truth.x_p - ref.pose.x_p;
      pos_err.add(ep);
      Vec3 eR = Vec3::Zero();
      if (rigid_) {
        eR = attitude_error(truth.R_p, ref.pose.R_p);
        att_err.add(eR);
      }
      for (int i = 0; i < m_; ++i) {
        const double el = truth.l[i] - ref.pose.l[i];
        sum_l[i] += el;
        sq_l[i] += el * el;
        S.length_error_max[i] = std::max(S.length_error_max[i], std::abs(el));
      }
      ++samples;
      if (!(ep.norm() < 10.0) || !(eR.norm() < 1.5)) {  // 10 m or ~86 deg away: diverged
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
          // Expected moments about J of gravity and of the cables (the tensions the controller
          // distributed: the paper's conclusion, point (v)).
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
      if (rigid_) {
        row.q_p = x_.segment<4>(6);
        row.w_p = x_.segment<3>(10);
        row.attitude_desired = reference.attitude();
      }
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
      if (rigid_) truth.R_p = rotation_of(x_, 6);
      kinematics::cable_parameters(km, true_quads, truth);
      for (int i = 0; i < m_; ++i) {
        row.l[i] = truth.l[i];
        row.l_desired[i] = ref.pose.l[i];
        row.tension[i] = tension[i];
        row.winch_speed[i] = x_[winch_offset(i) + 1];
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
  pos_err.finish(S.payload_error_mean, S.payload_error_std, S.payload_error_rms,
                 S.payload_error_max);
  att_err.finish(S.attitude_error_mean, S.attitude_error_std, S.attitude_error_rms,
                 S.attitude_error_max);
  if (samples > 0) {
    const double ns = static_cast<double>(samples);
    S.length_error_mean = sum_l / ns;
    S.length_error_std = (sq_l / ns - S.length_error_mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  }
  S.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return S;
}

}  // namespace vacts::sim
