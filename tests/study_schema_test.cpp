// The System schema (model/schema.hpp) against the code it drives: every field is reachable as a
// sweep path that writes that field, rejects values outside its range with the range in the
// message (path check, validate_system, and the loader reading the value from a file), and
// round-trips through the JSON echo of the resolved study (system_json, loaded back).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

#include "vacts/model/schema.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/study.hpp"

namespace {

using vacts::model::Element;
using vacts::model::Field;
using vacts::model::Kind;
namespace model = vacts::model;
namespace study = vacts::study;

const std::string kData = std::string(VACTS_SOURCE_DIR) + "/tests/data/";

// The sweep path of element 0 of field `f`, as a study writes it.
std::string path_of(const Field& f) {
  switch (f.element) {
    case Element::quadrotor:
      return "quadrotors[0]." + std::string(f.name);
    case Element::cable:
      return "cables[0]." + std::string(f.name);
    case Element::attachment:
      return std::string(f.name) + "[0]";
    case Element::system:
      break;
  }
  return std::string(f.name);
}

// The JSON value of element 0 of `f` in a system_json document, or null when the echo leaves it
// out (attach with a winch, tension_max without a cap) and `create` is false.
nlohmann::json* json_of(nlohmann::json& sys, const Field& f, bool create = false) {
  nlohmann::json* at = &sys;
  if (f.element == Element::quadrotor) at = &sys.at("quadrotors").at(0);
  if (f.element == Element::cable) at = &sys.at("cables").at(0);
  std::string name(f.name);
  for (std::size_t dot = 0; dot != std::string::npos; name.erase(0, dot + 1)) {
    dot = name.find('.');
    const std::string key = name.substr(0, dot);
    if (!create && (!at->is_object() || !at->contains(key))) return nullptr;
    at = &(*at)[key];
    if (dot == std::string::npos) break;
  }
  if (f.element == Element::attachment) at = &at->at(0);
  return at;
}

// A value inside the range of `f`, different from common defaults (file units).
double inside(const Field& f) {
  if (f.kind == Kind::sign) return -1.0;
  const model::Bounds& r = f.range;
  if (std::isfinite(r.lo) && std::isfinite(r.hi)) return r.lo + 0.375 * (r.hi - r.lo);
  if (std::isfinite(r.lo)) return r.lo + 0.375;
  if (std::isfinite(r.hi)) return r.hi - 0.375;
  return 0.375;
}

// A value outside the range (NaN when the range is "finite" only).
double outside(const Field& f) {
  if (f.kind == Kind::sign) return 0.0;
  const model::Bounds& r = f.range;
  if (std::isfinite(r.lo)) return r.lo_open ? r.lo : r.lo - 1.0;
  if (std::isfinite(r.hi)) return r.hi_open ? r.hi : r.hi + 1.0;
  return std::nan("");
}

// The study a field of the table is tested in: a rigid VACTS with one cable per quadrotor (no
// pair to keep closed), or one with a quadrotor placed by its position.
const study::Study& study_for(const Field& f) {
  static const study::Study rigid = study::load(kData + "good/rigid.yaml");
  static const study::Study placed = study::load_text(R"(vacts: 1
system:
  quadrotor: {mass: 1.05, arm_length: 0.125, k_f: 3.55e-6, k_m: 5.4e-8, thrust_max: 4.5}
  winch: {mass: 0.15, drum_radius: 0.02, torque_max: 0.5886}
  payload: {type: point, mass: 1.0}
  quadrotors: [{position: [0.7, 0.1, 1.2]}]
  cables: [{quadrotor: 0}]
)",
                                                      "placed.yaml");
  return f.name == "position" ? placed : rigid;
}

}  // namespace

TEST(StudySchema, TableIsConsistent) {
  for (const Field& f : model::kFields) {
    SCOPED_TRACE(std::string(f.name));
    EXPECT_EQ(model::find_field(f.element, f.name), &f) << "a name appears twice";
    EXPECT_EQ(f.angle, f.file_unit == "deg");
    if (f.numeric() && f.kind != Kind::attitude) {
      EXPECT_TRUE((f.at != nullptr) != (f.sign_at != nullptr)) << "one accessor";
    }
    if (!f.not_below.empty()) EXPECT_NE(model::find_field(f.element, f.not_below), nullptr);
  }
}

TEST(StudySchema, EveryFieldIsASweepPathWithItsRange) {
  int walked = 0;
  for (const Field& f : model::kFields) {
    if (!f.numeric()) continue;
    SCOPED_TRACE(std::string(f.name));
    const study::Study& st = study_for(f);
    // Reachable: the element path, and the base key when there is one.
    const std::string path = path_of(f);
    const study::PathRef ref = study::compile_path(st, path, {"t", 1, 1});
    EXPECT_EQ(ref.field, &f) << path;
    EXPECT_EQ(ref.width, f.width());
    EXPECT_EQ(ref.angle, f.angle);
    if (!f.base.empty()) {
      const study::PathRef base = study::compile_path(st, std::string(f.base), {"t", 1, 1});
      EXPECT_EQ(base.field, &f) << f.base;
    }
    // One component (the path a design variable uses).
    const std::string one = f.width() == 3 ? path + "[1]" : path;
    const study::PathRef ref1 = study::compile_path(st, one, {"t", 1, 1});
    ASSERT_EQ(ref1.width, 1);

    // Inside the range: accepted, written, read back, echoed and loaded back the same.
    const double good = inside(f);
    EXPECT_EQ(ref1.check(good), "") << one << " = " << good;
    model::System sys = st.system;
    ref1.set(sys, &good);
    double back = 0.0;
    ref1.get(sys, &back);
    EXPECT_NEAR(back, good, 1e-9) << one;
    if (f.kind != Kind::attitude) {
      EXPECT_NEAR(model::file_value(f, sys, 0, f.width() == 3 ? 1 : 0), good, 1e-9);
    }
    const auto bad_now = study::validate_system(sys);
    if (!bad_now) {
      nlohmann::json echo = study::system_json(sys);
      if (const nlohmann::json* v = json_of(echo, f)) {
        EXPECT_NEAR((f.width() == 3 ? v->at(1) : *v).get<double>(), good, 1e-9) << echo.dump();
      } else {
        EXPECT_TRUE(f.name == "attach") << "the echo lacks it: " << echo.dump();
      }
      const nlohmann::json doc = {{"vacts", 1}, {"system", echo}};
      const study::Study again = study::load_text(doc.dump(), "echo.json");
      double reread = 0.0;
      ref1.get(again.system, &reread);
      // With a winch, attach is accepted and ignored, so the echo leaves it out.
      if (f.name != "attach") EXPECT_NEAR(reread, good, 1e-9);
      ++walked;
    } else if (!f.not_below.empty() || f.name.starts_with("mount.") ||
               f.name.starts_with("winch.") || f.name == "position") {
      // A value alone may break a rule with another field (thrust_min <= thrust_max) or the
      // placement: the echo is then not a valid study; the range checks below still run.
    } else {
      ADD_FAILURE() << "in-range value rejected: " << bad_now->path << ": " << bad_now->message;
    }

    // Outside the range: the path, validate_system and the loader all name the table's range.
    const double bad = outside(f);
    const std::string expected = f.kind == Kind::sign
                                     ? std::string("expected -1 or 1")
                                     : "expected " + study::Range::of(f.range).describe();
    EXPECT_EQ(ref1.check(bad).rfind(expected, 0), 0u) << ref1.check(bad);
    if (f.kind == Kind::attitude) continue;  // any finite angle is a rotation
    model::System broken = st.system;
    if (f.kind == Kind::sign) {
      *f.sign_at(broken, 0) = 0;
    } else {
      model::set_file_value(f, broken, 0, f.width() == 3 ? 1 : 0, bad);
    }
    const auto v = study::validate_system_open(broken);
    ASSERT_TRUE(v.has_value()) << one << " = " << bad;
    EXPECT_EQ(v->path, f.width() == 3 ? path + "[1]" : path);
    EXPECT_EQ(v->message.rfind(expected, 0), 0u) << v->message;
    if (!std::isnan(bad) && f.kind != Kind::sign && f.name != "position") {
      // The loader reads the same range: the value written into the echo is refused at its key.
      nlohmann::json echo = study::system_json(st.system);
      nlohmann::json* at = json_of(echo, f, true);
      ASSERT_NE(at, nullptr) << echo.dump();
      if (f.width() == 3) {
        (*at)[1] = bad;
      } else {
        *at = bad;
      }
      const nlohmann::json doc = {{"vacts", 1}, {"system", echo}};
      try {
        (void)study::load_text(doc.dump(), "bad.json");
        ADD_FAILURE() << "the loader accepted " << one << " = " << bad;
      } catch (const study::Error& e) {
        EXPECT_NE(e.message().find(expected), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_GE(walked, 30) << "fields round-tripped through the JSON echo";
}

namespace {

std::string number_text(double x) {
  std::ostringstream os;
  os << std::setprecision(17) << x;
  // the shortest of the 17-digit text and its 6-digit rounding that reads back the same
  std::ostringstream shortest;
  shortest << x;
  return std::stod(shortest.str()) == x ? shortest.str() : os.str();
}

// One Markdown table row per field of model::kFields.
std::string render_schema_table() {
  std::string out =
      "| path | base key | kind | unit (file) | range | default | meaning |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const Field& f : model::kFields) {
    std::string path;
    switch (f.element) {
      case Element::quadrotor:
        path = "quadrotors[j]." + std::string(f.name);
        break;
      case Element::cable:
        path = "cables[i]." + std::string(f.name);
        break;
      case Element::attachment:
        path = std::string(f.name) + "[k]";
        break;
      case Element::system:
        path = std::string(f.name);
        break;
    }
    const char* kinds[] = {"number", "3-vector", "-1 or 1", "3 angles", "word", "index"};
    std::string range;
    std::string fallback;
    if (f.kind == Kind::choice) {
      range = std::string(f.words);
      fallback = f.name == "winch.exit" ? "tangent" : "point";
    } else if (f.kind == Kind::index) {
      range = "an existing index";
      fallback = f.name == "attachment" ? "0" : "required";
    } else if (f.kind == Kind::sign) {
      range = "-1 or 1";
      fallback = number_text(f.fallback);
    } else {
      range = study::Range::of(f.range).describe();
      if (f.infinite_means_none) range += "; absent: no cap";
      fallback = f.required               ? "required"
                 : std::isinf(f.fallback) ? "none"
                                          : number_text(f.fallback);
      if (f.width() == 3 && !f.required) {
        const std::string one = fallback;
        fallback = "[";
        fallback.append(one).append(", ").append(one).append(", ").append(one).append("]");
      }
    }
    std::string notes(f.doc);
    if (f.needs_winch) notes += " (VACTS)";
    if (f.rigid_only) notes += " (rigid payload)";
    if (f.derived_when_placed) notes += " (derived when the quadrotor is placed)";
    out.append("| `").append(path).append("` | ");
    if (!f.base.empty()) out.append("`").append(f.base).append("`");
    out.append(" | ").append(kinds[static_cast<int>(f.kind)]).append(" | ").append(f.unit);
    if (f.angle) out.append(" (deg)");
    out.append(" | ").append(range).append(" | ").append(fallback).append(" | ").append(notes);
    out.append(" |\n");
  }
  return out;
}

}  // namespace

TEST(StudySchema, DocMatchesTable) {
  const std::string doc_path = std::string(VACTS_SOURCE_DIR) + "/docs/study-format.md";
  std::ifstream in(doc_path);
  ASSERT_TRUE(in) << doc_path;
  std::stringstream buf;
  buf << in.rdbuf();
  std::string doc = buf.str();
  const std::string begin = "<!-- schema:begin -->\n";
  const std::string end = "<!-- schema:end -->";
  const std::size_t b = doc.find(begin);
  const std::size_t e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  const std::string have = doc.substr(b + begin.size(), e - b - begin.size());
  const std::string want = render_schema_table();
  if (const char* w = std::getenv("VACTS_WRITE_SCHEMA_DOC"); w != nullptr && have != want) {
    doc.replace(b + begin.size(), e - b - begin.size(), want);
    std::ofstream(doc_path) << doc;
    GTEST_SKIP() << "rewrote " << doc_path;
  }
  EXPECT_EQ(have, want) << "docs/study-format.md's field table differs from model::kFields; run "
                           "VACTS_WRITE_SCHEMA_DOC=1 build/tests/study_schema_test";
}
