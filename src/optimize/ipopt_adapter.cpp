// The one Ipopt TNLP adapter of the project (Ipopt 3.11): a SmoothProblem with dense first
// derivatives, solved with a limited-memory quasi-Newton Hessian. Nothing is printed: print_level
// 0, no banner, no option file, and the intermediate callback records the iteration history.
#include <chrono>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <exception>
#include <vector>

#include "vacts/optimize/solver.hpp"

namespace vacts::optimize {
namespace {

using Ipopt::Index;
using Ipopt::Number;

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

/// Ipopt reads +-1e19 as "no bound" (its default nlp_upper_bound_inf).
double ipopt_bound(double b) {
  if (!(b < 1e19)) return 1e19;
  if (!(b > -1e19)) return -1e19;
  return b;
}

class Adapter final : public Ipopt::TNLP {
 public:
  Adapter(SmoothProblem& p, const Eigen::VectorXd& x0, IpoptResult& out)
      : p_(p), x0_(x0), out_(out), n_(p.n()), m_(p.m()), x_(n_), g_(m_), grad_(n_), jac_(m_, n_) {
    p_.jacobian_structure(jrow_, jcol_);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = static_cast<Index>(jrow_.size());
    nnz_h_lag = 0;  // limited-memory Hessian: no structure needed
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    Eigen::VectorXd xl(n), xu(n), gl(m), gu(m);
    p_.bounds(xl, xu, gl, gu);
    for (Index i = 0; i < n; ++i) {
      x_l[i] = ipopt_bound(xl[i]);
      x_u[i] = ipopt_bound(xu[i]);
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = ipopt_bound(gl[i]);
      g_u[i] = ipopt_bound(gu[i]);
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;  // we never ask for a warm start of the duals
    if (init_x) {
      for (Index i = 0; i < n; ++i)
        x[i] = x0_[i];
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj) override {
    load(n, x);
    ++out_.f_evaluations;
    return guarded([&] { return p_.eval_f(x_, obj, nullptr) && std::isfinite(obj); });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    load(n, x);
    double f = 0.0;
    if (!guarded([&] { return p_.eval_f(x_, f, &grad_); })) return false;
    for (Index i = 0; i < n; ++i) {
      if (!std::isfinite(grad_[i])) return false;
      grad[i] = grad_[i];
    }
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    load(n, x);
    ++out_.g_evaluations;
    if (!guarded([&] { return p_.eval_g(x_, g_, nullptr); })) return false;
    for (Index i = 0; i < m; ++i) {
      if (!std::isfinite(g_[i])) return false;
      g[i] = g_[i];
    }
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    (void)m;
    if (values == nullptr) {  // the structure the problem declared
      for (std::size_t k = 0; k < jrow_.size(); ++k) {
        iRow[k] = jrow_[k];
        jCol[k] = jcol_[k];
      }
      return true;
    }
    load(n, x);
    if (!guarded([&] { return p_.eval_g(x_, g_, &jac_); })) return false;
    for (std::size_t k = 0; k < jrow_.size(); ++k) {
      const double v = jac_(jrow_[k], jcol_[k]);
      if (!std::isfinite(v)) return false;
      values[k] = v;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number* g, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    out_.z_lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    out_.z_upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    out_.g = Eigen::Map<const Eigen::VectorXd>(g, m);
    out_.lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    out_.objective = obj_value;
    finalized_ = true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr,
                             Number inf_du, Number mu, Number, Number, Number, Number alpha_pr,
                             Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    IterationRecord r;
    r.iteration = iter;
    r.restoration = mode == Ipopt::RestorationPhaseMode;
    r.objective = obj_value;
    r.inf_pr = inf_pr;
    r.inf_du = inf_du;
    r.mu = mu;
    r.alpha_pr = alpha_pr;
    r.x = seen_ ? x_ : x0_;
    out_.history.push_back(std::move(r));
    return true;
  }

  [[nodiscard]] bool finalized() const { return finalized_; }

 private:
  void load(Index n, const Number* x) {
    for (Index i = 0; i < n; ++i)
      x_[i] = x[i];
    seen_ = true;
  }
  // A throwing callback must not unwind through Ipopt's C++ frames: it becomes a failed evaluation.
  template <class F>
  static bool guarded(F&& f) {
    try {
      return f();
    } catch (const std::exception&) {
      return false;
    }
  }

  SmoothProblem& p_;
  Eigen::VectorXd x0_;
  IpoptResult& out_;
  int n_, m_;
  Eigen::VectorXd x_, g_, grad_;
  Eigen::MatrixXd jac_;
  std::vector<int> jrow_, jcol_;
  bool seen_ = false;
  bool finalized_ = false;
};

}  // namespace

IpoptResult solve_ipopt(SmoothProblem& problem, const Eigen::VectorXd& x0,
                        const IpoptSettings& settings) {
  IpoptResult out;
  const auto t0 = std::chrono::steady_clock::now();
  out.x = x0;
  if (x0.size() != problem.n()) {
    out.status = "Invalid_Problem_Definition";
    return out;
  }
  Ipopt::SmartPtr<Adapter> nlp = new Adapter(problem, x0, out);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto& opt = *app->Options();
  opt.SetIntegerValue("print_level", 0);
  opt.SetStringValue("sb", "yes");  // no banner
  opt.SetStringValue("hessian_approximation", "limited-memory");
  opt.SetNumericValue("tol", settings.tol);
  opt.SetNumericValue("acceptable_tol", settings.acceptable_tol);
  opt.SetIntegerValue("max_iter", settings.max_iter);
  opt.SetNumericValue("max_cpu_time", settings.max_cpu_time);
  if (settings.bound_push_small) {
    // A start from a global search is already good: keep Ipopt's interior push small.
    opt.SetNumericValue("bound_push", 1e-6);
    opt.SetNumericValue("bound_frac", 1e-6);
  }
  // Initialize("") reads no ipopt.opt from the working directory: results depend on the study only.
  Ipopt::ApplicationReturnStatus st = app->Initialize("");
  if (st == Ipopt::Solve_Succeeded) {
    try {
      st = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
    } catch (const std::exception&) {
      st = Ipopt::NonIpopt_Exception_Thrown;
    }
  }
  out.status = status_name(st);
  out.converged = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
  if (Ipopt::IsValid(app->Statistics())) out.iterations = app->Statistics()->IterationCount();
  if (!nlp->finalized()) {
    // Ipopt stopped before finalize_solution (invalid problem, exception): report the start point.
    Eigen::VectorXd g(problem.m());
    double f = 0.0;
    out.x = x0;
    if (problem.eval_f(x0, f, nullptr)) out.objective = f;
    if (problem.eval_g(x0, g, nullptr)) out.g = g;
    out.lambda = Eigen::VectorXd::Zero(problem.m());
    out.z_lower = out.z_upper = Eigen::VectorXd::Zero(problem.n());
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace vacts::optimize
