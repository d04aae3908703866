#include "vacts/model/system.hpp"

#include "vacts/model/frames.hpp"

namespace vacts::model {

int cables_on(const System& sys, int j) {
  int s = 0;
  for (const Cable& c : sys.cables)
    s += (c.quadrotor == j) ? 1 : 0;
  return s;
}

int polygon_quadrotors(const System& sys) {
  int n = 0;
  for (int j = 0; j < sys.n(); ++j)
    n += cables_on(sys, j) == 2 ? 1 : 0;
  return n;
}

std::vector<int> cable_indices_on(const System& sys, int j) {
  std::vector<int> idx;
  for (int i = 0; i < sys.m(); ++i)
    if (sys.cables[static_cast<size_t>(i)].quadrotor == j) idx.push_back(i);
  return idx;
}

double quadrotor_mass(const System& sys, int j) {
  const QuadrotorSlot& q = sys.quadrotors[static_cast<size_t>(j)];
  if (!sys.has_winch) return q.body.mass;
  return q.body.mass + cables_on(sys, j) * q.winch.mass;
}

Vec3 quadrotor_com(const System& sys, int j) {
  const QuadrotorSlot& q = sys.quadrotors[static_cast<size_t>(j)];
  if (!sys.has_winch) return q.body.com;
  // x_G by the core's formula (model::quadrotor_com_t, docs/model.md §2) over j's cables.
  std::vector<Vec3> xw;
  std::vector<Mat3> Rw;
  for (const Cable& c : sys.cables) {
    if (c.quadrotor != j) continue;
    xw.push_back(c.mount.offset);
    Rw.push_back(mount_rotation(c.mount));
  }
  double mass = 0.0;
  return quadrotor_com_t(q.body.mass, q.body.com, q.winch.mass, q.winch.com, xw.data(), Rw.data(),
                         static_cast<int>(xw.size()), mass);
}

Vec3 coincident_point(const System& sys, int i, const Vec3& v, const Mat3& R_j) {
  const Cable& c = sys.cables[static_cast<size_t>(i)];
  const QuadrotorSlot& q = sys.quadrotors[static_cast<size_t>(c.quadrotor)];
  if (!sys.has_winch) return q.attach;
  const WinchParams& w = q.winch;
  if (w.exit == ExitModel::fixed) return w.point;
  // Tangent exit: the core's coincident point (tangent_exit_point, docs/model.md §3).
  const Mat3 R_w = mount_rotation(c.mount);
  double dperp = 0.0;
  return tangent_exit_point<double>(R_w, c.mount.offset, R_j.transpose() * v, w.axial_offset,
                                    w.drum_radius, static_cast<double>(w.side), dperp);
}

}  // namespace vacts::model
