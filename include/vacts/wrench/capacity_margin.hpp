#pragma once
// Required wrench set and capacity margin (docs/model.md §5; Ruiz et al., ARACHNIS; as CASPR).

#include <vector>

#include "vacts/model/system.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::wrench {

/// Wrench-space dimension of a System: 3 for a point mass, 6 for a rigid payload.
inline int wrench_dimension(const model::System& sys) {
  return sys.payload.type == model::PayloadType::rigid ? 6 : 3;
}

/// The wrench the cables must supply, w_r = -[m_p g + f_e ; ((R_p x_C) x m_p g + m_e)/L] with
/// g = [0, 0, -g0] (N; N m / L in rows 4-6, 6-D only), and the half-widths of the disturbance box
/// (force N, moment N m / L). Components beyond d are zero.
void required_wrench(const model::System& sys, int d, Vec6& center, Vec6& half);

/// The 2^k vertices of the disturbance box (k = number of non-zero half-widths; duplicates of
/// zero half-widths removed), appended to `out` after clear. Vertex index bit b (b-th non-zero
/// half-width in component order) set means +half, clear means -half.
void required_box_vertices(int d, const Vec6& center, const Vec6& half, std::vector<Vec6>& out);

struct Margin {
  double gamma = -model::kInf;  ///< min_k min_j (d_j - n_j . w_r,k)
  int facet = -1;               ///< limiting facet
  int vertex = -1;              ///< limiting box vertex (index as required_box_vertices)
};

/// gamma = min_j (d_j - n_j . w_r - sum_c |n_jc| half_c), the closed form of the minimum over the
/// box vertices for each facet. Empty facet list -> gamma = -inf.
Margin capacity_margin(int d, const std::vector<Facet>& facets, const Vec6& center,
                       const Vec6& half);

}  // namespace vacts::wrench
