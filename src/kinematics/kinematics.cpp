// Geometric and kinematic models (paper section 2; see kinematics.hpp for the vector layouts).
#include "vacts/kinematics/kinematics.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "vacts/model/frames.hpp"

namespace vacts::kinematics {

using model::Vec3;

Model make_model(const model::System& sys) {
  Model model;
  model.n = sys.n();
  model.m = sys.m();
  model.rigid = sys.payload.type == model::PayloadType::rigid;
  model.cables_on.assign(static_cast<size_t>(model.n), 0);
  for (int i = 0; i < model.m; ++i) {
    const model::Cable& c = sys.cables[static_cast<size_t>(i)];
    if (c.quadrotor < 0 || c.quadrotor >= model.n) {
      throw std::invalid_argument("cable " + std::to_string(i) + " names quadrotor " +
                                  std::to_string(c.quadrotor) + " of " + std::to_string(model.n));
    }
    model.quad_of.push_back(c.quadrotor);
    ++model.cables_on[static_cast<size_t>(c.quadrotor)];
    Vec3 xb = Vec3::Zero();
    if (model.rigid) {
      if (c.attachment < 0 || c.attachment >= static_cast<int>(sys.payload.attachments.size())) {
        throw std::invalid_argument("cable " + std::to_string(i) + " names attachment " +
                                    std::to_string(c.attachment) + " that does not exist");
      }
      xb = sys.payload.attachments[static_cast<size_t>(c.attachment)];
    }
    model.x_B.push_back(xb);
    const Vec3 v = sys.payload.orientation * model::cable_unit(c.azimuth, c.inclination);
    model.x_I.push_back(coincident_point(sys, i, v, Mat3::Identity()));
  }
  return model;
}

Data::Data(const Model& model)
    : A(MatrixXd::Zero(3 * Eigen::Index{model.m}, model.nt())),
      B(MatrixXd::Zero(3 * Eigen::Index{model.m}, model.nq())),
      Bpinv(MatrixXd::Zero(model.nq(), 3 * Eigen::Index{model.m})),
      J(MatrixXd::Zero(model.nt(), model.nq())),
      a(VectorXd::Zero(model.nt())),
      rhs(VectorXd::Zero(3 * Eigen::Index{model.m})),
      b(VectorXd::Zero(3 * Eigen::Index{model.m})),
      cod(3 * Eigen::Index{model.m}, model.nt()) {
  // B and B^+ do not depend on the configuration (eq:B): fill them once. B^T B = diag(s_j I_3),
  // so B^+ = (B^T B)^{-1} B^T averages the rows of the cables of each quadrotor.
  for (int i = 0; i < model.m; ++i) {
    const int j = model.quad_of[static_cast<size_t>(i)];
    B.block<3, 3>(3 * Eigen::Index{i}, 3 * Eigen::Index{j}).setIdentity();
    Bpinv.block<3, 3>(3 * Eigen::Index{j}, 3 * Eigen::Index{i}) =
        Mat3::Identity() / static_cast<double>(model.cables_on[static_cast<size_t>(j)]);
  }
}

void quadrotor_positions(const Model& model, const Configuration& cfg, Quadrotors& quads) {
  std::vector<bool> done(static_cast<size_t>(model.n), false);  // n small; outside hot loops
  for (int i = 0; i < model.m; ++i) {
    const int j = model.quad_of[static_cast<size_t>(i)];
    if (done[static_cast<size_t>(j)]) continue;
    done[static_cast<size_t>(j)] = true;
    const Vec3 u = model::cable_unit(cfg.phi[i], cfg.theta[i]);
    quads.x[static_cast<size_t>(j)] =
        cfg.x_p + cfg.R_p * (model.x_B[static_cast<size_t>(i)] + cfg.l[i] * u) -
        quads.R[static_cast<size_t>(j)] * model.x_I[static_cast<size_t>(i)];
  }
}

bool cable_parameters(const Model& model, const Quadrotors& quads, Configuration& cfg) {
  bool ok = true;
  for (int i = 0; i < model.m; ++i) {
    const auto j = static_cast<size_t>(model.quad_of[static_cast<size_t>(i)]);
    const Vec3 r = quads.x[j] + quads.R[j] * model.x_I[static_cast<size_t>(i)] - cfg.x_p -
                   cfg.R_p * model.x_B[static_cast<size_t>(i)];
    const Vec3 rp = cfg.R_p.transpose() * r;
    const double l = rp.norm();
    if (!(l > 0.0)) {
      ok = false;
      continue;
    }
    cfg.l[i] = l;
    cfg.theta[i] = std::acos(std::clamp(rp.z() / l, -1.0, 1.0));
    cfg.phi[i] = std::atan2(rp.y(), rp.x());
  }
  return ok;
}

void task_velocity(const Model& model, const Configuration& cfg, const Vec3& v_p,
                   const Vec3& omega_p, const Quadrotors& quads, VectorXd& xdot_t) {
  xdot_t.head<3>() = v_p;
  const Vec3 w_p = model.rigid ? omega_p : Vec3::Zero();
  if (model.rigid) xdot_t.segment<3>(3) = w_p;
  for (int i = 0; i < model.m; ++i) {
    const auto j = static_cast<size_t>(model.quad_of[static_cast<size_t>(i)]);
    const Vec3 xI = quads.R[j] * model.x_I[static_cast<size_t>(i)];
    const Vec3 xB = cfg.R_p * model.x_B[static_cast<size_t>(i)];
    const Vec3 r = quads.x[j] + xI - cfg.x_p - xB;
    const Vec3 rdot = quads.v[j] + quads.omega[j].cross(xI) - v_p - w_p.cross(xB);
    // Rate of rho = l u seen in F_p (eq:KM with the payload rotation removed).
    const Vec3 rho_dot = cfg.R_p.transpose() * (rdot - w_p.cross(r));
    const Vec3 u = model::cable_unit(cfg.phi[i], cfg.theta[i]);
    const Eigen::Matrix<double, 3, 2> C = model::cable_unit_jacobian(cfg.phi[i], cfg.theta[i]);
    const double ldot = u.dot(rho_dot);
    const Vec3 w = (rho_dot - ldot * u) / cfg.l[i];  // = C [phidot, thetadot]
    // C's columns are orthogonal with norms sin(theta) and 1: C^+ w by projections.
    const double s2 = C.col(0).squaredNorm();
    const int k = model.cable_col(i);
    xdot_t[k] = s2 > 1e-24 ? C.col(0).dot(w) / s2 : 0.0;
    xdot_t[k + 1] = C.col(1).dot(w);
    xdot_t[k + 2] = ldot;
  }
}

void jacobians(const Model& model, const Configuration& cfg, Data& data) {
  for (int i = 0; i < model.m; ++i) {
    const Vec3 u = model::cable_unit(cfg.phi[i], cfg.theta[i]);
    auto rows = data.A.middleRows(3 * Eigen::Index{i}, 3);
    rows.leftCols<3>().setIdentity();
    if (model.rigid) {  // A_i2 = [R_p (x_B + l u)]_x^T
      rows.middleCols<3>(3) =
          model::skew(cfg.R_p * (model.x_B[static_cast<size_t>(i)] + cfg.l[i] * u)).transpose();
    }
    const int k = model.cable_col(i);
    rows.middleCols<2>(k) =
        cfg.l[i] * cfg.R_p * model::cable_unit_jacobian(cfg.phi[i], cfg.theta[i]);
    rows.col(k + 2) = cfg.R_p * u;
  }
}

namespace {

// eq:a's bracket: omega_j x (R_j x_I) per cable (xdot_I = 0, see the header).
void drift_rhs(const Model& model, const Quadrotors& quads, Data& data) {
  for (int i = 0; i < model.m; ++i) {
    const auto j = static_cast<size_t>(model.quad_of[static_cast<size_t>(i)]);
    data.rhs.segment<3>(3 * Eigen::Index{i}) =
        quads.omega[j].cross(quads.R[j] * model.x_I[static_cast<size_t>(i)]);
  }
}

}  // namespace

bool first_order(const Model& model, const Configuration& cfg, const Quadrotors& quads,
                 Data& data) {
  jacobians(model, cfg, data);
  drift_rhs(model, quads, data);
  // Relative rank threshold: entries of A are O(1) and O(l); 1e-10 separates true rank loss.
  data.cod.setThreshold(1e-10);
  data.cod.compute(data.A);
  data.J.noalias() = data.cod.solve(data.B);  // A^+ B, minimum-norm (A is wide: under-determined)
  data.a.noalias() = data.cod.solve(data.rhs);
  return data.cod.rank() == std::min<Eigen::Index>(data.A.rows(), data.A.cols());
}

bool first_order_sparse(const Model& model, const Configuration& cfg, const Quadrotors& quads,
                        Data& data) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(model.m) * (model.rigid ? 21 : 12));
  for (int i = 0; i < model.m; ++i) {
    const Vec3 u = model::cable_unit(cfg.phi[i], cfg.theta[i]);
    const int k = model.cable_col(i);
    Eigen::Matrix<double, 3, 3> cab;
    cab.leftCols<2>() = cfg.l[i] * cfg.R_p * model::cable_unit_jacobian(cfg.phi[i], cfg.theta[i]);
    cab.col(2) = cfg.R_p * u;
    const Mat3 a2 =
        model::skew(cfg.R_p * (model.x_B[static_cast<size_t>(i)] + cfg.l[i] * u)).transpose();
    for (int r = 0; r < 3; ++r) {
      trip.emplace_back(3 * i + r, r, 1.0);
      for (int c = 0; c < 3; ++c) {
        if (model.rigid) trip.emplace_back(3 * i + r, 3 + c, a2(r, c));
        trip.emplace_back(3 * i + r, k + c, cab(r, c));
      }
    }
  }
  Eigen::SparseMatrix<double> A(3 * Eigen::Index{model.m}, model.nt());
  A.setFromTriplets(trip.begin(), trip.end());
  data.A = MatrixXd(A);
  drift_rhs(model, quads, data);
  const Eigen::SparseMatrix<double> AAt = A * A.transpose();
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> chol(AAt);
  if (chol.info() != Eigen::Success) return false;
  const MatrixXd Y = chol.solve(data.B);
  const VectorXd y = chol.solve(data.rhs);
  if (chol.info() != Eigen::Success) return false;
  data.J.noalias() = A.transpose() * Y;
  data.a.noalias() = A.transpose() * y;
  return true;
}

void second_order(const Model& model, const Configuration& cfg, const VectorXd& xdot_t,
                  const Quadrotors& quads, Data& data) {
  const Vec3 w_p = model.rigid ? Vec3(xdot_t.segment<3>(3)) : Vec3::Zero();
  for (int i = 0; i < model.m; ++i) {
    const int k = model.cable_col(i);
    const double ph = cfg.phi[i], th = cfg.theta[i], l = cfg.l[i];
    const double pd = xdot_t[k], td = xdot_t[k + 1], ld = xdot_t[k + 2];
    const double cp = std::cos(ph), sp = std::sin(ph), ct = std::cos(th), st = std::sin(th);
    const Vec3 u = model::cable_unit(ph, th);
    const Vec3 Ca = model::cable_unit_jacobian(ph, th) * Eigen::Vector2d(pd, td);
    // Cdot [phidot, thetadot] = u_phiphi phidot^2 + 2 u_phitheta phidot thetadot + u_thth
    // thetadot^2.
    const Vec3 Cda = Vec3(-cp * st, -sp * st, 0.0) * pd * pd +
                     2.0 * Vec3(-sp * ct, cp * ct, 0.0) * pd * td +
                     Vec3(-cp * st, -sp * st, -ct) * td * td;
    const Vec3 rho = cfg.R_p * (model.x_B[static_cast<size_t>(i)] + l * u);
    const auto j = static_cast<size_t>(model.quad_of[static_cast<size_t>(i)]);
    const Vec3 xI = quads.R[j] * model.x_I[static_cast<size_t>(i)];
    const Vec3& wj = quads.omega[j];
    // eq:bi with xdot_I = xddot_I = 0.
    data.b.segment<3>(3 * Eigen::Index{i}) =
        w_p.cross(w_p.cross(rho)) + 2.0 * ld * w_p.cross(cfg.R_p * u) + 2.0 * ld * (cfg.R_p * Ca) +
        2.0 * l * w_p.cross(cfg.R_p * Ca) + l * (cfg.R_p * Cda) - quads.alpha[j].cross(xI) -
        wj.cross(wj.cross(xI));
  }
}

}  // namespace vacts::kinematics
