// Tension distribution QP by null-space elimination and Lawson-Hanson LDP/NNLS; see
// tension_distribution.hpp and docs/model.md §13.
#include "vacts/control/tension_distribution.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace vacts::control {
namespace {

// Lawson-Hanson NNLS: u >= 0 minimising |E u - f|, E (rows x m). An active-set method: a
// constraint leaves the zero set when its gradient is the largest positive one, and the
// least-squares step on the passive set is cut back to the first constraint it would violate.
// Returns the number of passive-set changes.
int nnls(TensionData& d, int rows, int m) {
  d.u.setZero(m);
  d.passive.setZero(m);
  d.s.setZero(m);
  int changes = 0;
  const int max_outer = 3 * m + 10;  // finite in exact arithmetic; a guard against round-off cycles
  constexpr double tol = 1e-12;
  auto solve_passive = [&] {
    int np = 0;
    for (int k = 0; k < m; ++k) {
      if (d.passive[k]) d.EP.col(np++) = d.E.col(k).head(rows);
    }
    d.qrP.compute(d.EP.leftCols(np).topRows(rows));
    const TensionData::Vec sp = d.qrP.solve(d.f.head(rows));
    d.s.setZero(m);
    np = 0;
    for (int k = 0; k < m; ++k) {
      if (d.passive[k]) d.s[k] = sp[np++];
    }
  };
  d.EP.resize(rows, m);
  for (int outer = 0; outer < max_outer; ++outer) {
    d.r.noalias() = d.E.topRows(rows) * d.u;
    d.r -= d.f.head(rows);
    d.grad.noalias() = -(d.E.topRows(rows).transpose() * d.r);
    int j = -1;
    double best = tol;
    for (int k = 0; k < m; ++k) {
      if (!d.passive[k] && d.grad[k] > best) {
        best = d.grad[k];
        j = k;
      }
    }
    if (j < 0) break;
    d.passive[j] = 1;
    ++changes;
    for (int inner = 0; inner <= m; ++inner) {
      solve_passive();
      bool positive = true;
      double alpha = 1.0;
      for (int k = 0; k < m; ++k) {
        if (d.passive[k] && d.s[k] <= tol) {
          positive = false;
          alpha = std::min(alpha, d.u[k] / (d.u[k] - d.s[k]));
        }
      }
      if (positive) {
        d.u = d.s;
        break;
      }
      d.u += alpha * (d.s - d.u);
      for (int k = 0; k < m; ++k) {
        if (d.passive[k] && d.u[k] <= tol) {
          d.passive[k] = 0;
          d.u[k] = 0.0;
          ++changes;
        }
      }
    }
  }
  d.r.noalias() = d.E.topRows(rows) * d.u;
  d.r -= d.f.head(rows);
  return changes;
}

}  // namespace

TensionResult distribute_tensions(const Eigen::MatrixXd& W, const Eigen::VectorXd& w,
                                  const Eigen::VectorXd& t_min, TensionData& d,
                                  Eigen::VectorXd& t) {
  TensionResult res;
  const auto nw = static_cast<int>(W.rows()), m = static_cast<int>(W.cols());
  t.resize(m);
  d.Wt = W.transpose();
  d.qr.compute(d.Wt);
  if (d.qr.rank() < nw || m > kMaxTensionCables) {
    // Least squares on a degenerate wrench map (rare: a fallback, it allocates).
    t = W.completeOrthogonalDecomposition().solve(w);
    res.status = TensionStatus::rank_deficient;
    res.residual = (W * t - w).norm();
    return res;
  }
  // W^T P = Q R, so W t = w reads R1^T (Q1^T t) = P^T w; the min-norm solution is t_p = Q1 y.
  d.Q = d.qr.householderQ();
  d.rhs = d.qr.colsPermutation().transpose() * w;
  d.z =
      d.qr.matrixR().topLeftCorner(nw, nw).triangularView<Eigen::Upper>().transpose().solve(d.rhs);
  d.tp.noalias() = d.Q.leftCols(nw) * d.z;
  const int k = m - nw;
  // h = t_min - t_p, scaled to order one (the LDP's solution scales with h).
  d.grad = t_min - d.tp;
  const double scale = std::max(1.0, d.grad.cwiseAbs().maxCoeff());
  t = d.tp;
  if (k > 0) {
    d.N = d.Q.rightCols(k);
    // LDP: min |z| s.t. N z >= h  <=>  NNLS with E = [N^T; h^T], f = e_{k+1}; z = -r_{1:k}/r_{k+1}.
    d.E.resize(k + 1, m);
    d.E.topRows(k) = d.N.transpose();
    d.E.row(k) = d.grad.transpose() / scale;
    d.f.setZero(k + 1);
    d.f[k] = 1.0;
    res.iterations = nnls(d, k + 1, m);
    if (d.r.norm() > 1e-10 && std::abs(d.r[k]) > 1e-14) {
      d.z = -(scale / d.r[k]) * d.r.head(k);
      t.noalias() += d.N * d.z;
    } else {
      res.status = TensionStatus::infeasible;
    }
  }
  // Feasibility with a round-off margin relative to the tensions' size.
  const double slack = 1e-9 * (1.0 + t.cwiseAbs().maxCoeff());
  if (res.status == TensionStatus::optimal && ((t - t_min).minCoeff() < -slack)) {
    res.status = TensionStatus::infeasible;
    t = d.tp;
  }
  d.rhs.noalias() = W * t;
  d.rhs -= w;
  res.residual = d.rhs.norm();
  return res;
}

}  // namespace vacts::control
