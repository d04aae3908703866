// Geometry that closes (docs/model.md §10b): the closure rule of model::validate.
#include "vacts/model/closure.hpp"

#include <cmath>

#include "vacts/model/frames.hpp"
#include "vacts/model/placement.hpp"
#include "vacts/model/system.hpp"

namespace vacts::model {

namespace {

model::Vec3 attachment_of(const model::System& sys, const model::Cable& c) {
  return sys.payload.attachments[static_cast<std::size_t>(c.attachment)];
}

}  // namespace

double ClosureGap::gap() const {
  return std::abs(ends - points);
}

std::string ClosureGap::message() const {
  return "cables " + std::to_string(a) + " and " + std::to_string(b) + " of quadrotor " +
         std::to_string(quadrotor) +
         " do not meet: their ends (attachment + length x direction) are " + metres_text(ends) +
         " apart, their exit points on the quadrotor " + metres_text(points) + " (gap " +
         metres_text(gap()) + ", tolerance " + metres_text(tolerance) + ")";
}

ClosureGap closure_gap(const model::System& sys, int a, int b) {
  const model::Cable& ca = sys.cables[static_cast<std::size_t>(a)];
  const model::Cable& cb = sys.cables[static_cast<std::size_t>(b)];
  ClosureGap g;
  g.quadrotor = ca.quadrotor;
  g.a = a;
  g.b = b;
  // In F_p: R_p and x_p move both ends alike, so the distance needs no pose (docs/model.md §1).
  const model::Vec3 end_a =
      attachment_of(sys, ca) + ca.length * model::cable_unit(ca.azimuth, ca.inclination);
  const model::Vec3 end_b =
      attachment_of(sys, cb) + cb.length * model::cable_unit(cb.azimuth, cb.inclination);
  g.ends = (end_a - end_b).norm();
  // In F_j: R_j preserves the distance of two points fixed in F_j, so no attitude is needed.
  g.points = (model::attitude_free_exit(sys, a) - model::attitude_free_exit(sys, b)).norm();
  const model::QuadrotorSlot& q = sys.quadrotors[static_cast<std::size_t>(ca.quadrotor)];
  const bool tangent = sys.has_winch && q.winch.exit == model::ExitModel::tangent;
  g.tolerance = kClosureTolerance + (tangent ? 2.0 * q.winch.drum_radius : 0.0);
  return g;
}

std::optional<ClosureGap> first_open_pair(const model::System& sys) {
  const int m = sys.m();
  for (int j = 0; j < sys.n(); ++j) {
    int a = -1;
    int b = -1;
    for (int i = 0; i < m; ++i) {
      if (sys.cables[static_cast<std::size_t>(i)].quadrotor != j) continue;
      (a < 0 ? a : b) = i;
      if (b >= 0) break;
    }
    if (b < 0) continue;
    const ClosureGap g = closure_gap(sys, a, b);
    if (!g.closes()) return g;
  }
  return std::nullopt;
}

}  // namespace vacts::model
