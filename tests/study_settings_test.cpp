// The typed settings of a study (docs/architecture.md, "Study: typed settings"): the loader reads
// `optimize:` and `simulate:` into optimize::OptimizeSpec and sim::SimulateSpec (SI units), an
// absent section is nullopt and its users raise the error a missing section always gave, and a
// bad section is refused by the loader itself at file:line:column.
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "vacts/io/optimize_problem.hpp"
#include "vacts/study/study.hpp"

namespace {

using namespace vacts;

const std::string kSystem = R"(vacts: 1
name: typed
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  payload: {mass: 0.67}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50}
    - {quadrotor: 1, azimuth: 120, inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
)";

std::string error_of(const std::string& text) {
  try {
    (void)study::load_text(text, "s.yaml");
  } catch (const study::Error& e) {
    return e.what();
  }
  return "";
}

TEST(StudySettings, SectionsAreTypedAtLoad) {
  const study::Study st = study::load_text(kSystem + R"(optimize:
  variables: [{path: "cables[*].inclination", lower: 20, upper: 60, initial: 40}]
  ipopt: {tol: 1.0e-9}
  method: derivative_free
  derivative_free: {algorithm: cobyla, polygon_rays: 32}
simulate:
  step: 0.002
  rates: {main: 50, attitude: 250}
  waypoints:
    - {time: 1, payload: [0, 0, 0.1], azimuth: [10, 130, -110]}
)",
                                           "s.yaml");
  ASSERT_TRUE(st.optimize.has_value());
  const optimize::OptimizeSpec& o = *st.optimize;
  EXPECT_EQ(o.method, optimize::Method::derivative_free);
  EXPECT_EQ(o.free.algorithm, optimize::LocalAlgorithm::cobyla);
  EXPECT_EQ(o.free.polygon_rays, 32);
  EXPECT_EQ(o.free.evaluations, 300);  // default
  EXPECT_EQ(o.design.ipopt.tol, 1e-9);
  EXPECT_EQ(o.design.global.algorithm, optimize::GlobalAlgorithm::direct_l);  // default
  ASSERT_EQ(o.design.variables.size(), 1u);
  const optimize::DesignVariable& v = o.design.variables[0];
  EXPECT_EQ(v.path, "cables[*].inclination");
  EXPECT_EQ(v.lower, 20.0);  // design variables keep file units (degrees)
  EXPECT_EQ(v.upper, 60.0);
  EXPECT_EQ(v.initial, 40.0);
  model::System s = st.system;
  v.set(s, 30.0);
  EXPECT_NEAR(s.cables[2].inclination, 30.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(v.get(s), 30.0, 1e-12);

  ASSERT_TRUE(st.simulate.has_value());
  const sim::SimulateSpec& m = *st.simulate;
  EXPECT_EQ(m.step, 0.002);
  EXPECT_EQ(m.attitude_rate, 250.0);
  ASSERT_EQ(m.waypoints.size(), 1u);
  ASSERT_TRUE(m.waypoints[0].azimuth.has_value());
  EXPECT_NEAR((*m.waypoints[0].azimuth)[1], 130.0 * std::numbers::pi / 180.0, 1e-15);  // radians
  EXPECT_EQ(study::simulate_spec(st).waypoints.size(), 1u);

  // The chosen formulation is the optimiser's decision, made from the typed spec.
  const io::OptimizeProblem p = io::optimize_problem(st);
  EXPECT_FALSE(p.formulation.smooth);
  EXPECT_EQ(p.formulation.reason, "requested by optimize.method: derivative_free");
}

TEST(StudySettings, AbsentSectionsRaiseTheMissingSectionErrors) {
  const study::Study st = study::load_text(kSystem, "s.yaml");
  EXPECT_FALSE(st.optimize.has_value());
  EXPECT_FALSE(st.simulate.has_value());
  try {
    (void)study::optimize_spec(st);
    ADD_FAILURE() << "no optimize: section accepted";
  } catch (const study::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "s.yaml: optimize: the study has no 'optimize:' section; expected one with at "
              "least 'variables' (see docs/optimize.md)");
  }
  try {
    (void)study::simulate_spec(st);
    ADD_FAILURE() << "no simulate: section accepted";
  } catch (const study::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "s.yaml: simulate: expected `duration` > 0 or at least one waypoint");
  }
  // A section written empty is at its own line.
  const study::Study nul = study::load_text(kSystem + "optimize:\nsimulate: ~\n", "s.yaml");
  EXPECT_FALSE(nul.optimize.has_value());
  try {
    (void)study::simulate_spec(nul);
    ADD_FAILURE() << "an empty simulate: section accepted";
  } catch (const study::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("s.yaml:11:", 0), 0u) << e.what();
  }
}

TEST(StudySettings, BadSectionsAreRefusedByTheLoader) {
  EXPECT_NE(error_of(kSystem + "optimize:\n  variables: [{path: \"cables[*].inclination\", lower: "
                               "60, upper: 20}]\n")
                .find("s.yaml:11:"),
            std::string::npos);
  EXPECT_NE(error_of(kSystem + "optimize:\n  variables: [{path: \"cables[*].inclination\", lower: "
                               "20, upper: 60}]\n  methd: smooth\n")
                .find("optimize.methd"),
            std::string::npos);
  const std::string bad_rate =
      error_of(kSystem + "simulate:\n  rates: {main: 33}\n  duration: 1\n");
  EXPECT_NE(bad_rate.find("s.yaml:11:"), std::string::npos) << bad_rate;
  EXPECT_NE(bad_rate.find("simulate.rates.main"), std::string::npos) << bad_rate;
  // The system's own errors still come first.
  EXPECT_NE(error_of(std::string(kSystem).replace(kSystem.find("mass: 0.67"), 10, "mass: -1") +
                     "simulate:\n  rates: {main: 33}\n")
                .find("payload.mass"),
            std::string::npos);
}

}  // namespace
