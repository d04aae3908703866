// Dynamic models (paper section 2.C); see dynamics.hpp.
#include "vacts/dynamics/dynamics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "vacts/model/frames.hpp"
#include "vacts/model/propeller.hpp"

namespace vacts::dynamics {
namespace {

// Inertia of a point mass `mass` at p about the origin (kg m^2).
Mat3 point_inertia(double mass, const Vec3& p) {
  return mass * (p.squaredNorm() * Mat3::Identity() - p * p.transpose());
}

}  // namespace

Model make_model(const model::System& sys) {
  Model model;
  model.kin = kinematics::make_model(sys);
  model.g0 = sys.gravity;
  model.m_p = sys.payload.mass;
  model.has_winch = sys.has_winch;
  model.f_e = sys.required.external_force;
  model.m_e = sys.required.external_moment;
  if (model.kin.rigid) {
    model.x_C = sys.payload.com;
    model.I_p = sys.payload.inertia.asDiagonal();
  }
  for (int j = 0; j < sys.n(); ++j) {
    const model::QuadrotorSlot& slot = sys.quadrotors[static_cast<size_t>(j)];
    QuadrotorModel q;
    q.mass = model::quadrotor_mass(sys, j);
    q.com = model::quadrotor_com(sys, j);
    q.inertia = Mat3(slot.body.inertia.asDiagonal()) + point_inertia(slot.body.mass, slot.body.com);
    if (sys.has_winch) {
      for (const model::Cable& c : sys.cables) {
        if (c.quadrotor == j) {
          q.inertia += point_inertia(
              slot.winch.mass, c.mount.offset + model::mount_rotation(c.mount) * slot.winch.com);
        }
      }
    }
    const double kappa = slot.body.k_f > 0.0 ? slot.body.k_m / slot.body.k_f : 0.0;
    q.alloc = model::allocation_matrix(slot.body.arm_length, kappa);
    q.alloc_inv = model::allocation_inverse(slot.body.arm_length, kappa);
    q.f_min = slot.body.thrust_min;
    q.f_max = slot.body.thrust_max;
    q.yaw = slot.yaw;
    model.quads.push_back(q);
  }
  for (int i = 0; i < sys.m(); ++i) {
    WinchModel w;
    if (sys.has_winch) {
      const model::Cable& c = sys.cables[static_cast<size_t>(i)];
      const model::WinchParams& p = sys.quadrotors[static_cast<size_t>(c.quadrotor)].winch;
      w.drum_radius = p.drum_radius;
      w.drum_inertia = p.drum_inertia;
      w.torque_max = p.torque_max;
      w.speed_max = p.speed_max;
      w.lever = p.drum_radius;
      if (p.exit == model::ExitModel::tangent) {
        // tau = t r_d |d_perp| (docs/model.md §3), at the model's level attitude (R_j = I).
        const Vec3 v = sys.payload.orientation * model::cable_unit(c.azimuth, c.inclination);
        double dperp = 0.0;
        model::tangent_exit_point<double>(model::mount_rotation(c.mount), c.mount.offset, v,
                                          p.axial_offset, p.drum_radius,
                                          static_cast<double>(p.side), dperp);
        w.lever = p.drum_radius * dperp;
      }
    }
    model.winches.push_back(w);
  }
  return model;
}

Data::Data(const Model& model)
    : kin(model.kin),
      W(MatrixXd::Zero(model.kin.payload_dofs(), model.kin.m)),
      Wpinv(MatrixXd::Zero(model.kin.m, model.kin.payload_dofs())),
      Mp(MatrixXd::Zero(model.kin.payload_dofs(), model.kin.payload_dofs())),
      c(VectorXd::Zero(model.kin.payload_dofs())),
      U(MatrixXd::Zero(model.kin.nq(), model.kin.m)),
      Mq(MatrixXd::Zero(model.kin.nq(), model.kin.nq())),
      d(VectorXd::Zero(model.kin.nq())),
      Dq(MatrixXd::Zero(model.kin.nq(), model.kin.nt())),
      Gq(VectorXd::Zero(model.kin.nq())),
      WpMp(MatrixXd::Zero(model.kin.m, model.kin.nt())),
      cod(model.kin.payload_dofs(), model.kin.m) {
  for (int j = 0; j < model.kin.n; ++j) {
    Mq.block<3, 3>(3 * Eigen::Index{j}, 3 * Eigen::Index{j}) =
        model.quads[static_cast<size_t>(j)].mass * Mat3::Identity();
    d.segment<3>(3 * Eigen::Index{j}) =
        Vec3(0.0, 0.0, model.quads[static_cast<size_t>(j)].mass * model.g0);
  }
}

bool payload_terms(const Model& model, const kinematics::Configuration& cfg, const Vec3& omega_p,
                   Data& data) {
  const kinematics::Model& km = model.kin;
  const Vec3 g(0.0, 0.0, -model.g0);
  for (int i = 0; i < km.m; ++i) {
    const Vec3 u = model::cable_unit(cfg.phi[i], cfg.theta[i]);
    data.W.block<3, 1>(0, i) = cfg.R_p * u;
    if (km.rigid) data.W.block<3, 1>(3, i) = cfg.R_p * km.x_B[static_cast<size_t>(i)].cross(u);
  }
  data.Mp.topLeftCorner<3, 3>() = model.m_p * Mat3::Identity();
  data.c.head<3>() = -model.m_p * g - model.f_e;
  if (km.rigid) {
    const Mat3 Iw = cfg.R_p * model.I_p * cfg.R_p.transpose();
    data.Mp.bottomRightCorner<3, 3>() = Iw;
    data.c.tail<3>() =
        omega_p.cross(Iw * omega_p) - (cfg.R_p * model.x_C).cross(model.m_p * g) - model.m_e;
  }
  data.cod.setThreshold(1e-10);
  data.cod.compute(data.W);
  data.Wpinv = data.cod.pseudoInverse();
  return data.cod.rank() == std::min<Eigen::Index>(data.W.rows(), data.W.cols());
}

void tensions(const Data& data, const VectorXd& acc, VectorXd& t) {
  t.noalias() = data.Wpinv * (data.Mp * acc + data.c);
}

bool inverse_dynamics(const Model& model, const kinematics::Configuration& cfg,
                      const VectorXd& xdot_t, const kinematics::Quadrotors& quads, Data& data) {
  const kinematics::Model& km = model.kin;
  const bool ok_a = kinematics::first_order(km, cfg, quads, data.kin);
  kinematics::second_order(km, cfg, xdot_t, quads, data.kin);
  const Vec3 omega_p = km.rigid ? Vec3(xdot_t.segment<3>(3)) : Vec3::Zero();
  const bool ok_w = payload_terms(model, cfg, omega_p, data);
  data.U.setZero();
  for (int i = 0; i < km.m; ++i) {
    data.U.block<3, 1>(3 * Eigen::Index{km.quad_of[static_cast<size_t>(i)]}, i) =
        data.W.block<3, 1>(0, i);
  }
  const int np = km.payload_dofs();
  data.WpMp.leftCols(np).noalias() = data.Wpinv * data.Mp;
  // D_q = M_q B^+ A + U W^+ [M_p 0]; M_q is diagonal per quadrotor, applied blockwise.
  data.Dq.noalias() = data.kin.Bpinv * data.kin.A;
  for (int j = 0; j < km.n; ++j)
    data.Dq.middleRows<3>(3 * Eigen::Index{j}) *= model.quads[static_cast<size_t>(j)].mass;
  data.Dq.noalias() += data.U * data.WpMp;
  data.Gq.noalias() = data.kin.Bpinv * data.kin.b;
  for (int j = 0; j < km.n; ++j)
    data.Gq.segment<3>(3 * Eigen::Index{j}) *= model.quads[static_cast<size_t>(j)].mass;
  data.Gq.noalias() += data.U * (data.Wpinv * data.c);
  data.Gq += data.d;
  return ok_a && ok_w;
}

double drum_acceleration(const WinchModel& w, double motor_torque, double tension) {
  return (motor_torque + w.lever * tension) / w.drum_inertia;
}

double available_torque(const WinchModel& w, double omega, double torque) {
  if (!(w.speed_max > 0.0) || omega * torque <= 0.0) return w.torque_max;
  return w.torque_max * std::max(0.0, 1.0 - std::abs(omega) / w.speed_max);
}

void quadrotor_accelerations(const QuadrotorModel& q, const Mat3& R, const Vec3& omega,
                             const Vec3& F, const Vec3& M, Vec3& xddot, Vec3& alpha) {
  const Vec3 r = R * q.com;
  const Mat3 IJ = R * q.inertia * R.transpose();
  Eigen::Matrix<double, 6, 6> K;
  K.topLeftCorner<3, 3>() = q.mass * Mat3::Identity();
  K.topRightCorner<3, 3>() = -q.mass * model::skew(r);
  K.bottomLeftCorner<3, 3>() = q.mass * model::skew(r);
  K.bottomRightCorner<3, 3>() = IJ;
  Eigen::Matrix<double, 6, 1> rhs;
  rhs.head<3>() = F - q.mass * omega.cross(omega.cross(r));
  rhs.tail<3>() = M - omega.cross(IJ * omega);
  // K is the spatial inertia about J: symmetric positive definite, so LLT is exact and cheap.
  const Eigen::Matrix<double, 6, 1> acc = K.llt().solve(rhs);
  xddot = acc.head<3>();
  alpha = acc.tail<3>();
}

bool allocate(const QuadrotorModel& q, double fz, const Vec3& moment, Vec4& f_p, Vec4& delivered) {
  Vec4 demand;
  demand << fz, moment;
  f_p.noalias() = q.alloc_inv * demand;
  bool clipped = false;
  for (int k = 0; k < 4; ++k) {
    const double c = std::clamp(f_p[k], q.f_min, q.f_max);
    clipped = clipped || c != f_p[k];
    f_p[k] = c;
  }
  delivered.noalias() = q.alloc * f_p;
  return clipped;
}

}  // namespace vacts::dynamics
