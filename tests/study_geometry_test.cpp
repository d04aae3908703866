// Study area, geometry that closes and quadrotors placed by a position (docs/model.md §10b), and
// the `analysis:` section. Each derived quantity is checked against an independent construction
// (the cable end rebuilt from azimuth, inclination and length; distances by hand).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "vacts/kinematics/kinematics.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/study/geometry.hpp"
#include "vacts/study/study.hpp"

using namespace vacts;

namespace {

const std::string kStudies = std::string(VACTS_SOURCE_DIR) + "/studies/flycrane/";

// Two cables from a point payload to quadrotor 0 (ACTS: both end at its `attach`), one to 1.
std::string pair_study(double inclination_b, double length_b, const std::string& extra = "") {
  return "vacts: 1\nsystem:\n"
         "  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 6}\n"
         "  payload: {mass: 1.0}\n"
         "  cables:\n"
         "    - {quadrotor: 0, azimuth: 0, inclination: 30, length: 1}\n"
         "    - {quadrotor: 0, azimuth: 0, inclination: " +
         std::to_string(inclination_b) + ", length: " + std::to_string(length_b) +
         "}\n"
         "    - {quadrotor: 1, azimuth: 180, inclination: 40}\n" +
         extra;
}

// The world end of cable i from the payload reference point, rebuilt from its angles and length.
model::Vec3 cable_end(const model::System& s, int i) {
  const model::Cable& c = s.cables[static_cast<std::size_t>(i)];
  return s.payload.orientation * (s.payload.attachments[static_cast<std::size_t>(c.attachment)] +
                                  c.length * model::cable_unit(c.azimuth, c.inclination));
}

}  // namespace

TEST(StudyClosure, APairThatMeetsIsAcceptedOneThatDoesNotIsRefusedAtTheSecondCable) {
  // Same azimuth and inclination, same length: the ends coincide, as the single `attach` needs.
  EXPECT_NO_THROW(study::load_text(pair_study(30, 1), "pair.yaml"));
  // 0.5 mm apart (length 1.0005): inside the 1 mm tolerance.
  EXPECT_NO_THROW(study::load_text(pair_study(30, 1.0005), "pair.yaml"));
  // 2 mm apart: refused, at cable 1's line (line 7), naming both cables and the gap.
  try {
    (void)study::load_text(pair_study(30, 1.002), "pair.yaml");
    FAIL() << "an open pair was accepted";
  } catch (const study::Error& e) {
    EXPECT_EQ(e.where().line, 7);
    EXPECT_EQ(e.path(), "system.cables[1]");
    EXPECT_NE(e.message().find("cables 0 and 1 of quadrotor 0 do not meet"), std::string::npos)
        << e.what();
    EXPECT_NE(e.message().find("gap 0.002 m"), std::string::npos) << e.what();
  }
  // The case: a different inclination. Gap by hand: |u(30) - u(40)| for unit lengths.
  const double gap =
      (model::cable_unit(0, 30 * M_PI / 180) - model::cable_unit(0, 40 * M_PI / 180)).norm();
  try {
    (void)study::load_text(pair_study(40, 1), "pair.yaml");
    FAIL() << "an open pair was accepted";
  } catch (const study::Error& e) {
    char want[64];
    std::snprintf(want, sizeof want, "are %.6g m apart", gap);
    EXPECT_NE(e.message().find(want), std::string::npos) << e.what() << " / " << want;
  }
}

TEST(StudyClosure, TangentExitsAllowOneDrumDiameterFixedExitsOneMillimetre) {
  // Winch mounts 0.1 m apart along x_j: the drum-axis points are 0.1 m apart. Cable ends on the
  // same azimuth plane, lengths chosen so the ends are 0.1 + delta apart.
  const auto study = [](double delta, const std::string& exit) {
    const double l = 1.0;
    // Two cables at azimuth 0 and 180 deg, inclination theta: ends 2 l sin(theta) apart.
    const double theta = std::asin((0.1 + delta) / (2 * l)) * 180 / M_PI;
    char text[1024];
    std::snprintf(
        text, sizeof text,
        "vacts: 1\nsystem:\n"
        "  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, "
        "thrust_max: 6}\n"
        "  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886, %s}\n"
        "  payload: {mass: 1.0}\n"
        "  cables:\n"
        "    - {quadrotor: 0, azimuth: 0, inclination: %.17g, mount: {offset: [0.05, 0, 0]}}\n"
        "    - {quadrotor: 0, azimuth: 180, inclination: %.17g, mount: {offset: [-0.05, 0, 0]}}\n"
        "    - {quadrotor: 1, azimuth: 90, inclination: 40}\n",
        exit.c_str(), theta, theta);
    return std::string(text);
  };
  // Tangent: tolerance 2 r_d + 1 mm = 41 mm.
  EXPECT_NO_THROW(study::load_text(study(0.040, "exit: tangent"), "t.yaml"));
  EXPECT_THROW(study::load_text(study(0.042, "exit: tangent"), "t.yaml"), study::Error);
  // Fixed exit: one guide hole per quadrotor, so the two ends must coincide within 1 mm; here
  // they are 0.1 m apart whatever delta.
  EXPECT_THROW(study::load_text(study(0.0, "exit: fixed, point: [0, 0, -0.05]"), "f.yaml"),
               study::Error);
  // closure_gap by hand on the tangent case: ends 0.14 m apart, drum points 0.1 m.
  const study::Study st = study::load_text(study(0.040, "exit: tangent"), "t.yaml");
  const study::ClosureGap g = study::closure_gap(st.system, 0, 1);
  EXPECT_NEAR(g.ends, 0.14, 1e-12);
  EXPECT_NEAR(g.points, 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(g.tolerance, 0.041);
}

TEST(StudyPosition, CablesOfAPlacedQuadrotorEndAtItsExitPoints) {
  for (const char* file : {"flycrane_acts.yaml", "flycrane.yaml"}) {
    SCOPED_TRACE(file);
    const study::Study st = study::load(kStudies + file);
    const model::System& s = st.system;
    ASSERT_EQ(s.m(), 6);
    for (int i = 0; i < s.m(); ++i) {
      const model::Cable& c = s.cables[static_cast<std::size_t>(i)];
      const model::QuadrotorSlot& q = s.quadrotors[static_cast<std::size_t>(c.quadrotor)];
      ASSERT_TRUE(q.placed);
      const model::Mat3 level = model::rot_z(q.yaw);
      // The exit point at the level attitude for the cable's own direction: the fixed point.
      const model::Vec3 w = s.payload.orientation * model::cable_unit(c.azimuth, c.inclination);
      const model::Vec3 x_I = kinematics::coincident_point(s, i, w, level);
      EXPECT_LT((cable_end(s, i) - (q.position + level * x_I)).norm(), 1e-12) << "cable " << i;
    }
    // Every pair closes (ACTS: the two ends coincide).
    EXPECT_FALSE(study::first_open_pair(s).has_value());
    if (!s.has_winch) EXPECT_LT((cable_end(s, 0) - cable_end(s, 1)).norm(), 1e-12);
  }
}

TEST(StudyPosition, AnglesWithAPositionAreAnErrorAndTheResolvedStudyLoadsBack) {
  const study::Study st = study::load(kStudies + "flycrane.yaml");
  // The resolved system (check --json) is a study that loads to the same cables, bit for bit.
  nlohmann::json again = {{"vacts", 1}, {"system", st.resolved["system"]}};
  const study::Study back = study::load_text(again.dump(), "resolved.json");
  for (int i = 0; i < st.system.m(); ++i) {
    const auto& a = st.system.cables[static_cast<std::size_t>(i)];
    const auto& b = back.system.cables[static_cast<std::size_t>(i)];
    EXPECT_EQ(a.azimuth, b.azimuth);
    EXPECT_EQ(a.inclination, b.inclination);
    EXPECT_EQ(a.length, b.length);
  }
  EXPECT_FALSE(st.resolved["system"]["cables"][0].contains("inclination"));
  again["system"]["cables"][2]["length"] = 1.0;
  try {
    (void)study::load_text(again.dump(), "resolved.json");
    FAIL() << "a length with a position was accepted";
  } catch (const study::Error& e) {
    EXPECT_EQ(e.path(), "system.cables[2].length");
    EXPECT_NE(e.message().find("placed by quadrotors[1].position"), std::string::npos);
  }
}

TEST(StudyPosition, SweptHeightsMoveTheCablesAndNeedNoRowValidation) {
  const study::Study st = study::load(kStudies + "flycrane_height.yaml");
  ASSERT_EQ(st.row_count(), 3u);
  EXPECT_FALSE(study::rows_need_validation(st));
  model::System s = st.system;
  for (std::uint64_t r = 0; r < st.row_count(); ++r) {
    st.apply_row(r, s);
    const double h = 0.6 + 0.4 * static_cast<double>(r);
    for (int i = 0; i < s.m(); ++i) {
      const auto& c = s.cables[static_cast<std::size_t>(i)];
      const auto& q = s.quadrotors[static_cast<std::size_t>(c.quadrotor)];
      EXPECT_NEAR(q.position.z(), h, 1e-15);
      const model::Vec3 w = model::cable_unit(c.azimuth, c.inclination);
      const model::Mat3 level = model::rot_z(q.yaw);
      const model::Vec3 x_I = kinematics::coincident_point(s, i, w, level);
      EXPECT_LT((cable_end(s, i) - (q.position + level * x_I)).norm(), 1e-12);
    }
    EXPECT_FALSE(study::validate_system(s).has_value());
  }
  // A position path needs a placed quadrotor; an angle path of a placed one's cable is refused.
  const std::string text =
      "vacts: 1\nsystem:\n"
      "  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: "
      "5.4e-8, thrust_max: 6}\n"
      "  payload: {mass: 1.0}\n"
      "  quadrotors: [{position: [0.5, 0, 1]}, {}]\n"
      "  cables:\n"
      "    - {quadrotor: 0}\n"
      "    - {quadrotor: 1, azimuth: 180, inclination: 40}\n";
  EXPECT_NO_THROW(study::load_text(text, "p.yaml"));
  EXPECT_THROW(
      study::load_text(text + "sweep:\n  - {path: \"quadrotors[1].position[2]\", values: [1]}\n",
                       "p.yaml"),
      study::Error);
  EXPECT_THROW(study::load_text(
                   text + "sweep:\n  - {path: \"cables[*].inclination\", values: [1]}\n", "p.yaml"),
               study::Error);
  // The placed ACTS cable: from the origin to [0.5, 0, 1], by hand.
  const study::Study p = study::load_text(text, "p.yaml");
  EXPECT_NEAR(p.system.cables[0].length, std::sqrt(1.25), 1e-15);
  EXPECT_NEAR(p.system.cables[0].inclination, std::atan2(0.5, 1.0), 1e-15);
  EXPECT_EQ(p.system.cables[0].azimuth, 0.0);
}

TEST(StudyClosure, ASweepThatOpensAPairGivesErrorRowsNotARefusal) {
  // Axis on cable 1's length: 1 closes the pair, 1.5 opens it. Loaded (not refused), every row
  // validated, and the opening row breaks the closure rule with the message of the loader.
  const study::Study st = study::load_text(
      pair_study(30, 1, "sweep:\n  - {path: \"cables[1].length\", values: [1, 1.5]}\n"), "s.yaml");
  EXPECT_TRUE(study::rows_need_validation(st));
  model::System s = st.system;
  st.apply_row(0, s);
  EXPECT_FALSE(study::validate_system(s).has_value());
  st.apply_row(1, s);
  const auto v = study::validate_system(s);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->path, "cables[1]");
  EXPECT_NE(v->message.find("gap 0.5 m"), std::string::npos) << v->message;
  // Without a given pair, the same kind of axis needs no row validation.
  EXPECT_FALSE(study::rows_need_validation(study::load(kStudies + "flycrane_height.yaml")));
}

TEST(StudyAnalysis, PolygonRaysDefaultsTo64AndIsRecorded) {
  const study::Study plain = study::load_text(pair_study(30, 1), "pair.yaml");
  EXPECT_EQ(plain.analysis.polygon_rays, 64);
  EXPECT_EQ(plain.resolved["analysis"]["polygon_rays"], 64);  // a pair: the key acts, shown
  const study::Study k =
      study::load_text(pair_study(30, 1, "analysis: {polygon_rays: 4096}\n"), "pair.yaml");
  EXPECT_EQ(k.analysis.polygon_rays, 4096);
  EXPECT_EQ(k.resolved["analysis"]["polygon_rays"], 4096);
  EXPECT_EQ(study::load(kStudies + "flycrane.yaml").analysis.polygon_rays, 64);
  // Without a pair and without the section, the resolved study is as before the key existed.
  const study::Study single = study::load_text(
      "vacts: 1\nsystem:\n  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, "
      "thrust_max: 6}\n  payload: {mass: 1.0}\n  cables: [{quadrotor: 0, azimuth: 0, "
      "inclination: 0}]\n",
      "single.yaml");
  EXPECT_FALSE(single.resolved.contains("analysis"));
}

TEST(StudyAnalysis, CertifyKeyIsReadAndShownOnlyWhenTrue) {
  // docs/study-format.md `analysis`: certify (default false) asks every sweep of the study for
  // certified tension intervals (docs/model.md §11); the resolved study shows it when true.
  const study::Study plain = study::load_text(pair_study(30, 1), "pair.yaml");
  EXPECT_FALSE(plain.analysis.certify);
  EXPECT_FALSE(plain.resolved["analysis"].contains("certify"));
  const study::Study on =
      study::load_text(pair_study(30, 1, "analysis: {certify: true}\n"), "pair.yaml");
  EXPECT_TRUE(on.analysis.certify);
  EXPECT_EQ(on.resolved["analysis"]["certify"], true);
  EXPECT_EQ(on.analysis.polygon_rays, 64);
  const study::Study off =
      study::load_text(pair_study(30, 1, "analysis: {certify: false}\n"), "pair.yaml");
  EXPECT_FALSE(off.analysis.certify);
  EXPECT_FALSE(off.resolved["analysis"].contains("certify"));
}
