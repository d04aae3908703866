#pragma once
// Optimal design of a (V)ACTS (docs/optimize.md): maximise the worst capacity margin over an
// operating set, subject to geometric and reported-quantity constraints, by a global
// derivative-free search (NLopt) followed by Ipopt from the best points.
//
// The smooth problem (epigraph form of max_x min_{c,j,k} gamma): variables z = [u; s] with u the
// design variables scaled to [0, 1] and s the margin (N); minimise -s subject to, for every
// operating configuration c, every facet j of the zonotope W_a(c) (docs/model.md §5) and every
// required vertex k,
//   s |N_j| - (D_j - N_j . w_r,k) <= 0,
// where N_j = +-(v_a x v_b) is the unnormalised normal of the facet spanned by generators a, b and
// D_j = sum_l max(t_min,l N_j.v_l, t_max,l N_j.v_l) its offset (hyperplane shifting). Scaling by
// |N_j| keeps the constraint count fixed (2 C(m, 2) per configuration and vertex) and continuous
// when two generators become parallel: that facet's row becomes 0 <= 0 and the other facets bound
// W_a. The tension bounds t_max,l, t_min,l are differentiated implicitly (t solves c*(t, p) = 0 for
// the active leg constraint c*, dt/dp = -(dc/dp)/(dc/dt)) with Eigen's AutoDiffScalar through the
// templated quadrotor statics; the facet normals and offsets are differentiated through the
// generators. Everything applies to one cable per quadrotor (s_j = 1): a point-mass payload (3-D,
// pairs of generators) or a rigid payload (6-D: 5-subsets of the generators [v; R_p x_B x v / L],
// N_j by the generalised cross product; docs/model.md §12a).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "vacts/model/system.hpp"
#include "vacts/optimize/solver.hpp"

namespace vacts::optimize {

/// At most this many design variables (the AutoDiff directions are fixed-size: no allocation).
inline constexpr int kMaxDesignVariables = 15;

/// One scalar design variable: a numeric path of the System in study-file units (degrees for
/// angles, SI otherwise), with bounds lower <= x <= upper and a start value.
struct DesignVariable {
  std::string path;                                 ///< as written in the study
  std::function<void(model::System&, double)> set;  ///< writes the value (file units); affine
  std::function<double(const model::System&)> get;  ///< reads it back (file units)
  double lower = 0.0;
  double upper = 0.0;
  double initial = 0.0;  ///< start of the local solve without a global stage
};

/// One configuration the design must serve: applied to a copy of the base System after the design
/// variables (so an operating value wins over a design value of the same leaf).
struct OperatingPoint {
  std::vector<std::pair<std::string, std::vector<double>>> values;  ///< path -> value (file units)
  std::function<void(model::System&)> apply;                        ///< may be empty: the base
};

/// A reported quantity that a bound may constrain (docs/model.md §9 columns).
enum class Quantity { tension_min, tension_max, thrust_max, footprint };
const char* to_string(Quantity q);

/// lower <= quantity <= upper at every operating configuration, for element `index` (cable for
/// tensions, quadrotor for thrust_max and footprint) or every element (index -1).
struct QuantityBound {
  Quantity quantity = Quantity::tension_max;
  int index = -1;
  double lower = -model::kInf;
  double upper = model::kInf;
  std::string label;  ///< as written, e.g. "cables[*].tension_max"
};

struct DesignConstraints {
  /// Max horizontal reach |(x_j - x_p)_xy| of every quadrotor (m), with x_j from eq:GM:
  /// x_j = x_p + R_p x_Bi + l_i R_p u_i - R_j x_I, R_j and x_I at the equilibrium tensions.
  double footprint_radius = model::kInf;
  /// Min distance between the centres of any two quadrotors (m); 0 = none.
  double min_distance = 0.0;
  std::vector<QuantityBound> bounds;
};

struct DesignSpec {
  std::string name;
  model::System base;
  std::vector<DesignVariable> variables;
  std::vector<OperatingPoint> operating;  ///< empty: the base configuration only
  DesignConstraints constraints;
  GlobalSettings global;
  IpoptSettings ipopt;
};

/// Per operating configuration, at one design.
struct ConfigEvaluation {
  bool feasible = false;  ///< every tension interval non-empty and W_a full-dimensional
  double capacity_margin = -model::kInf;  ///< gamma (N): min over facets and required vertices
  std::vector<double> tension_min, tension_max;  ///< per cable (N)
  std::vector<std::string> limit;  ///< per cable: what bounds t_max (propeller, winch_torque, cap)
  std::vector<std::string>
      limit_min;                   ///< per cable: what bounds t_min (tension_min, propeller_min...)
  std::vector<double> thrust_max;  ///< per quadrotor fz_hi at t_max (N)
  std::vector<double> footprint;   ///< per quadrotor horizontal reach (m)
  std::vector<double> equilibrium_tension;  ///< per cable, minimum-norm equilibrium (N)
  double min_distance = model::kInf;        ///< smallest quadrotor centre distance (m)
  int limiting_facet = -1;                  ///< (pair index * 2 + sign) that sets gamma
};

/// The design model: builds the smooth problem, evaluates designs. Sized once from the spec.
class DesignModel {
 public:
  /// Throws std::invalid_argument when the spec is outside what the smooth formulation covers
  /// (s_j = 2, fewer than 3 cables (6 for a rigid payload), a moment disturbance box on a rigid
  /// payload, too many variables, a variable with no effect).
  explicit DesignModel(DesignSpec spec);
  ~DesignModel();
  DesignModel(DesignModel&&) noexcept;
  DesignModel& operator=(DesignModel&&) noexcept;

  [[nodiscard]] const DesignSpec& spec() const;
  [[nodiscard]] int variable_count() const;
  [[nodiscard]] int config_count() const;
  /// Which formulation the model uses: "smooth_3d" (point mass, facets of generator pairs) or
  /// "smooth_6d" (rigid payload, facets of generator 5-subsets), both solved by Ipopt with exact
  /// gradients (docs/model.md §12a).
  [[nodiscard]] const char* formulation() const;
  /// Number of smooth constraints (epigraph rows, then footprint, distance and bound rows).
  [[nodiscard]] int constraint_count() const;

  /// The System of configuration c at design x (file units).
  [[nodiscard]] model::System system_at(const Eigen::VectorXd& x, int c) const;

  /// Evaluates design x (file units) at every configuration. Returns false if some configuration
  /// is infeasible (empty tension interval, no attitude): then `out` still says which.
  bool evaluate(const Eigen::VectorXd& x, std::vector<ConfigEvaluation>& out);

  /// Smooth constraint rows at design x (file units) and margin s: values g (constraint_count())
  /// with bounds g <= 0 for every row, and, when jac is set, dg/d[x; s] (x in file units).
  bool constraints(const Eigen::VectorXd& x, double s, Eigen::VectorXd& g, Eigen::MatrixXd* jac);

  /// Names of the smooth constraint rows, e.g. "c0 margin facet(0,1,+) vertex 0".
  [[nodiscard]] const std::vector<std::string>& constraint_names() const;

  // ---- the lifted formulation that Ipopt solves ----------------------------------------------
  // The tension bounds t_max(p), t_min(p) are minima/maxima over the leg constraints: they have
  // kinks where the active constraint switches, and the max-min optimum sits on such kinks. The
  // lifted problem makes the tension box of every cable and configuration a variable
  // tau = [tau_lo (m); tau_hi (m)] per configuration, and asks both ends to be feasible tensions
  // (every leg constraint <= 0 at tau_lo and at tau_hi), tau_lo <= tau_hi, tau_lo >= tension_min.
  // The zonotope grows with its box, so at the optimum tau is the true interval wherever it
  // matters, and every row is smooth.

  /// Number of tension variables: configurations x 2m.
  [[nodiscard]] int tension_variable_count() const;
  /// Number of lifted rows: per configuration the epigraph rows, 2m x 10 leg rows, 2m order rows,
  /// then the side rows (footprint, distance, bounds).
  [[nodiscard]] int lifted_constraint_count() const;
  [[nodiscard]] const std::vector<std::string>& lifted_constraint_names() const;
  /// Lifted rows at design x (file units), margin s and tension variables tau; `jac` is
  /// d g / d [x; s; tau] (x in file units). Bound rows on reported quantities use the true tension
  /// intervals (implicit derivatives), as in `constraints`.
  bool lifted_constraints(const Eigen::VectorXd& x, double s, const Eigen::VectorXd& tau,
                          Eigen::VectorXd& g, Eigen::MatrixXd* jac);

  struct Impl;

 private:
  Impl* impl_;
};

/// The lifted smooth problem in Ipopt's form over z = [u (design scaled to [0,1]); s; tau]:
/// minimise -s subject to the lifted rows <= 0.
class EpigraphProblem final : public SmoothProblem {
 public:
  explicit EpigraphProblem(DesignModel& model);
  [[nodiscard]] int n() const override;
  [[nodiscard]] int m() const override;
  void bounds(Eigen::VectorXd& x_lower, Eigen::VectorXd& x_upper, Eigen::VectorXd& g_lower,
              Eigen::VectorXd& g_upper) const override;
  bool eval_f(const Eigen::VectorXd& z, double& f, Eigen::VectorXd* grad) override;
  bool eval_g(const Eigen::VectorXd& z, Eigen::VectorXd& g, Eigen::MatrixXd* jac) override;
  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const override;
  /// Design in file units from z, and z from a design, a margin and tension variables.
  [[nodiscard]] Eigen::VectorXd design(const Eigen::VectorXd& z) const;
  [[nodiscard]] Eigen::VectorXd scaled(const Eigen::VectorXd& x, double s,
                                       const Eigen::VectorXd& tau) const;

 private:
  DesignModel& model_;
  Eigen::VectorXd lo_, span_, x_, tau_, g_;
  Eigen::MatrixXd jac_;
};

/// The outcome of one local solve.
struct StartOutcome {
  std::string origin;                  ///< "initial" or "global #k"
  Eigen::VectorXd start;               ///< design at the start (file units)
  double start_margin = -model::kInf;  ///< min gamma at the start (N)
  IpoptResult ipopt;                   ///< status, iterations, evaluations, time, history
  Eigen::VectorXd design;              ///< design at the end (file units)
  double margin = -model::kInf;        ///< min gamma at the end, recomputed (N)
  double max_violation = 0.0;          ///< largest violation of a side constraint at the end
  bool feasible = false;               ///< every configuration feasible and violation <= 1e-6
};

struct OptimizeResult {
  std::string status;   ///< "optimal", "not_converged" (best point reported), "infeasible"
  GlobalResult global;  ///< the global stage (status "not_run" without one)
  std::vector<StartOutcome> starts;
  int best = -1;           ///< index into starts of the reported design (-1: none evaluated)
  Eigen::VectorXd design;  ///< best design (file units)
  double margin = -model::kInf;
  std::vector<ConfigEvaluation> configs;  ///< at the best design
  std::vector<std::string> active;        ///< active smooth constraints at the best design
  double seconds = 0.0;
};

/// Runs the whole pipeline: global stage (if any), then Ipopt from the initial point and from each
/// global start; reports every start and the best feasible design.
OptimizeResult optimize(DesignModel& model);

}  // namespace vacts::optimize
