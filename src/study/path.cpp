// Numeric paths into a System (docs/model.md §8): `a.b.c`, `list[k].field`, `list[*].field`,
// `vector[k]`, with or without a leading `system.`. A compiled path is a field descriptor of the
// System schema (model/schema.hpp) and the fixed element indices it reaches, so expanding a sweep
// row does no string work, and a reader (or a tool) sees which field a path writes.
#include <algorithm>
#include <cctype>
#include <optional>

#include "vacts/model/schema.hpp"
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

using Targets = std::vector<std::size_t>;

// The names of the numeric fields of `element` whose name starts with `prefix`, as a list for
// messages: the part after the prefix up to its next dot, each once, in table order, then `extra`.
// No element: those of every element.
std::string field_list(std::optional<model::Element> element, std::string_view prefix,
                       std::string_view extra = "") {
  std::vector<std::string_view> names;
  for (const model::Field& f : model::kFields) {
    if (element && f.element != *element) continue;
    if (!f.numeric() || !f.name.starts_with(prefix)) continue;
    std::string_view rest = f.name.substr(prefix.size());
    rest = rest.substr(0, rest.find('.'));
    if (std::find(names.begin(), names.end(), rest) == names.end()) names.push_back(rest);
  }
  std::string out;
  for (std::string_view nm : names)
    out.append(out.empty() ? "" : ", ").append(nm);
  if (!extra.empty()) out.append(", ").append(extra);
  return out;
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

  // ---- the leaf
  // ----------------------------------------------------------------------------------

  // Field `f` at segs[k] (its last segment) for the elements `t`: checks the shape of the
  // segment (a number has no index, a vector at most one component).
  PathRef leaf(const Targets& t, const model::Field& f, std::size_t k) const {
    int comp = -1;
    if (f.width() == 3) {
      comp = vector_component(k);
    } else {
      expect_scalar_end(k);
    }
    if (t.empty()) no_targets();
    PathRef ref;
    ref.path = path;
    ref.field = &f;
    ref.targets = t;
    ref.component = comp;
    ref.width = comp < 0 ? f.width() : 1;
    ref.angle = f.angle;
    return ref;
  }
  // The descriptor of `name` in `element`, or `unknown` with the fields of `section`.
  const model::Field& lookup(model::Element element, const std::string& name, std::size_t k,
                             const std::string& section, std::string_view prefix,
                             std::string_view extra = "") const {
    const model::Field* f = model::find_field(element, name);
    if (f == nullptr) unknown(k, section, field_list(element, prefix, extra));
    if (f->kind == model::Kind::choice)
      non_numeric(k, "is " + std::string(f->words) + ", not a number");
    if (f->kind == model::Kind::index)
      non_numeric(k, "is an index that fixes the structure, not a design number");
    return *f;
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
  [[noreturn]] void unknown(std::size_t k, const std::string& section,
                            const std::string& fields) const {
    fail("unknown field '" + segs[k].name + "' in " + section + "; expected one of: " + fields);
  }
  [[noreturn]] void non_numeric(std::size_t k, const std::string& why) const {
    fail("'" + segs[k].name + "' " + why + "; a path must name a numeric field");
  }
  void need_winch() const {
    if (!st.system.has_winch) fail("the system has no winch (an ACTS): winch fields do not exist");
  }

  // ---- sections
  // ----------------------------------------------------------------------------------

  // Fields of a quadrotor body at segs[k] for the slots `targets` gives per field key.
  PathRef quadrotor(std::size_t k,
                    const std::function<Targets(const std::string&)>& targets) const {
    const std::string key = "quadrotor." + segs[k].name;
    const model::Field& f = lookup(model::Element::quadrotor, key, k, "quadrotor", "quadrotor.");
    return leaf(targets(key), f, k);
  }

  // Fields of a winch mount at segs[k] for the cables `targets` gives per mount field.
  PathRef mount(std::size_t k, const std::function<Targets(const std::string&)>& targets) const {
    const model::Field& f =
        lookup(model::Element::cable, "mount." + segs[k].name, k, "mount", "mount.");
    return leaf(targets(segs[k].name), f, k);
  }

  // Fields of a winch at segs[k] for the slots given by `targets`; `mount_cables` maps a mount
  // field to the cables it reaches.
  PathRef winch(std::size_t k, const std::function<Targets(const std::string&)>& targets,
                const std::function<Targets(const std::string&)>& mount_cables) const {
    need_winch();
    const Seg& f = segs[k];
    if (f.name == "mount") {
      need_field_after(k, "a map (offset, rot_z, rot_y, rot_x)");
      if (!f.idx.empty()) fail("'mount' is a map, not a list: remove the [...]");
      return mount(k + 1, mount_cables);
    }
    const std::string key = "winch." + f.name;
    const model::Field& d = lookup(model::Element::quadrotor, key, k, "winch", "winch.", "mount");
    return leaf(targets(key), d, k);
  }

  PathRef cable(std::size_t k, const Targets& cables) const {
    const Seg& f = segs[k];
    if (f.name == "mount") {
      need_winch();
      need_field_after(k, "a map (offset, rot_z, rot_y, rot_x)");
      if (!f.idx.empty()) fail("'mount' is a map, not a list: remove the [...]");
      return mount(k + 1, [&cables](const std::string&) { return cables; });
    }
    const model::Field* d = model::find_field(model::Element::cable, f.name);
    if (d != nullptr && d->derived_when_placed) {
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
    return leaf(cables, lookup(model::Element::cable, f.name, k, "a cable", ""), k);
  }

  PathRef payload(std::size_t k) const {
    const Seg& f = segs[k];
    const std::string key = "payload." + f.name;
    const model::Field* d = model::find_field(
        f.name == "attachments" ? model::Element::attachment : model::Element::system, key);
    if (d == nullptr) unknown(k, "payload", field_list(std::nullopt, "payload."));
    if (d->kind == model::Kind::choice) lookup(d->element, key, k, "payload", "payload.");
    if (d->rigid_only && st.system.payload.type != model::PayloadType::rigid)
      fail("'" + f.name + "' applies to a rigid payload only (payload.type: rigid)");
    if (d->element != model::Element::attachment) return leaf(Targets{0}, *d, k);
    // payload.attachments[k] or [k][c]: a list of 3-vectors.
    if (k + 1 != segs.size()) fail("'attachments[k]' is a 3-vector and has no fields");
    const Targets t = list_targets(k, st.system.payload.attachments.size(), "attachments");
    if (f.idx.size() > 2) fail("'attachments' takes at most two indices: [k] or [k][c]");
    int comp = -1;
    if (f.idx.size() == 2) {
      if (f.idx[1] == kStar || f.idx[1] > 2)
        fail("'attachments[k][c]': the component c must be 0, 1 or 2");
      comp = f.idx[1];
    }
    PathRef ref;
    ref.path = path;
    ref.field = d;
    ref.targets = t;
    ref.component = comp;
    ref.width = comp < 0 ? 3 : 1;
    return ref;
  }

  PathRef required(std::size_t k) const {
    const Seg& f = segs[k];
    if (f.name == "disturbance") {
      need_field_after(k, "a map (force, moment)");
      if (!f.idx.empty()) fail("'disturbance' is a map, not a list: remove the [...]");
      const model::Field& d =
          lookup(model::Element::system, "required.disturbance." + segs[k + 1].name, k + 1,
                 "required.disturbance", "required.disturbance.");
      return leaf(Targets{0}, d, k + 1);
    }
    const model::Field& d =
        lookup(model::Element::system, "required." + f.name, k, "required", "required.");
    return leaf(Targets{0}, d, k);
  }

  // quadrotors[t].position (whole or one component, m, F_0): PathRef::set re-derives the cables
  // of each quadrotor it reaches (docs/model.md §10b), so every user of the path (sweep rows,
  // design variables) moves the cables with the quadrotor.
  PathRef position(const Targets& t) const {
    for (std::size_t j : t) {
      if (!st.system.quadrotors[j].placed) {
        fail("quadrotor " + std::to_string(j) +
             " is not placed by a position (its cables give azimuth, inclination and length); "
             "give it quadrotors[" +
             std::to_string(j) + "].position to sweep where it is");
      }
    }
    return leaf(t, model::field(model::Element::quadrotor, "position"), 1);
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
    if (head.name == "gravity")
      return leaf(Targets{0}, model::field(model::Element::system, "gravity"), 0);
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
    if (head.name == "attach")
      return leaf(slots_without("attach"), model::field(model::Element::quadrotor, "attach"), 0);
    if (head.name == "quadrotors") {
      const Targets t = list_targets(0, n, "quadrotors");
      if (head.idx.size() > 1) fail("'quadrotors' takes one index");
      need_field_after(0, "a list of quadrotors");
      const Seg& f = segs[1];
      // NOLINTNEXTLINE(performance-no-automatic-move): a capture is never implicitly moved
      const auto fixed = [t](const std::string&) { return t; };
      if (f.name == "yaw" || f.name == "attach")
        return leaf(t, *model::find_field(model::Element::quadrotor, f.name), 1);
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

void PathRef::set(model::System& sys, const double* v) const {
  if (field == nullptr) {
    custom_set(sys, v);
    return;
  }
  const model::Field& f = *field;
  if (f.kind == model::Kind::attitude) {
    // The System keeps R_p only: a single angle is set by decomposing the current R_p (exact
    // away from pitch = +-90 deg, where roll and yaw are not separable).
    model::Vec3 rpy = detail::attitude_angles(sys.payload.orientation);
    for (int c = 0; c < width; ++c)
      rpy[component < 0 ? c : component] = detail::to_radians(v[c]);
    sys.payload.orientation = detail::attitude_matrix(rpy);
    return;
  }
  for (std::size_t e : targets) {
    if (component >= 0) {
      model::set_file_value(f, sys, e, component, v[0]);
    } else {
      for (int c = 0; c < width; ++c)
        model::set_file_value(f, sys, e, c, v[c]);
    }
  }
  if (f.element == model::Element::quadrotor && f.name == "position") {
    // A placed quadrotor's cables follow from its position (docs/model.md §10b).
    for (std::size_t j : targets) {
      const std::string why = place_quadrotor(sys, static_cast<int>(j));
      if (!why.empty())
        throw std::runtime_error("quadrotors[" + std::to_string(j) + "].position: " + why);
    }
  }
}

void PathRef::get(const model::System& sys, double* v) const {
  if (field == nullptr) {
    custom_get(sys, v);
    return;
  }
  const model::Field& f = *field;
  if (f.kind == model::Kind::attitude) {
    const model::Vec3 rpy = detail::attitude_angles(sys.payload.orientation);
    for (int c = 0; c < width; ++c)
      v[c] = detail::to_degrees(rpy[component < 0 ? c : component]);
    return;
  }
  for (int c = 0; c < width; ++c)
    v[c] = model::file_value(f, sys, targets.front(), component < 0 ? c : component);
}

std::string PathRef::check(double v) const {
  if (field == nullptr) return "";
  if (field->kind == model::Kind::sign) {
    if (v == 1.0 || v == -1.0) return "";
    return "expected -1 or 1, found " + detail::format_number(v);
  }
  const Range r = Range::of(field->range);
  if (r.contains(v)) return "";
  return "expected " + r.describe() + ", found " + detail::format_number(v);
}

PathRef compile_path(const Study& study, const std::string& path, const Location& where) {
  Compiler c{study, path, where, {}};
  return c.compile();
}

}  // namespace vacts::study
