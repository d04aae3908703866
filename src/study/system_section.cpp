// The `system:` section of a study file (docs/model.md §8): resolution of defaults and
// per-quadrotor / per-cable overrides into a model::System, placed quadrotors and the closure of
// cable pairs (docs/model.md §10b), with every problem located at its key.
#include <algorithm>

#include "vacts/model/schema.hpp"
#include "vacts/study/detail.hpp"
#include "vacts/study/geometry.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/study.hpp"

namespace vacts::study {

namespace {

// ---- resolution of the system section ----------------------------------------------------------

using Fields = std::set<std::string, std::less<>>;

// The range of a schema field (model/schema.hpp), where every range is stated.
Range range_of(const model::Field& f) {
  return Range::of(f.range);
}

// Reads the number, vector and sign fields of `element` named `prefix` + KEY from the map `r`
// into element `e` of `sys`, in table order (model::kFields): the base (every required key) when
// `partial` is false, else an override map whose keys replace the values there and are recorded
// in `set` as `set_prefix` + KEY.
void read_fields(const Reader& r, std::string_view prefix, model::Element element, bool partial,
                 model::System& sys, std::size_t e, Fields& set, const std::string& set_prefix) {
  for (const model::Field& f : model::kFields) {
    if (f.element != element || !f.name.starts_with(prefix)) continue;
    const std::string_view key = f.name.substr(prefix.size());
    if (key.find('.') != std::string_view::npos) continue;
    const bool given = r.has(key);
    if (!given && (partial || !f.required)) continue;
    switch (f.kind) {
      case model::Kind::number:
        model::set_file_value(f, sys, e, 0, r.number(key, range_of(f)));
        break;
      case model::Kind::vector: {
        const model::Vec3 v = r.vec3(key, range_of(f));
        for (int c = 0; c < 3; ++c)
          model::set_file_value(f, sys, e, c, v[c]);
        break;
      }
      case model::Kind::sign: {
        const std::int64_t side = r.integer(key, -1, 1);
        if (side == 0) r.fail(key, "expected -1 or 1, found 0");
        model::set_file_value(f, sys, e, 0, static_cast<double>(side));
        break;
      }
      case model::Kind::choice:
        if (f.name != "winch.exit") continue;  // the only choice of a quadrotor slot
        sys.quadrotors[e].winch.exit = r.choice(key, {"tangent", "fixed"}) == "fixed"
                                           ? model::ExitModel::fixed
                                           : model::ExitModel::tangent;
        break;
      case model::Kind::attitude:
      case model::Kind::index:
        continue;
    }
    if (given) set.insert(set_prefix + std::string(key));
  }
}

// Reads a quadrotor section: the base (every required key) when `partial` is false, else an
// override map whose keys replace those of `q` and are recorded in `set`.
void read_quadrotor(const Reader& r, bool partial, model::QuadrotorParams& q, Fields& set) {
  r.expect_map();
  model::System tmp;  // the schema's accessors reach a slot of a System
  tmp.quadrotors.resize(1);
  tmp.quadrotors[0].body = q;
  read_fields(r, "quadrotor.", model::Element::quadrotor, partial, tmp, 0, set, "quadrotor.");
  q = tmp.quadrotors[0].body;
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
  model::System tmp;
  tmp.cables.resize(1);
  tmp.cables[0].mount = m;
  read_fields(r, "mount.", model::Element::cable, true, tmp, 0, set, prefix);
  m = tmp.cables[0].mount;
  r.finish();
}

void read_winch(const Reader& r, bool partial, model::WinchParams& w, model::WinchMount& mount,
                Fields& set) {
  r.expect_map();
  model::System tmp;
  tmp.quadrotors.resize(1);
  tmp.quadrotors[0].winch = w;
  read_fields(r, "winch.", model::Element::quadrotor, partial, tmp, 0, set, "winch.");
  w = tmp.quadrotors[0].winch;
  if (r.has("mount")) read_mount(r.map("mount"), mount, set, "winch.mount.");
  r.finish();
}

// The range of the field `name` of `element`, checked at compile time against the table.
#define VACTS_RANGE(element, name) range_of(model::field(model::Element::element, name))
// Its value when absent (file units).
#define VACTS_DEFAULT(element, name) model::field(model::Element::element, name).fallback

}  // namespace

detail::ResolvedSystem detail::read_system(const Reader& s) {
  detail::ResolvedSystem out;
  model::System& sys = out.sys;
  s.expect_map();
  sys.gravity =
      s.number("gravity", VACTS_DEFAULT(system, "gravity"), VACTS_RANGE(system, "gravity"));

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
  const model::Vec3 base_attach =
      s.vec3("attach", model::Vec3::Zero(), VACTS_RANGE(quadrotor, "attach"));

  // Payload.
  const Reader p = s.required("payload").expect_map();
  model::PayloadParams& pl = sys.payload;
  pl.type = p.choice("type", {"point", "rigid"}, "point") == "rigid" ? model::PayloadType::rigid
                                                                     : model::PayloadType::point;
  pl.mass = p.number("mass", VACTS_RANGE(system, "payload.mass"));
  pl.position = p.vec3("position", model::Vec3::Zero(), VACTS_RANGE(system, "payload.position"));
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
    pl.com = p.vec3("com", model::Vec3::Zero(), VACTS_RANGE(system, "payload.com"));
    pl.inertia = p.vec3("inertia", model::Vec3::Zero(), VACTS_RANGE(system, "payload.inertia"));
    for (const Reader& a : p.list("attachments", 1, kMaxCables))
      pl.attachments.push_back(a.as_vec3(VACTS_RANGE(attachment, "payload.attachments")));
    const model::Vec3 att =
        p.vec3("attitude", model::Vec3::Zero(), VACTS_RANGE(system, "payload.attitude"));
    pl.orientation =
        detail::attitude_matrix({to_radians(att[0]), to_radians(att[1]), to_radians(att[2])});
  }
  p.finish();

  // Which quadrotors are placed by a position (docs/model.md §10b), read from the raw list so that
  // the cables, read first, know which keys they may give; the list itself is checked below.
  std::vector<bool> placed;
  if (const YAML::Node qs = s.field("quadrotors").node(); qs.IsDefined() && qs.IsSequence()) {
    for (const YAML::Node& q : qs) {
      const bool has = q.IsMap() && q["position"].IsDefined() && !q["position"].IsNull();
      placed.push_back(has);
    }
  }
  const auto is_placed = [&placed](int j) {
    return j >= 0 && static_cast<std::size_t>(j) < placed.size() &&
           placed[static_cast<std::size_t>(j)];
  };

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
    if (is_placed(cb.quadrotor)) {
      // Derived from the position below; giving them too would say two things at once.
      for (std::string_view key : {"azimuth", "inclination", "length"}) {
        if (c.has(key)) {
          c.fail(key, "quadrotor " + std::to_string(cb.quadrotor) + " is placed by quadrotors[" +
                          std::to_string(cb.quadrotor) +
                          "].position, which gives this cable's direction and length; remove '" +
                          std::string(key) + "'");
        }
      }
    } else {
      cb.azimuth = to_radians(c.number("azimuth", VACTS_RANGE(cable, "azimuth")));
      cb.inclination = to_radians(c.number("inclination", VACTS_RANGE(cable, "inclination")));
      cb.length = c.number("length", VACTS_DEFAULT(cable, "length"), VACTS_RANGE(cable, "length"));
    }
    cb.tension_min = c.number("tension_min", VACTS_DEFAULT(cable, "tension_min"),
                              VACTS_RANGE(cable, "tension_min"));
    cb.tension_max = c.number("tension_max", VACTS_DEFAULT(cable, "tension_max"),
                              VACTS_RANGE(cable, "tension_max"));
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
    slot.yaw = to_radians(q.number("yaw", 0.0, VACTS_RANGE(quadrotor, "yaw")));
    if (q.has("yaw")) set.insert("yaw");
    if (q.has("quadrotor")) read_quadrotor(q.map("quadrotor"), true, slot.body, set);
    if (q.has("winch")) {
      if (!sys.has_winch)
        q.fail("winch", "a winch override needs a winch, but system.winch is absent (an ACTS)");
      read_winch(q.map("winch"), true, slot.winch, quad_mounts[static_cast<std::size_t>(j)], set);
    }
    if (q.has("attach")) {
      slot.attach = q.vec3("attach", VACTS_RANGE(quadrotor, "attach"));
      set.insert("attach");
    }
    if (q.has("position")) {
      slot.placed = true;
      slot.position = q.vec3("position", VACTS_RANGE(quadrotor, "position"));
      set.insert("position");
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

  // Placed quadrotors: their cables follow from the position; then every pair must close
  // (docs/model.md §10b), reported at the second cable of the pair.
  for (int j = 0; j < n; ++j) {
    if (!sys.quadrotors[static_cast<std::size_t>(j)].placed) continue;
    const std::string why = place_quadrotor(sys, j);
    if (!why.empty()) quads[static_cast<std::size_t>(j)].fail("position", why);
  }
  if (const auto g = first_open_pair(sys))
    cables[static_cast<std::size_t>(g->b)].fail(g->message());

  // Required wrench.
  const Reader rq = s.map("required");
  model::Required& req = sys.required;
  req.external_force = rq.vec3("force", model::Vec3::Zero(), VACTS_RANGE(system, "required.force"));
  req.external_moment =
      rq.vec3("moment", model::Vec3::Zero(), VACTS_RANGE(system, "required.moment"));
  const Reader dist = rq.map("disturbance");
  req.disturbance_force =
      dist.vec3("force", model::Vec3::Zero(), VACTS_RANGE(system, "required.disturbance.force"));
  req.disturbance_moment =
      dist.vec3("moment", model::Vec3::Zero(), VACTS_RANGE(system, "required.disturbance.moment"));
  dist.finish();
  req.moment_scale = rq.number("moment_scale", VACTS_DEFAULT(system, "required.moment_scale"),
                               VACTS_RANGE(system, "required.moment_scale"));
  rq.finish();
  s.finish();

  // Everything was checked with its location above; this is the same rule set the swept values
  // meet, run once more on the resolved whole (a mismatch is a bug, reported as such).
  if (const auto v = validate_system(sys))
    s.fail("internal check failed after resolution: " + v->path + ": " + v->message);
  return out;
}

#undef VACTS_RANGE
#undef VACTS_DEFAULT

}  // namespace vacts::study
