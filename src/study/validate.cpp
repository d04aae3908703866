// Range and cross-field rules of a resolved System, and its JSON form (study.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "vacts/io/text.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/model/schema.hpp"
#include "vacts/study/detail.hpp"
#include "vacts/study/geometry.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/study.hpp"

namespace vacts::study {

namespace {

using detail::to_degrees;
std::string fmt(double x) {
  return detail::format_number(x);
}

// Where a value sits, built into a string only when it is reported: validate_system runs on every
// sweep row, and building ~100 path strings per row (nearly all never shown) cost more than the
// analysis itself. head[index].tail[component], with index/component omitted when negative and
// the dot when tail is empty.
struct Path {
  std::string_view head;
  int index = -1;
  std::string_view tail = {};
  int component = -1;
  [[nodiscard]] Path at(int c) const { return {head, index, tail, c}; }
  [[nodiscard]] std::string str() const {
    // append() rather than operator+: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
    std::string out(head);
    if (index >= 0) out.append("[").append(std::to_string(index)).append("]");
    if (!tail.empty()) out.append(".").append(tail);
    if (component >= 0) out.append("[").append(std::to_string(component)).append("]");
    return out;
  }
};

// The path of element `e` of field `f` in a resolved System ("quadrotors[1].winch.drum_radius").
Path path_of(const model::Field& f, std::size_t e) {
  switch (f.element) {
    case model::Element::quadrotor:
      return {"quadrotors", static_cast<int>(e), f.name};
    case model::Element::cable:
      return {"cables", static_cast<int>(e), f.name};
    case model::Element::attachment:
      return {f.name, static_cast<int>(e), ""};
    case model::Element::system:
      break;
  }
  return {f.name};
}

// The last dotted component of a field name: "quadrotor.thrust_min" -> "thrust_min".
std::string_view leaf(std::string_view name) {
  const std::size_t dot = name.rfind('.');
  return dot == std::string_view::npos ? name : name.substr(dot + 1);
}

// A schema field as validate_fields checks it, with what the check needs looked up once.
struct Entry {
  const model::Field* field;
  Range range;                // Range::of(field->range)
  bool bounded;               // a bound besides finiteness
  const model::Field* lower;  // the field that must not exceed this one, or null
};

// Collects the first violation; every check is NaN-safe because Range::contains rejects NaN.
// Messages are lambdas for the same reason as Path: they are formatted only on failure.
struct Checker {
  std::optional<Violation> v;
  // The checks are inline and the failures out of line: ~100 checks run per sweep row and nearly
  // all pass, so a passing check must cost a comparison, not a call.
  [[gnu::always_inline]] void num(const Path& path, double x, const Range& r) {
    if (!r.contains(x)) [[unlikely]]
      fail_num(path, x, r);
  }
  template <class Message>
  [[gnu::always_inline]] void rule(bool ok, const Path& path, Message&& message) {
    if (!ok && !v) [[unlikely]]
      v = Violation{path.str(), message()};
  }
  [[gnu::cold, gnu::noinline]] void fail_num(const Path& path, double x, const Range& r) {
    if (!v) v = Violation{path.str(), "expected " + r.describe() + ", found " + fmt(x)};
  }

  // The range (and the rule lower <= this) of one value of a schema field, in file units.
  void field(const Entry& en, const model::System& sys, std::size_t e, const Path& path) {
    const model::Field& f = *en.field;
    auto& s = const_cast<model::System&>(sys);  // the accessors serve reading and writing
    const Range& r = en.range;
    switch (f.kind) {
      case model::Kind::number: {
        const double x = *f.at(s, e);
        if (f.angle) {
          // A finite-only angle: the same test as on its degrees, without converting.
          if (en.bounded) {
            num(path, to_degrees(x), r);
          } else if (!std::isfinite(x * (180.0 / std::numbers::pi))) [[unlikely]] {
            fail_num(path, to_degrees(x), r);
          }
        } else if (f.infinite_means_none) {
          rule(x == model::kInf || r.contains(x), path,
               [&] { return "expected " + r.describe() + ", found " + fmt(x); });
        } else {
          num(path, x, r);
        }
        break;
      }
      case model::Kind::vector: {
        const double* x = f.at(s, e);
        for (int c = 0; c < 3; ++c)
          num(path.at(c), x[c], r);
        break;
      }
      case model::Kind::sign: {
        const int x = *f.sign_at(s, e);
        rule(x == 1 || x == -1, path,
             [&] { return "expected -1 or 1, found " + std::to_string(x); });
        break;
      }
      case model::Kind::attitude: {
        const model::Mat3& R = sys.payload.orientation;
        rule(R.allFinite() && (R.transpose() * R - model::Mat3::Identity()).norm() < 1e-9, path,
             [] { return std::string("expected a rotation matrix"); });
        break;
      }
      case model::Kind::choice:
      case model::Kind::index:
        break;  // structural: checked by validate_fields itself
    }
    if (en.lower != nullptr && !v) {
      const model::Field* lower = en.lower;
      const double lo = *lower->at(s, e);
      const double hi = *f.at(s, e);
      rule(!(lo > hi), path_of(*lower, e), [&] {
        return "expected " + std::string(leaf(lower->name)) + " <= " + std::string(leaf(f.name)) +
               ", found " + fmt(lo) + " > " + fmt(hi);
      });
    }
  }
};

// The schema's fields grouped as validate_fields visits them (table order within a group).
struct Groups {
  std::vector<Entry> head;         // system fields before the quadrotors
  std::vector<Entry> quad_body;    // quadrotor fields without a winch
  std::vector<Entry> quad_winch;   // winch.* (VACTS only)
  std::vector<Entry> payload;      // payload.* and payload.attachments
  std::vector<Entry> cable_body;   // cable fields without a winch
  std::vector<Entry> cable_winch;  // mount.* (VACTS only)
  std::vector<Entry> required;     // required.*
};

const Groups& groups() {
  static const Groups g = [] {
    Groups out;
    for (const model::Field& f : model::kFields) {
      if (f.kind == model::Kind::choice || f.kind == model::Kind::index) continue;
      const Range r = Range::of(f.range);
      const Entry en{&f, r, std::isfinite(r.lo) || std::isfinite(r.hi),
                     f.not_below.empty() ? nullptr : model::find_field(f.element, f.not_below)};
      switch (f.element) {
        case model::Element::quadrotor:
          (f.needs_winch ? out.quad_winch : out.quad_body).push_back(en);
          break;
        case model::Element::cable:
          (f.needs_winch ? out.cable_winch : out.cable_body).push_back(en);
          break;
        case model::Element::attachment:
          out.payload.push_back(en);
          break;
        case model::Element::system:
          if (f.name.starts_with("payload.")) {
            out.payload.push_back(en);
          } else if (f.name.starts_with("required.")) {
            out.required.push_back(en);
          } else {
            out.head.push_back(en);
          }
          break;
      }
    }
    return out;
  }();
  return g;
}

nlohmann::json vec_json(const model::Vec3& x) {
  return nlohmann::json::array({x[0], x[1], x[2]});
}
nlohmann::json deg_json(const model::Vec3& x) {
  return nlohmann::json::array({to_degrees(x[0]), to_degrees(x[1]), to_degrees(x[2])});
}

// The number, vector, sign and choice fields of `element` named `prefix` + KEY of element `e`, as a
// JSON map KEY -> value in file units (model/schema.hpp: one list of fields for loader and echo).
nlohmann::json fields_json(const model::System& sys, model::Element element,
                           std::string_view prefix, std::size_t e) {
  nlohmann::json out = nlohmann::json::object();
  for (const model::Field& f : model::kFields) {
    if (f.element != element || !f.name.starts_with(prefix)) continue;
    const std::string key(f.name.substr(prefix.size()));
    if (key.find('.') != std::string::npos) continue;
    switch (f.kind) {
      case model::Kind::number:
        out[key] = model::file_value(f, sys, e, 0);
        break;
      case model::Kind::vector:
        out[key] =
            nlohmann::json::array({model::file_value(f, sys, e, 0), model::file_value(f, sys, e, 1),
                                   model::file_value(f, sys, e, 2)});
        break;
      case model::Kind::sign:
        out[key] = *f.sign_at(const_cast<model::System&>(sys), e);
        break;
      case model::Kind::choice:
        if (f.name == "winch.exit")
          out[key] =
              sys.quadrotors[e].winch.exit == model::ExitModel::tangent ? "tangent" : "fixed";
        break;
      case model::Kind::attitude:
      case model::Kind::index:
        break;
    }
  }
  return out;
}

nlohmann::json quadrotor_json(const model::System& sys, std::size_t j) {
  return fields_json(sys, model::Element::quadrotor, "quadrotor.", j);
}

nlohmann::json winch_json(const model::System& sys, std::size_t j) {
  return fields_json(sys, model::Element::quadrotor, "winch.", j);
}

nlohmann::json mount_json(const model::WinchMount& m) {
  model::System tmp;  // the schema's accessors reach a cable of a System
  tmp.cables.resize(1);
  tmp.cables[0].mount = m;
  return fields_json(tmp, model::Element::cable, "mount.", 0);
}

}  // namespace

namespace detail {

double to_degrees(double rad) {
  return model::to_degrees(rad);
}

double to_radians(double deg) {
  return model::to_radians(deg);
}

model::Vec3 attitude_angles(const model::Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  if (std::abs(R(2, 0)) > 1.0 - 1e-12) {
    // Gimbal lock: only yaw - roll (or yaw + roll) is defined; put it all in yaw.
    return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
  }
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

model::Mat3 attitude_matrix(const model::Vec3& rpy) {
  return model::rot_z(rpy[2]) * model::rot_y(rpy[1]) * model::rot_x(rpy[0]);
}

std::string format_number(double x) {
  return io::shortest_text(x);
}

}  // namespace detail

std::optional<Violation> detail::validate_fields(const model::System& sys) {
  // Ranges and the rules lower <= upper come from the schema (model/schema.hpp); the structural
  // rules (counts, indices, cables per quadrotor, the point payload's attachment) are here.
  const Groups& g = groups();
  Checker c;
  for (const Entry& f : g.head)
    c.field(f, sys, 0, path_of(*f.field, 0));
  const int n = sys.n();
  const int m = sys.m();
  c.rule(m >= 1 && m <= kMaxCables, Path{"cables"}, [&] {
    return "expected 1 to " + std::to_string(kMaxCables) + " cables, found " + std::to_string(m);
  });
  c.rule(n >= 1, Path{"quadrotors"}, [] { return std::string("expected at least one quadrotor"); });
  for (int j = 0; j < n && !c.v; ++j) {
    const auto e = static_cast<std::size_t>(j);
    for (const Entry& f : g.quad_body)
      c.field(f, sys, e, path_of(*f.field, e));
    const int sj = model::cables_on(sys, j);
    c.rule(sj == 1 || sj == 2, Path{"quadrotors", j},
           [&] { return "expected 1 or 2 cables on each quadrotor, found " + std::to_string(sj); });
    if (sys.has_winch)
      for (const Entry& f : g.quad_winch)
        c.field(f, sys, e, path_of(*f.field, e));
  }
  const model::PayloadParams& pl = sys.payload;
  const std::size_t na = pl.attachments.size();
  for (const Entry& f : g.payload) {
    if (f.field->element != model::Element::attachment) {
      c.field(f, sys, 0, path_of(*f.field, 0));
      continue;
    }
    c.rule(na >= 1 && na <= static_cast<std::size_t>(kMaxCables), Path{f.field->name}, [&] {
      return "expected 1 to " + std::to_string(kMaxCables) + " attachments, found " +
             std::to_string(na);
    });
    if (pl.type == model::PayloadType::point) {
      c.rule(na == 1 && pl.attachments[0].isZero(0.0), Path{f.field->name},
             [] { return std::string("a point payload has one attachment, at its origin"); });
    }
    for (std::size_t k = 0; k < na; ++k)
      c.field(f, sys, k, path_of(*f.field, k));
  }
  for (int i = 0; i < m && !c.v; ++i) {
    const model::Cable& cb = sys.cables[static_cast<std::size_t>(i)];
    const auto e = static_cast<std::size_t>(i);
    c.rule(cb.quadrotor >= 0 && cb.quadrotor < n, Path{"cables", i, "quadrotor"}, [&] {
      return "expected an index in [0, " + std::to_string(n - 1) + "], found " +
             std::to_string(cb.quadrotor);
    });
    c.rule(cb.attachment >= 0 && static_cast<std::size_t>(cb.attachment) < na,
           Path{"cables", i, "attachment"}, [&] {
             return "expected an index in [0, " + std::to_string(static_cast<long>(na) - 1) +
                    "], found " + std::to_string(cb.attachment);
           });
    for (const Entry& f : g.cable_body)
      c.field(f, sys, e, path_of(*f.field, e));
    if (sys.has_winch)
      for (const Entry& f : g.cable_winch)
        c.field(f, sys, e, path_of(*f.field, e));
  }
  for (const Entry& f : g.required)
    c.field(f, sys, 0, path_of(*f.field, 0));
  return c.v;
}

std::optional<Violation> validate_system_open(const model::System& sys) {
  return detail::validate_fields(sys);
}

std::optional<Violation> validate_system(const model::System& sys) {
  if (auto v = detail::validate_fields(sys)) return v;
  // Geometry that closes (docs/model.md §10b), once the indices it follows are known valid.
  if (const auto g = first_open_pair(sys))
    return Violation{"cables[" + std::to_string(g->b) + "]", g->message()};
  return std::nullopt;
}

namespace {

/// The cross-field rule of validate_system a swept path takes part in (0: none). The leaf is the
/// last field name of the path, without an index ("cables[*].tension_min" -> tension_min).
int cross_field_group(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  std::string leaf = path.substr(dot == std::string::npos ? 0 : dot + 1);
  leaf = leaf.substr(0, leaf.find('['));
  if (leaf == "thrust_min" || leaf == "thrust_max") return 1;
  if (leaf == "tension_min" || leaf == "tension_max") return 2;
  if (leaf == "quadrotor" || leaf == "attachment" || leaf == "attachments") return 3;
  // The closure of two cables on one quadrotor (docs/model.md §10b): their directions and
  // lengths, and what places their exit points (winch mounts, the drum).
  if (leaf == "azimuth" || leaf == "inclination" || leaf == "length" || leaf == "offset" ||
      leaf == "rot_z" || leaf == "rot_y" || leaf == "rot_x" || leaf == "axial_offset" ||
      leaf == "drum_radius")
    return 4;
  return 0;
}

// Whether some quadrotor carries two cables whose geometry is given (not derived from a
// position): only those can stop closing when an axis changes a direction, length or mount.
bool has_given_pair(const model::System& sys) {
  for (int j = 0; j < sys.n(); ++j)
    if (!sys.quadrotors[static_cast<std::size_t>(j)].placed && model::cables_on(sys, j) == 2)
      return true;
  return false;
}

}  // namespace

bool rows_need_validation(const Study& study) {
  int axes_in_group[5] = {0, 0, 0, 0, 0};
  for (const Axis& a : study.sweep.axes)
    ++axes_in_group[cross_field_group(a.target.path)];
  // Topology: the loader probes a scalar axis at its extremes only, and an interior cable index can
  // still give a quadrotor three cables, so any topology axis validates every row. Closure: the
  // loader does not probe it per axis (two axes may close a pair together), so every row is
  // checked when an axis moves the geometry of a given pair.
  return axes_in_group[1] > 1 || axes_in_group[2] > 1 || axes_in_group[3] > 0 ||
         (axes_in_group[4] > 0 && has_given_pair(study.system));
}

nlohmann::json system_json(const model::System& sys) {
  nlohmann::json out;
  out["gravity"] = sys.gravity;
  // The base sections are those of quadrotor 0; every quadrotor then lists its complete values,
  // so the JSON is a loadable study that resolves to the same System.
  if (!sys.quadrotors.empty()) {
    out["quadrotor"] = quadrotor_json(sys, 0);
    if (sys.has_winch) {
      out["winch"] = winch_json(sys, 0);
      // The base mount shown is cable 0's (the common one when the study sets only winch.mount);
      // every cable lists its own resolved mount below, so the JSON still resolves to this System.
      out["winch"]["mount"] =
          mount_json(sys.cables.empty() ? model::WinchMount{} : sys.cables[0].mount);
    } else {
      out["winch"] = nullptr;
      out["attach"] = vec_json(sys.quadrotors[0].attach);
    }
  }
  nlohmann::json quads = nlohmann::json::array();
  for (std::size_t j = 0; j < sys.quadrotors.size(); ++j) {
    const model::QuadrotorSlot& s = sys.quadrotors[j];
    nlohmann::json q = {{"yaw", to_degrees(s.yaw)}, {"quadrotor", quadrotor_json(sys, j)}};
    if (sys.has_winch) {
      q["winch"] = winch_json(sys, j);
    } else {
      q["attach"] = vec_json(s.attach);
    }
    if (s.placed) q["position"] = vec_json(s.position);
    quads.push_back(std::move(q));
  }
  out["quadrotors"] = std::move(quads);
  const model::PayloadParams& pl = sys.payload;
  nlohmann::json payload = {{"type", pl.type == model::PayloadType::point ? "point" : "rigid"},
                            {"mass", pl.mass},
                            {"position", vec_json(pl.position)}};
  if (pl.type == model::PayloadType::rigid) {
    payload["com"] = vec_json(pl.com);
    payload["inertia"] = vec_json(pl.inertia);
    nlohmann::json att = nlohmann::json::array();
    for (const model::Vec3& a : pl.attachments)
      att.push_back(vec_json(a));
    payload["attachments"] = std::move(att);
    payload["attitude"] = deg_json(detail::attitude_angles(pl.orientation));
  }
  out["payload"] = std::move(payload);
  nlohmann::json cables = nlohmann::json::array();
  for (const model::Cable& cb : sys.cables) {
    nlohmann::json c = {{"quadrotor", cb.quadrotor}, {"attachment", cb.attachment}};
    // A placed quadrotor's cables are derived from its position (docs/model.md §10b): giving them
    // again would be refused, and loading the JSON derives the same values.
    const bool placed = cb.quadrotor >= 0 && cb.quadrotor < sys.n() &&
                        sys.quadrotors[static_cast<std::size_t>(cb.quadrotor)].placed;
    if (!placed) {
      c["azimuth"] = to_degrees(cb.azimuth);
      c["inclination"] = to_degrees(cb.inclination);
      c["length"] = cb.length;
    }
    c["tension_min"] = cb.tension_min;
    if (std::isfinite(cb.tension_max)) c["tension_max"] = cb.tension_max;
    if (sys.has_winch) c["mount"] = mount_json(cb.mount);
    cables.push_back(std::move(c));
  }
  out["cables"] = std::move(cables);
  const model::Required& rq = sys.required;
  out["required"] = {
      {"force", vec_json(rq.external_force)},
      {"moment", vec_json(rq.external_moment)},
      {"disturbance",
       {{"force", vec_json(rq.disturbance_force)}, {"moment", vec_json(rq.disturbance_moment)}}},
      {"moment_scale", rq.moment_scale}};
  return out;
}

}  // namespace vacts::study
