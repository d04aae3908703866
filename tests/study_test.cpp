// Study area: loading, defaults, overrides, angle conversion, paths, sweep axes, the Reader, and a
// table of bad study files (tests/data/bad/expected.tsv) with their exact error locations.
#include "vacts/study/study.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "support/finite_difference.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/study/reader.hpp"

using namespace vacts;
using study::Error;

namespace {

const std::string kData = std::string(VACTS_SOURCE_DIR) + "/tests/data/";

// Degrees to radians computed independently of the library (the same product, so equality holds
// to the last bit: EXPECT_DOUBLE_EQ allows 4 ulps).
double rad(double deg) {
  return deg * std::numbers::pi / 180.0;
}

const char* kMinimal = R"(vacts: 1
name: minimal
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886}
  payload: {mass: 1.0}
  cables:
    - {quadrotor: 0, azimuth: 0, inclination: 50}
    - {quadrotor: 1, azimuth: 120, inclination: 50}
    - {quadrotor: 2, azimuth: -120, inclination: 50}
)";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// ---- defaults and resolution ------------------------------------------------------------------

TEST(StudyLoad, DefaultsFollowModelMdSection8) {
  const study::Study st = study::load_text(kMinimal, "minimal.yaml");
  const model::System& s = st.system;
  EXPECT_EQ(st.name, "minimal");
  EXPECT_EQ(s.gravity, 9.81);
  EXPECT_TRUE(s.has_winch);
  ASSERT_EQ(s.n(), 3);  // n from the cables: max index + 1
  ASSERT_EQ(s.m(), 3);
  for (const model::QuadrotorSlot& q : s.quadrotors) {
    EXPECT_EQ(q.yaw, 0.0);
    EXPECT_EQ(q.body.thrust_min, 0.0);
    EXPECT_TRUE(q.body.com.isZero(0.0));
    EXPECT_TRUE(q.body.inertia.isZero(0.0));
    EXPECT_EQ(q.winch.exit, model::ExitModel::tangent);
    EXPECT_EQ(q.winch.side, 1);
    EXPECT_EQ(q.winch.axial_offset, 0.0);
    EXPECT_EQ(q.winch.speed_max, 0.0);
  }
  for (const model::Cable& c : s.cables) {
    EXPECT_EQ(c.length, 1.0);
    EXPECT_EQ(c.tension_min, 0.0);
    EXPECT_EQ(c.tension_max, model::kInf);
    EXPECT_EQ(c.attachment, 0);
    EXPECT_TRUE(c.mount.offset.isZero(0.0));
    EXPECT_EQ(c.mount.rot_z, 0.0);
  }
  EXPECT_EQ(s.payload.type, model::PayloadType::point);
  ASSERT_EQ(s.payload.attachments.size(), 1u);
  EXPECT_TRUE(s.payload.attachments[0].isZero(0.0));
  EXPECT_TRUE(s.payload.orientation.isIdentity(0.0));
  EXPECT_EQ(s.required.moment_scale, 1.0);
  EXPECT_TRUE(s.required.disturbance_force.isZero(0.0));
  EXPECT_EQ(st.row_count(), 1u);
  EXPECT_TRUE(st.sweep.axes.empty());
  EXPECT_FALSE(st.optimize.has_value());
  EXPECT_FALSE(st.simulate.has_value());
}

TEST(StudyLoad, AnglesAreDegreesInFilesAndRadiansInTheSystem) {
  const study::Study st = study::load_text(kMinimal, "minimal.yaml");
  EXPECT_DOUBLE_EQ(st.system.cables[1].azimuth, rad(120));
  EXPECT_DOUBLE_EQ(st.system.cables[2].azimuth, rad(-120));
  EXPECT_DOUBLE_EQ(st.system.cables[0].inclination, rad(50));
  // The resolved JSON shows the file's degrees again (not 50.00000000000001).
  EXPECT_EQ(st.resolved["system"]["cables"][0]["inclination"].get<double>(), 50.0);
  EXPECT_EQ(st.resolved["system"]["cables"][1]["azimuth"].get<double>(), 120.0);
}

TEST(StudyLoad, OverridesMergeOverTheBaseSections) {
  const study::Study st = study::load(kData + "good/vacts.yaml");
  const model::System& s = st.system;
  ASSERT_EQ(s.n(), 3);
  EXPECT_EQ(s.gravity, 9.8);
  EXPECT_DOUBLE_EQ(s.quadrotors[0].yaw, rad(30));
  EXPECT_EQ(s.quadrotors[1].yaw, 0.0);
  // quadrotors[1].quadrotor {mass, thrust_max} replace only those keys.
  EXPECT_EQ(s.quadrotors[1].body.mass, 1.2);
  EXPECT_EQ(s.quadrotors[1].body.thrust_max, 5.0);
  EXPECT_EQ(s.quadrotors[1].body.thrust_min, 0.1);
  EXPECT_EQ(s.quadrotors[1].body.arm_length, 0.125);
  EXPECT_EQ(s.quadrotors[0].body.mass, 1.05);
  EXPECT_EQ(s.quadrotors[2].body.mass, 1.05);
  EXPECT_EQ(s.quadrotors[1].winch.drum_radius, 0.03);
  EXPECT_EQ(s.quadrotors[0].winch.drum_radius, 0.02);
  EXPECT_EQ(s.quadrotors[2].winch.torque_max, 0.4);
  EXPECT_EQ(s.quadrotors[2].winch.side, -1);  // base value kept
  // Mounts: cable's own keys > its quadrotor's winch.mount > the base winch.mount.
  EXPECT_DOUBLE_EQ(s.cables[0].mount.rot_z, rad(90));
  EXPECT_TRUE(s.cables[0].mount.offset.isApprox(model::Vec3(0, 0, -0.05)));
  EXPECT_DOUBLE_EQ(s.cables[1].mount.rot_z, rad(45));
  EXPECT_TRUE(s.cables[1].mount.offset.isApprox(model::Vec3(0, 0, -0.05)));
  EXPECT_DOUBLE_EQ(s.cables[2].mount.rot_z, rad(90));
  EXPECT_TRUE(s.cables[2].mount.offset.isApprox(model::Vec3(0.01, 0, -0.05)));
  EXPECT_EQ(s.cables[0].length, 1.5);
  EXPECT_EQ(s.cables[0].tension_min, 0.5);
  EXPECT_EQ(s.cables[0].tension_max, 30.0);
  EXPECT_TRUE(s.payload.position.isApprox(model::Vec3(0, 0, 1)));
  EXPECT_TRUE(s.required.external_force.isApprox(model::Vec3(0.5, 0, 0)));
  EXPECT_TRUE(s.required.disturbance_force.isApprox(model::Vec3(1, 1, 0.5)));
  EXPECT_EQ(s.required.moment_scale, 0.5);
}

TEST(StudyLoad, ActsRigidTwoCablesFixedExitAndJson) {
  const study::Study acts = study::load(kData + "good/acts.yaml");
  EXPECT_FALSE(acts.system.has_winch);
  EXPECT_TRUE(acts.system.quadrotors[2].attach.isApprox(model::Vec3(0, 0, -0.05)));
  EXPECT_DOUBLE_EQ(model::quadrotor_mass(acts.system, 0), 1.05);  // ACTS: m_q only

  const study::Study two = study::load(kData + "good/two_cables.yaml");
  ASSERT_EQ(two.system.n(), 2);
  EXPECT_EQ(model::cables_on(two.system, 0), 2);
  EXPECT_DOUBLE_EQ(model::quadrotor_mass(two.system, 0), 1.05 + 2 * 0.15);
  EXPECT_DOUBLE_EQ(two.system.cables[1].mount.rot_z, rad(180));
  EXPECT_TRUE(two.system.cables[2].mount.offset.isApprox(model::Vec3(0, 0, -0.05)));

  const study::Study rigid = study::load(kData + "good/rigid.yaml");
  const model::PayloadParams& p = rigid.system.payload;
  EXPECT_EQ(p.type, model::PayloadType::rigid);
  ASSERT_EQ(p.attachments.size(), 3u);
  EXPECT_EQ(rigid.system.cables[2].attachment, 2);
  // R_p = RotZ(yaw) RotY(pitch) RotX(roll), built here from elementary rotations.
  const model::Mat3 R = model::rot_z(rad(30)) * model::rot_y(rad(-5)) * model::rot_x(rad(10));
  EXPECT_TRUE(p.orientation.isApprox(R, 1e-14));

  const study::Study fixed = study::load(kData + "good/fixed_exit.yaml");
  EXPECT_EQ(fixed.system.quadrotors[0].winch.exit, model::ExitModel::fixed);
  EXPECT_TRUE(fixed.system.quadrotors[1].winch.point.isApprox(model::Vec3(0, 0, -0.064)));
  EXPECT_EQ(fixed.system.quadrotors[1].winch.speed_max, 30.0);

  const study::Study js = study::load(kData + "good/json_form.json");
  EXPECT_EQ(js.name, "json_form");
  EXPECT_EQ(js.row_count(), 2u);
  EXPECT_EQ(js.sweep.axes[0].target.width, 3);

  const study::Study sec = study::load(kData + "good/sections.yaml");
  EXPECT_FALSE(sec.system.has_winch);  // winch: null
  ASSERT_TRUE(sec.optimize.has_value());
  EXPECT_EQ(sec.optimize->design.variables.at(0).upper, 80.0);
  ASSERT_TRUE(sec.simulate.has_value());
  EXPECT_EQ(sec.simulate->duration, 2.0);
  EXPECT_EQ(sec.resolved["simulate"]["duration"].get<double>(), 2.0);
}

TEST(StudyLoad, PaperStudiesLoad) {
  const study::Study st =
      study::load(std::string(VACTS_SOURCE_DIR) + "/studies/paper/case_study.yaml");
  EXPECT_EQ(st.system.n(), 3);
  EXPECT_DOUBLE_EQ(st.system.cables[0].inclination, rad(50));
  EXPECT_DOUBLE_EQ(model::quadrotor_mass(st.system, 1), 1.2);
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(VACTS_SOURCE_DIR) + "/studies/paper")) {
    if (e.path().extension() == ".yaml")
      EXPECT_NO_THROW(study::load(e.path().string())) << e.path();
  }
}

TEST(StudyLoad, ResolvedJsonLoadsBackToTheSameSystem) {
  for (const char* f : {"good/vacts.yaml", "good/rigid.yaml", "good/two_cables.yaml",
                        "good/acts.yaml", "good/fixed_exit.yaml"}) {
    const study::Study a = study::load(kData + f);
    nlohmann::json doc = {{"vacts", 1}, {"name", "again"}, {"system", a.resolved["system"]}};
    const study::Study b = study::load_text(doc.dump(), "again.json");
    // Compare through the library's own JSON form and a few fields directly (1e-12: angles go
    // through degrees once; everything else is copied exactly).
    const nlohmann::json ja = study::system_json(a.system);
    const nlohmann::json jb = study::system_json(b.system);
    EXPECT_EQ(ja.dump(), jb.dump()) << f;
    for (int i = 0; i < a.system.m(); ++i) {
      EXPECT_NEAR(a.system.cables[i].inclination, b.system.cables[i].inclination, 1e-12);
      EXPECT_NEAR(a.system.cables[i].mount.rot_z, b.system.cables[i].mount.rot_z, 1e-12);
    }
    EXPECT_TRUE(a.system.payload.orientation.isApprox(b.system.payload.orientation, 1e-12)) << f;
  }
}

TEST(StudyLoad, ResolvedStudyRestatesALongRangeAndListsAShortOne) {
  // docs/study-format.md: the resolved study lists an axis's values up to kResolvedValuesMax; a
  // longer range is restated as written ({from, to, count} or {from, to, step}), and read again
  // it gives the same doubles. (A 10^7-value axis made 280 MB of JSON, found by the fuzzer.)
  const std::string head = std::string(kMinimal) + "sweep:\n  - {path: \"cables[*].length\", ";
  for (const std::string values :
       {"values: {from: 0.5, to: 2, count: 20001}}", "values: {from: 0.5, to: 2, step: 1e-4}}"}) {
    const study::Study a = study::load_text(head + values + "\n", "long.yaml");
    ASSERT_GT(a.sweep.axes[0].count(), study::kResolvedValuesMax);
    const nlohmann::json& v = a.resolved["sweep"][0]["values"];
    ASSERT_TRUE(v.is_object()) << v.dump().substr(0, 200);
    EXPECT_EQ(v["from"], 0.5);
    EXPECT_EQ(v["to"], 2.0);
    nlohmann::json doc = {{"vacts", 1},
                          {"name", "again"},
                          {"system", a.resolved["system"]},
                          {"sweep", a.resolved["sweep"]}};
    const study::Study b = study::load_text(doc.dump(), "again.json");
    EXPECT_EQ(b.sweep.axes[0].values, a.sweep.axes[0].values) << values;  // bit for bit
  }
  const study::Study shorter =
      study::load_text(head + "values: {from: 0.5, to: 2, count: 10000}}\n", "short.yaml");
  ASSERT_TRUE(shorter.resolved["sweep"][0]["values"].is_array());
  EXPECT_EQ(shorter.resolved["sweep"][0]["values"].size(), 10000u);
}

TEST(StudyLoad, Sha256OfTheFileBytes) {
  // Reference digest from coreutils `sha256sum` of exactly these bytes.
  const std::string text =
      "vacts: 1\nname: sha\nsystem:\n  quadrotor: {mass: 1, arm_length: 0.1, k_f: 1e-6, k_m: 0, "
      "thrust_max: 4}\n  payload: {mass: 1}\n  cables:\n    - {quadrotor: 0, azimuth: 0, "
      "inclination: 0}\n";
  const study::Study st = study::load_text(text, "sha.yaml");
  EXPECT_EQ(st.sha256, "ebda60eae414b651e017ba13f274c9dbb5d00f6a2c90885137ef8133261bd5e9");
}

// ---- bad files ---------------------------------------------------------------------------------

TEST(StudyBad, EveryBadFileGivesItsExpectedOneLineError) {
  std::ifstream tsv(kData + "bad/expected.tsv");
  ASSERT_TRUE(tsv) << "missing tests/data/bad/expected.tsv";
  std::string line;
  int checked = 0;
  while (std::getline(tsv, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t'))
      f.push_back(cell);
    if (f.size() == 4) f.emplace_back();  // trailing empty cell
    ASSERT_EQ(f.size(), 5u) << line;
    const std::string file = kData + "bad/" + f[0];
    SCOPED_TRACE(f[0]);
    try {
      (void)study::load(file);
      ADD_FAILURE() << "loaded without error";
    } catch (const Error& e) {
      EXPECT_EQ(e.where().file, file);
      EXPECT_EQ(e.where().line, std::stoi(f[1]));
      EXPECT_EQ(e.where().column, std::stoi(f[2]));
      EXPECT_EQ(e.path(), f[3]);
      EXPECT_NE(e.message().find(f[4]), std::string::npos) << e.what();
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos);
      EXPECT_EQ(what, file + ":" + f[1] + ":" + f[2] + ": " + (f[3].empty() ? "(document)" : f[3]) +
                          ": " + e.message());
    }
    ++checked;
  }
  EXPECT_GE(checked, 45);
  // Every bad file is in the table (none forgotten).
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(kData + "bad"))
    files += e.path().extension() == ".yaml" ? 1 : 0;
  EXPECT_EQ(files, checked);
}

TEST(StudyBad, FileOverSixteenMebibytesIsRefusedBeforeParsing) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("vacts_study_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "big.yaml").string();
  {
    std::ofstream out(path, std::ios::binary);
    out << kMinimal;
    const std::string comment(1023, '#');
    for (int k = 0; k < 20 * 1024; ++k)
      out << comment << '\n';  // 20 MiB of comments
  }
  try {
    (void)study::load(path);
    ADD_FAILURE() << "a 20 MiB file loaded";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 1);
    EXPECT_NE(e.message().find("expected at most 16777216"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(StudyBad, MissingFileIsAnError) {
  EXPECT_THROW((void)study::load(kData + "does_not_exist.yaml"), Error);
}

// ---- paths -------------------------------------------------------------------------------------

namespace {

// Sets a path to `v` on a copy and reads it back through the getter.
std::vector<double> set_get(const study::Study& st, const std::string& path,
                            const std::vector<double>& v, model::System& sys) {
  const study::PathRef ref = study::compile_path(st, path, {"t", 1, 1});
  EXPECT_EQ(static_cast<std::size_t>(ref.width), v.size()) << path;
  sys = st.system;
  ref.set(sys, v.data());
  std::vector<double> back(static_cast<std::size_t>(ref.width));
  ref.get(sys, back.data());
  return back;
}

}  // namespace

TEST(StudyPath, EveryPathFormSetsTheRightLeaf) {
  const study::Study st = study::load(kData + "good/vacts.yaml");
  model::System s;
  EXPECT_EQ(set_get(st, "gravity", {9.7}, s)[0], 9.7);
  EXPECT_EQ(s.gravity, 9.7);
  EXPECT_EQ(set_get(st, "system.payload.mass", {2.0}, s)[0], 2.0);  // leading system.
  EXPECT_EQ(s.payload.mass, 2.0);
  // list[k].field with an angle: degrees in, radians stored, degrees out.
  EXPECT_EQ(set_get(st, "cables[1].inclination", {35}, s)[0], 35.0);
  EXPECT_DOUBLE_EQ(s.cables[1].inclination, rad(35));
  EXPECT_DOUBLE_EQ(s.cables[0].inclination, rad(50));
  // list[*].field: every element.
  set_get(st, "cables[*].inclination", {20}, s);
  for (const model::Cable& c : s.cables)
    EXPECT_DOUBLE_EQ(c.inclination, rad(20));
  set_get(st, "quadrotors[*].yaw", {15}, s);
  for (const model::QuadrotorSlot& q : s.quadrotors)
    EXPECT_DOUBLE_EQ(q.yaw, rad(15));
  // vector (width 3) and vector[k].
  set_get(st, "cables[0].mount.offset", {0.1, 0.2, 0.3}, s);
  EXPECT_TRUE(s.cables[0].mount.offset.isApprox(model::Vec3(0.1, 0.2, 0.3)));
  set_get(st, "required.disturbance.force[0]", {4.0}, s);
  EXPECT_TRUE(s.required.disturbance_force.isApprox(model::Vec3(4.0, 1, 0.5)));
  set_get(st, "quadrotors[1].winch.drum_radius", {0.04}, s);
  EXPECT_EQ(s.quadrotors[1].winch.drum_radius, 0.04);
  EXPECT_EQ(s.quadrotors[0].winch.drum_radius, 0.02);
  set_get(st, "quadrotors[2].quadrotor.com[2]", {-0.03}, s);
  EXPECT_EQ(s.quadrotors[2].body.com.z(), -0.03);
  set_get(st, "winch.side", {1}, s);
  for (const model::QuadrotorSlot& q : s.quadrotors)
    EXPECT_EQ(q.winch.side, 1);
  set_get(st, "required.moment_scale", {2.0}, s);
  EXPECT_EQ(s.required.moment_scale, 2.0);
}

TEST(StudyPath, BasePathsReachOnlyWhatWasNotOverridden) {
  const study::Study st = study::load(kData + "good/vacts.yaml");
  model::System s;
  // quadrotors[1] set its own mass: quadrotor.mass reaches slots 0 and 2 only.
  set_get(st, "quadrotor.mass", {2.5}, s);
  EXPECT_EQ(s.quadrotors[0].body.mass, 2.5);
  EXPECT_EQ(s.quadrotors[1].body.mass, 1.2);
  EXPECT_EQ(s.quadrotors[2].body.mass, 2.5);
  // winch.drum_radius: quadrotor 1 overrides it.
  set_get(st, "winch.drum_radius", {0.01}, s);
  EXPECT_EQ(s.quadrotors[0].winch.drum_radius, 0.01);
  EXPECT_EQ(s.quadrotors[1].winch.drum_radius, 0.03);
  // winch.mount.rot_z: quadrotor 1's winch.mount.rot_z keeps cable 1; cable 2 only set its offset.
  set_get(st, "winch.mount.rot_z", {10}, s);
  EXPECT_DOUBLE_EQ(s.cables[0].mount.rot_z, rad(10));
  EXPECT_DOUBLE_EQ(s.cables[1].mount.rot_z, rad(45));
  EXPECT_DOUBLE_EQ(s.cables[2].mount.rot_z, rad(10));
  // winch.mount.offset (whole vector): cable 2 set its own offset.
  set_get(st, "winch.mount.offset", {0.03, 0, -0.05}, s);
  EXPECT_TRUE(s.cables[0].mount.offset.isApprox(model::Vec3(0.03, 0, -0.05)));
  EXPECT_TRUE(s.cables[1].mount.offset.isApprox(model::Vec3(0.03, 0, -0.05)));
  EXPECT_TRUE(s.cables[2].mount.offset.isApprox(model::Vec3(0.01, 0, -0.05)));
  set_get(st, "winch.mount.offset[2]", {-0.1}, s);
  EXPECT_EQ(s.cables[0].mount.offset.z(), -0.1);
  EXPECT_EQ(s.cables[2].mount.offset.z(), -0.05);
  // A per-quadrotor winch path reaches that quadrotor's cables unless they set the field; one
  // that would change nothing (cable 2 set its own offset) is an error, not a silent no-op.
  set_get(st, "quadrotors[1].winch.mount.offset", {1, 2, 3}, s);
  EXPECT_TRUE(s.cables[1].mount.offset.isApprox(model::Vec3(1, 2, 3)));
  EXPECT_TRUE(s.cables[0].mount.offset.isApprox(model::Vec3(0, 0, -0.05)));
  EXPECT_THROW(study::compile_path(st, "quadrotors[2].winch.mount.offset", {"t", 1, 1}), Error);
  // ACTS attach and a rigid payload's attitude component.
  const study::Study acts = study::load(kData + "good/acts.yaml");
  set_get(acts, "attach", {0, 0, -0.1}, s);
  for (const model::QuadrotorSlot& q : s.quadrotors)
    EXPECT_EQ(q.attach.z(), -0.1);
  const study::Study rigid = study::load(kData + "good/rigid.yaml");
  EXPECT_NEAR(set_get(rigid, "payload.attitude[2]", {60}, s)[0], 60.0, 1e-12);
  const model::Mat3 R = model::rot_z(rad(60)) * model::rot_y(rad(-5)) * model::rot_x(rad(10));
  EXPECT_TRUE(s.payload.orientation.isApprox(R, 1e-12));  // roll and pitch kept
  set_get(rigid, "payload.attachments[1][2]", {0.01}, s);
  EXPECT_EQ(s.payload.attachments[1].z(), 0.01);
}

TEST(StudyPath, BadPathsNameThePathAndTheReason) {
  const study::Study st = study::load(kData + "good/vacts.yaml");
  const auto message = [&](const std::string& p) {
    try {
      (void)study::compile_path(st, p, {"f.yaml", 3, 7});
    } catch (const Error& e) {
      EXPECT_EQ(e.where().line, 3);
      EXPECT_EQ(e.where().column, 7);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("winch.exit").find("not a number"), std::string::npos);
  EXPECT_NE(message("payload.type").find("not a number"), std::string::npos);
  EXPECT_NE(message("cables[9].length").find("out of range"), std::string::npos);
  EXPECT_NE(message("quadrotors[3].yaw").find("out of range"), std::string::npos);
  EXPECT_NE(message("cables.length").find("is a list"), std::string::npos);
  EXPECT_NE(message("gravity[0]").find("not a list"), std::string::npos);
  EXPECT_NE(message("winch.mount.offset[*]").find("component"), std::string::npos);
  EXPECT_NE(message("payload.attitude").find("rigid payload only"), std::string::npos);
  EXPECT_NE(message("quadrotor").find("expected a field"), std::string::npos);
  EXPECT_NE(message("").find("empty path"), std::string::npos);
  EXPECT_NE(message("bogus.x").find("unknown field 'bogus'"), std::string::npos);
  EXPECT_EQ(message("f.yaml").find("f.yaml:3:7: f.yaml: unknown field 'f'"), 0u);
}

// ---- sweep axes --------------------------------------------------------------------------------

TEST(StudySweep, CountStepAndListExpansion) {
  const study::Study st = study::load(kData + "good/vacts.yaml");
  ASSERT_EQ(st.sweep.axes.size(), 2u);
  const study::Axis& r = st.sweep.axes[0];
  ASSERT_EQ(r.count(), 5u);
  // {from 0.01, to 0.05, count 5}: from + i (to - from)/4, the last exactly `to`.
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_NEAR(r.values[i], 0.01 + 0.01 * static_cast<double>(i), 1e-17);
  EXPECT_EQ(r.values[4], 0.05);
  // {from 0, to 1, step 0.1}: 1/0.1 = 10.000000000000002 is within 1e-9 of 10 -> 11 values, the
  // last exactly 1 (not a 10-value axis, not 0.9999999999999999).
  const study::Axis& inc = st.sweep.axes[1];
  ASSERT_EQ(inc.count(), 11u);
  EXPECT_EQ(inc.values.back(), 1.0);
  EXPECT_TRUE(inc.target.angle);
  EXPECT_EQ(st.row_count(), 55u);
  EXPECT_EQ(st.axis_columns(),
            (std::vector<std::string>{"winch.drum_radius", "cables[*].inclination"}));

  // Steps that do not land on `to` stop before it; a negative step walks down.
  std::string text = kMinimal;
  text +=
      "sweep:\n  - {path: gravity, values: {from: 9, to: 10, step: 0.3}}\n"
      "  - {path: \"cables[0].azimuth\", values: {from: 90, to: 0, step: -45}}\n"
      "  - {path: winch.mount.offset, values: [[0, 0, 0], [0.03, 0, -0.05]]}\n";
  const study::Study b = study::load_text(text, "steps.yaml");
  ASSERT_EQ(b.sweep.axes[0].count(), 4u);
  EXPECT_NEAR(b.sweep.axes[0].values[3], 9.9, 1e-12);
  EXPECT_EQ(b.sweep.axes[1].values, (std::vector<double>{90, 45, 0}));
  EXPECT_EQ(b.sweep.axes[2].count(), 2u);
  EXPECT_EQ(b.sweep.axes[2].target.width, 3);
  EXPECT_EQ(b.axis_columns(),
            (std::vector<std::string>{"gravity", "cables[0].azimuth", "winch.mount.offset[0]",
                                      "winch.mount.offset[1]", "winch.mount.offset[2]"}));
  EXPECT_EQ(b.row_count(), 24u);
  EXPECT_EQ(b.resolved["sweep"][2]["values"][1][2].get<double>(), -0.05);
}

TEST(StudySweep, FirstAxisIsSlowest) {
  std::string text = kMinimal;
  text +=
      "sweep:\n  - {path: gravity, values: [9, 10]}\n"
      "  - {path: \"cables[*].length\", values: [1, 2, 3]}\n"
      "  - {path: winch.mount.offset, values: [[0, 0, 0], [1, 2, 3]]}\n";
  const study::Study st = study::load_text(text, "order.yaml");
  ASSERT_EQ(st.row_count(), 12u);
  std::vector<double> v;
  std::uint64_t index = 0;
  for (double g : {9.0, 10.0}) {
    for (double l : {1.0, 2.0, 3.0}) {
      for (int o = 0; o < 2; ++o, ++index) {
        model::System s = st.system;
        st.apply_row(index, s);
        EXPECT_EQ(s.gravity, g);
        EXPECT_EQ(s.cables[2].length, l);
        EXPECT_EQ(s.cables[1].mount.offset.y(), o == 0 ? 0.0 : 2.0);
        st.row_values(index, v);
        EXPECT_EQ(v, (std::vector<double>{g, l, o * 1.0, o * 2.0, o * 3.0}));
      }
    }
  }
}

TEST(StudySweep, OverlappingAxesLaterAxisWins) {
  std::string text = kMinimal;
  text +=
      "sweep:\n  - {path: \"cables[*].length\", values: [2, 3]}\n"
      "  - {path: \"cables[0].length\", values: [5]}\n";
  const study::Study st = study::load_text(text, "overlap.yaml");
  model::System s = st.system;
  st.apply_row(1, s);
  EXPECT_EQ(s.cables[0].length, 5.0);
  EXPECT_EQ(s.cables[1].length, 3.0);
}

TEST(StudySweep, RandomRowsMatchMixedRadixDigits) {
  const unsigned seed = vacts::testing::test_seed(20261214u);
  std::cout << "seed " << seed << " (set VACTS_SEED to replay)\n";
  std::mt19937_64 rng(seed);
  std::string text = kMinimal;
  text +=
      "sweep:\n  - {path: gravity, values: {from: 1, to: 7, count: 7}}\n"
      "  - {path: \"cables[0].length\", values: {from: 1, to: 13, count: 13}}\n"
      "  - {path: payload.mass, values: {from: 1, to: 5, count: 5}}\n";
  const study::Study st = study::load_text(text, "random.yaml");
  ASSERT_EQ(st.row_count(), 7u * 13u * 5u);
  std::vector<double> v;
  for (int k = 0; k < 200; ++k) {
    const std::uint64_t index = rng() % st.row_count();
    st.row_values(index, v);
    // Digits computed here: index = (d0 * 13 + d1) * 5 + d2; value = digit + 1.
    const std::uint64_t d0 = index / 65;
    EXPECT_EQ(v[0], static_cast<double>(d0 + 1));
    EXPECT_EQ(v[1], static_cast<double>((index / 5) % 13 + 1));
    EXPECT_EQ(v[2], static_cast<double>(index % 5 + 1));
  }
}

TEST(StudySweep, IncrementalRowsLeaveTheSystemFullRowsLeave) {
  // apply_row with an AppliedRow writes only the axes from the first changed one on; the System
  // must be the one writing every axis into a fresh copy gives (system_json: every field), in
  // sweep order, on random jumps, with overlapping axes (the later must still win) and after a
  // forget(). An attitude angle (a decomposition of R_p) makes it write every axis.
  const unsigned seed = vacts::testing::test_seed(20261224u);
  std::cout << "seed " << seed << " (set VACTS_SEED to replay)\n";
  std::mt19937_64 rng(seed);
  std::string text = kMinimal;
  text +=
      "sweep:\n  - {path: \"cables[*].length\", values: [1, 2, 3]}\n"
      "  - {path: winch.mount.offset, values: [[0, 0, 0], [0.01, 0.02, -0.03]]}\n"
      "  - {path: \"cables[1].length\", values: [5, 7]}\n"
      "  - {path: \"cables[*].inclination\", values: {from: 10, to: 70, count: 7}}\n";
  const study::Study st = study::load_text(text, "incremental.yaml");
  ASSERT_EQ(st.row_count(), 3u * 2u * 2u * 7u);
  EXPECT_TRUE(st.plain_rows);  // only the changed axes are written
  model::System inc = st.system;
  study::AppliedRow last;
  auto check = [&](std::uint64_t r) {
    model::System full = st.system;
    study::AppliedRow fresh;  // its digits by division
    st.apply_row(r, full, fresh);
    st.apply_row(r, inc, last);
    ASSERT_EQ(study::system_json(inc), study::system_json(full)) << "row " << r;
    ASSERT_TRUE(last.valid);
    ASSERT_EQ(last.index, r);
    // A row a few on from the last is moved on from its digits, not divided: the same digits,
    // and the table's axis values read from them are row_values' by division.
    ASSERT_EQ(last.digits, fresh.digits) << "row " << r;
    std::vector<double> by_digits, by_division;
    st.row_values(r, last, by_digits);
    st.row_values(r, by_division);
    ASSERT_EQ(by_digits, by_division) << "row " << r;
  };
  for (std::uint64_t r = 0; r < st.row_count(); ++r)
    check(r);
  for (std::uint64_t r = 1; r < st.row_count(); r += 2)  // every other row, as pairs of rows go
    check(r);
  EXPECT_EQ(inc.cables[1].length, 7.0);  // the later, narrower axis wins over cables[*]
  for (int k = 0; k < 300; ++k) {
    // Random jumps, and short steps forward (within the fastest axis's run or past its end).
    check(k % 2 == 0 ? rng() % st.row_count()
                     : std::min<std::uint64_t>(last.index + 1 + rng() % 9, st.row_count() - 1));
    if (k % 50 == 0) {
      inc.cables[0].length = 99.0;  // changed otherwise: the caller forgets
      last.forget();
    }
  }
  std::string rigid = read_file(kData + "good/rigid.yaml");
  const study::Study at = study::load_text(rigid, "rigid.yaml");
  EXPECT_FALSE(at.plain_rows);  // an attitude angle: every axis is written
  model::System a = at.system;
  study::AppliedRow al;
  for (std::uint64_t r = 0; r < at.row_count(); ++r) {
    model::System full = at.system;
    at.apply_row(r, full);
    at.apply_row(r, a, al);
    ASSERT_EQ(study::system_json(a), study::system_json(full)) << "rigid row " << r;
  }
}

TEST(StudySweep, RowCountSaturatesAndTheLimitNeedsForce) {
  std::string text = kMinimal;
  text += "sweep:\n";
  for (const char* p :
       {"gravity", "payload.mass", "cables[0].length", "cables[1].length", "cables[2].length"})
    text += std::string("  - {path: \"") + p + "\", values: {from: 1, to: 2, count: 10000}}\n";
  const study::Study st = study::load_text(text, "huge.yaml");
  EXPECT_EQ(st.row_count(), UINT64_MAX);  // 1e20 rows > 2^64 - 1
  EXPECT_THROW(study::check_row_limit(st, false), Error);
  EXPECT_NO_THROW(study::check_row_limit(st, true));
  const study::Study small = study::load(kData + "good/vacts.yaml");
  EXPECT_NO_THROW(study::check_row_limit(small, false));
  try {
    study::check_row_limit(small, false, 50);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 26);  // the sweep list (the value of `sweep:` on line 25)
    EXPECT_NE(e.message().find("55 rows exceed the limit of 50"), std::string::npos) << e.what();
  }
}

// ---- validate_system ---------------------------------------------------------------------------

TEST(StudyValidate, CrossFieldRulesOnAModifiedSystem) {
  const study::Study st = study::load_text(kMinimal, "minimal.yaml");
  EXPECT_FALSE(study::validate_system(st.system).has_value());
  model::System s = st.system;
  s.quadrotors[1].body.thrust_min = 5.0;
  auto v = study::validate_system(s);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->path, "quadrotors[1].quadrotor.thrust_min");
  s = st.system;
  s.cables[2].length = std::nan("");
  v = study::validate_system(s);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->path, "cables[2].length");
  s = st.system;
  s.cables[0].quadrotor = 1;  // quadrotor 0 left without a cable
  v = study::validate_system(s);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->path, "quadrotors[0]");
}

TEST(StudyValidate, RowsNeedValidationOnlyWhereAxesMeetInACrossFieldRule) {
  const auto with_sweep = [](const std::string& sweep) {
    return study::load_text(std::string(kMinimal) + "sweep:\n" + sweep, "sweep.yaml");
  };
  // Fields of no cross-field rule, or one axis per rule (checked value by value at load).
  EXPECT_FALSE(study::rows_need_validation(
      with_sweep("  - {path: winch.drum_radius, values: [0.01, 0.02]}\n"
                 "  - {path: \"cables[*].inclination\", values: [40, 50]}\n")));
  EXPECT_FALSE(study::rows_need_validation(
      with_sweep("  - {path: quadrotor.thrust_min, values: [0, 1]}\n"
                 "  - {path: \"cables[*].tension_max\", values: [5, 6]}\n")));
  // Two axes in one rule: thrust_min against thrust_max, tension_min against tension_max.
  const study::Study thrust = with_sweep(
      "  - {path: quadrotor.thrust_min, values: [0, 3]}\n"
      "  - {path: quadrotor.thrust_max, values: [2, 4.5]}\n");
  EXPECT_TRUE(study::rows_need_validation(thrust));
  // ... and such a row does break it (row 2: thrust_min 3 > thrust_max 2).
  model::System s = thrust.system;
  thrust.apply_row(2, s);
  ASSERT_TRUE(study::validate_system(s).has_value());
  EXPECT_TRUE(study::rows_need_validation(
      with_sweep("  - {path: \"cables[0].tension_min\", values: [0, 3]}\n"
                 "  - {path: \"cables[*].tension_max\", values: [2, 5]}\n")));
  // The cable topology cannot be swept at all (it fixes the shape the workspaces are sized for).
  EXPECT_THROW(with_sweep("  - {path: \"cables[0].quadrotor\", values: [0, 0]}\n"), study::Error);
}

TEST(StudyValidate, PaperSweepsThatSkipRowValidationHaveOnlyValidRows) {
  // The claim behind rows_need_validation, on the real studies: where it says a row cannot break a
  // rule, no row does.
  int checked = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(VACTS_SOURCE_DIR) + "/studies/paper")) {
    if (e.path().extension() != ".yaml") continue;
    const study::Study st = study::load(e.path().string());
    if (st.sweep.axes.empty() || study::rows_need_validation(st) || st.row_count() > 20000)
      continue;
    model::System s = st.system;
    for (std::uint64_t r = 0; r < st.row_count(); ++r) {
      st.apply_row(r, s);
      const auto v = study::validate_system(s);
      ASSERT_FALSE(v.has_value()) << e.path() << " row " << r << ": " << v->path;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

// ---- the Reader (for other areas' sections) ----------------------------------------------------

TEST(StudyReader, TypedGettersPathsAndUnknownKeys) {
  const YAML::Node root = YAML::Load(
      "optimize:\n  tolerance: 1e-8\n  algorithm: nlopt\n  verbose: true\n  iterations: 50\n"
      "  start: [1, 2, 3]\n  variables:\n    - {path: a, lower: 0, upper: 1}\n"
      "    - {path: b, lower: 0, upper: 2}\n    - {path: c, lower: x, upper: 2}\n");
  const study::Reader r(root["optimize"], "optimize", "s.yaml");
  EXPECT_EQ(r.number("tolerance", study::Range::positive()), 1e-8);
  EXPECT_EQ(r.number("absent", 3.5), 3.5);
  EXPECT_FALSE(r.optional_number("absent2").has_value());
  EXPECT_EQ(r.choice("algorithm", {"ipopt", "nlopt"}), "nlopt");
  EXPECT_TRUE(r.boolean("verbose"));
  EXPECT_EQ(r.integer("iterations", 1, 1000), 50);
  EXPECT_TRUE(r.vec3("start").isApprox(model::Vec3(1, 2, 3)));
  const std::vector<study::Reader> vars = r.list("variables", 1);
  ASSERT_EQ(vars.size(), 3u);
  EXPECT_EQ(vars[1].string("path"), "b");
  try {
    (void)vars[2].number("lower", study::Range::finite());
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "s.yaml:10:24: optimize.variables[2].lower: expected a finite number, found x");
  }
  try {
    (void)r.number("iterations", study::Range::closed(0, 10));
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "expected a number in [0, 10], found 50");
  }
  EXPECT_NO_THROW(r.finish());  // every key was asked for
  const study::Reader& v0 = vars[0];
  (void)v0.string("path");
  try {
    v0.finish();
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.path(), "optimize.variables[0].lower");
    EXPECT_EQ(e.message(), "unknown key 'lower'; expected one of: path");
    EXPECT_EQ(e.where().line, 8);
  }
  // A missing section reads as an empty map; required keys name the section's location.
  const study::Reader none(YAML::Node(), "simulate", "s.yaml", {"s.yaml", 4, 2});
  EXPECT_EQ(none.number("duration", 1.0), 1.0);
  EXPECT_THROW((void)none.number("rate"), Error);
  EXPECT_TRUE(study::Range::non_negative().contains(0.0));
  EXPECT_FALSE(study::Range::positive().contains(0.0));
  EXPECT_FALSE(study::Range::finite().contains(std::nan("")));
  EXPECT_FALSE(study::Range::closed(0, 1).contains(std::numeric_limits<double>::infinity()));
}
