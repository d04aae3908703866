// Numeric paths into a System (docs/model.md §8): `a.b.c`, `list[k].field`, `list[*].field`,
// `vector[k]`, with or without a leading `system.`. A compiled path is a setter/getter pair over
// fixed indices, so expanding a sweep row does no string work.
#include <cctype>

#include "vacts/study/detail.hpp"
#include "vacts/study/geometry.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/study.hpp"

namespace vacts::study {

namespace {

constexpr int kStar = -1;  // `[*]`: every element

struct Seg {
  std::string name;
  std::vector<int> idx;  // [k] or [*] suffixes, in order
};

template <class Obj>
using ObjAt = std::function<Obj&(model::System&, std::size_t)>;

using Targets = std::vector<std::size_t>;

std::function<std::string(double)> range_check(const Range& r) {
  return [r](double v) -> std::string {
    if (r.contains(v)) return "";
    return "expected " + r.describe() + ", found " + detail::format_number(v);
  };
}

struct Compiler {
  const Study& st;
  std::string path;  // without "system."
  const Location& where;
  std::vector<Seg> segs;

  [[noreturn]] void fail(const std::string& msg) const { throw Error(where, path, msg); }

  void parse() {
    std::string_view s = path;
    if (s.empty()) fail("empty path: expected a numeric field of system, e.g. winch.drum_radius");
    std::size_t i = 0;
    while (true) {
      Seg seg;
      const std::size_t start = i;
      while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_'))
        ++i;
      if (i == start) fail("bad path: expected a field name at character " + std::to_string(i + 1));
      seg.name = std::string(s.substr(start, i - start));
      while (i < s.size() && s[i] == '[') {
        ++i;
        if (i < s.size() && s[i] == '*') {
          seg.idx.push_back(kStar);
          ++i;
        } else {
          const std::size_t d0 = i;
          long long k = 0;
          while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) {
            k = k * 10 + (s[i] - '0');
            if (k > 1000000)
              fail("bad path: index too large at character " + std::to_string(d0 + 1));
            ++i;
          }
          if (i == d0)
            fail("bad path: expected an index (digits) or * at character " + std::to_string(i + 1));
          seg.idx.push_back(static_cast<int>(k));
        }
        if (i >= s.size() || s[i] != ']')
          fail("bad path: expected ']' at character " + std::to_string(i + 1));
        ++i;
      }
      segs.push_back(std::move(seg));
      if (i == s.size()) break;
      if (s[i] != '.') {
        fail("bad path: expected '.' or '[' at character " + std::to_string(i + 1) + ", found '" +
             std::string(1, s[i]) + "'");
      }
      ++i;
    }
  }

  // ---- leaf builders
  // -----------------------------------------------------------------------------

  template <class Obj>
  PathRef scalar(const Targets& t, ObjAt<Obj> at, double Obj::*m, const Range& r,
                 bool angle) const {
    if (t.empty()) no_targets();
    PathRef ref;
    ref.path = path;
    ref.width = 1;
    ref.angle = angle;
    ref.check = range_check(r);
    ref.set = [t, at, m, angle](model::System& sys, const double* v) {
      const double x = angle ? detail::to_radians(v[0]) : v[0];
      for (std::size_t i : t)
        at(sys, i).*m = x;
    };
    ref.get = [t, at, m, angle](const model::System& sys, double* v) {
      const double x = at(const_cast<model::System&>(sys), t.front()).*m;
      v[0] = angle ? detail::to_degrees(x) : x;
    };
    return ref;
  }

  // A 3-vector leaf: the whole vector (width 3) or one component `comp`.
  template <class Obj>
  PathRef vector(const Targets& t, ObjAt<Obj> at, model::Vec3 Obj::*m, int comp,
                 const Range& r) const {
    if (t.empty()) no_targets();
    PathRef ref;
    ref.path = path;
    ref.width = comp < 0 ? 3 : 1;
    ref.check = range_check(r);
    if (comp < 0) {
      ref.set = [t, at, m](model::System& sys, const double* v) {
        for (std::size_t i : t)
          at(sys, i).*m = model::Vec3(v[0], v[1], v[2]);
      };
      ref.get = [t, at, m](const model::System& sys, double* v) {
        const model::Vec3& x = at(const_cast<model::System&>(sys), t.front()).*m;
        v[0] = x[0];
        v[1] = x[1];
        v[2] = x[2];
      };
    } else {
      ref.set = [t, at, m, comp](model::System& sys, const double* v) {
        for (std::size_t i : t)
          (at(sys, i).*m)[comp] = v[0];
      };
      ref.get = [t, at, m, comp](const model::System& sys, double* v) {
        v[0] = (at(const_cast<model::System&>(sys), t.front()).*m)[comp];
      };
    }
    return ref;
  }

  [[noreturn]] void no_targets() const {
    fail(
        "every quadrotor or cable this path would reach sets the field itself, so it would "
        "change nothing; use the path of the element that sets it (e.g. cables[k].mount...)");
  }

  // The last segment of a scalar leaf: no index, nothing after it.
  void expect_scalar_end(std::size_t k) const {
    if (!segs[k].idx.empty())
      fail("'" + segs[k].name + "' is a number, not a list: remove the [...]");
    if (k + 1 != segs.size())
      fail("'" + segs[k].name + "' is a number and has no field '" + segs[k + 1].name + "'");
  }
  // The last segment of a vector leaf: returns the component, or -1 for the whole vector.
  int vector_component(std::size_t k) const {
    if (k + 1 != segs.size())
      fail("'" + segs[k].name + "' is a 3-vector and has no field '" + segs[k + 1].name + "'");
    const auto& idx = segs[k].idx;
    if (idx.empty()) return -1;
    if (idx.size() > 1) fail("'" + segs[k].name + "' is a 3-vector: expected at most one index");
    if (idx[0] == kStar) {
      fail("'" + segs[k].name +
           "[*]': a vector component must be 0, 1 or 2 (or give the whole "
           "vector: '" +
           segs[k].name + "')");
    }
    if (idx[0] > 2) {
      fail("index " + std::to_string(idx[0]) + " out of range: '" + segs[k].name +
           "' is a 3-vector with components 0..2");
    }
    return idx[0];
  }
  // One index of a list segment: its targets among `size` elements.
  Targets list_targets(std::size_t k, std::size_t size, const char* what) const {
    const auto& idx = segs[k].idx;
    if (idx.empty()) {
      fail("'" + segs[k].name + "' is a list: expected '" + segs[k].name + "[k]' or '" +
           segs[k].name + "[*]'");
    }
    Targets t;
    if (idx[0] == kStar) {
      for (std::size_t i = 0; i < size; ++i)
        t.push_back(i);
    } else {
      if (static_cast<std::size_t>(idx[0]) >= size) {
        fail("index " + std::to_string(idx[0]) + " out of range: there " +
             (size == 1 ? "is 1 " : "are " + std::to_string(size) + " ") + what + " (0.." +
             std::to_string(size - 1) + ")");
      }
      t.push_back(static_cast<std::size_t>(idx[0]));
    }
    return t;
  }
  void need_field_after(std::size_t k, const std::string& what) const {
    if (k + 1 >= segs.size())
      fail("'" + segs[k].name + "' is " + what + ": expected a field after it");
  }
  [[noreturn]] void unknown(std::size_t k, const std::string& section, const char* fields) const {
    fail("unknown field '" + segs[k].name + "' in " + section + "; expected one of: " + fields);
  }
  [[noreturn]] void non_numeric(std::size_t k, const char* why) const {
    fail("'" + segs[k].name + "' " + why + "; a path must name a numeric field");
  }
  void need_winch() const {
    if (!st.system.has_winch) fail("the system has no winch (an ACTS): winch fields do not exist");
  }

  // ---- sections
  // ----------------------------------------------------------------------------------

  // Fields of a quadrotor body at segs[k] for the slots `t`.
  PathRef quadrotor(std::size_t k,
                    const std::function<Targets(const std::string&)>& targets) const {
    const Seg& f = segs[k];
    const ObjAt<model::QuadrotorParams> at = [](model::System& s,
                                                std::size_t j) -> model::QuadrotorParams& {
      return s.quadrotors[j].body;
    };
    const auto sc = [&](double model::QuadrotorParams::*m, const Range& r) {
      expect_scalar_end(k);
      return scalar(targets("quadrotor." + f.name), at, m, r, false);
    };
    if (f.name == "mass") return sc(&model::QuadrotorParams::mass, Range::positive());
    if (f.name == "arm_length") return sc(&model::QuadrotorParams::arm_length, Range::positive());
    if (f.name == "k_f") return sc(&model::QuadrotorParams::k_f, Range::positive());
    if (f.name == "k_m") return sc(&model::QuadrotorParams::k_m, Range::non_negative());
    if (f.name == "thrust_min")
      return sc(&model::QuadrotorParams::thrust_min, Range::non_negative());
    if (f.name == "thrust_max") return sc(&model::QuadrotorParams::thrust_max, Range::positive());
    if (f.name == "com") {
      return vector(targets("quadrotor.com"), at, &model::QuadrotorParams::com, vector_component(k),
                    Range::finite());
    }
    if (f.name == "inertia") {
      return vector(targets("quadrotor.inertia"), at, &model::QuadrotorParams::inertia,
                    vector_component(k), Range::non_negative());
    }
    unknown(k, "quadrotor", "mass, com, arm_length, k_f, k_m, thrust_min, thrust_max, inertia");
  }

  // Fields of a winch mount at segs[k] for the cables `t`.
  PathRef mount(std::size_t k, const std::function<Targets(const std::string&)>& targets) const {
    const Seg& f = segs[k];
    const ObjAt<model::WinchMount> at = [](model::System& s, std::size_t i) -> model::WinchMount& {
      return s.cables[i].mount;
    };
    if (f.name == "offset") {
      return vector(targets("offset"), at, &model::WinchMount::offset, vector_component(k),
                    Range::finite());
    }
    if (f.name == "rot_z" || f.name == "rot_y" || f.name == "rot_x") {
      expect_scalar_end(k);
      double model::WinchMount::*m = f.name == "rot_z"   ? &model::WinchMount::rot_z
                                     : f.name == "rot_y" ? &model::WinchMount::rot_y
                                                         : &model::WinchMount::rot_x;
      return scalar(targets(f.name), at, m, Range::finite(), true);
    }
    unknown(k, "mount", "offset, rot_z, rot_y, rot_x");
  }

  // Fields of a winch at segs[k] for the slots given by `targets`; `mount_cables` maps a mount
  // field to the cables it reaches.
  PathRef winch(std::size_t k, const std::function<Targets(const std::string&)>& targets,
                const std::function<Targets(const std::string&)>& mount_cables) const {
    need_winch();
    const Seg& f = segs[k];
    const ObjAt<model::WinchParams> at = [](model::System& s,
                                            std::size_t j) -> model::WinchParams& {
      return s.quadrotors[j].winch;
    };
    const auto sc = [&](double model::WinchParams::*m, const Range& r) {
      expect_scalar_end(k);
      return scalar(targets("winch." + f.name), at, m, r, false);
    };
    if (f.name == "mass") return sc(&model::WinchParams::mass, Range::non_negative());
    if (f.name == "drum_radius") return sc(&model::WinchParams::drum_radius, Range::positive());
    if (f.name == "torque_max") return sc(&model::WinchParams::torque_max, Range::positive());
    if (f.name == "axial_offset") return sc(&model::WinchParams::axial_offset, Range::finite());
    if (f.name == "drum_inertia")
      return sc(&model::WinchParams::drum_inertia, Range::non_negative());
    if (f.name == "speed_max") return sc(&model::WinchParams::speed_max, Range::non_negative());
    if (f.name == "com") {
      return vector(targets("winch.com"), at, &model::WinchParams::com, vector_component(k),
                    Range::finite());
    }
    if (f.name == "point") {
      return vector(targets("winch.point"), at, &model::WinchParams::point, vector_component(k),
                    Range::finite());
    }
    if (f.name == "side") {
      expect_scalar_end(k);
      const Targets t = targets("winch.side");
      if (t.empty()) no_targets();
      PathRef ref;
      ref.path = path;
      ref.check = [](double v) -> std::string {
        if (v == 1.0 || v == -1.0) return "";
        return "expected -1 or 1, found " + detail::format_number(v);
      };
      ref.set = [t](model::System& s, const double* v) {
        for (std::size_t j : t)
          s.quadrotors[j].winch.side = v[0] < 0 ? -1 : 1;
      };
      ref.get = [t](const model::System& s, double* v) {
        v[0] = s.quadrotors[t.front()].winch.side;
      };
      return ref;
    }
    if (f.name == "exit") non_numeric(k, "is tangent or fixed, not a number");
    if (f.name == "mount") {
      need_field_after(k, "a map (offset, rot_z, rot_y, rot_x)");
      if (!f.idx.empty()) fail("'mount' is a map, not a list: remove the [...]");
      return mount(k + 1, mount_cables);
    }
    unknown(k, "winch",
            "mass, drum_radius, com, torque_max, axial_offset, side, point, drum_inertia, "
            "speed_max, mount");
  }

  PathRef cable(std::size_t k, const Targets& cables) const {
    const Seg& f = segs[k];
    const ObjAt<model::Cable> at = [](model::System& s, std::size_t i) -> model::Cable& {
      return s.cables[i];
    };
    const auto sc = [&](double model::Cable::*m, const Range& r, bool angle) {
      expect_scalar_end(k);
      return scalar(cables, at, m, r, angle);
    };
    if (f.name == "azimuth" || f.name == "inclination" || f.name == "length") {
      for (std::size_t i : cables) {
        const int j = st.system.cables[i].quadrotor;
        if (st.system.quadrotors[static_cast<std::size_t>(j)].placed) {
          fail("cable " + std::to_string(i) + " ends on quadrotor " + std::to_string(j) +
               ", which is placed by quadrotors[" + std::to_string(j) +
               "].position: its direction and length follow from the position; sweep the "
               "position instead");
        }
      }
    }
    if (f.name == "azimuth") return sc(&model::Cable::azimuth, Range::finite(), true);
    if (f.name == "inclination") return sc(&model::Cable::inclination, Range::closed(0, 180), true);
    if (f.name == "length") return sc(&model::Cable::length, Range::positive(), false);
    if (f.name == "tension_min")
      return sc(&model::Cable::tension_min, Range::non_negative(), false);
    if (f.name == "tension_max") return sc(&model::Cable::tension_max, Range::positive(), false);
    if (f.name == "quadrotor" || f.name == "attachment")
      non_numeric(k, "is an index that fixes the structure, not a design number");
    if (f.name == "mount") {
      need_winch();
      need_field_after(k, "a map (offset, rot_z, rot_y, rot_x)");
      if (!f.idx.empty()) fail("'mount' is a map, not a list: remove the [...]");
      return mount(k + 1, [&cables](const std::string&) { return cables; });
    }
    unknown(k, "a cable", "azimuth, inclination, length, tension_min, tension_max, mount");
  }

  PathRef payload(std::size_t k) const {
    const Seg& f = segs[k];
    const ObjAt<model::PayloadParams> at =
        [](model::System& s, std::size_t) -> model::PayloadParams& { return s.payload; };
    const bool rigid = st.system.payload.type == model::PayloadType::rigid;
    const auto rigid_only = [&] {
      if (!rigid) fail("'" + f.name + "' applies to a rigid payload only (payload.type: rigid)");
    };
    if (f.name == "mass") {
      expect_scalar_end(k);
      return scalar(Targets{0}, at, &model::PayloadParams::mass, Range::positive(), false);
    }
    if (f.name == "position") {
      return vector(Targets{0}, at, &model::PayloadParams::position, vector_component(k),
                    Range::finite());
    }
    if (f.name == "com") {
      rigid_only();
      return vector(Targets{0}, at, &model::PayloadParams::com, vector_component(k),
                    Range::finite());
    }
    if (f.name == "inertia") {
      rigid_only();
      return vector(Targets{0}, at, &model::PayloadParams::inertia, vector_component(k),
                    Range::non_negative());
    }
    if (f.name == "attachments") {
      rigid_only();
      if (k + 1 != segs.size()) fail("'attachments[k]' is a 3-vector and has no fields");
      const Targets t = list_targets(k, st.system.payload.attachments.size(), "attachments");
      if (f.idx.size() > 2) fail("'attachments' takes at most two indices: [k] or [k][c]");
      int comp = -1;
      if (f.idx.size() == 2) {
        if (f.idx[1] == kStar || f.idx[1] > 2)
          fail("'attachments[k][c]': the component c must be 0, 1 or 2");
        comp = f.idx[1];
      }
      const ObjAt<model::Vec3> att = [](model::System& s, std::size_t i) -> model::Vec3& {
        return s.payload.attachments[i];
      };
      PathRef ref;
      ref.path = path;
      ref.width = comp < 0 ? 3 : 1;
      ref.check = range_check(Range::finite());
      ref.set = [t, comp](model::System& s, const double* v) {
        for (std::size_t i : t) {
          if (comp < 0) {
            s.payload.attachments[i] = model::Vec3(v[0], v[1], v[2]);
          } else {
            s.payload.attachments[i][comp] = v[0];
          }
        }
      };
      ref.get = [t, comp](const model::System& s, double* v) {
        const model::Vec3& a = s.payload.attachments[t.front()];
        if (comp < 0) {
          v[0] = a[0];
          v[1] = a[1];
          v[2] = a[2];
        } else {
          v[0] = a[comp];
        }
      };
      (void)att;
      return ref;
    }
    if (f.name == "attitude") {
      rigid_only();
      const int comp = vector_component(k);
      PathRef ref;
      ref.path = path;
      ref.width = comp < 0 ? 3 : 1;
      ref.angle = true;
      ref.check = range_check(Range::finite());
      // The System keeps R_p only: a single angle is set by decomposing the current R_p (exact
      // away from pitch = +-90 deg, where roll and yaw are not separable).
      ref.set = [comp](model::System& s, const double* v) {
        model::Vec3 rpy = detail::attitude_angles(s.payload.orientation);
        if (comp < 0) {
          rpy = model::Vec3(detail::to_radians(v[0]), detail::to_radians(v[1]),
                            detail::to_radians(v[2]));
        } else {
          rpy[comp] = detail::to_radians(v[0]);
        }
        s.payload.orientation = detail::attitude_matrix(rpy);
      };
      ref.get = [comp](const model::System& s, double* v) {
        const model::Vec3 rpy = detail::attitude_angles(s.payload.orientation);
        if (comp < 0) {
          for (int c = 0; c < 3; ++c)
            v[c] = detail::to_degrees(rpy[c]);
        } else {
          v[0] = detail::to_degrees(rpy[comp]);
        }
      };
      return ref;
    }
    if (f.name == "type") non_numeric(k, "is point or rigid, not a number");
    unknown(k, "payload", "mass, position, com, inertia, attachments, attitude");
  }

  PathRef required(std::size_t k) const {
    const Seg& f = segs[k];
    const ObjAt<model::Required> at = [](model::System& s, std::size_t) -> model::Required& {
      return s.required;
    };
    if (f.name == "moment_scale") {
      expect_scalar_end(k);
      return scalar(Targets{0}, at, &model::Required::moment_scale, Range::positive(), false);
    }
    if (f.name == "force") {
      return vector(Targets{0}, at, &model::Required::external_force, vector_component(k),
                    Range::finite());
    }
    if (f.name == "moment") {
      return vector(Targets{0}, at, &model::Required::external_moment, vector_component(k),
                    Range::finite());
    }
    if (f.name == "disturbance") {
      need_field_after(k, "a map (force, moment)");
      if (!f.idx.empty()) fail("'disturbance' is a map, not a list: remove the [...]");
      const Seg& g = segs[k + 1];
      if (g.name == "force") {
        return vector(Targets{0}, at, &model::Required::disturbance_force, vector_component(k + 1),
                      Range::non_negative());
      }
      if (g.name == "moment") {
        return vector(Targets{0}, at, &model::Required::disturbance_moment, vector_component(k + 1),
                      Range::non_negative());
      }
      unknown(k + 1, "required.disturbance", "force, moment");
    }
    unknown(k, "required", "force, moment, disturbance, moment_scale");
  }

  // quadrotors[t].position (whole or one component, m, F_0): the setter re-derives the cables of
  // each quadrotor it reaches (docs/model.md §10b), so every user of the path (sweep rows, design
  // variables) moves the cables with the quadrotor; a position that cannot be placed throws
  // std::runtime_error with the reason.
  PathRef position(const Targets& t) const {
    for (std::size_t j : t) {
      if (!st.system.quadrotors[j].placed) {
        fail("quadrotor " + std::to_string(j) +
             " is not placed by a position (its cables give azimuth, inclination and length); "
             "give it quadrotors[" +
             std::to_string(j) + "].position to sweep where it is");
      }
    }
    const ObjAt<model::QuadrotorSlot> at =
        [](model::System& s, std::size_t j) -> model::QuadrotorSlot& { return s.quadrotors[j]; };
    PathRef ref =
        vector(t, at, &model::QuadrotorSlot::position, vector_component(1), Range::finite());
    ref.set = [t, set = ref.set](model::System& s, const double* v) {
      set(s, v);
      for (std::size_t j : t) {
        const std::string why = place_quadrotor(s, static_cast<int>(j));
        if (!why.empty())
          throw std::runtime_error("quadrotors[" + std::to_string(j) + "].position: " + why);
      }
    };
    return ref;
  }

  PathRef compile() {
    if (path.rfind("system.", 0) == 0) path = path.substr(7);
    parse();
    const model::System& sys = st.system;
    const auto& qo = st.overrides.quadrotor;
    const auto& co = st.overrides.cable;
    const std::size_t n = sys.quadrotors.size();
    const std::size_t m = sys.cables.size();
    // Slots (or cables) that did not set a field themselves: the reach of a base path.
    const auto slots_without = [&](const std::string& field) {
      Targets t;
      for (std::size_t j = 0; j < n; ++j)
        if (j >= qo.size() || qo[j].count(field) == 0) t.push_back(j);
      return t;
    };
    const auto cables_without = [&](const Targets& among, const std::string& field) {
      Targets t;
      for (std::size_t i : among) {
        const auto j = static_cast<std::size_t>(sys.cables[i].quadrotor);
        const bool quad_set = j < qo.size() && qo[j].count("winch.mount." + field) != 0;
        const bool cable_set = i < co.size() && co[i].count("mount." + field) != 0;
        if (!quad_set && !cable_set) t.push_back(i);
      }
      return t;
    };
    Targets all_cables;
    for (std::size_t i = 0; i < m; ++i)
      all_cables.push_back(i);

    const Seg& head = segs[0];
    const auto no_index = [&] {
      if (!head.idx.empty()) fail("'" + head.name + "' is not a list: remove the [...]");
    };
    if (head.name == "gravity") {
      expect_scalar_end(0);
      const ObjAt<model::System> at = [](model::System& s, std::size_t) -> model::System& {
        return s;
      };
      return scalar(Targets{0}, at, &model::System::gravity, Range::positive(), false);
    }
    if (head.name == "quadrotor") {
      no_index();
      need_field_after(0, "a map");
      return quadrotor(1, slots_without);
    }
    if (head.name == "winch") {
      no_index();
      need_field_after(0, "a map");
      return winch(1, slots_without,
                   [&](const std::string& field) { return cables_without(all_cables, field); });
    }
    if (head.name == "attach") {
      const ObjAt<model::QuadrotorSlot> at =
          [](model::System& s, std::size_t j) -> model::QuadrotorSlot& { return s.quadrotors[j]; };
      return vector(slots_without("attach"), at, &model::QuadrotorSlot::attach, vector_component(0),
                    Range::finite());
    }
    if (head.name == "quadrotors") {
      const Targets t = list_targets(0, n, "quadrotors");
      if (head.idx.size() > 1) fail("'quadrotors' takes one index");
      need_field_after(0, "a list of quadrotors");
      const Seg& f = segs[1];
      // NOLINTNEXTLINE(performance-no-automatic-move): a capture is never implicitly moved
      const auto fixed = [t](const std::string&) { return t; };
      if (f.name == "yaw") {
        expect_scalar_end(1);
        const ObjAt<model::QuadrotorSlot> at = [](model::System& s,
                                                  std::size_t j) -> model::QuadrotorSlot& {
          return s.quadrotors[j];
        };
        return scalar(t, at, &model::QuadrotorSlot::yaw, Range::finite(), true);
      }
      if (f.name == "attach") {
        const ObjAt<model::QuadrotorSlot> at = [](model::System& s,
                                                  std::size_t j) -> model::QuadrotorSlot& {
          return s.quadrotors[j];
        };
        return vector(t, at, &model::QuadrotorSlot::attach, vector_component(1), Range::finite());
      }
      if (f.name == "position") return position(t);
      if (f.name == "quadrotor") {
        if (!f.idx.empty()) fail("'quadrotor' is a map, not a list: remove the [...]");
        need_field_after(1, "a map");
        return quadrotor(2, fixed);
      }
      if (f.name == "winch") {
        if (!f.idx.empty()) fail("'winch' is a map, not a list: remove the [...]");
        need_field_after(1, "a map");
        Targets their_cables;
        for (std::size_t i = 0; i < m; ++i) {
          for (std::size_t j : t)
            if (static_cast<std::size_t>(sys.cables[i].quadrotor) == j) their_cables.push_back(i);
        }
        return winch(2, fixed, [&co, their_cables](const std::string& field) {
          Targets c;
          for (std::size_t i : their_cables)
            if (i >= co.size() || co[i].count("mount." + field) == 0) c.push_back(i);
          return c;
        });
      }
      unknown(1, "a quadrotor", "yaw, quadrotor, winch, attach, position");
    }
    if (head.name == "cables") {
      if (head.idx.size() > 1) fail("'cables' takes one index");
      const Targets t = list_targets(0, m, "cables");
      need_field_after(0, "a list of cables");
      return cable(1, t);
    }
    if (head.name == "payload") {
      no_index();
      need_field_after(0, "a map");
      return payload(1);
    }
    if (head.name == "required") {
      no_index();
      need_field_after(0, "a map");
      return required(1);
    }
    unknown(0, "system",
            "gravity, quadrotor, winch, attach, payload, quadrotors, cables, required");
  }
};

}  // namespace

PathRef compile_path(const Study& study, const std::string& path, const Location& where) {
  Compiler c{study, path, where, {}};
  return c.compile();
}

}  // namespace vacts::study
