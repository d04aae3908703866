// Tension distribution QP (control/tension_distribution.hpp) against an independent solve: the
// KKT point found by enumerating every active set (2^m equality-constrained QPs, each solved by a
// dense LU of its KKT matrix), on seeded random wrench maps, feasible and infeasible.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <random>

#include "support/finite_difference.hpp"
#include "vacts/control/tension_distribution.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// min 1/2|t|^2 s.t. W t = w, t >= t_min by brute force: for each set S of active bounds solve
// [I W^T E_S^T; W 0 0; E_S 0 0] [t; lambda; mu] = [0; w; t_min,S] and keep the point that is
// primal feasible with multipliers of the right sign (mu >= 0 for t_S >= t_min,S in this sign
// convention: t = -W^T lambda - E_S^T mu, so a bound that pushes t up has mu <= 0).
bool brute_force(const MatrixXd& W, const VectorXd& w, const VectorXd& tmin, VectorXd& best) {
  const int m = static_cast<int>(W.cols()), nw = static_cast<int>(W.rows());
  bool found = false;
  double best_cost = 1e300;
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    const int na = __builtin_popcount(mask);
    const int n = m + nw + na;
    MatrixXd K = MatrixXd::Zero(n, n);
    VectorXd b = VectorXd::Zero(n);
    K.topLeftCorner(m, m).setIdentity();
    K.block(0, m, m, nw) = W.transpose();
    K.block(m, 0, nw, m) = W;
    b.segment(m, nw) = w;
    int r = m + nw;
    for (int i = 0; i < m; ++i) {
      if (mask & (1u << i)) {
        K(r, i) = 1.0;
        K(i, r) = 1.0;
        b[r] = tmin[i];
        ++r;
      }
    }
    Eigen::FullPivLU<MatrixXd> lu(K);
    if (lu.rank() < n) continue;
    const VectorXd s = lu.solve(b);
    const VectorXd t = s.head(m);
    if ((t - tmin).minCoeff() < -1e-9) continue;
    if (na > 0 && s.tail(na).maxCoeff() > 1e-9) continue;  // a bound that pulls t down
    const double cost = t.squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best = t;
      found = true;
    }
  }
  return found;
}

TEST(TensionDistribution, MatchesActiveSetEnumeration) {
  const unsigned seed = vacts::testing::test_seed(1414u);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.0, 1.0);
  vacts::control::TensionData data;
  int feasible = 0, infeasible = 0, active = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int nw = trial % 3 == 0 ? 3 : 6;
    const int m = nw + static_cast<int>(rng() % 5);  // 0 to 4 redundant cables
    MatrixXd W(nw, m);
    for (int i = 0; i < nw; ++i) {
      for (int k = 0; k < m; ++k)
        W(i, k) = U(rng);
    }
    const VectorXd tmin = VectorXd::Constant(m, 2.0 * P(rng));
    VectorXd w;
    if (trial % 4 == 3) {
      w = 20.0 * VectorXd::NullaryExpr(nw, [&] { return U(rng); });  // often infeasible
    } else {
      const VectorXd ts = tmin + 10.0 * VectorXd::NullaryExpr(m, [&] { return P(rng); });
      w = W * ts;
    }
    VectorXd t, ref;
    const vacts::control::TensionResult r =
        vacts::control::distribute_tensions(W, w, tmin, data, t);
    const bool ok = brute_force(W, w, tmin, ref);
    if (!ok) {
      // Infeasible (or no KKT point): the solver must say so.
      EXPECT_EQ(r.status, vacts::control::TensionStatus::infeasible) << "trial " << trial;
      ++infeasible;
      continue;
    }
    ++feasible;
    ASSERT_EQ(r.status, vacts::control::TensionStatus::optimal) << "trial " << trial;
    // Both are the unique minimiser of a strictly convex QP: agreement to round-off of the two
    // factorisations (1e-8 relative to the tensions' size, ~10 N).
    EXPECT_LT((t - ref).norm(), 1e-8 * (1.0 + ref.norm())) << "trial " << trial;
    EXPECT_LT(r.residual, 1e-9 * (1.0 + w.norm()));
    EXPECT_GE((t - tmin).minCoeff(), -1e-9);
    if ((t - tmin).minCoeff() < 1e-9) ++active;
  }
  std::printf("%d feasible (%d with an active bound), %d infeasible\n", feasible, active,
              infeasible);
  // The sample must exercise every branch, or the test proves little.
  EXPECT_GT(active, 20);
  EXPECT_GT(infeasible, 10);
}

TEST(TensionDistribution, SquareMapIsTheUniqueSolution) {
  MatrixXd W = MatrixXd::Identity(3, 3);
  W(0, 1) = 0.3;
  const VectorXd w(Eigen::Vector3d(4.0, 2.0, 1.0));
  vacts::control::TensionData data;
  VectorXd t;
  auto r = vacts::control::distribute_tensions(W, w, VectorXd::Constant(3, 0.5), data, t);
  EXPECT_EQ(r.status, vacts::control::TensionStatus::optimal);
  EXPECT_LT((W * t - w).norm(), 1e-12);
  r = vacts::control::distribute_tensions(W, w, VectorXd::Constant(3, 1.5), data, t);
  EXPECT_EQ(r.status, vacts::control::TensionStatus::infeasible);  // t_2 = 1 < 1.5
  MatrixXd D = MatrixXd::Zero(3, 4);
  D.row(0).setOnes();
  r = vacts::control::distribute_tensions(D, w, VectorXd::Zero(4), data, t);
  EXPECT_EQ(r.status, vacts::control::TensionStatus::rank_deficient);
}

}  // namespace
