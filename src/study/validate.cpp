// Range and cross-field rules of a resolved System, and its JSON form (study.hpp).
#include "vacts/model/validate.hpp"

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

nlohmann::json vec_json(const model::Vec3& x) {
  return nlohmann::json::array({x[0], x[1], x[2]});
}
nlohmann::json deg_json(const model::Vec3& x) {
  return nlohmann::json::array({to_degrees(x[0]), to_degrees(x[1]), to_degrees(x[2])});
}

// Whether field `f` of element `e` appears in the echo: a field the System does not have (a winch
// field without winches, a rigid-body field of a point payload), a cable's direction and length
// derived from its placed quadrotor (giving them again would be refused; loading the JSON derives
// the same values, docs/model.md §10b), and an infinite tension_max ("no limit": absent) are left
// out.
bool echoed(const model::Field& f, const model::System& sys, std::size_t e) {
  if (f.needs_winch && !sys.has_winch) return false;
  if (f.rigid_only && sys.payload.type != model::PayloadType::rigid) return false;
  if (f.derived_when_placed && f.element == model::Element::cable) {
    const int q = sys.cables[e].quadrotor;
    if (q >= 0 && q < sys.n() && sys.quadrotors[static_cast<std::size_t>(q)].placed) return false;
  }
  if (f.infinite_means_none && !std::isfinite(*f.at(const_cast<model::System&>(sys), e)))
    return false;
  return true;
}

// One value of field `f` of element `e` in file units (degrees for angles).
nlohmann::json value_json(const model::Field& f, const model::System& sys, std::size_t e) {
  auto& s = const_cast<model::System&>(sys);  // the accessors serve reading and writing
  switch (f.kind) {
    case model::Kind::number:
      return model::file_value(f, sys, e, 0);
    case model::Kind::vector:
      return nlohmann::json::array({model::file_value(f, sys, e, 0),
                                    model::file_value(f, sys, e, 1),
                                    model::file_value(f, sys, e, 2)});
    case model::Kind::sign:
      return *f.sign_at(s, e);
    case model::Kind::attitude:
      return deg_json(detail::attitude_angles(sys.payload.orientation));
    case model::Kind::choice:
      if (f.name == "winch.exit")
        return sys.quadrotors[e].winch.exit == model::ExitModel::tangent ? "tangent" : "fixed";
      return sys.payload.type == model::PayloadType::point ? "point" : "rigid";
    case model::Kind::index: {
      const model::Cable& cb = sys.cables[e];
      return f.name == "quadrotor" ? cb.quadrotor : cb.attachment;
    }
  }
  return nullptr;
}

// The fields of `element` named `prefix` + KEY of element `e`, as a JSON map KEY -> value in file
// units, a dotted KEY nested ("disturbance.force" -> {"disturbance": {"force": ...}}); payload
// attachments (Element::attachment under "payload.") as a list (model/schema.hpp: one list of
// fields for loader and echo).
nlohmann::json fields_json(const model::System& sys, model::Element element,
                           std::string_view prefix, std::size_t e) {
  nlohmann::json out = nlohmann::json::object();
  for (const model::Field& f : model::kFields) {
    const bool list = element == model::Element::system && f.element == model::Element::attachment;
    if ((f.element != element && !list) || !f.name.starts_with(prefix)) continue;
    if (!echoed(f, sys, e)) continue;
    const std::string key(f.name.substr(prefix.size()));
    nlohmann::json value;
    if (list) {
      value = nlohmann::json::array();
      for (std::size_t k = 0; k < sys.payload.attachments.size(); ++k)
        value.push_back(value_json(f, sys, k));
    } else {
      value = value_json(f, sys, e);
    }
    std::string pointer = "/" + key;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    out[nlohmann::json::json_pointer(pointer)] = std::move(value);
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
  tmp.has_winch = true;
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
  return model::validate_open(sys);
}

std::optional<Violation> validate_system_open(const model::System& sys) {
  return model::validate_open(sys);
}

std::optional<Violation> validate_system(const model::System& sys) {
  return model::validate(sys);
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
  for (int j = 0; j < sys.n(); ++j) {
    if (!sys.quadrotors[static_cast<std::size_t>(j)].placed && model::cables_on(sys, j) == 2)
      return true;
  }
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
  out["payload"] = fields_json(sys, model::Element::system, "payload.", 0);
  nlohmann::json cables = nlohmann::json::array();
  for (std::size_t i = 0; i < sys.cables.size(); ++i)
    cables.push_back(fields_json(sys, model::Element::cable, "", i));
  out["cables"] = std::move(cables);
  out["required"] = fields_json(sys, model::Element::system, "required.", 0);
  return out;
}

}  // namespace vacts::study
