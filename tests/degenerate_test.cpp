// Degenerate physics (docs/reliability.md): configurations at the edges of the model, through the
// library (wrench::analyze on Systems loaded from small study texts, some then changed in code) and
// through the real program (a tiny `vacts sweep` whose CSV must hold no "nan").
//
// Each case must give a clear status (ok or infeasible for a valid system; error only with an
// ErrorCode for an invalid one) and finite numbers or none: never a NaN in the Analysis
// (docs/model.md §5: a flat W_a or an empty T is `infeasible` with capacity margin -inf).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "vacts/dynamics/manipulability.hpp"
#include "vacts/study/study.hpp"
#include "vacts/wrench/analysis.hpp"

namespace {

namespace fs = std::filesystem;
using vacts::model::System;
using vacts::wrench::Analysis;
using vacts::wrench::Status;

// The paper's case study (docs/model.md §7) with three fields left to the caller: the cable
// lines, and extra lines for the quadrotor and payload maps.
std::string study_text(const std::string& cables, const std::string& quadrotor_extra = "",
                       const std::string& payload = "{type: point, mass: 1.0}",
                       const std::string& winch =
                           "{mass: 0.15, drum_radius: 0.02, torque_max: "
                           "0.5886, axial_offset: 0.02}") {
  return "vacts: 1\nname: degenerate\nsystem:\n"
         "  quadrotor: {mass: 1.05, com: [0, 0, -0.02], arm_length: 0.125, k_f: 3.55e-6, "
         "k_m: 5.4e-8, thrust_max: 4.5" +
         quadrotor_extra + "}\n" + (winch.empty() ? "" : "  winch: " + winch + "\n") +
         "  payload: " + payload + "\n  cables:\n" + cables;
}

// Three cables, one per quadrotor; `extra0` is appended to the first cable's map (", key: value").
std::string three_cables(double inc0, double inc1, double inc2, double az0 = 0, double az1 = 120,
                         double az2 = -120, const std::string& extra0 = "") {
  std::ostringstream s;
  s << "    - {quadrotor: 0, azimuth: " << az0 << ", inclination: " << inc0 << extra0 << "}\n"
    << "    - {quadrotor: 1, azimuth: " << az1 << ", inclination: " << inc1 << "}\n"
    << "    - {quadrotor: 2, azimuth: " << az2 << ", inclination: " << inc2 << "}\n";
  return s.str();
}

System load_system(const std::string& text) {
  return vacts::study::load_text(text, "degenerate.yaml").system;
}

// Every number of an Analysis is checked: NaN nowhere (infinities only where the contract allows
// them: the capacity margin of an infeasible configuration).
::testing::AssertionResult no_nan(const Analysis& a) {
  const auto fail = [](const std::string& where) {
    return ::testing::AssertionFailure() << "NaN in " << where;
  };
  if (std::isnan(a.capacity_margin)) return fail("capacity_margin");
  for (std::size_t i = 0; i < a.cables.size(); ++i) {
    if (std::isnan(a.cables[i].tension_min))
      return fail("cables[" + std::to_string(i) + "].tension_min");
    if (std::isnan(a.cables[i].tension_max))
      return fail("cables[" + std::to_string(i) + "].tension_max");
  }
  for (std::size_t j = 0; j < a.quadrotors.size(); ++j) {
    const auto& q = a.quadrotors[j];
    const std::string p = "quadrotors[" + std::to_string(j) + "].";
    if (std::isnan(q.thrust_max)) return fail(p + "thrust_max");
    for (double f : q.propeller_forces_at_tension_max)
      if (std::isnan(f)) return fail(p + "propeller_forces_at_tension_max");
    if (q.attitude.hasNaN()) return fail(p + "attitude");
    for (const auto& v : q.polygon)
      if (v.hasNaN()) return fail(p + "polygon");
  }
  for (std::size_t k = 0; k < a.wrench_set.facets.size(); ++k) {
    const auto& f = a.wrench_set.facets[k];
    if (f.normal.hasNaN() || std::isnan(f.offset))
      return fail("wrench_set.facets[" + std::to_string(k) + "]");
  }
  for (const auto& v : a.wrench_set.vertices)
    if (v.hasNaN()) return fail("wrench_set.vertices");
  if (a.required_center.hasNaN()) return fail("required_center");
  for (const auto& v : a.required_vertices)
    if (v.hasNaN()) return fail("required_vertices");
  return ::testing::AssertionSuccess();
}

const Analysis& run(const System& sys, vacts::wrench::Workspace& ws) {
  return vacts::wrench::analyze(sys, ws);
}

// Capacity margin of a point-mass payload held by exactly three cables in closed form: W_a is the
// parallelepiped { sum_i t_i v_i : t_i in [t_min,i, t_max,i] } (v_i = R_p u_i, world). Its facets
// have normals n = +-(v_a x v_b)/|v_a x v_b| for each pair (a, b), and the offset of a facet is
// the support value over the box, which only the third generator c changes:
// d = t_a(n.v_a) + ... = max(n.v_c t_min,c, n.v_c t_max,c) (n.v_a = n.v_b = 0).
// gamma = min over facets of d - n.w_r with w_r = -m_p g = [0, 0, m_p g0] (docs/model.md §5).
double parallelepiped_margin(const System& sys, const Analysis& a) {
  vacts::model::Vec3 v[3];
  for (int i = 0; i < 3; ++i) {
    const auto& c = sys.cables[static_cast<std::size_t>(i)];
    const double st = std::sin(c.inclination);
    v[i] = sys.payload.orientation * vacts::model::Vec3(std::cos(c.azimuth) * st,
                                                        std::sin(c.azimuth) * st,
                                                        std::cos(c.inclination));
  }
  const vacts::model::Vec3 w_r(0.0, 0.0, sys.payload.mass * sys.gravity);
  double gamma = vacts::model::kInf;
  for (int c = 0; c < 3; ++c) {
    const int p = (c + 1) % 3, q = (c + 2) % 3;
    const vacts::model::Vec3 n0 = v[p].cross(v[q]).normalized();
    for (double sign : {1.0, -1.0}) {
      const vacts::model::Vec3 n = sign * n0;
      const double nc = n.dot(v[c]);
      const double d = std::max(nc * a.cables[static_cast<std::size_t>(c)].tension_min,
                                nc * a.cables[static_cast<std::size_t>(c)].tension_max);
      gamma = std::min(gamma, d - n.dot(w_r));
    }
  }
  return gamma;
}

// A flat available wrench set (rank-deficient wrench matrix) is `infeasible` with gamma = -inf
// (docs/model.md §5), whatever the tensions.
void expect_flat(const System& sys) {
  vacts::wrench::Options opt;
  opt.want_vertices = true;  // the vertex path must cope with a flat set too
  vacts::wrench::Workspace ws(sys, opt);
  const Analysis& a = run(sys, ws);
  EXPECT_TRUE(no_nan(a));
  EXPECT_EQ(a.status, Status::infeasible) << vacts::wrench::to_string(a.status);
  EXPECT_EQ(a.capacity_margin, -vacts::model::kInf);
}

TEST(Degenerate, CoplanarCablesGiveAFlatWrenchSet) {
  // Azimuths 0, 180, 0: every cable direction lies in the x-z plane of F_p, so W_a has rank 2.
  expect_flat(load_system(study_text(three_cables(50, 50, 30, 0, 180, 0))));
  // ACTS twin (no winch): same geometry, same verdict.
  expect_flat(load_system(
      study_text(three_cables(50, 50, 30, 0, 180, 0), "", "{type: point, mass: 1.0}", "")));
}

TEST(Degenerate, VerticalCablesInclinationZero) {
  // Inclination 0: all three cables along z_p, W_a is a segment (rank 1). The tension intervals
  // themselves are well defined: every number must be finite.
  const System sys = load_system(study_text(three_cables(0, 0, 0)));
  vacts::wrench::Workspace ws(sys);
  const Analysis& a = run(sys, ws);
  EXPECT_TRUE(no_nan(a));
  EXPECT_EQ(a.status, Status::infeasible);
  EXPECT_EQ(a.capacity_margin, -vacts::model::kInf);
  for (const auto& c : a.cables) {
    EXPECT_TRUE(std::isfinite(c.tension_min));
    EXPECT_TRUE(std::isfinite(c.tension_max));
  }
  // The manipulability index of docs/model.md §6 is singular there (C_i = d u / d phi = 0 at
  // theta = 0): a number >= 0, never NaN, for ACTS and VACTS.
  for (bool vl : {false, true}) {
    const double w = vacts::dynamics::manipulability(sys, vl);
    EXPECT_TRUE(std::isfinite(w) && w >= 0.0) << "variable_lengths=" << vl << " w_s=" << w;
  }
}

TEST(Degenerate, HorizontalCablesInclinationNinety) {
  // Inclination 90: the cables span only the horizontal plane; nothing can carry the weight.
  expect_flat(load_system(study_text(three_cables(90, 90, 90))));
}

TEST(Degenerate, MixedVerticalAndHorizontalCablesSpanSpace) {
  // One vertical and two horizontal cables (azimuths 120, -120): rank 3, so W_a is a full
  // parallelepiped and the status is `ok` with a finite margin. The weight can only be carried
  // with zero horizontal tensions, so w_r lies at best on the boundary: gamma <= 0.
  const System sys = load_system(study_text(three_cables(0, 90, 90, 0, 120, -120)));
  vacts::wrench::Workspace ws(sys);
  const Analysis& a = run(sys, ws);
  EXPECT_TRUE(no_nan(a));
  EXPECT_EQ(a.status, Status::ok);
  EXPECT_TRUE(std::isfinite(a.capacity_margin));
  EXPECT_LE(a.capacity_margin, 1e-9);
}

TEST(Degenerate, ZeroLengthCableSetInCode) {
  // The loader refuses length 0 (docs/model.md §8: length > 0); a program building Systems in
  // code can still pass one. The statics do not depend on l_i, so the analysis must give either
  // exactly the result of the nominal length, or an explicit error status; never NaN.
  const System nominal = load_system(study_text(three_cables(50, 50, 50)));
  System zero = nominal;
  zero.cables[0].length = 0.0;
  vacts::wrench::Workspace ws(nominal);
  const Analysis ref = run(nominal, ws);
  ASSERT_EQ(ref.status, Status::ok);
  const Analysis& a = run(zero, ws);
  EXPECT_TRUE(no_nan(a));
  if (a.status == Status::error) {
    EXPECT_EQ(a.error, vacts::wrench::ErrorCode::invalid_parameter);
  } else {
    EXPECT_EQ(a.status, ref.status);
    EXPECT_EQ(a.capacity_margin, ref.capacity_margin);
  }
  // Manipulability: the index needs l_i > 0 (J_norm scales by l_i). dynamics::manipulability
  // answers NaN, its "does not apply" value (written as an empty CSV field), or 0 (singular);
  // never an infinity or a negative number.
  for (bool vl : {false, true}) {
    const double w = vacts::dynamics::manipulability(zero, vl);
    EXPECT_TRUE(std::isnan(w) || (std::isfinite(w) && w >= 0.0))
        << "variable_lengths=" << vl << " w_s=" << w;
  }
  // The smallest length the loader accepts (1e-300 > 0) loads and analyses like the nominal one.
  const System t =
      load_system(study_text(three_cables(50, 50, 50, 0, 120, -120, ", length: 1e-300")));
  vacts::wrench::Workspace wt(t);
  const Analysis& at = run(t, wt);
  EXPECT_TRUE(no_nan(at));
  EXPECT_EQ(at.status, ref.status);
  EXPECT_EQ(at.capacity_margin, ref.capacity_margin);
  EXPECT_FALSE(std::isnan(vacts::dynamics::manipulability(t, true)));
}

TEST(Degenerate, PayloadHeavierThanTheFleetCanLift) {
  // 1000 kg: the quadrotors' tension intervals do not depend on the payload, so W_a is the same
  // full-rank zonotope, but the required wrench lies far outside it: `ok` with a negative margin.
  // Independent checks: the largest vertical force W_a holds, sum_i t_max,i cos(theta_i), is
  // below the weight (the premise), and the margin equals the closed form of a parallelepiped
  // built from the analysis' own tension intervals (parallelepiped_margin).
  const System sys =
      load_system(study_text(three_cables(50, 50, 50), "", "{type: point, mass: 1000.0}"));
  vacts::wrench::Workspace ws(sys);
  const Analysis& a = run(sys, ws);
  EXPECT_TRUE(no_nan(a));
  ASSERT_EQ(a.status, Status::ok);
  double lift = 0.0;
  for (std::size_t i = 0; i < a.cables.size(); ++i)
    lift += a.cables[i].tension_max * std::cos(sys.cables[i].inclination);
  ASSERT_LT(lift, 1000.0 * sys.gravity);
  EXPECT_TRUE(std::isfinite(a.capacity_margin));
  EXPECT_LT(a.capacity_margin, 0.0);
  // Tolerance: both sides sum three products of O(1e4) N terms: 1e-9 relative.
  const double closed = parallelepiped_margin(sys, a);
  EXPECT_NEAR(a.capacity_margin, closed, 1e-9 * 1000.0 * sys.gravity);
  // The same system with the nominal 1 kg (the paper's case study at 50 deg, whose margin is
  // about -1.8 N with the tangent exit): the same closed form, and a higher margin than with
  // 1000 kg (the same W_a, a required point further out).
  const System light = load_system(study_text(three_cables(50, 50, 50)));
  vacts::wrench::Workspace wl(light);
  const Analysis& al = run(light, wl);
  ASSERT_EQ(al.status, Status::ok);
  EXPECT_LT(a.capacity_margin, al.capacity_margin);
  EXPECT_NEAR(al.capacity_margin, parallelepiped_margin(light, al), 1e-9 * 100.0);
}

TEST(Degenerate, TensionFloorAboveWhatAQuadrotorCanHold) {
  // tension_min = 1000 N on one cable: its tension space is empty, hence T is empty, which is
  // `infeasible` with gamma = -inf (docs/model.md §5) and no NaN in the empty interval.
  const System sys =
      load_system(study_text(three_cables(50, 50, 50, 0, 120, -120, ", tension_min: 1000")));
  vacts::wrench::Workspace ws(sys);
  const Analysis& a = run(sys, ws);
  EXPECT_TRUE(no_nan(a));
  EXPECT_EQ(a.status, Status::infeasible);
  EXPECT_EQ(a.capacity_margin, -vacts::model::kInf);
  EXPECT_EQ(a.cables[0].pieces, 0);
}

TEST(Degenerate, ThrustMinEqualsThrustMax) {
  // f_min = f_max: P is one point, so f_z = 4 f_max exactly and the moment must vanish. For the
  // ACTS with vertical cables and the attachment and COM on the z axis, the moment is zero for
  // every tension, and f_z = t + m_q g0 gives the single tension t* = 4 f_max - m_q g0.
  // The tension space is that point (or empty if the scan cannot resolve a zero-width
  // interval); either way: a clear status, and if a piece is reported it is at t*.
  const std::string extra = ", thrust_min: 4.5";
  const System sys =
      load_system(study_text(three_cables(0, 0, 0), extra, "{type: point, mass: 1.0}", ""));
  vacts::wrench::Workspace ws(sys);
  const Analysis& a = run(sys, ws);
  EXPECT_TRUE(no_nan(a));
  EXPECT_NE(a.status, Status::error) << vacts::wrench::message(a.error);
  const double t_star = 4 * 4.5 - 1.05 * sys.gravity;
  for (const auto& c : a.cables) {
    if (c.pieces == 0) continue;
    // Tolerance: the analysis' tension tolerance (1e-9 N, wrench::Options) plus the round-off of
    // f_z (~1e-14 relative): 1e-6 N leaves margin for a bracketing solver's last step.
    EXPECT_NEAR(c.tension_min, t_star, 1e-6);
    EXPECT_NEAR(c.tension_max, t_star, 1e-6);
  }
  // The VACTS case study with f_min = f_max: the winch moment makes the set empty or a point;
  // again no error and no NaN.
  const System v = load_system(study_text(three_cables(50, 50, 50), extra));
  vacts::wrench::Workspace wv(v);
  const Analysis& av = run(v, wv);
  EXPECT_TRUE(no_nan(av));
  EXPECT_NE(av.status, Status::error) << vacts::wrench::message(av.error);
}

TEST(Degenerate, TangentExitWithTheCableAlongTheDrumAxis) {
  // Cable 0 is vertical and its winch is pitched by 90 deg (rot_y), so the drum axis x_w is -z_j:
  // the cable leaves along the drum axis, |d_perp| = |cos(pi/2)| ~ 6e-17 <= 1e-9, the coincident
  // point is x_I = R_w (a, 0, 0) = (0, 0, -a) and the winch needs no torque (docs/model.md §3).
  // The winch is made so weak (0.01 N m) that every other cable is torque-bound.
  const std::string cables =
      "    - {quadrotor: 0, azimuth: 0, inclination: 0, mount: {rot_y: 90}}\n"
      "    - {quadrotor: 1, azimuth: 0, inclination: 50}\n"
      "    - {quadrotor: 2, azimuth: 120, inclination: 50}\n"
      "    - {quadrotor: 3, azimuth: -120, inclination: 50}\n";
  const double tau_max = 0.01, r_d = 0.02;
  const std::string weak = "{mass: 0.15, drum_radius: 0.02, torque_max: 0.01, axial_offset: 0.02}";
  const System sys = load_system(study_text(cables, "", "{type: point, mass: 0.1}", weak));
  vacts::wrench::Workspace ws(sys);
  const Analysis& a = run(sys, ws);
  EXPECT_TRUE(no_nan(a));
  EXPECT_NE(a.status, Status::error) << vacts::wrench::message(a.error);
  ASSERT_EQ(a.cables.size(), 4u);
  // Cable 0, closed form: the thrust is vertical (R_j = I), x_I = (0, 0, -a) and x_G lie on z_j,
  // so no moment is needed and t_max = 4 f_max - (m_q + m_w) g0 (propeller bound).
  EXPECT_EQ(a.cables[0].limit, vacts::wrench::Limit::propeller);
  // Tolerance: the analysis' tension tolerance is 1e-9 N (wrench::Options); 1e-6 N is loose.
  EXPECT_NEAR(a.cables[0].tension_max, 4 * 4.5 - (1.05 + 0.15) * sys.gravity, 1e-6);
  // The inclined cables: bound by the winch, at tau = t r_d |d_perp| = tau_max, where
  // d = -(R_w^T R_j^T v) with R_w = I and R_j the attitude reported at t_max.
  for (int i = 1; i < 4; ++i) {
    const auto& c = sys.cables[static_cast<std::size_t>(i)];
    EXPECT_EQ(a.cables[static_cast<std::size_t>(i)].limit, vacts::wrench::Limit::winch_torque)
        << "cable " << i;
    const double st = std::sin(c.inclination);
    const vacts::model::Vec3 v(std::cos(c.azimuth) * st, std::sin(c.azimuth) * st,
                               std::cos(c.inclination));
    const vacts::model::Vec3 d =
        -(a.quadrotors[static_cast<std::size_t>(c.quadrotor)].attitude.transpose() * v);
    const double d_perp = std::hypot(d.y(), d.z());
    // Tolerance: 1e-9 N on t (the analysis' tension tolerance) times r_d |d_perp| < 0.02 N m/N,
    // plus round-off: 1e-9 N m.
    EXPECT_NEAR(a.cables[static_cast<std::size_t>(i)].tension_max * r_d * d_perp, tau_max, 1e-9)
        << "cable " << i;
  }
}

TEST(Degenerate, RigidPayloadWithAllAttachmentsAtTheCentre) {
  // Six cables all attached at the payload origin: no cable can exert a moment about it, so the
  // 6-D wrench matrix has rank 3: a flat W_a, `infeasible`, -inf.
  std::string cables;
  const int az[6] = {0, 60, 120, 180, 240, 300};
  for (int i = 0; i < 6; ++i) {
    cables += "    - {quadrotor: " + std::to_string(i) +
              ", attachment: 0, azimuth: " + std::to_string(az[i]) + ", inclination: 45}\n";
  }
  const std::string payload =
      "{type: rigid, mass: 1.0, inertia: [0.01, 0.01, 0.02], attachments: [[0, 0, 0]]}";
  expect_flat(load_system(study_text(cables, "", payload)));
}

// ---- through the program: a tiny sweep of degenerate rows, the CSV scanned for "nan" --------

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DegenerateCli, SweepOfDegenerateRowsHasNoNan) {
  const fs::path dir =
      fs::temp_directory_path() / ("vacts-degenerate-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // 4 inclinations (0, 90 and 180 included) x 2 payloads (1 kg, 1000 kg) x f_min = 0 or f_max
  // x 2 lengths (1e-9 m, 1 m) = 32 rows; the second cable set is coplanar.
  const std::string text = study_text(three_cables(50, 50, 50), ", thrust_min: 0") +
                           "sweep:\n"
                           "  - {path: \"cables[*].inclination\", values: [0, 45, 90, 180]}\n"
                           "  - {path: payload.mass, values: [1, 1000]}\n"
                           "  - {path: quadrotor.thrust_min, values: [0, 4.5]}\n"
                           "  - {path: \"cables[*].length\", values: [1e-9, 1]}\n";
  std::ofstream(dir / "degenerate.yaml") << text;
  const std::string coplanar =
      study_text(three_cables(50, 50, 30, 0, 180, 0)) +
      "sweep:\n  - {path: \"cables[0].inclination\", values: [0, 30, 90]}\n";
  std::ofstream(dir / "coplanar.yaml") << coplanar;
  for (const char* name : {"degenerate", "coplanar"}) {
    const fs::path out = dir / (std::string(name) + "-out");
    const std::string cmd = std::string("\"") + VACTS_EXECUTABLE + "\" sweep \"" +
                            (dir / (std::string(name) + ".yaml")).string() + "\" --out \"" +
                            out.string() + "\" > \"" + (dir / "log.txt").string() + "\" 2>&1";
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc)) << cmd;
    // Status 0: every row ok or infeasible (docs/sweep.md); never a crash, an error row or 2.
    EXPECT_EQ(WEXITSTATUS(rc), 0) << slurp(dir / "log.txt");
    const std::string csv = slurp(out / "results.csv");
    ASSERT_FALSE(csv.empty()) << slurp(dir / "log.txt");
    std::string lower = csv;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    EXPECT_EQ(lower.find("nan"), std::string::npos) << name << ":\n" << csv;
    // Every row is ok or infeasible: a valid-but-degenerate configuration is not an error.
    std::istringstream lines(csv);
    std::string line, header;
    std::getline(lines, header);
    const auto status_col = [&] {
      std::istringstream h(header);
      std::string f;
      int k = 0;
      while (std::getline(h, f, ',')) {
        if (f == "status") return k;
        ++k;
      }
      return -1;
    }();
    ASSERT_GE(status_col, 0) << header;
    int rows = 0;
    while (std::getline(lines, line)) {
      ++rows;
      std::istringstream l(line);
      std::string f;
      for (int k = 0; k <= status_col; ++k)
        std::getline(l, f, ',');
      EXPECT_TRUE(f == "ok" || f == "infeasible") << name << " row: " << line;
    }
    EXPECT_EQ(rows, std::string(name) == "degenerate" ? 32 : 3);
  }
  fs::remove_all(dir);
}

}  // namespace
