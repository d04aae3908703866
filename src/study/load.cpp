// Loading a study file (model.md section 8): hostile-input pre-scans, YAML parsing, resolution of
// defaults and per-quadrotor / per-cable overrides into a model::System, and validation.
#include <openssl/evp.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "vacts/study/detail.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/study.hpp"

namespace vacts::study {

namespace {

std::string where_text(const Location& w) {
  std::string s = w.file;
  if (w.line > 0) s += ":" + std::to_string(w.line) + ":" + std::to_string(w.column);
  return s;
}

// The message is one line whatever the input: control characters of keys or paths taken from
// the file (a quoted "x\ny" key, a NUL in a path; found by fuzzing) are written as \n, \xNN.
std::string one_line(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace

Error::Error(Location where, std::string path, std::string message)
    : std::runtime_error(one_line(where_text(where) + ": " + (path.empty() ? "(document)" : path) +
                                  ": " + message)),
      where_(std::move(where)),
      path_(std::move(path)),
      message_(std::move(message)) {}

namespace {

using detail::to_radians;

// ---- pre-scans of the raw bytes (before yaml-cpp sees them) -----------------------------------

// Rejects bytes that are not UTF-8 (overlong forms, surrogates and code points beyond U+10FFFF
// included) and the control characters YAML forbids. Columns count code points, like YAML marks.
void check_text(std::string_view t, const std::string& file) {
  int line = 1;
  int column = 1;
  std::size_t i = 0;
  const auto bad = [&](const std::string& what) {
    throw Error(Location{file, line, column}, "", what);
  };
  if (t.size() >= 3 && static_cast<unsigned char>(t[0]) == 0xEF &&
      static_cast<unsigned char>(t[1]) == 0xBB && static_cast<unsigned char>(t[2]) == 0xBF)
    i = 3;  // a byte order mark is allowed at the start
  while (i < t.size()) {
    const auto b = static_cast<unsigned char>(t[i]);
    if (b < 0x80) {
      if (b == '\n') {
        ++line;
        column = 1;
      } else {
        if (b < 0x20 && b != '\t' && b != '\r') {
          char hex[8];
          std::snprintf(hex, sizeof hex, "0x%02X", b);
          bad(std::string("expected text, found the control byte ") + hex);
        }
        if (b == 0x7F) bad("expected text, found the control byte 0x7F");
        ++column;
      }
      ++i;
      continue;
    }
    int len = 0;
    std::uint32_t cp = 0;
    if (b >= 0xC2 && b <= 0xDF) {
      len = 2;
      cp = b & 0x1F;
    } else if (b >= 0xE0 && b <= 0xEF) {
      len = 3;
      cp = b & 0x0F;
    } else if (b >= 0xF0 && b <= 0xF4) {
      len = 4;
      cp = b & 0x07;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", b);
      bad(std::string("expected UTF-8 text, found the byte ") + hex);
    }
    if (i + static_cast<std::size_t>(len) > t.size())
      bad("expected UTF-8 text, found a truncated sequence");
    for (int k = 1; k < len; ++k) {
      const auto c = static_cast<unsigned char>(t[i + static_cast<std::size_t>(k)]);
      if ((c & 0xC0) != 0x80) bad("expected UTF-8 text, found an invalid continuation byte");
      cp = (cp << 6) | (c & 0x3F);
    }
    if ((len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000))
      bad("expected UTF-8 text, found an overlong encoding");
    if (cp >= 0xD800 && cp <= 0xDFFF) bad("expected UTF-8 text, found an encoded surrogate");
    if (cp > 0x10FFFF) bad("expected UTF-8 text, found a code point beyond U+10FFFF");
    i += static_cast<std::size_t>(len);
    ++column;
  }
}

// yaml-cpp builds nodes recursively: a file nested 100000 deep would exhaust the stack before any
// check runs. This conservative scan estimates the nesting (flow brackets plus block indentation
// levels plus compact "- - -" entries) and stops at kMaxNesting with the position.
void check_nesting(std::string_view t, const std::string& file) {
  int line = 1;
  int column = 1;
  int flow = 0;
  std::vector<int> indents;  // block indentation levels open at this point
  bool at_line_start = true;
  char quote = 0;
  bool comment = false;
  char prev = ' ';
  const auto too_deep = [&](int depth) {
    throw Error(Location{file, line, column}, "",
                "nesting deeper than " + std::to_string(kMaxNesting) + " levels (found " +
                    std::to_string(depth) + ")");
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char ch = t[i];
    if (ch == '\n') {
      ++line;
      column = 1;
      at_line_start = true;
      comment = false;
      if (quote == '\'' && flow == 0) quote = 0;  // a plain apostrophe, not a quote
      prev = ' ';
      continue;
    }
    if (comment) {
      ++column;
      continue;
    }
    if (at_line_start && quote == 0 && flow == 0) {
      // Measure the indentation and the compact sequence entries of this line.
      std::size_t k = i;
      while (k < t.size() && t[k] == ' ')
        ++k;
      if (k < t.size() && t[k] != '\n' && t[k] != '#' && t[k] != '\r') {
        const int indent = static_cast<int>(k - i);
        while (!indents.empty() && indents.back() > indent)
          indents.pop_back();
        if (indents.empty() || indents.back() < indent) indents.push_back(indent);
        int compact = 0;
        while (k + 1 < t.size() && (t[k] == '-' || t[k] == '?') && (t[k + 1] == ' ')) {
          ++compact;
          k += 2;
          while (k < t.size() && t[k] == ' ')
            ++k;
        }
        const int depth = static_cast<int>(indents.size()) + compact;
        if (depth > kMaxNesting) {
          column += static_cast<int>(k - i);
          too_deep(depth);
        }
      }
      at_line_start = false;
    }
    if (quote != 0) {
      if (ch == quote && !(quote == '"' && prev == '\\')) quote = 0;
    } else if (ch == '#' && (prev == ' ' || prev == '\t' || column == 1)) {
      comment = true;
    } else if ((ch == '"' || ch == '\'') && (prev == ' ' || prev == '[' || prev == '{' ||
                                             prev == ',' || prev == ':' || column == 1)) {
      quote = ch;
    } else if (ch == '[' || ch == '{') {
      ++flow;
      const int depth = static_cast<int>(indents.size()) + flow;
      if (depth > kMaxNesting) too_deep(depth);
    } else if ((ch == ']' || ch == '}') && flow > 0) {
      --flow;
    }
    prev = (quote != 0 && ch == '\\' && prev == '\\') ? ' ' : ch;
    if ((static_cast<unsigned char>(ch) & 0xC0) != 0x80) ++column;
  }
}

std::string sha256_hex(std::string_view bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 failed (OpenSSL EVP_Digest)");
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int k = 0; k < len; ++k) {
    out += hex[md[k] >> 4];
    out += hex[md[k] & 15];
  }
  return out;
}

// The raw optimize/simulate sections are kept for their areas; results.json shows them as JSON.
// A budget bounds the work (aliases can make a small file describe a huge tree).
nlohmann::json yaml_to_json(const YAML::Node& n, std::size_t& budget, const std::string& file,
                            const std::string& path, int depth = 0) {
  // An alias may point into its own anchor (`&a [*a]`): the tree is then cyclic, so depth is
  // bounded as well as size.
  if (depth > kMaxNesting) {
    throw Error(location_of(n, file), path.size() > 60 ? path.substr(0, 60) + "..." : path,
                "nesting deeper than " + std::to_string(kMaxNesting) +
                    " levels (a YAML alias inside its own anchor?)");
  }
  if (budget == 0)
    throw Error(location_of(n, file), path, "section too large (more than 100000 nodes)");
  --budget;
  if (!n.IsDefined() || n.IsNull()) return nullptr;
  if (n.IsSequence()) {
    nlohmann::json a = nlohmann::json::array();
    std::size_t k = 0;
    for (const auto& e : n)
      a.push_back(yaml_to_json(e, budget, file, path + "[" + std::to_string(k++) + "]", depth + 1));
    return a;
  }
  if (n.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
      std::string child = path;
      child.append(".").append(key);
      o[key] = yaml_to_json(kv.second, budget, file, child, depth + 1);
    }
    return o;
  }
  const std::string& s = n.Scalar();
  if (n.Tag() != "!") {
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
    Reader r(n, path, file);
    try {
      return r.as_number();
    } catch (const Error&) {
      // not a finite number: keep the text
    }
  }
  return s;
}

// ---- resolution of the system section ----------------------------------------------------------

using Fields = std::set<std::string, std::less<>>;

// Reads a quadrotor section: the base (every required key) when `partial` is false, else an
// override map whose keys replace those of `q` and are recorded in `set`.
void read_quadrotor(const Reader& r, bool partial, model::QuadrotorParams& q, Fields& set) {
  r.expect_map();
  const auto num = [&](std::string_view key, double& dst, const Range& range, bool required) {
    if (partial || !required) {
      if (r.has(key)) {
        dst = r.number(key, range);
        set.insert("quadrotor." + std::string(key));
      }
    } else {
      dst = r.number(key, range);
    }
  };
  const auto vec = [&](std::string_view key, model::Vec3& dst, const Range& range) {
    if (r.has(key)) {
      dst = r.vec3(key, range);
      set.insert("quadrotor." + std::string(key));
    }
  };
  num("mass", q.mass, Range::positive(), true);
  vec("com", q.com, Range::finite());
  num("arm_length", q.arm_length, Range::positive(), true);
  num("k_f", q.k_f, Range::positive(), true);
  num("k_m", q.k_m, Range::non_negative(), true);
  num("thrust_min", q.thrust_min, Range::non_negative(), false);
  num("thrust_max", q.thrust_max, Range::positive(), true);
  vec("inertia", q.inertia, Range::non_negative());
  r.finish();
  if (q.thrust_min > q.thrust_max) {
    const std::string_view key = r.has("thrust_min") ? "thrust_min" : "thrust_max";
    r.fail(key, "expected thrust_min <= thrust_max, found " + detail::format_number(q.thrust_min) +
                    " > " + detail::format_number(q.thrust_max));
  }
}

// A winch mount map: keys replace those of `m`; `prefix` ("winch.mount." or "mount.") names them
// in `set`.
void read_mount(const Reader& r, model::WinchMount& m, Fields& set, const std::string& prefix) {
  r.expect_map();
  if (r.has("offset")) {
    m.offset = r.vec3("offset");
    set.insert(prefix + "offset");
  }
  const auto angle = [&](std::string_view key, double& dst) {
    if (r.has(key)) {
      dst = to_radians(r.number(key, Range::finite()));
      set.insert(prefix + std::string(key));
    }
  };
  angle("rot_z", m.rot_z);
  angle("rot_y", m.rot_y);
  angle("rot_x", m.rot_x);
  r.finish();
}

void read_winch(const Reader& r, bool partial, model::WinchParams& w, model::WinchMount& mount,
                Fields& set) {
  r.expect_map();
  const auto num = [&](std::string_view key, double& dst, const Range& range, bool required) {
    if (partial || !required) {
      if (r.has(key)) {
        dst = r.number(key, range);
        set.insert("winch." + std::string(key));
      }
    } else {
      dst = r.number(key, range);
    }
  };
  const auto vec = [&](std::string_view key, model::Vec3& dst) {
    if (r.has(key)) {
      dst = r.vec3(key);
      set.insert("winch." + std::string(key));
    }
  };
  num("mass", w.mass, Range::non_negative(), true);
  num("drum_radius", w.drum_radius, Range::positive(), true);
  vec("com", w.com);
  num("torque_max", w.torque_max, Range::positive(), true);
  num("axial_offset", w.axial_offset, Range::finite(), false);
  if (r.has("exit")) {
    w.exit = r.choice("exit", {"tangent", "fixed"}) == "fixed" ? model::ExitModel::fixed
                                                               : model::ExitModel::tangent;
    set.insert("winch.exit");
  }
  if (r.has("side")) {
    const std::int64_t side = r.integer("side", -1, 1);
    if (side == 0) r.fail("side", "expected -1 or 1, found 0");
    w.side = static_cast<int>(side);
    set.insert("winch.side");
  }
  vec("point", w.point);
  num("drum_inertia", w.drum_inertia, Range::non_negative(), false);
  num("speed_max", w.speed_max, Range::non_negative(), false);
  if (r.has("mount")) read_mount(r.map("mount"), mount, set, "winch.mount.");
  r.finish();
}

struct Resolved {
  model::System sys;
  Overrides over;
};

Resolved read_system(const Reader& s) {
  Resolved out;
  model::System& sys = out.sys;
  s.expect_map();
  sys.gravity = s.number("gravity", 9.81, Range::positive());

  // Base sections.
  model::QuadrotorParams base_q;
  Fields unused;
  read_quadrotor(s.required("quadrotor"), false, base_q, unused);
  sys.has_winch = s.has("winch");
  model::WinchParams base_w;
  model::WinchMount base_mount;
  Location fixed_without_point;
  if (sys.has_winch) read_winch(s.map("winch"), false, base_w, base_mount, unused);
  // `attach` is the ACTS attachment point; with a winch it is accepted and ignored (the coincident
  // point follows from the winch), so that a file keeps working when its winch is removed.
  const model::Vec3 base_attach = s.vec3("attach", model::Vec3::Zero());

  // Payload.
  const Reader p = s.required("payload").expect_map();
  model::PayloadParams& pl = sys.payload;
  pl.type = p.choice("type", {"point", "rigid"}, "point") == "rigid" ? model::PayloadType::rigid
                                                                     : model::PayloadType::point;
  pl.mass = p.number("mass", Range::positive());
  pl.position = p.vec3("position", model::Vec3::Zero());
  if (pl.type == model::PayloadType::point) {
    for (std::string_view key : {"com", "inertia", "attachments", "attitude"}) {
      if (p.has(key)) {
        p.fail(key,
               "applies to a rigid payload only (payload.type: rigid); a point payload has "
               "one attachment at its origin");
      }
    }
    pl.attachments = {model::Vec3::Zero()};
  } else {
    pl.com = p.vec3("com", model::Vec3::Zero());
    pl.inertia = p.vec3("inertia", model::Vec3::Zero(), Range::non_negative());
    for (const Reader& a : p.list("attachments", 1, kMaxCables))
      pl.attachments.push_back(a.as_vec3());
    const model::Vec3 att = p.vec3("attitude", model::Vec3::Zero());
    pl.orientation =
        detail::attitude_matrix({to_radians(att[0]), to_radians(att[1]), to_radians(att[2])});
  }
  p.finish();

  // Cables (before the quadrotor count is known: n may follow from them).
  const Reader cables_r = s.field("cables");
  if (cables_r.is_null())
    s.fail("cables", "missing required key 'cables': expected a list of 1 to 24 cables");
  const std::vector<Reader> cables = cables_r.as_list(1, kMaxCables);
  std::vector<Reader> cable_mounts;
  std::vector<Location> cable_q_where;
  for (const Reader& c : cables) {
    c.expect_map();
    model::Cable cb;
    cb.quadrotor = static_cast<int>(c.integer("quadrotor", 0, kMaxCables - 1));
    cable_q_where.push_back(c.where("quadrotor"));
    cb.attachment = static_cast<int>(c.integer("attachment", 0, 0, kMaxCables - 1));
    if (static_cast<std::size_t>(cb.attachment) >= pl.attachments.size()) {
      c.fail("attachment", "expected an attachment index in [0, " +
                               std::to_string(pl.attachments.size() - 1) +
                               "] (payload.attachments), found " + std::to_string(cb.attachment));
    }
    cb.azimuth = to_radians(c.number("azimuth", Range::finite()));
    cb.inclination = to_radians(c.number("inclination", Range::closed(0.0, 180.0)));
    cb.length = c.number("length", 1.0, Range::positive());
    cb.tension_min = c.number("tension_min", 0.0, Range::non_negative());
    cb.tension_max = c.number("tension_max", model::kInf, Range::positive());
    if (cb.tension_min > cb.tension_max) {
      c.fail("tension_max", "expected tension_max >= tension_min (" +
                                detail::format_number(cb.tension_min) + "), found " +
                                detail::format_number(cb.tension_max));
    }
    cable_mounts.push_back(c.field("mount"));
    if (!sys.has_winch && !cable_mounts.back().is_null())
      c.fail("mount", "a winch mount needs a winch, but system.winch is absent (an ACTS)");
    c.finish();
    sys.cables.push_back(cb);
  }

  // Quadrotors: n from the override list, else from the cables.
  const Reader quads_r = s.field("quadrotors");
  const std::vector<Reader> quads =
      quads_r.is_null() ? std::vector<Reader>{} : quads_r.as_list(1, kMaxCables);
  int n = 0;
  if (!quads_r.is_null()) {
    n = static_cast<int>(quads.size());
  } else {
    for (const model::Cable& cb : sys.cables)
      n = std::max(n, cb.quadrotor + 1);
  }
  out.over.quadrotor.assign(static_cast<std::size_t>(n), {});
  out.over.cable.assign(sys.cables.size(), {});
  std::vector<model::WinchMount> quad_mounts(static_cast<std::size_t>(n), base_mount);
  sys.quadrotors.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    model::QuadrotorSlot& slot = sys.quadrotors[static_cast<std::size_t>(j)];
    slot.body = base_q;
    slot.winch = base_w;
    slot.attach = base_attach;
    Fields& set = out.over.quadrotor[static_cast<std::size_t>(j)];
    if (quads.empty()) continue;
    const Reader& q = quads[static_cast<std::size_t>(j)];
    q.expect_map();
    slot.yaw = to_radians(q.number("yaw", 0.0, Range::finite()));
    if (q.has("yaw")) set.insert("yaw");
    if (q.has("quadrotor")) read_quadrotor(q.map("quadrotor"), true, slot.body, set);
    if (q.has("winch")) {
      if (!sys.has_winch)
        q.fail("winch", "a winch override needs a winch, but system.winch is absent (an ACTS)");
      read_winch(q.map("winch"), true, slot.winch, quad_mounts[static_cast<std::size_t>(j)], set);
    }
    if (q.has("attach")) {
      slot.attach = q.vec3("attach");
      set.insert("attach");
    }
    q.finish();
    if (sys.has_winch && set.count("winch.exit") && slot.winch.exit == model::ExitModel::fixed &&
        !set.count("winch.point") && !s.map("winch").has("point"))
      q.fail("winch", "exit: fixed needs winch.point (the guide hole x_I in F_j, m)");
  }
  if (sys.has_winch && base_w.exit == model::ExitModel::fixed && !s.map("winch").has("point")) {
    // Every quadrotor that keeps the fixed exit needs a point; report at the base winch.
    for (int j = 0; j < n; ++j) {
      const model::QuadrotorSlot& slot = sys.quadrotors[static_cast<std::size_t>(j)];
      if (slot.winch.exit == model::ExitModel::fixed &&
          !out.over.quadrotor[static_cast<std::size_t>(j)].count("winch.point"))
        s.map("winch").fail("exit: fixed needs winch.point (the guide hole x_I in F_j, m)");
    }
  }

  // Cable-to-quadrotor structure: indices exist, s_j in {1, 2}.
  std::vector<std::vector<int>> on(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < sys.cables.size(); ++i) {
    const int j = sys.cables[i].quadrotor;
    if (j >= n) {
      throw Error(cable_q_where[i], "system.cables[" + std::to_string(i) + "].quadrotor",
                  "expected a quadrotor index in [0, " + std::to_string(n - 1) + "] (" +
                      std::to_string(n) + " quadrotors in system.quadrotors), found " +
                      std::to_string(j));
    }
    auto& list = on[static_cast<std::size_t>(j)];
    if (list.size() == 2) {
      throw Error(cable_q_where[i], "system.cables[" + std::to_string(i) + "].quadrotor",
                  "quadrotor " + std::to_string(j) + " already carries cables " +
                      std::to_string(list[0]) + " and " + std::to_string(list[1]) +
                      "; expected at most 2 cables per quadrotor");
    }
    list.push_back(static_cast<int>(i));
  }
  for (int j = 0; j < n; ++j) {
    if (on[static_cast<std::size_t>(j)].empty()) {
      if (!quads.empty()) {
        quads[static_cast<std::size_t>(j)].fail(
            "quadrotor " + std::to_string(j) + " carries no cable; expected 1 or 2 cables on each");
      }
      s.fail("cables", "quadrotor " + std::to_string(j) +
                           " carries no cable; expected 1 or 2 cables on each");
    }
  }

  // Cable mounts: the cable's own keys over its quadrotor's winch.mount over the base winch.mount.
  for (std::size_t i = 0; i < sys.cables.size(); ++i) {
    model::Cable& cb = sys.cables[i];
    cb.mount = quad_mounts[static_cast<std::size_t>(cb.quadrotor)];
    if (!cable_mounts[i].is_null())
      read_mount(cable_mounts[i], cb.mount, out.over.cable[i], "mount.");
  }

  // Required wrench.
  const Reader rq = s.map("required");
  model::Required& req = sys.required;
  req.external_force = rq.vec3("force", model::Vec3::Zero());
  req.external_moment = rq.vec3("moment", model::Vec3::Zero());
  const Reader dist = rq.map("disturbance");
  req.disturbance_force = dist.vec3("force", model::Vec3::Zero(), Range::non_negative());
  req.disturbance_moment = dist.vec3("moment", model::Vec3::Zero(), Range::non_negative());
  dist.finish();
  req.moment_scale = rq.number("moment_scale", 1.0, Range::positive());
  rq.finish();
  s.finish();

  // Everything was checked with its location above; this is the same rule set the swept values
  // meet, run once more on the resolved whole (a mismatch is a bug, reported as such).
  if (const auto v = validate_system(sys))
    s.fail("internal check failed after resolution: " + v->path + ": " + v->message);
  return out;
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 128 || s.front() == '.') return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  }
  return true;
}

}  // namespace

namespace {

// Counts documents and records where the second one's content starts; every other event is
// ignored (used only to count, before any node is built).
struct DocumentCounter : YAML::EventHandler {
  int documents = 0;
  bool have_second = false;
  YAML::Mark second;
  void node(const YAML::Mark& mark) {
    if (documents == 2 && !have_second) {
      second = mark;
      have_second = true;
    }
  }
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 2) second = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}
};

}  // namespace

// Parses the sweep section into axes (axes.cpp).
void read_sweep(const Reader& sweep, Study& study);

Study load_text(std::string_view text, const std::string& file) {
  if (text.size() > kMaxFileBytes) {
    throw Error(Location{file, 1, 1}, "",
                "file is " + std::to_string(text.size()) + " bytes; expected at most " +
                    std::to_string(kMaxFileBytes) + " (16 MiB)");
  }
  check_text(text, file);
  check_nesting(text, file);
  std::vector<YAML::Node> docs;
  try {
    // Count the documents before building any: yaml-cpp 0.7's LoadAll never ends on some inputs
    // (a lone ',' yields null documents forever, found by fuzzing), so stop at the second one.
    const std::string owned(text);
    {
      std::istringstream in(owned);
      YAML::Parser parser(in);
      DocumentCounter counter;
      constexpr int kMaxDocuments = 64;
      int count = 0;
      while (count <= kMaxDocuments && parser.HandleNextDocument(counter))
        ++count;
      if (count > 1) {
        throw Error(Location{file, counter.second.line + 1, counter.second.column + 1}, "",
                    "expected one YAML document, found " +
                        (count > kMaxDocuments ? "more than " + std::to_string(kMaxDocuments)
                                               : std::to_string(count)) +
                        " (a '---' or stray text after the study?)");
      }
    }
    docs.push_back(YAML::Load(owned));
  } catch (const YAML::Exception& e) {
    Location loc{file, 1, 1};
    if (!e.mark.is_null()) loc = Location{file, e.mark.line + 1, e.mark.column + 1};
    throw Error(loc, "", "YAML syntax error: " + e.msg);
  }
  if (docs.size() > 1) {
    throw Error(location_of(docs[1], file), "",
                "expected one YAML document, found " + std::to_string(docs.size()));
  }
  if (docs.empty() || docs[0].IsNull()) {
    throw Error(Location{file, 1, 1}, "",
                "empty study: expected a map with at least the keys 'vacts' and 'system'");
  }
  const Reader root(docs[0], "", file, Location{file, 1, 1});
  if (!docs[0].IsMap()) {
    root.fail("expected a map with at least the keys 'vacts' and 'system', found " +
              describe_node(docs[0]));
  }

  Study st;
  st.file = file;
  st.sha256 = sha256_hex(text);
  if (!root.has("vacts"))
    root.fail("vacts", "missing required key 'vacts': expected 1 (the schema version)");
  const Reader ver = root.field("vacts");
  const std::int64_t v = ver.as_integer();
  if (v != 1)
    ver.fail("unsupported schema version " + std::to_string(v) + "; this program reads version 1");
  std::string stem = std::filesystem::path(file).stem().string();
  if (!valid_name(stem)) stem = "study";
  st.name = root.string("name", stem);
  if (!valid_name(st.name)) {
    root.fail("name",
              "expected a name of letters, digits, '_', '-' or '.' (not starting with '.', "
              "at most 128), found \"" +
                  st.name.substr(0, 40) + "\"");
  }
  Resolved r = read_system(root.required("system"));
  st.system = std::move(r.sys);
  st.overrides = std::move(r.over);
  st.optimize = root.field("optimize").node();
  st.simulate = root.field("simulate").node();
  if (!st.optimize.IsDefined()) st.optimize = YAML::Node();
  if (!st.simulate.IsDefined()) st.simulate = YAML::Node();
  {  // `analysis:` (docs/model.md §12b)
    const Reader an = root.map("analysis");
    st.analysis.optimal_yaw = an.choice("yaw", {"fixed", "optimal"}, "fixed") == "optimal";
    an.finish();
  }
  const Reader sweep = root.field("sweep");
  st.sweep_where = sweep.is_null() ? Location{file, 1, 1} : sweep.where();
  root.finish();
  read_sweep(sweep, st);

  // The resolved study (results.json): the system with every default, the expanded axes.
  nlohmann::json& j = st.resolved;
  j["vacts"] = 1;
  j["name"] = st.name;
  j["system"] = system_json(st.system);
  nlohmann::json axes = nlohmann::json::array();
  for (const Axis& a : st.axes) {
    nlohmann::json vals = nlohmann::json::array();
    const auto w = static_cast<std::size_t>(a.target.width);
    for (std::size_t k = 0; k < a.count(); ++k) {
      if (w == 1) {
        vals.push_back(a.values[k]);
      } else {
        nlohmann::json e = nlohmann::json::array();
        for (std::size_t c = 0; c < w; ++c)
          e.push_back(a.values[k * w + c]);
        vals.push_back(std::move(e));
      }
    }
    axes.push_back({{"path", a.target.path}, {"values", std::move(vals)}});
  }
  if (!st.axes.empty()) j["sweep"] = std::move(axes);
  std::size_t budget = 100000;
  if (!st.optimize.IsNull()) j["optimize"] = yaml_to_json(st.optimize, budget, file, "optimize");
  if (!st.simulate.IsNull()) j["simulate"] = yaml_to_json(st.simulate, budget, file, "simulate");
  if (st.analysis.optimal_yaw) j["analysis"] = {{"yaw", "optimal"}};
  return st;
}

Study load(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(Location{path, 0, 0}, "", "cannot read the study file: " + ec.message());
  if (size > kMaxFileBytes) {
    throw Error(Location{path, 1, 1}, "",
                "file is " + std::to_string(size) + " bytes; expected at most " +
                    std::to_string(kMaxFileBytes) + " (16 MiB)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(Location{path, 0, 0}, "",
                std::string("cannot open the study file: ") + std::strerror(errno));
  }
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw Error(Location{path, 0, 0}, "", "cannot read the study file: short read");
  return load_text(text, path);
}

}  // namespace vacts::study
