#pragma once
// The System schema (docs/model.md §8, docs/study-format.md "Fields"): one descriptor per field of
// a System that a study file sets. The study loader, the path compiler (sweep axes, design
// variables, operating sets), validate_system, the JSON echo of the resolved study and the
// field list of docs/study-format.md are all driven by this table, so that a field's range, unit
// and reach are stated once, here. Plain data: no file-format library (docs/architecture.md).

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>

#include "vacts/model/system.hpp"

namespace vacts::model {

/// Accepted values of a field, in file units (degrees for angles). Every bound also requires a
/// finite value, so a NaN is never accepted.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  ///< lo itself excluded
  bool hi_open = false;  ///< hi itself excluded

  [[nodiscard]] static constexpr Bounds finite() { return {}; }
  [[nodiscard]] static constexpr Bounds positive() {
    return {0.0, std::numeric_limits<double>::infinity(), true, false};
  }
  [[nodiscard]] static constexpr Bounds non_negative() {
    return {0.0, std::numeric_limits<double>::infinity(), false, false};
  }
  [[nodiscard]] static constexpr Bounds closed(double a, double b) { return {a, b, false, false}; }

  /// True when x is finite and inside the bounds (false for NaN). Inline: model::validate calls it
  /// ~100 times per sweep row.
  [[nodiscard]] bool contains(double x) const {
    if (!std::isfinite(x)) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
  }
  /// Whether a bound besides finiteness is set.
  [[nodiscard]] bool bounded() const { return std::isfinite(lo) || std::isfinite(hi); }
  /// "a finite number > 0", "a number in [0, 180]", ...: the range in messages (file units).
  [[nodiscard]] std::string describe() const;
};

/// Shortest decimal text that reads back to the same double (std::to_chars' shortest form;
/// "nan" for NaN, "inf" / "-inf"): the numbers of validation messages.
std::string number_text(double x);

/// What one value of a field belongs to, and so how a resolved path names it.
enum class Element {
  system,      ///< one value per System: `gravity`, `payload.mass`, `required.force`
  quadrotor,   ///< one per quadrotor slot: `quadrotors[j].<name>`
  cable,       ///< one per cable: `cables[i].<name>`
  attachment,  ///< one per payload attachment: `payload.attachments[k]`
};

/// Where a study may set the field (the reach of a base path, docs/model.md §8).
enum class Scope {
  system,     ///< once, at its own key
  quadrotor,  ///< per quadrotor (`quadrotors[j].<name>`), over the base key when `base` is set
  cable,      ///< per cable (`cables[i].<name>`), over `quadrotors[j].<base>` over the base key
};

enum class Kind {
  number,    ///< one double
  vector,    ///< a 3-vector (a path may name one component, [c])
  sign,      ///< an int, -1 or +1 (winch.side)
  attitude,  ///< roll, pitch, yaw (deg in files) of the payload's R_p: a 3-vector stored as R_p
  choice,    ///< a word (winch.exit, payload.type): not numeric, not a path
  index,     ///< a structural index (cable.quadrotor): not a design number, not a path
};

/// One field of a System.
struct Field {
  std::string_view name;  ///< dotted, relative to its element ("winch.drum_radius", "azimuth")
  Element element;
  Kind kind;
  Scope scope;
  /// The key of the base section that also sets it ("winch.mount.rot_z" for cable mount.rot_z;
  /// the name itself for quadrotor.* and winch.*), or "" when there is no base key.
  std::string_view base;
  std::string_view unit;       ///< SI unit inside the System ("rad" for angles; "1": none)
  std::string_view file_unit;  ///< unit in study files ("deg" for angles)
  bool angle;                  ///< degrees in files, radians in the System
  Bounds range;                ///< accepted values, file units
  /// Value when absent (file units); `required` fields have none in their base section.
  double fallback;
  bool required;             ///< the base section (or the element) must give it
  bool needs_winch;          ///< exists only with a winch (VACTS)
  bool rigid_only;           ///< exists only for payload.type: rigid
  bool infinite_means_none;  ///< +inf is accepted and means "no limit" (tension_max)
  /// Derived from quadrotors[j].position when that quadrotor is placed (docs/model.md §10b).
  bool derived_when_placed;
  /// The field of the same element that must not exceed this one ("" when none): a cross-field
  /// rule lower <= this, checked by validate_system.
  std::string_view not_below;
  std::string_view words;  ///< choice: the accepted words, "tangent or fixed"
  std::string_view doc;    ///< one line for docs/study-format.md (symbol, frame, meaning)
  /// Number / vector: the value's first double (SI) in element `e` of `sys` (a 3-vector's three
  /// doubles are contiguous). Null for the other kinds.
  double* (*at)(System& sys, std::size_t e);
  /// Sign: the int of element `e`. Null for the other kinds.
  int* (*sign_at)(System& sys, std::size_t e);

  /// Numbers per value: 3 for a vector or an attitude, else 1.
  [[nodiscard]] constexpr int width() const {
    return kind == Kind::vector || kind == Kind::attitude ? 3 : 1;
  }
  /// Whether a path may name it (sweep axes, design variables).
  [[nodiscard]] constexpr bool numeric() const {
    return kind != Kind::choice && kind != Kind::index;
  }
};

namespace schema_detail {
inline constexpr double kNoFallback = 0.0;
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr Field make(std::string_view name, Element el, Kind kind, Scope scope,
                     std::string_view base, std::string_view unit, Bounds range, double fallback,
                     bool required, std::string_view doc, double* (*at)(System&, std::size_t)) {
  const bool angle = unit == "rad";
  const bool winch = name.starts_with("winch.") || name.starts_with("mount.");
  const std::string_view file_unit = angle ? std::string_view("deg") : unit;
  return Field{name,     el,    kind,  scope, base,  unit, file_unit, angle, range, fallback,
               required, winch, false, false, false, "",   "",        doc,   at,    nullptr};
}
constexpr Field with_rigid(Field f) {
  f.rigid_only = true;
  return f;
}
constexpr Field with_placed(Field f) {
  f.derived_when_placed = true;
  return f;
}
constexpr Field with_not_below(Field f, std::string_view lower) {
  f.not_below = lower;
  return f;
}
constexpr Field with_inf(Field f) {
  f.infinite_means_none = true;
  return f;
}
constexpr Field choice_field(std::string_view name, Element el, std::string_view w,
                             std::string_view doc) {
  Field f =
      make(name, el, Kind::choice, el == Element::quadrotor ? Scope::quadrotor : Scope::system,
           el == Element::quadrotor ? name : "", "1", Bounds::finite(), 0.0, false, doc, nullptr);
  f.words = w;
  return f;
}
constexpr Field index_field(std::string_view name, std::string_view doc) {
  return make(name, Element::cable, Kind::index, Scope::cable, "", "1", Bounds::non_negative(), 0.0,
              false, doc, nullptr);
}
}  // namespace schema_detail

// NOLINTBEGIN(readability-function-cognitive-complexity): a table, one entry per field
// Accessors: captureless lambdas, so the table is constexpr and a tool can list it. The lambda is
// parenthesised like any expression macro (bugprone-macro-parentheses: its `double*` otherwise
// reads as a multiplication); a parenthesised lambda is the same closure.
#define VACTS_FIELD_AT(...) \
  ([](System& s, [[maybe_unused]] std::size_t e) -> double* { return (__VA_ARGS__); })
/// Every field of a System, in the order the loader reads and validate_system checks them within
/// an element (the first failing rule is the one reported).
inline constexpr auto kFields = [] {
  using namespace schema_detail;
  using B = Bounds;
  using E = Element;
  using K = Kind;
  using S = Scope;
  return std::array{
      // ---- system
      make("gravity", E::system, K::number, S::system, "", "m/s^2", B::positive(), 9.81, false,
           "g0: gravity is -g0 e3 in F_0", VACTS_FIELD_AT(&s.gravity)),
      // ---- quadrotor slots: the body
      make("yaw", E::quadrotor, K::number, S::quadrotor, "", "rad", B::finite(), 0.0, false,
           "psi_j: yaw of quadrotor j about z_0", VACTS_FIELD_AT(&s.quadrotors[e].yaw)),
      make("quadrotor.mass", E::quadrotor, K::number, S::quadrotor, "quadrotor.mass", "kg",
           B::positive(), kNoFallback, true, "m_q: body mass without winches",
           VACTS_FIELD_AT(&s.quadrotors[e].body.mass)),
      make("quadrotor.com", E::quadrotor, K::vector, S::quadrotor, "quadrotor.com", "m",
           B::finite(), 0.0, false, "x_Q: COM of the body in F_j",
           VACTS_FIELD_AT(s.quadrotors[e].body.com.data())),
      make("quadrotor.arm_length", E::quadrotor, K::number, S::quadrotor, "quadrotor.arm_length",
           "m", B::positive(), kNoFallback, true, "r: propeller distance from J",
           VACTS_FIELD_AT(&s.quadrotors[e].body.arm_length)),
      make("quadrotor.k_f", E::quadrotor, K::number, S::quadrotor, "quadrotor.k_f", "N s^2/rad^2",
           B::positive(), kNoFallback, true, "thrust coefficient",
           VACTS_FIELD_AT(&s.quadrotors[e].body.k_f)),
      make("quadrotor.k_m", E::quadrotor, K::number, S::quadrotor, "quadrotor.k_m", "N m s^2/rad^2",
           B::non_negative(), kNoFallback, true, "drag-moment coefficient",
           VACTS_FIELD_AT(&s.quadrotors[e].body.k_m)),
      make("quadrotor.thrust_min", E::quadrotor, K::number, S::quadrotor, "quadrotor.thrust_min",
           "N", B::non_negative(), 0.0, false, "f_min: per-propeller lower bound",
           VACTS_FIELD_AT(&s.quadrotors[e].body.thrust_min)),
      with_not_below(make("quadrotor.thrust_max", E::quadrotor, K::number, S::quadrotor,
                          "quadrotor.thrust_max", "N", B::positive(), kNoFallback, true,
                          "f_max: per-propeller upper bound, >= thrust_min",
                          VACTS_FIELD_AT(&s.quadrotors[e].body.thrust_max)),
                     "quadrotor.thrust_min"),
      make("quadrotor.inertia", E::quadrotor, K::vector, S::quadrotor, "quadrotor.inertia",
           "kg m^2", B::non_negative(), 0.0, false, "principal inertia about the COM, in F_j",
           VACTS_FIELD_AT(s.quadrotors[e].body.inertia.data())),
      make("attach", E::quadrotor, K::vector, S::quadrotor, "attach", "m", B::finite(), 0.0, false,
           "ACTS: cable attachment x_I in F_j (ignored with a winch)",
           VACTS_FIELD_AT(s.quadrotors[e].attach.data())),
      make("position", E::quadrotor, K::vector, S::quadrotor, "", "m", B::finite(), 0.0, false,
           "x_J - x_p in F_0 at level attitude: places quadrotor j (docs/model.md §10b)",
           VACTS_FIELD_AT(s.quadrotors[e].position.data())),
      // ---- quadrotor slots: the winch (VACTS)
      make("winch.mass", E::quadrotor, K::number, S::quadrotor, "winch.mass", "kg",
           B::non_negative(), kNoFallback, true, "m_w: one winch",
           VACTS_FIELD_AT(&s.quadrotors[e].winch.mass)),
      make("winch.drum_radius", E::quadrotor, K::number, S::quadrotor, "winch.drum_radius", "m",
           B::positive(), kNoFallback, true, "r_d: drum radius",
           VACTS_FIELD_AT(&s.quadrotors[e].winch.drum_radius)),
      make("winch.com", E::quadrotor, K::vector, S::quadrotor, "winch.com", "m", B::finite(), 0.0,
           false, "x_A: COM of the winch in F_w", VACTS_FIELD_AT(s.quadrotors[e].winch.com.data())),
      make("winch.torque_max", E::quadrotor, K::number, S::quadrotor, "winch.torque_max", "N m",
           B::positive(), kNoFallback, true, "tau_max: stall torque",
           VACTS_FIELD_AT(&s.quadrotors[e].winch.torque_max)),
      make("winch.axial_offset", E::quadrotor, K::number, S::quadrotor, "winch.axial_offset", "m",
           B::finite(), 0.0, false, "a: coincident point along x_w (tangent exit)",
           VACTS_FIELD_AT(&s.quadrotors[e].winch.axial_offset)),
      choice_field("winch.exit", E::quadrotor, "tangent or fixed",
                   "exit model: tangent to the drum, or a fixed guide hole at winch.point"),
      Field{"winch.side",
            E::quadrotor,
            K::sign,
            S::quadrotor,
            "winch.side",
            "1",
            "1",
            false,
            B::closed(-1, 1),
            1.0,
            false,
            true,
            false,
            false,
            false,
            "",
            "",
            "which side of the drum the cable leaves (tangent exit): -1 or 1",
            nullptr,
            [](System& s, std::size_t e) -> int* { return &s.quadrotors[e].winch.side; }},
      make("winch.point", E::quadrotor, K::vector, S::quadrotor, "winch.point", "m", B::finite(),
           0.0, false, "x_I in F_j of the fixed exit (guide hole)",
           VACTS_FIELD_AT(s.quadrotors[e].winch.point.data())),
      make("winch.drum_inertia", E::quadrotor, K::number, S::quadrotor, "winch.drum_inertia",
           "kg m^2", B::non_negative(), 0.0, false, "I_xx of the drum about x_w (dynamics only)",
           VACTS_FIELD_AT(&s.quadrotors[e].winch.drum_inertia)),
      make("winch.speed_max", E::quadrotor, K::number, S::quadrotor, "winch.speed_max", "rad/s",
           B::non_negative(), 0.0, false, "no-load drum speed (dynamics only); 0 = unlimited",
           VACTS_FIELD_AT(&s.quadrotors[e].winch.speed_max)),
      // ---- payload
      choice_field("payload.type", E::system, "point or rigid", "point mass or rigid body"),
      make("payload.mass", E::system, K::number, S::system, "", "kg", B::positive(), kNoFallback,
           true, "m_p", VACTS_FIELD_AT(&s.payload.mass)),
      make("payload.position", E::system, K::vector, S::system, "", "m", B::finite(), 0.0, false,
           "x_p in F_0", VACTS_FIELD_AT(s.payload.position.data())),
      with_rigid(make("payload.com", E::system, K::vector, S::system, "", "m", B::finite(), 0.0,
                      false, "x_C in F_p", VACTS_FIELD_AT(s.payload.com.data()))),
      with_rigid(make("payload.inertia", E::system, K::vector, S::system, "", "kg m^2",
                      B::non_negative(), 0.0, false, "principal inertia about C in F_p",
                      VACTS_FIELD_AT(s.payload.inertia.data()))),
      with_rigid(make("payload.attachments", E::attachment, K::vector, S::system, "", "m",
                      B::finite(), 0.0, true, "x_B,k in F_p: 1 to 24 attachment points",
                      VACTS_FIELD_AT(s.payload.attachments[e].data()))),
      with_rigid(make("payload.attitude", E::system, K::attitude, S::system, "", "rad", B::finite(),
                      0.0, false, "[roll, pitch, yaw]: R_p = RotZ(yaw) RotY(pitch) RotX(roll)",
                      nullptr)),
      // ---- cables
      index_field("quadrotor", "index j of the quadrotor the cable ends on"),
      index_field("attachment", "index k into payload.attachments (default 0)"),
      with_placed(make("azimuth", E::cable, K::number, S::cable, "", "rad", B::finite(),
                       kNoFallback, true, "phi_i in F_p", VACTS_FIELD_AT(&s.cables[e].azimuth))),
      with_placed(make("inclination", E::cable, K::number, S::cable, "", "rad",
                       B::closed(0.0, 180.0), kNoFallback, true, "theta_i from z_p",
                       VACTS_FIELD_AT(&s.cables[e].inclination))),
      with_placed(make("length", E::cable, K::number, S::cable, "", "m", B::positive(), 1.0, false,
                       "l_i", VACTS_FIELD_AT(&s.cables[e].length))),
      make("tension_min", E::cable, K::number, S::cable, "", "N", B::non_negative(), 0.0, false,
           "lower tension bound", VACTS_FIELD_AT(&s.cables[e].tension_min)),
      with_not_below(
          with_inf(make("tension_max", E::cable, K::number, S::cable, "", "N", B::positive(),
                        kInfinity, false, "optional cap (absent: none), >= tension_min",
                        VACTS_FIELD_AT(&s.cables[e].tension_max))),
          "tension_min"),
      make("mount.offset", E::cable, K::vector, S::cable, "winch.mount.offset", "m", B::finite(),
           0.0, false, "x_w: origin of F_w in F_j",
           VACTS_FIELD_AT(s.cables[e].mount.offset.data())),
      make("mount.rot_z", E::cable, K::number, S::cable, "winch.mount.rot_z", "rad", B::finite(),
           0.0, false, "R_w = RotZ(rot_z) RotY(rot_y) RotX(rot_x)",
           VACTS_FIELD_AT(&s.cables[e].mount.rot_z)),
      make("mount.rot_y", E::cable, K::number, S::cable, "winch.mount.rot_y", "rad", B::finite(),
           0.0, false, "see rot_z", VACTS_FIELD_AT(&s.cables[e].mount.rot_y)),
      make("mount.rot_x", E::cable, K::number, S::cable, "winch.mount.rot_x", "rad", B::finite(),
           0.0, false, "see rot_z", VACTS_FIELD_AT(&s.cables[e].mount.rot_x)),
      // ---- required wrench
      make("required.force", E::system, K::vector, S::system, "", "N", B::finite(), 0.0, false,
           "f_e on the payload, in F_0", VACTS_FIELD_AT(s.required.external_force.data())),
      make("required.moment", E::system, K::vector, S::system, "", "N m", B::finite(), 0.0, false,
           "m_e on the payload, in F_0", VACTS_FIELD_AT(s.required.external_moment.data())),
      make("required.disturbance.force", E::system, K::vector, S::system, "", "N",
           B::non_negative(), 0.0, false, "half-widths of the disturbance box",
           VACTS_FIELD_AT(s.required.disturbance_force.data())),
      make("required.disturbance.moment", E::system, K::vector, S::system, "", "N m",
           B::non_negative(), 0.0, false, "half-widths of the disturbance box",
           VACTS_FIELD_AT(s.required.disturbance_moment.data())),
      make("required.moment_scale", E::system, K::number, S::system, "", "m", B::positive(), 1.0,
           false, "L: moments are divided by L in W", VACTS_FIELD_AT(&s.required.moment_scale)),
  };
}();
#undef VACTS_FIELD_AT
// NOLINTEND(readability-function-cognitive-complexity)

/// The descriptor of `name` in `element`, or null.
constexpr const Field* find_field(Element element, std::string_view name) {
  for (const Field& f : kFields)
    if (f.element == element && f.name == name) return &f;
  return nullptr;
}

/// The descriptor of `name` in `element`; a name missing from the table does not compile when
/// called in a constant expression (static checks of the sources that use it).
/// Indexed, with no pointer compared to null: under -fsanitize=undefined GCC 12 instruments such
/// comparisons, and they are then not constant expressions.
consteval const Field& field(Element element, std::string_view name) {
  for (std::size_t i = 0; i < kFields.size(); ++i)
    if (kFields[i].element == element && kFields[i].name == name) return kFields[i];
  throw "no such field in model::kFields";
}

/// Radians to file units of an angle (degrees), snapped to 9 decimals when within 1e-12 relative
/// so that 50 deg read and written back prints as 50 (not 50.00000000000001).
double to_degrees(double rad);
/// Degrees (file units) to radians.
inline double to_radians(double deg) {
  return deg * (std::numbers::pi / 180.0);
}

/// Value of component `c` of field `f` (number, vector or sign) of element `e`, in file units.
inline double file_value(const Field& f, const System& sys, std::size_t e, int c) {
  // The accessors take a mutable System so that one pointer serves reading and writing.
  auto& s = const_cast<System&>(sys);
  if (f.kind == Kind::sign) return static_cast<double>(*f.sign_at(s, e));
  const double x = f.at(s, e)[c < 0 ? 0 : c];
  return f.angle ? to_degrees(x) : x;
}
/// Sets component `c` of field `f` (number, vector or sign) of element `e` from file units.
/// Inline: a sweep row's axes set their values through it.
inline void set_file_value(const Field& f, System& sys, std::size_t e, int c, double v) {
  if (f.kind == Kind::sign) {
    *f.sign_at(sys, e) = v < 0 ? -1 : 1;
    return;
  }
  f.at(sys, e)[c < 0 ? 0 : c] = f.angle ? to_radians(v) : v;
}

/// Number of elements of `element` in `sys` (1 for Element::system).
std::size_t element_count(const System& sys, Element element);

}  // namespace vacts::model
