// The rules of a resolved System (model/validate.hpp), walked from the schema (model/schema.hpp).
#include "vacts/model/validate.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "vacts/model/closure.hpp"
#include "vacts/model/schema.hpp"

namespace vacts::model {

namespace {

std::string fmt(double x) {
  return number_text(x);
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
Path path_of(const Field& f, std::size_t e) {
  switch (f.element) {
    case Element::quadrotor:
      return {"quadrotors", static_cast<int>(e), f.name};
    case Element::cable:
      return {"cables", static_cast<int>(e), f.name};
    case Element::attachment:
      return {f.name, static_cast<int>(e), ""};
    case Element::system:
      break;
  }
  return {f.name};
}

// The last dotted component of a field name: "quadrotor.thrust_min" -> "thrust_min".
std::string_view leaf(std::string_view name) {
  const std::size_t dot = name.rfind('.');
  return dot == std::string_view::npos ? name : name.substr(dot + 1);
}

// A schema field as validate_open checks it, with what the check needs looked up once.
struct Entry {
  const Field* field;
  Bounds range;        // field->range
  bool bounded;        // a bound besides finiteness
  const Field* lower;  // the field that must not exceed this one, or null
};

// Collects the first violation; every check is NaN-safe because Range::contains rejects NaN.
// Messages are lambdas for the same reason as Path: they are formatted only on failure.
struct Checker {
  std::optional<Violation> v;
  // The checks are inline and the failures out of line: ~100 checks run per sweep row and nearly
  // all pass, so a passing check must cost a comparison, not a call.
  [[gnu::always_inline]] void num(const Path& path, double x, const Bounds& r) {
    if (!r.contains(x)) [[unlikely]]
      fail_num(path, x, r);
  }
  template <class Message>
  [[gnu::always_inline]] void rule(bool ok, const Path& path, Message&& message) {
    if (!ok && !v) [[unlikely]]
      v = Violation{path.str(), message()};
  }
  [[gnu::cold, gnu::noinline]] void fail_num(const Path& path, double x, const Bounds& r) {
    if (!v) v = Violation{path.str(), "expected " + r.describe() + ", found " + fmt(x)};
  }

  // The range (and the rule lower <= this) of one value of a schema field, in file units.
  void field(const Entry& en, const System& sys, std::size_t e, const Path& path) {
    const Field& f = *en.field;
    auto& s = const_cast<System&>(sys);  // the accessors serve reading and writing
    const Bounds& r = en.range;
    switch (f.kind) {
      case Kind::number: {
        const double x = *f.at(s, e);
        if (f.angle) {
          // A finite-only angle: the same test as on its degrees, without converting.
          if (en.bounded) {
            num(path, to_degrees(x), r);
          } else if (!std::isfinite(x * (180.0 / std::numbers::pi))) [[unlikely]] {
            fail_num(path, to_degrees(x), r);
          }
        } else if (f.infinite_means_none) {
          rule(x == kInf || r.contains(x), path,
               [&] { return "expected " + r.describe() + ", found " + fmt(x); });
        } else {
          num(path, x, r);
        }
        break;
      }
      case Kind::vector: {
        const double* x = f.at(s, e);
        for (int c = 0; c < 3; ++c)
          num(path.at(c), x[c], r);
        break;
      }
      case Kind::sign: {
        const int x = *f.sign_at(s, e);
        rule(x == 1 || x == -1, path,
             [&] { return "expected -1 or 1, found " + std::to_string(x); });
        break;
      }
      case Kind::attitude: {
        const Mat3& R = sys.payload.orientation;
        rule(R.allFinite() && (R.transpose() * R - Mat3::Identity()).norm() < 1e-9, path,
             [] { return std::string("expected a rotation matrix"); });
        break;
      }
      case Kind::choice:
      case Kind::index:
        break;  // structural: checked by validate_open itself
    }
    if (en.lower != nullptr && !v) {
      const Field* lower = en.lower;
      const double lo = *lower->at(s, e);
      const double hi = *f.at(s, e);
      rule(!(lo > hi), path_of(*lower, e), [&] {
        return "expected " + std::string(leaf(lower->name)) + " <= " + std::string(leaf(f.name)) +
               ", found " + fmt(lo) + " > " + fmt(hi);
      });
    }
  }
};

// The schema's fields grouped as validate_open visits them (table order within a group).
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
    for (const Field& f : kFields) {
      if (f.kind == Kind::choice || f.kind == Kind::index) continue;
      const Bounds r = f.range;
      const Entry en{&f, r, r.bounded(),
                     f.not_below.empty() ? nullptr : find_field(f.element, f.not_below)};
      switch (f.element) {
        case Element::quadrotor:
          (f.needs_winch ? out.quad_winch : out.quad_body).push_back(en);
          break;
        case Element::cable:
          (f.needs_winch ? out.cable_winch : out.cable_body).push_back(en);
          break;
        case Element::attachment:
          out.payload.push_back(en);
          break;
        case Element::system:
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

}  // namespace

std::optional<Violation> validate_open(const System& sys) {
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
    const int sj = cables_on(sys, j);
    c.rule(sj == 1 || sj == 2, Path{"quadrotors", j},
           [&] { return "expected 1 or 2 cables on each quadrotor, found " + std::to_string(sj); });
    if (sys.has_winch) {
      for (const Entry& f : g.quad_winch)
        c.field(f, sys, e, path_of(*f.field, e));
    }
  }
  const PayloadParams& pl = sys.payload;
  const std::size_t na = pl.attachments.size();
  for (const Entry& f : g.payload) {
    if (f.field->element != Element::attachment) {
      c.field(f, sys, 0, path_of(*f.field, 0));
      continue;
    }
    c.rule(na >= 1 && na <= static_cast<std::size_t>(kMaxCables), Path{f.field->name}, [&] {
      return "expected 1 to " + std::to_string(kMaxCables) + " attachments, found " +
             std::to_string(na);
    });
    if (pl.type == PayloadType::point) {
      c.rule(na == 1 && pl.attachments[0].isZero(0.0), Path{f.field->name},
             [] { return std::string("a point payload has one attachment, at its origin"); });
    }
    for (std::size_t k = 0; k < na; ++k)
      c.field(f, sys, k, path_of(*f.field, k));
  }
  for (int i = 0; i < m && !c.v; ++i) {
    const Cable& cb = sys.cables[static_cast<std::size_t>(i)];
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
    if (sys.has_winch) {
      for (const Entry& f : g.cable_winch)
        c.field(f, sys, e, path_of(*f.field, e));
    }
  }
  for (const Entry& f : g.required)
    c.field(f, sys, 0, path_of(*f.field, 0));
  return c.v;
}

std::optional<Violation> validate(const System& sys) {
  if (auto v = validate_open(sys)) return v;
  // Geometry that closes (docs/model.md §10b), once the indices it follows are known valid.
  if (const auto g = first_open_pair(sys))
    return Violation{"cables[" + std::to_string(g->b) + "]", g->message()};
  return std::nullopt;
}

}  // namespace vacts::model
