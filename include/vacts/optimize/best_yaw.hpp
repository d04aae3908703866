#pragma once
// Best quadrotor yaw per configuration (docs/optimize.md, docs/model.md §12b): maximise the
// capacity margin gamma (wrench::analyze, docs/model.md §5) over every quadrotor's yaw psi_j,
// the paper's open question ("optimize it as a function of the state").
//
// gamma is 2 pi periodic in each psi_j, bounded and piecewise smooth, with kinks where the
// limiting facet of W_a changes (coordinate ascent stalls on them: measured on the ACTS case
// study, 3.24 N against a grid point's 3.39 N). The search:
//  1. a joint coarse grid of `joint_grid` values per yaw (when joint_grid^n <= joint_budget);
//  2. NLopt SBPLX jointly over all yaws from its `local_starts` best points;
//  3. at the best point, for each j a 1-D grid of `grid` values over one period with the others
//     fixed; a better grid value restarts step 2 from it (at most `max_sweeps` times).
// What is certified: on return no 1-D grid value of any coordinate beats the reported gamma by
// more than `tolerance`. `lipschitz_estimate` is the largest |d gamma| / d psi seen between
// neighbouring values of those grids; if it bounds the true slope, each coordinate's own maximum
// exceeds the reported gamma by at most lipschitz_estimate x pi / grid (`gap_bound`). The joint
// maximum over all yaws is bracketed by the joint grid and the local searches, not certified.

#include <vector>

#include "vacts/model/system.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::optimize {

struct BestYawSettings {
  int joint_grid = 12;          ///< values per yaw of the joint coarse grid (30 deg)
  int joint_budget = 4096;      ///< skip the joint grid when joint_grid^n exceeds this
  int local_starts = 4;         ///< best grid points the joint local search starts from
  int local_evaluations = 400;  ///< budget of each joint local search
  int grid = 72;                ///< values of each coordinate-wise 1-D grid (5 deg)
  int max_sweeps = 6;
  double tolerance = 1e-9;  ///< N: a sweep that gains less ends the search
};

struct BestYaw {
  wrench::Status status = wrench::Status::error;  ///< of the analysis at the best yaws
  double capacity_margin = -model::kInf;          ///< gamma at the best yaws (N)
  double margin_at_start = -model::kInf;          ///< gamma at the System's own yaws (N)
  std::vector<double> yaw;                        ///< best psi_j (rad, in [-pi, pi))
  int analyses = 0;
  int sweeps = 0;
  double lipschitz_estimate = 0.0;  ///< N / rad, see the header comment
  double gap_bound = 0.0;           ///< N, lipschitz_estimate x pi / grid
};

/// Maximises gamma over every quadrotor's yaw. `sys` is the configuration (read only); `scratch`
/// receives it with the best yaws written (so a caller can analyse or tabulate it); `ws` must be
/// sized for sys's shape. Allocates nothing but `scratch`'s copy and the result's vector.
BestYaw best_yaw(const model::System& sys, model::System& scratch, wrench::Workspace& ws,
                 const BestYawSettings& settings = {});

}  // namespace vacts::optimize
