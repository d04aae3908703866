// Piecewise-quintic reference of the closed-loop simulation; see reference.hpp.
#include "vacts/sim/reference.hpp"

#include <algorithm>

#include "vacts/model/frames.hpp"
#include "vacts/sim/simulation.hpp"

namespace vacts::sim {

using kinematics::Mat3;
using kinematics::Vec3;
using kinematics::VectorXd;

Mat3 attitude_matrix(const Vec3& rpy) {
  return model::rot_z(rpy[2]) * model::rot_y(rpy[1]) * model::rot_x(rpy[0]);
}

void attitude_rates(const Vec3& rpy, const Vec3& rate, const Vec3& acc, Vec3& omega, Vec3& alpha) {
  // The three elementary axes in F_0: e_z, R_z e_y, R_z R_y e_x; each turns with the angular
  // velocity of the frames before it, which gives alpha's cross terms.
  const Mat3 Rz = model::rot_z(rpy[2]);
  const Mat3 Rzy = Rz * model::rot_y(rpy[1]);
  const Vec3 ez = Vec3::UnitZ(), ey = Rz.col(1), ex = Rzy.col(0);
  const Vec3 w_z = rate[2] * ez, w_zy = w_z + rate[1] * ey;
  omega = w_zy + rate[0] * ex;
  alpha =
      acc[2] * ez + acc[1] * ey + rate[1] * w_z.cross(ey) + acc[0] * ex + rate[0] * w_zy.cross(ex);
}

Reference::Reference(const kinematics::Model& km, const Vec3& x0, const Vec3& rpy0,
                     const VectorXd& phi0, const VectorXd& theta0, const VectorXd& l0,
                     const std::vector<Waypoint>& waypoints)
    : m_(km.m), na_(km.rigid ? 3 : 0) {
  const int nr = 3 + na_ + 3 * m_;
  for (int i = 0; i < m_; ++i)
    cable_col_.push_back(km.cable_col(i));
  VectorXd p(nr);
  p.head<3>() = x0;  // the reference starts at the equilibrium, not at a perturbed state
  if (na_ > 0) p.segment<3>(3) = rpy0;
  p.segment(3 + na_, m_) = phi0;
  p.segment(3 + na_ + m_, m_) = theta0;
  p.segment(3 + na_ + 2 * m_, m_) = l0;
  double t_prev = 0.0;
  for (const Waypoint& w : waypoints) {
    VectorXd q = p;
    if (w.payload) q.head<3>() = *w.payload;
    if (w.attitude && na_ > 0) q.segment<3>(3) = *w.attitude;
    if (w.azimuth) q.segment(3 + na_, m_) = *w.azimuth;
    if (w.inclination) q.segment(3 + na_ + m_, m_) = *w.inclination;
    if (w.lengths) q.segment(3 + na_ + 2 * m_, m_) = *w.lengths;
    segs_.push_back({t_prev, std::max(w.time - t_prev, 1e-9), p, q});
    p = q;
    t_prev = w.time;
  }
  if (segs_.empty()) segs_.push_back({0.0, 1.0, p, p});
  p_ = v_ = a_ = VectorXd::Zero(nr);
}

void Reference::eval(double t, control::TaskReference& ref) {
  size_t s = 0;
  while (s + 1 < segs_.size() && t >= segs_[s].t0 + segs_[s].T)
    ++s;
  segs_[s].eval(t, p_, v_, a_);
  ref.pose.x_p = p_.head<3>();
  ref.xdot.head<3>() = v_.head<3>();
  ref.xddot.head<3>() = a_.head<3>();
  if (na_ > 0) {
    rpy_ = p_.segment<3>(3);
    ref.pose.R_p = attitude_matrix(rpy_);
    Vec3 w, al;
    attitude_rates(rpy_, v_.segment<3>(3), a_.segment<3>(3), w, al);
    ref.xdot.segment<3>(3) = w;
    ref.xddot.segment<3>(3) = al;
  }
  const int o = 3 + na_;
  for (int i = 0; i < m_; ++i) {
    const int k = cable_col_[static_cast<size_t>(i)];
    const int idx[3] = {o + i, o + m_ + i, o + 2 * m_ + i};
    ref.pose.phi[i] = p_[idx[0]];
    ref.pose.theta[i] = p_[idx[1]];
    ref.pose.l[i] = p_[idx[2]];
    for (int c = 0; c < 3; ++c) {
      ref.xdot[k + c] = v_[idx[c]];
      ref.xddot[k + c] = a_[idx[c]];
    }
  }
}

}  // namespace vacts::sim
