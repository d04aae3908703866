// The derivative-free design path (docs/optimize.md, docs/model.md §12b): routing, the quadrotor
// position variable and closure, and, on every new system kind, the optimum against a dense grid
// of the same variables analysed by wrench::analyze directly (what `vacts sweep` does per row).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "support/case_study.hpp"
#include "vacts/io/optimize_problem.hpp"
#include "vacts/model/placement.hpp"
#include "vacts/optimize/best_yaw.hpp"
#include "vacts/optimize/derivative_free.hpp"
#include "vacts/study/study.hpp"
#include "vacts/wrench/analysis.hpp"

namespace {

using vacts::optimize::FreeModel;
using vacts::optimize::FreeResult;

// A rigid 1.2 kg payload held by six quadrotors, one cable each (6-D, s_j = 1), attachments 0.3 m
// from the centre, cables twisted +-40 deg so that W_a has a z-moment (radial cables give a flat
// W_a). `extra` is appended to the system (e.g. a winch), `opt` is the optimize section.
std::string rigid_six(const std::string& opt,
                      const std::string& extra = "  attach: [0, 0, -0.05]\n") {
  return R"(vacts: 1
name: rigid_six
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
)" + extra +
         R"(  payload:
    type: rigid
    mass: 1.2
    inertia: [0.02, 0.02, 0.04]
    attachments: [[0.3, 0, 0], [0.15, 0.259807621135, 0], [-0.15, 0.259807621135, 0],
                  [-0.3, 0, 0], [-0.15, -0.259807621135, 0], [0.15, -0.259807621135, 0]]
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: 40, inclination: 30, length: 1.0}
    - {quadrotor: 1, attachment: 1, azimuth: 20, inclination: 30, length: 1.0}
    - {quadrotor: 2, attachment: 2, azimuth: 160, inclination: 30, length: 1.0}
    - {quadrotor: 3, attachment: 3, azimuth: 140, inclination: 30, length: 1.0}
    - {quadrotor: 4, attachment: 4, azimuth: 280, inclination: 30, length: 1.0}
    - {quadrotor: 5, attachment: 5, azimuth: 260, inclination: 30, length: 1.0}
  required: {moment_scale: 0.3}
optimize:
)" + opt;
}

// FlyCrane-like (docs/model.md §12b): rigid 1.2 kg payload, three attachments 0.3 m from its
// centre, three ACTS quadrotors each holding two cables (s_j = 2) that meet 5 cm under J; the
// quadrotors sit 0.55 m from the axis, 0.9 m above the payload (angles to 12 digits: closed to
// ~1e-11 m).
std::string flycrane(const std::string& opt) {
  return R"(vacts: 1
name: flycrane
system:
  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8,
              thrust_max: 4.5, inertia: [0.0123, 0.0123, 0.0224]}
  attach: [0, 0, -0.05]
  payload:
    type: rigid
    mass: 1.2
    inertia: [0.02, 0.02, 0.04]
    attachments: [[0.3, 0, 0], [-0.15, 0.259807621135, 0], [-0.15, -0.259807621135, 0]]
  cables:
    - {quadrotor: 0, attachment: 0, azimuth: 93.0044915989, inclination: 29.2985567693, length: 0.974679434481}
    - {quadrotor: 0, attachment: 1, azimuth: 26.9955084011, inclination: 29.2985567693, length: 0.974679434481}
    - {quadrotor: 1, attachment: 1, azimuth: -146.995508401, inclination: 29.2985567693, length: 0.974679434481}
    - {quadrotor: 1, attachment: 2, azimuth: 146.995508401, inclination: 29.2985567693, length: 0.974679434481}
    - {quadrotor: 2, attachment: 2, azimuth: -26.9955084011, inclination: 29.2985567693, length: 0.974679434481}
    - {quadrotor: 2, attachment: 0, azimuth: -93.0044915989, inclination: 29.2985567693, length: 0.974679434481}
  required: {moment_scale: 0.3}
optimize:
)" + opt;
}

// A point mass with s_j = 2 on quadrotor 0 (VACTS, 3-D, polygon tension set) and a third cable.
std::string point_two_cables(const std::string& opt) {
  return R"(vacts: 1
name: two_cables
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, mount: {offset: [0, 0, -0.05]}}
  payload: {mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50, mount: {offset: [0.05, 0, -0.05]}}
    - {quadrotor: 0, azimuth: 7.48, inclination: 50, mount: {offset: [-0.05, 0, -0.05], rot_z: 180}}
    - {quadrotor: 1, azimuth: 180, inclination: 50}
    - {quadrotor: 2, azimuth: 270, inclination: 50}
optimize:
)" + opt;
}

struct Solved {
  vacts::study::Study st;
  vacts::io::OptimizeProblem problem;
  FreeResult res;
};

Solved solve(const std::string& text) {
  Solved s{vacts::study::load_text(text, "test.yaml"), {}, {}};
  s.problem = vacts::io::optimize_problem(s.st);
  // These tests hold the derivative-free path to dense grids: a system the smooth (Ipopt) path
  // covers as well (a rigid payload with one cable per quadrotor, docs/model.md §12a) is run on
  // the derivative-free path all the same, as `optimize.method: derivative_free` would.
  if (s.problem.formulation.smooth) {
    s.problem.formulation =
        vacts::optimize::choose_formulation(s.problem.spec, s.problem.free, true);
  }
  EXPECT_FALSE(s.problem.formulation.smooth);
  FreeModel model = vacts::io::make_free_model(s.st, s.problem.spec, s.problem.free);
  s.res = vacts::optimize::optimize_free(model, s.problem.formulation);
  return s;
}

// The best margin over a dense grid of the study's variables (count points per variable, ends
// included), each System written by the study's own path setters and analysed by wrench::analyze:
// what `vacts sweep` computes per row.
double grid_best(const Solved& s, int count) {
  const auto& vars = s.problem.spec.variables;
  vacts::wrench::Options o;
  o.polygon_rays = s.problem.free.polygon_rays;
  vacts::wrench::Workspace ws(s.st.system, o);
  double best = -vacts::model::kInf;
  const int nv = static_cast<int>(vars.size());
  long total = 1;
  for (int k = 0; k < nv; ++k)
    total *= count;
  for (long idx = 0; idx < total; ++idx) {
    vacts::model::System sys = s.st.system;
    long r = idx;
    for (int k = 0; k < nv; ++k) {
      const double t = static_cast<double>(r % count) / (count - 1);
      r /= count;
      vars[static_cast<std::size_t>(k)].set(sys,
                                            vars[k].lower + t * (vars[k].upper - vars[k].lower));
    }
    const vacts::wrench::Analysis& a = vacts::wrench::analyze(sys, ws);
    if (a.status == vacts::wrench::Status::ok) best = std::max(best, a.capacity_margin);
  }
  return best;
}

// Tolerance against the grid: the local method stops at xtol 1e-6 of the unit box; near a kink
// (slope at most a few N per unit of the box) that costs well under 1e-5 N. Where a tension set
// is a polygon, the grid and the optimum are evaluated on the same polygon_rays, so the same
// tolerance applies (the discretisation error of the polygon, 2e-3 N at 64 rays, is common to
// both and cancels).
constexpr double kGridTol = 1e-5;

TEST(OptimizeFree, RoutesBySystem) {
  const std::string v = "  variables: [{path: \"cables[*].inclination\", lower: 5, upper: 70}]\n";
  const auto rigid = vacts::io::optimize_problem(vacts::study::load_text(rigid_six(v), "r.yaml"));
  // A rigid payload with one cable per quadrotor (6 cables) takes the smooth 6-D formulation.
  EXPECT_TRUE(rigid.formulation.smooth);
  EXPECT_NE(rigid.formulation.reason.find("rigid payload"), std::string::npos);
  const auto two =
      vacts::io::optimize_problem(vacts::study::load_text(point_two_cables(v), "t.yaml"));
  EXPECT_FALSE(two.formulation.smooth);
  EXPECT_NE(two.formulation.reason.find("s_j = 2"), std::string::npos);
  // A point mass with s_j = 1 stays on the smooth (Ipopt) path unless asked otherwise.
  const std::string point = R"(vacts: 1
name: p
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, mount: {offset: [0, 0, -0.05]}}
  payload: {mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50}
    - {quadrotor: 1, azimuth: 120, inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
optimize:
)";
  EXPECT_TRUE(
      vacts::io::optimize_problem(vacts::study::load_text(point + v, "p.yaml")).formulation.smooth);
  EXPECT_FALSE(vacts::io::optimize_problem(
                   vacts::study::load_text(point + v + "  method: derivative_free\n", "p.yaml"))
                   .formulation.smooth);
  // method: smooth on a system the smooth path does not cover (two cables on a quadrotor) is a
  // one-line error, not the old refusal.
  EXPECT_THROW(vacts::io::optimize_problem(
                   vacts::study::load_text(point_two_cables(v + "  method: smooth\n"), "t.yaml")),
               vacts::study::Error);
}

TEST(OptimizeFree, RigidSixInclinationBeatsGrid) {
  const Solved s =
      solve(rigid_six("  variables: [{path: \"cables[*].inclination\", lower: 5, upper: 70}]\n"
                      "  global: {algorithm: direct_l, evaluations: 40, starts: 2}\n"));
  ASSERT_EQ(s.res.status, "optimal");
  const double grid = grid_best(s, 651);  // 0.1 deg
  EXPECT_GE(s.res.margin, grid - kGridTol) << "grid " << grid;
  EXPECT_GT(s.res.margin, 0.0);
}

TEST(OptimizeFree, RigidSixTwoVariablesBeatGrid) {
  const Solved s =
      solve(rigid_six("  variables:\n"
                      "    - {path: \"cables[*].inclination\", lower: 5, upper: 70}\n"
                      "    - {path: \"quadrotors[*].yaw\", lower: -90, upper: 90}\n"
                      "  global: {algorithm: direct_l, evaluations: 100, starts: 3}\n"));
  ASSERT_EQ(s.res.status, "optimal");
  EXPECT_GE(s.res.margin, grid_best(s, 61) - kGridTol);
}

TEST(OptimizeFree, AttachmentPointBeatsGrid) {
  const Solved s = solve(
      rigid_six("  variables: [{path: \"payload.attachments[0][2]\", lower: -0.2, upper: 0.2}]\n"
                "  global: {algorithm: direct_l, evaluations: 30, starts: 2}\n"));
  ASSERT_EQ(s.res.status, "optimal");
  EXPECT_GE(s.res.margin, grid_best(s, 401) - kGridTol);
}

TEST(OptimizeFree, QuadrotorYawBeatsGrid) {
  const Solved s =
      solve(rigid_six("  variables: [{path: \"quadrotors[2].yaw\", lower: -180, upper: 180}]\n"
                      "  global: {algorithm: direct_l, evaluations: 30, starts: 2}\n"));
  ASSERT_EQ(s.res.status, "optimal");
  EXPECT_GE(s.res.margin, grid_best(s, 721) - kGridTol);
}

TEST(OptimizeFree, PerCableWinchMountBeatsGrid) {
  const std::string winch =
      "  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, axial_offset: 0.02,\n"
      "          exit: tangent, mount: {offset: [0.03, 0, -0.05]}}\n";
  const Solved s = solve(
      rigid_six("  variables: [{path: \"cables[0].mount.offset[0]\", lower: -0.05, upper: 0.05}]\n"
                "  global: {algorithm: direct_l, evaluations: 30, starts: 2}\n",
                winch));
  ASSERT_EQ(s.res.status, "optimal");
  EXPECT_GE(s.res.margin, grid_best(s, 401) - kGridTol);
}

TEST(OptimizeFree, QuadrotorHeightBeatsGridAndMovesCables) {
  const Solved s = solve(
      rigid_six("  variables: [{path: \"quadrotors[*].position[2]\", lower: 0.3, upper: 1.5}]\n"
                "  global: {algorithm: direct_l, evaluations: 30, starts: 2}\n"));
  ASSERT_EQ(s.res.status, "optimal");
  EXPECT_GE(s.res.margin, grid_best(s, 481) - kGridTol);
  // The variable rewrote cable angles and lengths: J read back from every cable is the optimum.
  vacts::model::System best = s.st.system;
  s.problem.spec.variables[0].set(best, s.res.design[0]);
  for (int i = 0; i < best.m(); ++i)
    EXPECT_NEAR(vacts::model::quadrotor_position_from_cable(best, i).z(), s.res.design[0], 1e-12);
}

TEST(OptimizeFree, PointMassTwoCablesBeatsGrid) {
  const Solved s = solve(
      point_two_cables("  variables: [{path: \"cables[3].inclination\", lower: 20, upper: 70}]\n"
                       "  global: {algorithm: direct_l, evaluations: 20, starts: 2}\n"
                       "  derivative_free: {polygon_rays: 16}\n"));
  ASSERT_EQ(s.res.status, "optimal");
  EXPECT_GE(s.res.margin, grid_best(s, 201) - kGridTol);
}

TEST(OptimizeFree, RobustOverMassAndAttitudeReportsWorst) {
  const Solved s =
      solve(rigid_six("  variables: [{path: \"cables[*].inclination\", lower: 5, upper: 70}]\n"
                      "  operating:\n"
                      "    - {path: payload.mass, values: [1.0, 1.4]}\n"
                      "    - {path: \"payload.attitude[0]\", values: [-10, 0, 10]}\n"
                      "    - {path: \"payload.com[0]\", values: [0, 0.03]}\n"
                      "  global: {algorithm: direct_l, evaluations: 40, starts: 2}\n"));
  ASSERT_EQ(s.res.configs.size(), 12u);
  ASSERT_GE(s.res.worst_config, 0);
  double worst = vacts::model::kInf;
  for (const auto& c : s.res.configs)
    worst = std::min(worst, c.capacity_margin);
  EXPECT_EQ(s.res.configs[static_cast<std::size_t>(s.res.worst_config)].capacity_margin, worst);
  EXPECT_EQ(s.res.margin, worst);
  // Each configuration's margin is wrench::analyze's of that System at the optimum.
  vacts::wrench::Workspace ws(s.st.system);
  for (int c = 0; c < 12; ++c) {
    FreeModel m = vacts::io::make_free_model(s.st, s.problem.spec, s.problem.free);
    const vacts::model::System sys = m.system_at(s.res.design, c);
    EXPECT_EQ(vacts::wrench::analyze(sys, ws).capacity_margin,
              s.res.configs[static_cast<std::size_t>(c)].capacity_margin);
  }
}

TEST(OptimizeFree, PlaceQuadrotorClosesTwoCables) {
  vacts::study::Study st = vacts::study::load_text(
      flycrane("  variables: [{path: \"quadrotors[*].position[2]\", lower: 0.3, upper: 1.5}]\n"),
      "f.yaml");
  vacts::model::System sys = st.system;
  EXPECT_LT(vacts::optimize::closure_gap(sys), 1e-9);
  const vacts::model::Vec3 j0 = vacts::model::quadrotor_position_from_cable(sys, 0);
  EXPECT_NEAR(j0.z(), 0.9, 1e-9);
  ASSERT_EQ(vacts::model::place_quadrotor(
                sys, 0, j0 + vacts::model::Vec3(0.1, -0.2, 0.3) - sys.payload.position),
            "");
  EXPECT_LT(vacts::optimize::closure_gap(sys), 1e-10);
  EXPECT_LT((vacts::model::quadrotor_position_from_cable(sys, 1) -
             (j0 + vacts::model::Vec3(0.1, -0.2, 0.3)))
                .norm(),
            1e-10);
}

TEST(OptimizeFree, GeometryThatCannotCloseIsInfeasibleNotACrash) {
  // One cable of a two-cable quadrotor moved alone: the two cables no longer meet.
  const vacts::study::Study st = vacts::study::load_text(
      flycrane("  variables: [{path: \"cables[0].inclination\", lower: 20, upper: 40}]\n"
               "  derivative_free: {polygon_rays: 8}\n"),
      "f.yaml");
  auto p = vacts::io::optimize_problem(st);
  FreeModel model = vacts::io::make_free_model(st, p.spec, p.free);
  ASSERT_TRUE(model.closure_enforced());
  std::vector<vacts::optimize::FreeConfig> ev;
  Eigen::VectorXd x(1);
  x << 35.0;
  EXPECT_EQ(model.evaluate(x, ev), -vacts::model::kInf);
  EXPECT_GT(ev[0].closure_gap, 1e-3);
  EXPECT_GE(model.merit(x), 1e6);
  EXPECT_GT(model.violation(ev), 1e-3);
}

}  // namespace

// ---- best yaw per configuration ---------------------------------------------------------------

namespace {

// The case study (VACTS, winch 3 cm off J so that yaw matters, and its ACTS twin) at several
// inclinations: the best yaw is at least the System's own yaw 0 and at least every point of a
// dense joint grid (24 values per yaw, 15 deg; 13824 analyses) up to the grid's own resolution,
// and the reported yaws reproduce the reported margin through wrench::analyze.
TEST(BestYaw, BeatsYawZeroAndADenseJointGrid) {
  for (const bool winch : {true, false}) {
    for (const double inc : {20.0, 50.0, 70.0}) {
      vacts::model::System sys = vacts::testing::case_study_system(winch, inc);
      if (winch) {
        for (auto& c : sys.cables)
          c.mount.offset = vacts::model::Vec3(0.03, 0.0, -0.05);
      }
      vacts::wrench::Workspace ws(sys);
      vacts::model::System scratch;
      const vacts::optimize::BestYaw b = vacts::optimize::best_yaw(sys, scratch, ws);
      SCOPED_TRACE(std::string(winch ? "VACTS" : "ACTS") + " inclination " + std::to_string(inc));
      ASSERT_EQ(b.status, vacts::wrench::Status::ok);
      EXPECT_GE(b.capacity_margin, b.margin_at_start);
      vacts::model::System check = sys;
      for (int j = 0; j < sys.n(); ++j)
        check.quadrotors[static_cast<std::size_t>(j)].yaw = b.yaw[static_cast<std::size_t>(j)];
      EXPECT_EQ(vacts::wrench::analyze(check, ws).capacity_margin, b.capacity_margin);
      double grid = -vacts::model::kInf;
      const int G = 24;
      for (int a = 0; a < G; ++a) {
        for (int c = 0; c < G; ++c) {
          for (int d = 0; d < G; ++d) {
            check.quadrotors[0].yaw = -std::numbers::pi + 2 * std::numbers::pi * a / G;
            check.quadrotors[1].yaw = -std::numbers::pi + 2 * std::numbers::pi * c / G;
            check.quadrotors[2].yaw = -std::numbers::pi + 2 * std::numbers::pi * d / G;
            const auto& r = vacts::wrench::analyze(check, ws);
            if (r.status == vacts::wrench::Status::ok) grid = std::max(grid, r.capacity_margin);
          }
        }
      }
      EXPECT_GE(b.capacity_margin, grid - 1e-9) << "yaw 0: " << b.margin_at_start;
      std::printf(
          "%s %.0f deg: yaw 0 %.6f N, best %.6f N (grid 15 deg %.6f N), %d analyses, "
          "gap bound %.2e N\n",
          winch ? "VACTS" : "ACTS", inc, b.margin_at_start, b.capacity_margin, grid, b.analyses,
          b.gap_bound);
    }
  }
}

}  // namespace
