#pragma once
// The solver layer of the optimize area: one smooth-problem interface, one Ipopt adapter (local,
// gradient based, limited-memory quasi-Newton Hessian) and one NLopt adapter (global, derivative
// free). Both return their outcome as a value (status, iterations, evaluations, time, point) and
// never print: Ipopt runs with print_level 0 and its intermediate callback fills the iteration
// history.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace vacts::optimize {

/// A smooth nonlinear program in Ipopt's form:
///   minimise f(x) subject to x_l <= x <= x_u and g_l <= g(x) <= g_u,
/// with x in R^n and g in R^m, dense first derivatives. Units are the problem's own.
/// Evaluations return false when x cannot be evaluated (Ipopt then shortens its step).
class SmoothProblem {
 public:
  virtual ~SmoothProblem() = default;
  [[nodiscard]] virtual int n() const = 0;
  [[nodiscard]] virtual int m() const = 0;
  /// Variable bounds (n each) and constraint bounds (m each); +-inf (or |b| >= 1e19) means none.
  virtual void bounds(Eigen::VectorXd& x_lower, Eigen::VectorXd& x_upper, Eigen::VectorXd& g_lower,
                      Eigen::VectorXd& g_upper) const = 0;
  /// Objective f(x) and, when `grad` is not null, its gradient (n).
  virtual bool eval_f(const Eigen::VectorXd& x, double& f, Eigen::VectorXd* grad) = 0;
  /// Constraints g(x) (m) and, when `jac` is not null, the dense m x n Jacobian dg/dx.
  virtual bool eval_g(const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd* jac) = 0;
  /// The entries (row, column) of the Jacobian that may be nonzero, handed to Ipopt as its sparsity
  /// structure (values are still read from the dense matrix). Default: every entry.
  virtual void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const {
    rows.clear();
    cols.clear();
    for (int i = 0; i < m(); ++i) {
      for (int j = 0; j < n(); ++j) {
        rows.push_back(i);
        cols.push_back(j);
      }
    }
  }
};

/// One Ipopt iteration as its intermediate callback reports it.
struct IterationRecord {
  int iteration = 0;
  bool restoration = false;  ///< Ipopt is in its feasibility-restoration phase
  double objective = 0.0;    ///< f at the iterate (restoration: of the restoration problem)
  double inf_pr = 0.0;       ///< primal infeasibility (max constraint violation)
  double inf_du = 0.0;       ///< dual infeasibility
  double mu = 0.0;           ///< barrier parameter
  double alpha_pr = 0.0;     ///< primal step length
  Eigen::VectorXd x;         ///< the last point evaluated before the callback (the iterate
                             ///< except right after a restoration step)
};

struct IpoptSettings {
  double tol = 1e-8;         ///< Ipopt `tol` (relative KKT error)
  int max_iter = 200;        ///< Ipopt `max_iter`
  double max_cpu_time = 60;  ///< Ipopt `max_cpu_time` (s)
  double acceptable_tol = 1e-6;
  bool bound_push_small = false;  ///< start very close to the given x (warm start from a search)
};

struct IpoptResult {
  std::string status = "not_run";  ///< Ipopt's ApplicationReturnStatus, e.g. "Solve_Succeeded"
  bool converged = false;          ///< Solve_Succeeded or Solved_To_Acceptable_Level
  int iterations = 0;
  int f_evaluations = 0;    ///< calls of eval_f (with or without gradient)
  int g_evaluations = 0;    ///< calls of eval_g (with or without Jacobian)
  double seconds = 0.0;     ///< wall time of the solve (s)
  Eigen::VectorXd x;        ///< final point (the best point Ipopt returns, also on failure)
  double objective = 0.0;   ///< f(x)
  Eigen::VectorXd g;        ///< g(x)
  Eigen::VectorXd lambda;   ///< constraint multipliers (m)
  Eigen::VectorXd z_lower;  ///< lower-bound multipliers (n)
  Eigen::VectorXd z_upper;  ///< upper-bound multipliers (n)
  std::vector<IterationRecord> history;
};

/// Solves `problem` from `x0` (n, clipped into the bounds by Ipopt) with Ipopt: exact first
/// derivatives from the problem, limited-memory BFGS Hessian, print_level 0. Never throws on a
/// failed solve: the status says what happened and x holds the point Ipopt ended at.
IpoptResult solve_ipopt(SmoothProblem& problem, const Eigen::VectorXd& x0,
                        const IpoptSettings& settings = {});

/// Derivative-free global search over a box with NLopt.
enum class GlobalAlgorithm {
  none,      ///< no global stage: Ipopt starts from the initial point only
  direct_l,  ///< NLopt GN_DIRECT_L (locally biased DIRECT, Gablonsky and Kelley 2001)
  crs2,      ///< NLopt GN_CRS2_LM (controlled random search, seeded)
  halton,    ///< a Halton low-discrepancy sample of the box (deterministic multistart)
};

const char* to_string(GlobalAlgorithm a);
/// Parses "none", "direct_l", "crs2", "halton"; returns false on anything else.
bool parse_global_algorithm(const std::string& text, GlobalAlgorithm& out);

struct GlobalSettings {
  GlobalAlgorithm algorithm = GlobalAlgorithm::direct_l;
  int evaluations = 200;  ///< budget of objective evaluations
  int starts = 4;         ///< number of distinct best points handed to the local solver
  unsigned seed = 1;      ///< NLopt's seed (crs2)
};

struct Candidate {
  Eigen::VectorXd x;
  double value = 0.0;
};

struct GlobalResult {
  std::string status = "not_run";  ///< NLopt result name, e.g. "MAXEVAL_REACHED", or "SAMPLED"
  int evaluations = 0;
  double seconds = 0.0;
  Eigen::VectorXd best_x;
  double best_value = 0.0;
  /// The `starts` best evaluated points, best first, pairwise at least 5 % of the box diagonal
  /// apart (in coordinates scaled to the unit box) so that the local solves start in different
  /// basins.
  std::vector<Candidate> starts;
};

/// Minimises the (possibly nonsmooth, finite-valued) `objective` over [lower, upper] (equal sizes,
/// finite bounds) with the chosen algorithm and returns its best points. Every evaluation is
/// recorded, so every algorithm yields `starts` candidates.
GlobalResult global_search(const std::function<double(const Eigen::VectorXd&)>& objective,
                           const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           const GlobalSettings& settings);

/// Point `index` (0-based) of the Halton sequence in [0,1)^dim (bases: the first dim primes;
/// dim <= 32), skipping the first point 0. Used for deterministic multistart.
void halton_point(std::uint64_t index, int dim, double* out);

}  // namespace vacts::optimize
