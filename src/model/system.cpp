#include "vacts/model/system.hpp"

#include "vacts/model/frames.hpp"

namespace vacts::model {

int cables_on(const System& sys, int j) {
  int s = 0;
  for (const Cable& c : sys.cables) s += (c.quadrotor == j) ? 1 : 0;
  return s;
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
  Vec3 moment = q.body.mass * q.body.com;
  double mass = q.body.mass;
  for (const Cable& c : sys.cables) {
    if (c.quadrotor != j) continue;
    moment += q.winch.mass * (c.mount.offset + mount_rotation(c.mount) * q.winch.com);
    mass += q.winch.mass;
  }
  return moment / mass;
}

}  // namespace vacts::model
