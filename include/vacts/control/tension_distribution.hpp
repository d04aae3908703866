#pragma once
// Tension distribution of the centralised controller (docs/model.md §13): the cable tensions
// t (N, m values) that deliver the desired payload wrench exactly and stay above a floor,
//   minimise 1/2 |t|^2   subject to   W t = w,   t >= t_min,
// a strictly convex QP solved at every main-loop step. Debian 12 packages no small dense QP solver
// (no OSQP, no qpOASES), so it is solved here by an active-set method: the equality is eliminated
// through the null space of W (t = t_p + N z, t_p = W^+ w orthogonal to N), which leaves the
// least-distance programme  min |z|  s.t.  N z >= t_min - t_p, solved as Lawson and Hanson's
// LDP (Solving Least Squares Problems, 1974, ch. 23) through their active-set NNLS.
// Every matrix has a fixed maximum size (24 cables), so a solve allocates nothing.

#include <Eigen/Core>
#include <Eigen/QR>

namespace vacts::control {

inline constexpr int kMaxTensionCables = 24;  ///< the study format's cable limit

enum class TensionStatus {
  optimal,         ///< the QP's unique solution (KKT conditions hold)
  infeasible,      ///< no t >= t_min delivers w: t is then the min-norm W^+ w
  rank_deficient,  ///< W has less than full row rank: t = W^+ w (least squares)
};

/// What a solve returns (solver outcomes are values, not exceptions).
struct TensionResult {
  TensionStatus status = TensionStatus::optimal;
  int iterations = 0;   ///< NNLS passive-set changes
  double residual = 0;  ///< |W t - w| (N or N m)
};

/// Workspace, sized for up to kMaxTensionCables cables and 6 wrench rows.
struct TensionData {
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTensionCables + 1,
                            kMaxTensionCables>;
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTensionCables + 1, 1>;
  using Idx = Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxTensionCables, 1>;
  Mat Wt, Q, N, E, EP;
  Vec tp, z, u, s, r, grad, rhs, f;
  Idx passive;  ///< 1 when cable constraint k is in NNLS's passive set
  Eigen::ColPivHouseholderQR<Mat> qr, qrP;
};

/// Solves the QP above for W (nw x m, nw = 3 or 6, m <= 24; the wrench map eq:W), w (nw; N, N m,
/// F_0) and t_min (m, N). Writes t (m, N).
TensionResult distribute_tensions(const Eigen::MatrixXd& W, const Eigen::VectorXd& w,
                                  const Eigen::VectorXd& t_min, TensionData& data,
                                  Eigen::VectorXd& t);

}  // namespace vacts::control
