// Tests of the optimize area: the Ipopt and NLopt adapters on problems with known optima, the
// exact gradients of the design model against finite differences, and design optima against dense
// grids and the paper's case study (docs/model.md §7).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "support/case_study.hpp"
#include "support/finite_difference.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/optimize/design.hpp"
#include "vacts/optimize/solver.hpp"
#include "vacts/wrench/analysis.hpp"

namespace vo = vacts::optimize;
namespace vm = vacts::model;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// ---- small test problems ---------------------------------------------------------------------

/// Rosenbrock in the unit disk: min (1-x)^2 + 100 (y - x^2)^2 s.t. x^2 + y^2 <= 1.
struct DiskRosenbrock final : vo::SmoothProblem {
  int n() const override { return 2; }
  int m() const override { return 1; }
  void bounds(VectorXd& xl, VectorXd& xu, VectorXd& gl, VectorXd& gu) const override {
    xl = VectorXd::Constant(2, -2.0);
    xu = VectorXd::Constant(2, 2.0);
    gl = VectorXd::Constant(1, -vm::kInf);
    gu = VectorXd::Constant(1, 1.0);
  }
  bool eval_f(const VectorXd& x, double& f, VectorXd* g) override {
    f = (1 - x[0]) * (1 - x[0]) + 100 * std::pow(x[1] - x[0] * x[0], 2);
    if (g) {
      g->resize(2);
      (*g)[0] = -2 * (1 - x[0]) - 400 * x[0] * (x[1] - x[0] * x[0]);
      (*g)[1] = 200 * (x[1] - x[0] * x[0]);
    }
    return true;
  }
  bool eval_g(const VectorXd& x, VectorXd& g, MatrixXd* J) override {
    g.resize(1);
    g[0] = x.squaredNorm();
    if (J) {
      J->resize(1, 2);
      (*J)(0, 0) = 2 * x[0];
      (*J)(0, 1) = 2 * x[1];
    }
    return true;
  }
};

/// QP: min (x-3)^2 + (y-2)^2 s.t. x + 2y <= 4, 0 <= y, x <= 2.5. Closed form: the projection of
/// (3, 2) on x + 2y = 4 is (2.4, 0.8), inside the bounds; multiplier 2 * 0.6 = 1.2.
struct ProjectionQP final : vo::SmoothProblem {
  double rhs = 4.0;
  int n() const override { return 2; }
  int m() const override { return 1; }
  void bounds(VectorXd& xl, VectorXd& xu, VectorXd& gl, VectorXd& gu) const override {
    xl = VectorXd(2);
    xu = VectorXd(2);
    xl << -vm::kInf, 0.0;
    xu << 2.5, vm::kInf;
    gl = VectorXd::Constant(1, -vm::kInf);
    gu = VectorXd::Constant(1, rhs);
  }
  bool eval_f(const VectorXd& x, double& f, VectorXd* g) override {
    f = std::pow(x[0] - 3, 2) + std::pow(x[1] - 2, 2);
    if (g) {
      g->resize(2);
      (*g) << 2 * (x[0] - 3), 2 * (x[1] - 2);
    }
    return true;
  }
  bool eval_g(const VectorXd& x, VectorXd& g, MatrixXd* J) override {
    g.resize(1);
    g[0] = x[0] + 2 * x[1];
    if (J) {
      J->resize(1, 2);
      (*J) << 1, 2;
    }
    return true;
  }
};

TEST(Ipopt, RosenbrockInDiskSatisfiesKKT) {
  DiskRosenbrock p;
  const vo::IpoptResult r = vo::solve_ipopt(p, VectorXd::Zero(2));
  ASSERT_TRUE(r.converged) << r.status;
  EXPECT_EQ(r.status, "Solve_Succeeded");
  // Independent check: the KKT conditions. The constraint is active (the free optimum (1,1) lies
  // outside), grad f + lambda grad g = 0 with lambda >= 0. Tolerances: Ipopt's tol is 1e-8 on the
  // scaled KKT error; 1e-6 leaves margin for its scaling.
  EXPECT_NEAR(r.x.squaredNorm(), 1.0, 1e-7);
  VectorXd gf;
  double f = 0;
  p.eval_f(r.x, f, &gf);
  const VectorXd gg = 2 * r.x;
  const double lambda = -gf.dot(gg) / gg.squaredNorm();
  EXPECT_GT(lambda, 0.0);
  EXPECT_LT((gf + lambda * gg).norm(), 1e-6);
  EXPECT_NEAR(r.lambda[0], lambda, 1e-5);
  // The known optimum (MATLAB's fmincon example): (0.7864, 0.6177), f = 0.0457.
  EXPECT_NEAR(r.x[0], 0.7864, 1e-4);
  EXPECT_NEAR(r.x[1], 0.6177, 1e-4);
  EXPECT_GT(r.iterations, 0);
  EXPECT_FALSE(r.history.empty());
  EXPECT_GT(r.f_evaluations, 0);
  EXPECT_GE(r.seconds, 0.0);
}

TEST(Ipopt, QPWithActiveConstraintMatchesClosedForm) {
  ProjectionQP p;
  const vo::IpoptResult r = vo::solve_ipopt(p, VectorXd::Zero(2));
  ASSERT_TRUE(r.converged) << r.status;
  // Tolerance 1e-7: the solution is unique and Ipopt's tol is 1e-8.
  EXPECT_NEAR(r.x[0], 2.4, 1e-7);
  EXPECT_NEAR(r.x[1], 0.8, 1e-7);
  EXPECT_NEAR(r.objective, 0.36 + 1.44, 1e-7);
  EXPECT_NEAR(r.lambda[0], 1.2, 1e-6);
  // Move the constraint so that the bound x <= 2.5 becomes active: min over x = 2.5 of
  // (y - 2)^2 s.t. 2y <= rhs - 2.5; rhs = 5.5: y = 1.5.
  p.rhs = 5.5;
  const vo::IpoptResult r2 = vo::solve_ipopt(p, VectorXd::Zero(2));
  ASSERT_TRUE(r2.converged);
  EXPECT_NEAR(r2.x[0], 2.5, 1e-7);
  EXPECT_NEAR(r2.x[1], 1.5, 1e-7);
  EXPECT_GT(r2.z_upper[0], 0.1);  // the bound is active: its multiplier is positive
}

TEST(Ipopt, InfeasibleProblemIsAReportedStatus) {
  ProjectionQP p;
  p.rhs = -1.0;  // x + 2y <= -1 with y >= 0 and x free: feasible; make it infeasible with x >= 0
  struct Infeasible final : vo::SmoothProblem {
    int n() const override { return 1; }
    int m() const override { return 1; }
    void bounds(VectorXd& xl, VectorXd& xu, VectorXd& gl, VectorXd& gu) const override {
      xl = VectorXd::Constant(1, -10);
      xu = VectorXd::Constant(1, 10);
      gl = VectorXd::Constant(1, -vm::kInf);
      gu = VectorXd::Constant(1, -1.0);  // x^2 <= -1: impossible
    }
    bool eval_f(const VectorXd& x, double& f, VectorXd* g) override {
      f = x[0];
      if (g) *g = VectorXd::Ones(1);
      return true;
    }
    bool eval_g(const VectorXd& x, VectorXd& g, MatrixXd* J) override {
      g = VectorXd::Constant(1, x[0] * x[0]);
      if (J) *J = MatrixXd::Constant(1, 1, 2 * x[0]);
      return true;
    }
  } q;
  const vo::IpoptResult r = vo::solve_ipopt(q, VectorXd::Constant(1, 3.0));
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.status, "Solve_Succeeded");
  EXPECT_EQ(r.x.size(), 1);
  EXPECT_TRUE(std::isfinite(r.x[0]));
}

// ---- NLopt adapter ---------------------------------------------------------------------------

/// A multimodal function on [-3, 3]^2 with its global minimum -2 at (1, -0.5) (a narrow Gaussian
/// well on a cosine landscape whose other minima are >= -1).
double wells(const VectorXd& x) {
  const double a = x[0] - 1.0, b = x[1] + 0.5;
  return -std::cos(3 * x[0]) * std::cos(3 * x[1]) * 0.5 - 1.5 * std::exp(-(a * a + b * b) / 0.05) -
         0.5 * std::exp(-(a * a + b * b));
}

TEST(NLopt, DirectLFindsTheGlobalWell) {
  vo::GlobalSettings s;
  s.algorithm = vo::GlobalAlgorithm::direct_l;
  s.evaluations = 2000;
  s.starts = 3;
  const VectorXd lo = VectorXd::Constant(2, -3), hi = VectorXd::Constant(2, 3);
  const vo::GlobalResult r = vo::global_search(wells, lo, hi, s);
  EXPECT_EQ(r.status, "MAXEVAL_REACHED");
  EXPECT_LE(r.evaluations, 2000 + 20);  // DIRECT may finish the current sweep of boxes
  ASSERT_FALSE(r.starts.empty());
  // 0.05: the well's half-width is ~0.2, so DIRECT within 2000 evaluations lands inside it.
  EXPECT_NEAR(r.best_x[0], 1.0, 0.05);
  EXPECT_NEAR(r.best_x[1], -0.5, 0.05);
  EXPECT_LT(r.best_value, -1.9);
  EXPECT_EQ(r.starts.size(), 3u);
  for (std::size_t i = 0; i < r.starts.size(); ++i) {
    for (std::size_t j = i + 1; j < r.starts.size(); ++j)
      EXPECT_GE(((r.starts[i].x - r.starts[j].x) / 6.0).norm(), 0.05 * std::sqrt(2.0) - 1e-12);
  }
}

TEST(NLopt, HaltonSampleIsDeterministicAndInTheBox) {
  double p[3];
  vo::halton_point(0, 3, p);
  // Radical inverses of 1 in bases 2, 3, 5.
  EXPECT_DOUBLE_EQ(p[0], 0.5);
  EXPECT_DOUBLE_EQ(p[1], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(p[2], 0.2);
  vo::halton_point(4, 2, p);  // index 5: base 2 -> 0.101b = 0.625, base 3 -> 12_3 -> 2/3 + 1/9
  EXPECT_DOUBLE_EQ(p[0], 0.625);
  EXPECT_NEAR(p[1], 2.0 / 3.0 + 1.0 / 9.0, 1e-15);
  vo::GlobalSettings s;
  s.algorithm = vo::GlobalAlgorithm::halton;
  s.evaluations = 300;
  const VectorXd lo = VectorXd::Constant(2, -3), hi = VectorXd::Constant(2, 3);
  const vo::GlobalResult a = vo::global_search(wells, lo, hi, s);
  const vo::GlobalResult b = vo::global_search(wells, lo, hi, s);
  EXPECT_EQ(a.evaluations, 300);
  EXPECT_EQ(a.best_x, b.best_x);
  EXPECT_TRUE((a.best_x.array() >= lo.array()).all() && (a.best_x.array() <= hi.array()).all());
}

// ---- the design model ------------------------------------------------------------------------

/// The paper's case study (docs/model.md §7) with every winch 5 cm below J, so that the winch's
/// own moment arm matters (winch_placement.yaml's z offset).
vm::System case_study(bool winch) {
  vm::System s = vacts::testing::case_study_system(winch);
  for (vm::Cable& c : s.cables)
    c.mount.offset = vm::Vec3(0, 0, -0.05);
  return s;
}

vo::DesignVariable common_inclination(double lo, double hi, double init) {
  vo::DesignVariable v;
  v.path = "cables[*].inclination";
  v.set = [](vm::System& s, double x) {
    for (auto& c : s.cables)
      c.inclination = x * kDeg;
  };
  v.get = [](const vm::System& s) { return s.cables[0].inclination / kDeg; };
  v.lower = lo;
  v.upper = hi;
  v.initial = init;
  return v;
}

/// The 5-variable winch placement (mount.offset x, y, z, mount.rot_z, drum_radius) of every winch.
std::vector<vo::DesignVariable> winch_placement() {
  std::vector<vo::DesignVariable> vars;
  for (int k = 0; k < 3; ++k) {
    vo::DesignVariable v;
    v.path = "winch.mount.offset[" + std::to_string(k) + "]";
    v.set = [k](vm::System& s, double x) {
      for (auto& c : s.cables)
        c.mount.offset[k] = x;
    };
    v.get = [k](const vm::System& s) { return s.cables[0].mount.offset[k]; };
    v.lower = k == 2 ? -0.08 : -0.05;
    v.upper = k == 2 ? 0.0 : 0.05;
    v.initial = k == 2 ? -0.05 : 0.02;
    vars.push_back(v);
  }
  vo::DesignVariable rz;
  rz.path = "winch.mount.rot_z";
  rz.set = [](vm::System& s, double x) {
    for (auto& c : s.cables)
      c.mount.rot_z = x * kDeg;
  };
  rz.get = [](const vm::System& s) { return s.cables[0].mount.rot_z / kDeg; };
  rz.lower = -90;
  rz.upper = 90;
  rz.initial = 30;
  vars.push_back(rz);
  vo::DesignVariable rd;
  rd.path = "winch.drum_radius";
  rd.set = [](vm::System& s, double x) {
    for (auto& q : s.quadrotors)
      q.winch.drum_radius = x;
  };
  rd.get = [](const vm::System& s) { return s.quadrotors[0].winch.drum_radius; };
  rd.lower = 0.005;
  rd.upper = 0.05;
  rd.initial = 0.02;
  vars.push_back(rd);
  return vars;
}

/// Checks every row of the constraint Jacobian (design variables and s) against central
/// differences at x. Tolerances: rel 1e-5, abs 1e-6 (N or m^2 per file unit): the tension ends are
/// refined to adjacent doubles, so the finite differences carry about 1e-16/1e-6 = 1e-10 noise
/// relative; the margin covers the curvature of the facet offsets over the 1e-6 step.
void expect_jacobian_matches(vo::DesignModel& model, const VectorXd& x, double s) {
  VectorXd g;
  MatrixXd J;
  ASSERT_TRUE(model.constraints(x, s, g, &J));
  VectorXd z(x.size() + 1);
  z << x, s;
  auto f = [&](const VectorXd& zz) {
    VectorXd gg;
    EXPECT_TRUE(model.constraints(zz.head(x.size()), zz[x.size()], gg, nullptr));
    return gg;
  };
  EXPECT_TRUE(vacts::testing::jacobian_matches(f, z, J, 1e-5, 1e-6));
}

/// The same for the lifted rows over [x; s; tau], with tau near the true intervals.
void expect_lifted_jacobian_matches(vo::DesignModel& model, const VectorXd& x, double s,
                                    const std::vector<vo::ConfigEvaluation>& ev) {
  const int m = static_cast<int>(ev[0].tension_max.size());
  VectorXd tau(model.tension_variable_count());
  for (int c = 0; c < model.config_count(); ++c) {
    for (int i = 0; i < m; ++i) {
      tau[c * 2 * m + i] = ev[static_cast<std::size_t>(c)].tension_min[i] + 0.3;
      tau[c * 2 * m + m + i] = ev[static_cast<std::size_t>(c)].tension_max[i] - 0.2;
    }
  }
  VectorXd g;
  MatrixXd J;
  ASSERT_TRUE(model.lifted_constraints(x, s, tau, g, &J));
  EXPECT_EQ(g.size(), model.lifted_constraint_count());
  const int nx = static_cast<int>(x.size());
  VectorXd z(nx + 1 + tau.size());
  z << x, s, tau;
  auto f = [&](const VectorXd& zz) {
    VectorXd gg;
    EXPECT_TRUE(model.lifted_constraints(zz.head(nx), zz[nx], zz.tail(tau.size()), gg, nullptr));
    return gg;
  };
  EXPECT_TRUE(vacts::testing::jacobian_matches(f, z, J, 1e-5, 1e-6));
}

TEST(DesignModel, WinchPlacementGradientsMatchFiniteDifferences) {
  const unsigned seed = vacts::testing::test_seed(20261214u);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  vo::DesignSpec spec;
  spec.base = case_study(true);
  spec.variables = winch_placement();
  spec.variables.push_back(common_inclination(20, 70, 50));
  spec.constraints.footprint_radius = 0.9;
  spec.constraints.min_distance = 0.5;
  spec.constraints.bounds.push_back({vo::Quantity::tension_max, -1, 1.0, 30.0, "tension_max"});
  spec.constraints.bounds.push_back({vo::Quantity::thrust_max, 1, 5.0, 25.0, "thrust_max"});
  spec.constraints.bounds.push_back({vo::Quantity::footprint, -1, 0.1, 2.0, "footprint"});
  vo::DesignModel model(spec);
  EXPECT_EQ(model.constraint_count(), 6 + 3 + 3 + 6 + 2 + 6);
  std::uniform_real_distribution<double> u(0.15, 0.85);
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    VectorXd x(6);
    for (int k = 0; k < 6; ++k) {
      const auto& v = spec.variables[static_cast<std::size_t>(k)];
      x[k] = v.lower + u(rng) * (v.upper - v.lower);
    }
    std::vector<vo::ConfigEvaluation> ev;
    if (!model.evaluate(x, ev)) continue;  // an empty tension interval: no derivative there
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_jacobian_matches(model, x, 0.3);
    expect_lifted_jacobian_matches(model, x, 0.3, ev);
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(DesignModel, DisturbanceOperatingSetAndActsGradients) {
  vo::DesignSpec spec;
  spec.base = case_study(false);
  spec.base.required.disturbance_force = vm::Vec3(0.5, 0.3, 0.2);
  spec.variables = {common_inclination(20, 70, 40)};
  vo::DesignVariable len;
  len.path = "cables[1].length";
  len.set = [](vm::System& s, double x) { s.cables[1].length = x; };
  len.get = [](const vm::System& s) { return s.cables[1].length; };
  len.lower = 0.5;
  len.upper = 1.5;
  len.initial = 1.0;
  spec.variables.push_back(len);
  for (double mass : {0.5, 1.0}) {
    vo::OperatingPoint op;
    op.values = {{"payload.mass", {mass}}};
    op.apply = [mass](vm::System& s) { s.payload.mass = mass; };
    spec.operating.push_back(op);
  }
  spec.constraints.footprint_radius = 1.0;
  vo::DesignModel model(spec);
  EXPECT_EQ(model.config_count(), 2);
  EXPECT_EQ(model.constraint_count(), 2 * (6 * 8 + 3));
  VectorXd x(2);
  x << 43.0, 1.2;
  expect_jacobian_matches(model, x, 0.1);
  std::vector<vo::ConfigEvaluation> ev;
  ASSERT_TRUE(model.evaluate(x, ev));
  expect_lifted_jacobian_matches(model, x, 0.1, ev);
}

/// The capacity margin and tension bounds of the design model agree with the wrench area's
/// analysis (an independent implementation of docs/model.md §4-§5).
TEST(DesignModel, AgreesWithWrenchAnalysis) {
  for (bool winch : {false, true}) {
    vo::DesignSpec spec;
    spec.base = case_study(winch);
    spec.variables = winch ? winch_placement() : std::vector<vo::DesignVariable>{};
    spec.variables.push_back(common_inclination(10, 80, 45));
    vo::DesignModel model(spec);
    for (double inc : {20.0, 35.0, 50.0, 65.0}) {
      VectorXd x(model.variable_count());
      for (int k = 0; k < x.size(); ++k)
        x[k] = spec.variables[static_cast<std::size_t>(k)].initial;
      x[x.size() - 1] = inc;
      std::vector<vo::ConfigEvaluation> ev;
      const bool ok = model.evaluate(x, ev);
      const vm::System sys = model.system_at(x, 0);
      vacts::wrench::Workspace ws(sys);
      const vacts::wrench::Analysis& a = vacts::wrench::analyze(sys, ws);
      SCOPED_TRACE(std::string(winch ? "VACTS" : "ACTS") + " inclination " + std::to_string(inc));
      ASSERT_EQ(ok, a.status == vacts::wrench::Status::ok);
      if (!ok) continue;
      // 1e-7 N: both evaluate the same statics (wrench/statics.hpp) and tension search (to 1e-12 N
      // here, 1e-9 N there), and the facets independently (epigraph rows here, HSM there), plus
      // the facet arithmetic; gamma is O(10 N).
      EXPECT_NEAR(ev[0].capacity_margin, a.capacity_margin, 1e-7);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(ev[0].tension_max[i], a.cables[i].tension_max, 1e-7);
        EXPECT_NEAR(ev[0].tension_min[i], a.cables[i].tension_min, 1e-7);
        EXPECT_EQ(ev[0].limit[i], vacts::wrench::to_string(a.cables[i].limit));
        EXPECT_NEAR(ev[0].thrust_max[i], a.quadrotors[i].thrust_max, 1e-6);
      }
    }
  }
}

// ---- optima --------------------------------------------------------------------------------

double gamma_at(vo::DesignModel& model, const VectorXd& x) {
  std::vector<vo::ConfigEvaluation> ev;
  if (!model.evaluate(x, ev)) return -vm::kInf;
  double g = vm::kInf;
  for (const auto& e : ev)
    g = std::min(g, e.capacity_margin);
  return g;
}

TEST(Optimize, ActsOptimalInclinationNearThePapers50Degrees) {
  vo::DesignSpec spec;
  spec.base = case_study(false);
  spec.variables = {common_inclination(5, 85, 30)};
  spec.global.algorithm = vo::GlobalAlgorithm::none;
  vo::DesignModel model(spec);
  const vo::OptimizeResult r = vo::optimize(model);
  ASSERT_EQ(r.status, "optimal");
  // "Near 50 deg": the paper reads 50 deg off its own figure, with propeller geometry (r, k_f,
  // k_m) it does not state; with docs/model.md §7's chosen values this model puts the optimum
  // at 43.7 deg, and the wrench area's independent analysis agrees (AgreesWithWrenchAnalysis, and
  // the grid below). 7 deg is the distance we can defend as "near"; a modelling error (e.g. a wrong
  // moment sign) moves the optimum by tens of degrees.
  EXPECT_NEAR(r.design[0], 50.0, 7.0);
  // Dense grid of the same problem (0.05 deg): the optimum is never worse than the grid's best,
  // and the grid's best is within the grid's resolution of it (gamma's slope is < 1 N/deg).
  double best = -vm::kInf, arg = 0;
  for (double t = 5; t <= 85 + 1e-9; t += 0.05) {
    const double g = gamma_at(model, VectorXd::Constant(1, t));
    if (g > best) best = g, arg = t;
  }
  EXPECT_GE(r.margin, best - 1e-9);
  EXPECT_LE(r.margin - best, 0.05 * 1.0);
  EXPECT_NEAR(r.design[0], arg, 0.05 + 1e-6);
  std::printf("ACTS optimum: inclination %.4f deg, gamma %.6f N (grid: %.2f deg, %.6f N)\n",
              r.design[0], r.margin, arg, best);
}

TEST(Optimize, VactsOptimumDiffersFromActs) {
  vo::DesignSpec acts, vacts_spec;
  acts.base = case_study(false);
  acts.variables = {common_inclination(5, 85, 30)};
  acts.global.algorithm = vo::GlobalAlgorithm::none;
  vacts_spec = acts;
  vacts_spec.base = case_study(true);
  // The winch at the quadrotor's centre (studies/paper/inclination.yaml): the best case of
  // conclusion (i), with an interior optimum.
  for (auto& c : vacts_spec.base.cables)
    c.mount.offset = vm::Vec3::Zero();
  vo::DesignModel ma(acts), mv(vacts_spec);
  const vo::OptimizeResult ra = vo::optimize(ma), rv = vo::optimize(mv);
  ASSERT_EQ(ra.status, "optimal");
  ASSERT_EQ(rv.status, "optimal");
  std::printf("ACTS %.3f deg (%.4f N), VACTS %.3f deg (%.4f N)\n", ra.design[0], ra.margin,
              rv.design[0], rv.margin);
  // The paper's conclusion (iii): the optimal inclination changes with winches, and (i) the VACTS
  // margin is smaller. 0.5 deg is ten times Ipopt's resolution on this one-variable problem.
  EXPECT_GT(std::abs(ra.design[0] - rv.design[0]), 0.5);
  EXPECT_LT(rv.margin, ra.margin);
  EXPECT_GT(rv.margin, 0.0);  // an interior optimum that carries the payload
  EXPECT_GT(rv.design[0], 5.0 + 0.5);
}

TEST(Optimize, WinchPlacementBeatsAGridAndReportsEveryStart) {
  vo::DesignSpec spec;
  spec.base = case_study(true);
  // Two variables so that a dense grid stays cheap: offset x and z of every winch.
  auto all = winch_placement();
  spec.variables = {all[0], all[2]};
  spec.global.algorithm = vo::GlobalAlgorithm::direct_l;
  spec.global.evaluations = 150;
  spec.global.starts = 3;
  vo::DesignModel model(spec);
  const vo::OptimizeResult r = vo::optimize(model);
  ASSERT_EQ(r.status, "optimal");
  EXPECT_EQ(r.starts.size(), 1 + r.global.starts.size());
  for (const auto& s : r.starts)
    EXPECT_FALSE(s.ipopt.status.empty());
  // Grid 41 x 41 on [-0.05, 0.05] x [-0.08, 0]: steps 2.5 mm and 2 mm.
  double best = -vm::kInf;
  for (int i = 0; i <= 40; ++i) {
    for (int k = 0; k <= 40; ++k) {
      VectorXd x(2);
      x << -0.05 + 0.1 * i / 40, -0.08 + 0.08 * k / 40;
      best = std::max(best, gamma_at(model, x));
    }
  }
  // Never worse than the grid (1e-7 N: Ipopt's tolerance on s).
  EXPECT_GE(r.margin, best - 1e-7);
  std::printf("winch x, z optimum (%.5f, %.5f) m: gamma %.6f N; grid best %.6f N\n", r.design[0],
              r.design[1], r.margin, best);
}

TEST(Optimize, ImpossibleFootprintIsReportedInfeasible) {
  vo::DesignSpec spec;
  spec.base = case_study(false);
  spec.variables = {common_inclination(20, 80, 50)};
  // With 1 m cables at >= 20 deg every quadrotor is at least sin(20 deg) = 0.34 m out.
  spec.constraints.footprint_radius = 0.1;
  spec.global.algorithm = vo::GlobalAlgorithm::halton;
  spec.global.evaluations = 20;
  vo::DesignModel model(spec);
  const vo::OptimizeResult r = vo::optimize(model);
  EXPECT_EQ(r.status, "infeasible");
  ASSERT_GE(r.best, 0);
  EXPECT_GT(r.starts[static_cast<std::size_t>(r.best)].max_violation, 0.01);
}

TEST(Optimize, FootprintConstraintIsActiveWhenItBinds) {
  vo::DesignSpec spec;
  spec.base = case_study(false);
  spec.variables = {common_inclination(5, 85, 30)};
  spec.constraints.footprint_radius = 0.6;  // sin(theta) <= 0.6 roughly: theta <= ~37 deg
  spec.global.algorithm = vo::GlobalAlgorithm::none;
  vo::DesignModel model(spec);
  const vo::OptimizeResult r = vo::optimize(model);
  ASSERT_EQ(r.status, "optimal");
  for (double f : r.configs[0].footprint)
    EXPECT_LE(f, 0.6 + 1e-6);
  double worst = 0;
  for (double f : r.configs[0].footprint)
    worst = std::max(worst, f);
  EXPECT_NEAR(worst, 0.6, 1e-6);
  bool listed = false;
  for (const auto& a : r.active)
    listed |= a.find("footprint_radius") != std::string::npos;
  EXPECT_TRUE(listed);
}

/// A rigid payload held by six quadrotors, one cable each (studies/rigid/six_quadrotors_optimize):
/// attachments on a hexagon of radius 0.2 m, azimuths alternately 30 deg either side of radial.
vm::System six_rigid(bool winch = false) {
  vm::System sys = case_study(winch);
  const vm::QuadrotorSlot q = sys.quadrotors[0];
  sys.quadrotors.assign(6, q);
  sys.cables.clear();
  sys.payload.type = vm::PayloadType::rigid;
  sys.payload.mass = 2.0;
  sys.payload.inertia = vm::Vec3(0.05, 0.05, 0.08);
  sys.payload.attachments.clear();
  const double az[6] = {30, 30, 150, 150, -90, -90};
  for (int i = 0; i < 6; ++i) {
    const double a = M_PI / 3.0 * i;
    sys.payload.attachments.emplace_back(0.2 * std::cos(a), 0.2 * std::sin(a), 0.0);
    vm::Cable c;
    if (winch) c.mount.offset = vm::Vec3(0, 0, -0.05);
    c.quadrotor = i;
    c.attachment = i;
    c.azimuth = az[i] * M_PI / 180.0;
    c.inclination = 40.0 * M_PI / 180.0;
    sys.cables.push_back(c);
  }
  return sys;
}

TEST(DesignModel, RigidSixQuadrotorsGradientsAndAnalysis) {
  // The 6-D rows (facets of 5-subsets by the generalised cross product, docs/model.md §12a):
  // their Jacobians against central differences at seeded random designs (inclination and the
  // ACTS attachment height), and the margin against wrench::analyze (CGAL-free HSM, unit normals)
  // to 1e-7 N (two independent facet computations of an O(1 N) margin, tension ends to 1e-9 N).
  const unsigned seed = vacts::testing::test_seed(612u);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  vo::DesignSpec spec;
  spec.base = six_rigid();
  spec.variables = {common_inclination(10, 70, 40)};
  vo::DesignVariable h;
  h.path = "attach[2]";
  h.set = [](vm::System& s, double x) {
    for (vm::QuadrotorSlot& q : s.quadrotors)
      q.attach[2] = x;
  };
  h.get = [](const vm::System& s) { return s.quadrotors[0].attach[2]; };
  h.lower = -0.1;
  h.upper = 0.0;
  h.initial = -0.05;
  spec.variables.push_back(h);
  vo::DesignModel model(spec);
  EXPECT_EQ(model.constraint_count(), 2 * 6);  // C(6, 5) facets, two sides each
  std::uniform_real_distribution<double> u(0.1, 0.9);
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    VectorXd x(2);
    x << 10 + 60 * u(rng), -0.1 + 0.1 * u(rng);
    std::vector<vo::ConfigEvaluation> ev;
    const bool ok = model.evaluate(x, ev);
    const vm::System sys = model.system_at(x, 0);
    vacts::wrench::Workspace ws(sys);
    const vacts::wrench::Analysis& a = vacts::wrench::analyze(sys, ws);
    SCOPED_TRACE("trial " + std::to_string(trial));
    ASSERT_EQ(ok, a.status == vacts::wrench::Status::ok);
    if (!ok) continue;
    EXPECT_NEAR(ev[0].capacity_margin, a.capacity_margin, 1e-7);
    expect_jacobian_matches(model, x, 0.3);
    expect_lifted_jacobian_matches(model, x, 0.3, ev);
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(DesignModel, RigidSixQuadrotorsVactsGradientsAndAnalysis) {
  // The same 6-D rows with a winch on every quadrotor (tangent exit), the inclination as the
  // variable: Jacobians against central differences, gamma against wrench::analyze (1e-7 N).
  vo::DesignSpec spec;
  spec.base = six_rigid(true);
  spec.variables = {common_inclination(5, 40, 10)};
  vo::DesignModel model(spec);
  int checked = 0;
  for (double inc : {6.0, 10.5, 17.0, 25.0}) {
    VectorXd x(1);
    x << inc;
    std::vector<vo::ConfigEvaluation> ev;
    const bool ok = model.evaluate(x, ev);
    const vm::System sys = model.system_at(x, 0);
    vacts::wrench::Workspace ws(sys);
    const vacts::wrench::Analysis& a = vacts::wrench::analyze(sys, ws);
    SCOPED_TRACE("inclination " + std::to_string(inc));
    ASSERT_EQ(ok, a.status == vacts::wrench::Status::ok);
    if (!ok) continue;
    EXPECT_NEAR(ev[0].capacity_margin, a.capacity_margin, 1e-7);
    expect_jacobian_matches(model, x, 0.05);
    expect_lifted_jacobian_matches(model, x, 0.05, ev);
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

TEST(DesignModel, RejectsWhatTheFormulationDoesNotCover) {
  vo::DesignSpec spec;
  spec.base = case_study(false);
  EXPECT_THROW(vo::DesignModel{spec}, std::invalid_argument);  // no variable
  vo::DesignVariable noop;
  noop.path = "quadrotor.inertia[0]";
  noop.set = [](vm::System& s, double x) { s.quadrotors[0].body.inertia[0] = x; };
  noop.get = [](const vm::System& s) { return s.quadrotors[0].body.inertia[0]; };
  noop.lower = 0.01;
  noop.upper = 0.02;
  noop.initial = 0.015;
  spec.variables = {noop};
  EXPECT_THROW(vo::DesignModel{spec}, std::invalid_argument);  // no effect on the margin
  // A rigid payload needs six cables at least (6-D), and no moment disturbance box.
  vo::DesignSpec rigid;
  rigid.base = six_rigid();
  rigid.base.cables.pop_back();
  rigid.base.quadrotors.pop_back();
  rigid.variables = {common_inclination(10, 70, 40)};
  EXPECT_THROW(vo::DesignModel{rigid}, std::invalid_argument);
  rigid.base = six_rigid();
  rigid.base.required.disturbance_moment = vm::Vec3(0.1, 0.0, 0.0);
  EXPECT_THROW(vo::DesignModel{rigid}, std::invalid_argument);
}

}  // namespace
