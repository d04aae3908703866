#pragma once
// Derivative-free optimal design (docs/optimize.md, docs/model.md §12b) for the systems the smooth
// Ipopt formulation does not cover: rigid payloads (6-D wrench space), quadrotors holding two
// cables (s_j = 2, polygon tension sets), and any mix. The objective is the worst capacity margin
// over the operating set, computed by wrench::analyze itself (the one physics core, docs/model.md
// §5): no copy of the statics. It is only piecewise smooth -- and for s_j = 2 a polygonal
// approximation of a curved tension set (polygon_rays) -- so no gradient is used: a global NLopt
// search over the box (the same adapter as the smooth path) is followed by a derivative-free local
// method (NLopt SBPLX by default, BOBYQA or COBYLA on request) from the best distinct points.
//
// Side constraints (footprint, distance, quantity bounds, the closure of two cables on one
// quadrotor) enter as an exact penalty 1e3 x violation on the negated margin; a design whose
// analysis is infeasible (empty tension set, flat W_a) or whose geometry does not close scores
// 1e6 + violation, so the search treats it as an infeasible point and never stops on it.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vacts/optimize/design.hpp"
#include "vacts/optimize/spec.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vacts::optimize {

const char* to_string(LocalAlgorithm a);
/// Parses "sbplx", "bobyqa", "cobyla"; returns false on anything else.
bool parse_local_algorithm(const std::string& text, LocalAlgorithm& out);

/// Which formulation solves a design problem, and why (reported in optimum.json and the summary).
struct Formulation {
  bool smooth = false;  ///< true: Ipopt on the lifted epigraph problem (design.hpp)
  std::string
      method;  ///< "ipopt (smooth epigraph)" or "nlopt <global> + <local> (derivative-free)"
  std::string reason;  ///< one sentence: what in the system decided it
};

/// The smooth formulation covers point-mass payloads with one cable per quadrotor (s_j = 1);
/// everything else goes to the derivative-free path. `forced_derivative_free` (the study's
/// `optimize: {method: derivative_free}`) sends a smooth system there too.
Formulation choose_formulation(const DesignSpec& spec, const DerivativeFreeSettings& settings,
                               bool forced_derivative_free);
/// The same for the typed `optimize:` settings: forced when spec.method is derivative_free (the
/// caller refuses Method::smooth when the result is not smooth).
Formulation choose_formulation(const OptimizeSpec& spec);

/// Per operating configuration, at one design: wrench::analyze's outcome and the side quantities.
struct FreeConfig {
  wrench::Status status = wrench::Status::error;
  double capacity_margin = -model::kInf;         ///< gamma (N; 6-D: N and N m / L mixed)
  std::vector<double> tension_min, tension_max;  ///< per cable (N)
  std::vector<std::string> limit;                ///< per cable: what bounds t_max
  std::vector<double> thrust_max;                ///< per quadrotor (N)
  std::vector<double> footprint;                 ///< per quadrotor horizontal reach (m)
  double min_distance = model::kInf;             ///< smallest quadrotor centre distance (m)
  double closure_gap = 0.0;  ///< largest distance between the J positions of one quadrotor's cables
};

/// Closure tolerance: two cables of one quadrotor must end at the same J within this (m).
inline constexpr double kClosureTolerance = 1e-6;

/// Largest |J_j(cable a) - J_j(cable b)| over the quadrotors with two or more cables (m), J_j
/// from each cable by model::quadrotor_position_from_cable (eq:GM, level attitude).
double closure_gap(const model::System& sys);

/// The derivative-free design model: one wrench::Workspace per operating configuration, sized
/// once from the base System's shape (design variables never change the shape).
class FreeModel {
 public:
  /// Throws std::invalid_argument when the spec has no variable, a variable with non-finite
  /// bounds, or an operating configuration that changes the system's shape.
  FreeModel(DesignSpec spec, const DerivativeFreeSettings& settings);

  [[nodiscard]] const DesignSpec& spec() const { return spec_; }
  [[nodiscard]] const DerivativeFreeSettings& settings() const { return settings_; }
  [[nodiscard]] int variable_count() const { return static_cast<int>(spec_.variables.size()); }
  [[nodiscard]] int config_count() const { return static_cast<int>(work_.size()); }

  /// The System of configuration c at design x (file units): base, then the design, then the
  /// operating values (an operating value wins over a design value of the same leaf).
  [[nodiscard]] model::System system_at(const Eigen::VectorXd& x, int c) const;

  /// Evaluates design x at every configuration into `out` (config_count() entries). Returns the
  /// worst margin (-inf if some configuration is infeasible or does not close).
  double evaluate(const Eigen::VectorXd& x, std::vector<FreeConfig>& out);

  /// Largest violation of the side constraints (footprint, distance, bounds, closure) in `ev`.
  [[nodiscard]] double violation(const std::vector<FreeConfig>& ev) const;
  /// Names of the side constraints active (within 1e-6) or violated in `ev`.
  [[nodiscard]] std::vector<std::string> active(const std::vector<FreeConfig>& ev) const;

  /// The merit minimised by both stages: -gamma_min + 1e3 x violation, or 1e6 + violation when a
  /// configuration is infeasible or the geometry does not close (finite everywhere).
  double merit(const Eigen::VectorXd& x);

  /// Whether closure is a constraint: true when the base System at the initial design closes
  /// (gap <= kClosureTolerance). A study written with cables that never met (legacy s_j = 2
  /// studies that `analyze` accepts) keeps its geometry unconstrained, and optimum.json says so.
  [[nodiscard]] bool closure_enforced() const { return enforce_closure_; }
  [[nodiscard]] double initial_closure_gap() const { return initial_gap_; }

 private:
  bool enforce_closure_ = true;
  double initial_gap_ = 0.0;
  DesignSpec spec_;
  DerivativeFreeSettings settings_;
  std::vector<wrench::Workspace> work_;
  std::vector<model::System> sys_;  ///< scratch System per configuration
  std::vector<FreeConfig> scratch_;
};

/// One local solve of the derivative-free path.
struct FreeStart {
  std::string origin;                  ///< "initial" or "global #k"
  Eigen::VectorXd start;               ///< design at the start (file units)
  double start_margin = -model::kInf;  ///< worst gamma at the start (N)
  std::string status = "not_run";      ///< NLopt's result, e.g. "XTOL_REACHED"
  int evaluations = 0;
  double seconds = 0.0;
  Eigen::VectorXd design;        ///< design at the end (file units)
  double margin = -model::kInf;  ///< worst gamma at the end (N)
  double max_violation = 0.0;
  bool feasible = false;  ///< every configuration ok, geometry closed, violation <= 1e-6
  /// Every evaluation of the local solve: design (file units) then merit, in order.
  std::vector<Eigen::VectorXd> history;
};

struct FreeResult {
  std::string status;  ///< "optimal" (a local solve stopped on its tolerances at a feasible
                       ///< point), "not_converged" (budget spent; best point kept), "infeasible"
  Formulation formulation;
  GlobalResult global;
  std::vector<FreeStart> starts;
  int best = -1;
  Eigen::VectorXd design;
  double margin = -model::kInf;
  std::vector<FreeConfig> configs;  ///< at the best design
  int worst_config = -1;            ///< the configuration that sets the margin
  std::vector<std::string> active;  ///< side constraints and variable bounds active at the best
  double seconds = 0.0;
};

/// Global stage (spec.global) then the local method from the initial point and every global start.
FreeResult optimize_free(FreeModel& model, const Formulation& formulation);

}  // namespace vacts::optimize
