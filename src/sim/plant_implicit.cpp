// Implicit midpoint integrator of the plant (docs/simulation.md): x+ = x + h f((x + x+)/2) solved
// by a modified Newton iteration whose matrix I - h/2 J is sparse (a quadrotor's state couples
// only with the payload's and its own winches') and factorised by SuiteSparse SPQR; see
// simulation.hpp.
#include <Eigen/SPQRSupport>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vacts/sim/simulation.hpp"

namespace vacts::sim {

struct ImplicitWork {
  Eigen::SparseMatrix<double> M;  // I - h/2 J (N x N)
  Eigen::SPQR<Eigen::SparseMatrix<double>> solver;
  std::vector<Eigen::Triplet<double>> triplets;
  VectorXd f0, f1, xp, xm, y, G, delta;
  long since = -1;  // steps since the last Jacobian (-1: none yet)
  Simulation::ImplicitStats stats;
};

Simulation::ImplicitStats Simulation::implicit_stats() const {
  return implicit_ ? implicit_->stats : ImplicitStats{};
}

void Simulation::implicit_jacobian(const VectorXd& xm) {
  // J by forward differences, column by column (N derivative calls). Entries of states that do
  // not interact come out exactly zero (the same arithmetic on unchanged inputs), so the sparsity
  // pattern is the plant's own; only nonzeros enter the sparse matrix.
  ImplicitWork& w = *implicit_;
  const auto N = static_cast<int>(xm.size());
  const double h = opt_.step;
  derivative(xm, w.f0);
  w.triplets.clear();
  w.xp = xm;
  for (int k = 0; k < N; ++k) {
    const double d = 1e-7 * (1.0 + std::abs(xm[k]));
    w.xp[k] = xm[k] + d;
    derivative(w.xp, w.f1);
    w.xp[k] = xm[k];
    for (int r = 0; r < N; ++r) {
      const double jr = (w.f1[r] - w.f0[r]) / d;
      if (jr != 0.0) w.triplets.emplace_back(r, k, -0.5 * h * jr);
    }
    w.triplets.emplace_back(k, k, 1.0);
  }
  w.M.resize(N, N);
  w.M.setFromTriplets(w.triplets.begin(), w.triplets.end());  // sums the diagonal duplicates
  w.solver.compute(w.M);
  w.since = 0;
  ++w.stats.jacobians;
}

void Simulation::step_implicit(VectorXd* tension) {
  if (!implicit_) {
    implicit_ = std::make_shared<ImplicitWork>();
    const Eigen::Index N = x_.size();
    ImplicitWork& w = *implicit_;
    w.f0 = w.f1 = w.xp = w.xm = w.y = w.G = w.delta = VectorXd::Zero(N);
    w.triplets.reserve(static_cast<size_t>(N) * 40);
  }
  ImplicitWork& w = *implicit_;
  const double h = opt_.step;
  derivative(x_, k1_, tension);  // tensions at the start of the step, as for RK4
  w.y = x_ + h * k1_;            // explicit Euler predictor
  bool converged = false;
  for (int attempt = 0; attempt < 2 && !converged; ++attempt) {
    if (w.since < 0 || w.since >= opt_.jacobian_every || attempt > 0) {
      w.xm = 0.5 * (x_ + w.y);
      implicit_jacobian(w.xm);
    }
    for (int it = 0; it < 8; ++it) {
      w.xm = 0.5 * (x_ + w.y);
      derivative(w.xm, w.f1);
      w.G = w.y - x_ - h * w.f1;
      w.delta = w.solver.solve(w.G);
      w.y -= w.delta;
      ++w.stats.newton_iterations;
      if (w.delta.lpNorm<Eigen::Infinity>() <=
          opt_.newton_tolerance * (1.0 + w.y.lpNorm<Eigen::Infinity>())) {
        converged = true;
        break;
      }
    }
  }
  if (!converged) ++w.stats.unconverged;
  ++w.since;
  x_ = w.y;
  if (rigid_) x_.segment<4>(6).normalize();
  for (int j = 0; j < n_; ++j)
    x_.segment<4>(quad_offset(j) + 6).normalize();
}

}  // namespace vacts::sim
