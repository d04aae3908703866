// Required wrench set and capacity margin (docs/model.md §5).
#include "vacts/wrench/capacity_margin.hpp"

#include <cmath>

#include "vacts/wrench/margin_kernel.hpp"

namespace vacts::wrench {

void required_wrench(const model::System& sys, int d, Vec6& center, Vec6& half) {
  center.setZero();
  half.setZero();
  center.head<3>() =
      required_force_t(sys.payload.mass, sys.gravity, Vec3(sys.required.external_force));
  half.head<3>() = sys.required.disturbance_force;
  if (d == 6) {
    const double L = sys.required.moment_scale;
    const Vec3 xc = sys.payload.orientation * sys.payload.com;
    center.tail<3>() =
        required_moment_t(sys.payload.mass, sys.gravity, xc, Vec3(sys.required.external_moment), L);
    half.tail<3>() = sys.required.disturbance_moment / L;
  }
  // -(0 + 0) is -0: adding +0 turns negative zeros into +0 so reports and tables print "0".
  center.array() += 0.0;
}

void required_box_vertices(int d, const Vec6& center, const Vec6& half, std::vector<Vec6>& out) {
  out.clear();
  int dims[6];
  int k = 0;
  for (int c = 0; c < d; ++c)
    if (half[c] > 0.0) dims[k++] = c;
  for (unsigned mask = 0; mask < (1u << k); ++mask) {
    Vec6 v = center;
    for (int b = 0; b < k; ++b)
      v[dims[b]] += ((mask >> b) & 1u) ? half[dims[b]] : -half[dims[b]];
    out.push_back(v);
  }
}

Margin capacity_margin(int d, const std::vector<Facet>& facets, const Vec6& center,
                       const Vec6& half) {
  Margin m;
  for (size_t j = 0; j < facets.size(); ++j) {
    const Facet& f = facets[j];
    const double g = facet_margin_t(d, f.normal, f.offset, center, half);
    if (g < m.gamma || m.facet < 0) {
      m.gamma = g;
      m.facet = static_cast<int>(j);
    }
  }
  if (m.facet >= 0) {
    // The worst box vertex moves along the facet normal: +half where n_c >= 0.
    const Facet& f = facets[static_cast<size_t>(m.facet)];
    unsigned mask = 0;
    int b = 0;
    for (int c = 0; c < d; ++c) {
      if (!(half[c] > 0.0)) continue;
      if (f.normal[c] >= 0.0) mask |= 1u << b;
      ++b;
    }
    m.vertex = static_cast<int>(mask);
  }
  return m;
}

}  // namespace vacts::wrench
