// The four-space analysis P -> H -> T -> W_a -> gamma (docs/model.md §4-§5): composition.
#include "vacts/wrench/analysis.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "vacts/wrench/capacity_margin.hpp"
#include "vacts/wrench/hull.hpp"
#include "vacts/wrench/minkowski.hpp"
#include "vacts/wrench/statics.hpp"
#include "vacts/wrench/tension_space.hpp"
#include "vacts/wrench/thrust_space.hpp"
#include "vacts/wrench/zonotope.hpp"

namespace vacts::wrench {

const char* to_string(Status s) {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::infeasible:
      return "infeasible";
    case Status::error:
      return "error";
  }
  return "error";
}

const char* to_string(Limit l) {
  switch (l) {
    case Limit::none:
      return "none";
    case Limit::propeller:
      return "propeller";
    case Limit::winch_torque:
      return "winch_torque";
    case Limit::cap:
      return "cap";
  }
  return "none";
}

const char* to_string(InfeasibleReason r) {
  switch (r) {
    case InfeasibleReason::none:
      return "none";
    case InfeasibleReason::empty_tension_space:
      return "empty tension space";
    case InfeasibleReason::flat_wrench_set:
      return "flat available wrench set (the cable wrenches do not span the wrench space)";
  }
  return "none";
}

const char* message(ErrorCode e) {
  switch (e) {
    case ErrorCode::none:
      return "no error";
    case ErrorCode::bad_shape:
      return "the system does not have the shape the workspace was sized for";
    case ErrorCode::invalid_parameter:
      return "a parameter is non-finite or out of range";
    case ErrorCode::hull_failed:
      return "the convex hull of the available wrench set failed";
  }
  return "unknown error";
}

struct Workspace::Impl {
  Options options;
  bool shape_ok = true;
  int n = 0, m = 0, d = 3;
  model::PayloadType payload = model::PayloadType::point;
  bool all_single = true;
  std::vector<int> cable_quad;              // quadrotor of each cable
  std::vector<std::array<int, 2>> on_quad;  // cables of each quadrotor
  std::vector<int> s;                       // s_j
  std::vector<QuadStaticsModel> models;
  std::vector<StaticsModelMemo> memos;  // what each model was last built from (a sweep's next row)
  std::vector<TensionInterval> intervals;  // all_single: every quadrotor's, from tension_intervals
  Analysis result;
  std::vector<Vec6> gens;
  std::vector<double> half;
  std::vector<double> tmin, tmax;
  ZonotopeScratch zs;
  PolygonScratch ps;
  std::vector<std::vector<Vec6>> sets;
  std::vector<Vec6> vertex_scratch;
  MinkowskiScratch mink;      // s_j = 2: the sum's summands (docs/model.md §10a)
  TensionContinuation cont;   // Options::continuation: the previous rows' boundaries
  Vec6 req_center, req_half;  // the required wrench box (analyze_begin, analyze_end)
  // analyze_end's report at t_max of the quadrotors with one cable (quad_statics_each)
  std::vector<const QuadStaticsModel*> report_models;
  std::vector<double> report_t;
  std::vector<QuadStaticsState> report_states;
  std::vector<QuadrotorResult*> report_out;
};

Workspace::Workspace(const model::System& shape, const Options& options) : impl_(new Impl) {
  Impl& w = *impl_;
  w.options = options;
  w.n = shape.n();
  w.m = shape.m();
  w.payload = shape.payload.type;
  w.d = shape.payload.type == model::PayloadType::rigid ? 6 : 3;
  w.cable_quad.resize(static_cast<size_t>(w.m));
  w.on_quad.assign(static_cast<size_t>(w.n), {-1, -1});
  w.s.assign(static_cast<size_t>(w.n), 0);
  for (int i = 0; i < w.m; ++i) {
    const int j = shape.cables[static_cast<size_t>(i)].quadrotor;
    w.cable_quad[static_cast<size_t>(i)] = j;
    if (j < 0 || j >= w.n) {
      w.shape_ok = false;
      continue;
    }
    int& sj = w.s[static_cast<size_t>(j)];
    if (sj < 2) w.on_quad[static_cast<size_t>(j)][static_cast<size_t>(sj)] = i;
    ++sj;
  }
  for (int j = 0; j < w.n; ++j) {
    const int sj = w.s[static_cast<size_t>(j)];
    if (sj < 1 || sj > 2) w.shape_ok = false;
    if (sj != 1) w.all_single = false;
  }
  if (w.m < 1) w.shape_ok = false;
  w.models.resize(static_cast<size_t>(w.n));
  w.memos.resize(static_cast<size_t>(w.n));
  w.report_models.resize(static_cast<size_t>(w.n));
  w.report_t.resize(static_cast<size_t>(w.n));
  w.report_states.resize(static_cast<size_t>(w.n));
  w.report_out.resize(static_cast<size_t>(w.n));
  w.intervals.resize(static_cast<size_t>(w.n));
  if (options.continuation) w.cont.tracks.resize(static_cast<size_t>(w.n));
  Analysis& a = w.result;
  a.cables.resize(static_cast<size_t>(w.m));
  a.quadrotors.resize(static_cast<size_t>(w.n));
  for (int j = 0; j < w.n; ++j) {
    a.quadrotors[static_cast<size_t>(j)].cables = w.s[static_cast<size_t>(j)];
    if (w.s[static_cast<size_t>(j)] == 2) {
      a.quadrotors[static_cast<size_t>(j)].polygon.reserve(
          static_cast<size_t>(options.polygon_rays) + 8);
    }
  }
  a.wrench_set.dimension = w.d;
  if (w.all_single && w.shape_ok) a.wrench_set.facets.reserve(2 * binomial(w.m, w.d - 1));
  a.required_vertices.reserve(64);
  w.gens.resize(static_cast<size_t>(w.m));
  w.half.resize(static_cast<size_t>(w.m));
  w.tmin.resize(static_cast<size_t>(w.m));
  w.tmax.resize(static_cast<size_t>(w.m));
  w.zs.reserve(w.m);
  w.sets.resize(static_cast<size_t>(w.n));
  if (!w.all_single && w.shape_ok) {
    const int K = std::max(8, options.polygon_rays);
    w.mink.reserve(w.n, K);
    // The facet count of the sum (docs/wrench.md): reserved once from the work estimate, capped
    // so that a huge estimate does not reserve memory that the sum may never need.
    const WorkEstimate est = estimate_work(shape, options);
    a.wrench_set.facets.reserve(static_cast<size_t>(std::min(est.candidate_faces, 131072.0)) + 16);
  }
}

Workspace::~Workspace() {
  delete impl_;
}
Workspace::Workspace(Workspace&& o) noexcept : impl_(o.impl_) {
  o.impl_ = nullptr;
}
Workspace& Workspace::operator=(Workspace&& o) noexcept {
  if (this != &o) {
    delete impl_;
    impl_ = o.impl_;
    o.impl_ = nullptr;
  }
  return *this;
}
const Options& Workspace::options() const {
  return impl_->options;
}

void reset_continuation(Workspace& ws) {
  ws.impl().cont.reset();
}

void swap_continuation(Workspace& a, Workspace& b) {
  std::swap(a.impl().cont, b.impl().cont);
}

ContinuationCounts continuation_counts(const Workspace& ws) {
  const TensionContinuation& c = ws.impl().cont;
  return {c.hits, c.misses};
}

namespace {

bool payload_valid(const model::System& sys, int d) {
  const model::PayloadParams& p = sys.payload;
  if (!(std::isfinite(p.mass) && p.mass >= 0)) return false;
  if (!model::all_finite(p.orientation) || !model::all_finite(p.position)) return false;
  const model::Required& r = sys.required;
  if (!model::all_finite(r.external_force) || !model::all_finite(r.external_moment)) return false;
  if (!(model::all_finite(r.disturbance_force) && (r.disturbance_force.array() >= 0).all()))
    return false;
  if (!(model::all_finite(r.disturbance_moment) && (r.disturbance_moment.array() >= 0).all()))
    return false;
  if (d == 6) {
    if (!(std::isfinite(r.moment_scale) && r.moment_scale > 0)) return false;
    if (!model::all_finite(p.com)) return false;
    for (const Vec3& b : p.attachments)
      if (!model::all_finite(b)) return false;
  }
  return true;
}

/// The quadrotor report from its equilibrium `st` at the tensions of its cables.
void report_state(const QuadStaticsModel& q, const QuadStaticsState& st, QuadrotorResult& out) {
  const ThrustRange<double> H = thrust_range(st.mb, q.r, q.kappa, q.f_min, q.f_max);
  out.thrust_max = st.attitude_ok ? H.hi : 0.0;
  for (int k = 0; k < 4; ++k)
    out.propeller_forces_at_tension_max[static_cast<size_t>(k)] = st.fp[k];
  out.attitude = st.R;
}

/// Fills the quadrotor report at tensions t (N) of its cables.
void report_quadrotor(const QuadStaticsModel& q, const double* t, QuadrotorResult& out) {
  QuadStaticsState st;
  quad_statics(q, t, st);
  report_state(q, st, out);
}

}  // namespace

namespace {

/// Where analyze_begin left an analysis.
enum class Begun {
  done,      ///< decided already (an error): the result stands
  together,  ///< every quadrotor holds one cable and its model is built: tension_intervals next
  alone,     ///< analyze_end builds the models and computes the tension spaces one by one
};

/// The analysis of `sys` up to the tension spaces: the result cleared, the shape and the
/// parameters checked, the required wrench box, and with one cable on every quadrotor its statics
/// models (w.models), whose tension intervals the caller then computes into w.intervals.
Begun analyze_begin(const model::System& sys, Workspace::Impl& w) {
  Analysis& a = w.result;
  a.status = Status::error;
  a.error = ErrorCode::none;
  a.reason = InfeasibleReason::none;
  a.capacity_margin = -model::kInf;
  a.wrench_set.facets.clear();
  a.wrench_set.vertices.clear();
  a.wrench_set.candidate_count = 0;
  a.wrench_set.facets_listed = true;
  a.wrench_set.facets_pruned = 0;
  a.required_vertices.clear();
  a.required_center.setZero();
  a.limiting_facet = -1;
  a.limiting_vertex = -1;
  for (CableResult& c : a.cables)
    c = CableResult{};
  for (QuadrotorResult& q : a.quadrotors) {
    q.thrust_max = 0.0;
    q.propeller_forces_at_tension_max.fill(0.0);
    q.attitude.setIdentity();
    q.polygon.clear();
  }

  // Shape: the Workspace was sized for this (n, m, cable -> quadrotor map, payload type).
  bool shape = w.shape_ok && sys.n() == w.n && sys.m() == w.m && sys.payload.type == w.payload;
  for (int i = 0; shape && i < w.m; ++i)
    shape = sys.cables[static_cast<size_t>(i)].quadrotor == w.cable_quad[static_cast<size_t>(i)];
  if (shape && w.d == 6) {
    for (int i = 0; shape && i < w.m; ++i) {
      const int b = sys.cables[static_cast<size_t>(i)].attachment;
      shape = b >= 0 && b < static_cast<int>(sys.payload.attachments.size());
    }
  }
  if (!shape) {
    a.error = ErrorCode::bad_shape;
    return Begun::done;
  }
  if (!payload_valid(sys, w.d) || !(std::isfinite(sys.gravity) && sys.gravity > 0)) {
    a.error = ErrorCode::invalid_parameter;
    return Begun::done;
  }
  required_wrench(sys, w.d, w.req_center, w.req_half);
  a.required_center = w.req_center;
  required_box_vertices(w.d, w.req_center, w.req_half, a.required_vertices);

  // P -> H -> T, quadrotor by quadrotor. With one cable on every quadrotor the tension intervals
  // are computed together first (tension_intervals: their boundary refinements share vector
  // evaluations; the same values as tension_interval one by one). Should a model fail to build,
  // the loop below builds them again one by one and stops at the first that fails, as before.
  bool together = w.all_single;
  for (int j = 0; together && j < w.n; ++j) {
    const auto ju = static_cast<size_t>(j);
    together = build_statics_model(sys, j, w.on_quad[ju].data(), 1, w.models[ju], w.memos[ju]);
  }
  return together ? Begun::together : Begun::alone;
}

/// The rest of the analysis of `sys` once analyze_begin returned `together` or `alone` (and, for
/// `together`, w.intervals holds the quadrotors' tension intervals): T, W_a, gamma.
const Analysis& analyze_end(const model::System& sys, Workspace::Impl& w, bool together) {
  Analysis& a = w.result;
  const int d = w.d;
  const Vec6& center = w.req_center;
  const Vec6& half = w.req_half;
  bool empty = false;
  // The quadrotors with one cable and a non-empty interval, reported together at t_max after the
  // loop (quad_statics_each: the same values as report_quadrotor one by one).
  int single = 0;
  const auto report_singles = [&w, &single] {
    quad_statics_each(w.report_models.data(), w.report_t.data(), w.report_states.data(), single);
    for (int k = 0; k < single; ++k) {
      const auto ku = static_cast<size_t>(k);
      report_state(*w.report_models[ku], w.report_states[ku], *w.report_out[ku]);
    }
  };
  for (int j = 0; j < w.n; ++j) {
    const auto ju = static_cast<size_t>(j);
    const int sj = w.s[ju];
    QuadStaticsModel& q = w.models[ju];
    if (!together && !build_statics_model(sys, j, w.on_quad[ju].data(), sj, q, w.memos[ju])) {
      report_singles();  // the quadrotors before it reported, as one by one
      a.error = ErrorCode::invalid_parameter;
      return a;
    }
    QuadrotorResult& qr = a.quadrotors[ju];
    if (sj == 1) {
      const int i = w.on_quad[ju][0];
      const TensionInterval T = together ? w.intervals[ju] : tension_interval(q, w.options);
      CableResult& cr = a.cables[static_cast<size_t>(i)];
      cr.pieces = T.pieces;
      cr.certified = T.certified;
      cr.corrected = T.corrected;
      if (T.pieces == 0) {
        empty = true;
        continue;
      }
      cr.tension_min = T.lo;
      cr.tension_max = T.hi;
      cr.limit = T.limit;
      w.tmin[static_cast<size_t>(i)] = T.lo;
      w.tmax[static_cast<size_t>(i)] = T.hi;
      w.report_models[static_cast<size_t>(single)] = &q;
      w.report_t[static_cast<size_t>(single)] = T.hi;
      w.report_out[static_cast<size_t>(single++)] = &qr;
    } else {
      const TensionPolygon P = tension_polygon(q, w.options, qr.polygon, w.ps);
      if (P.empty) {
        for (int k = 0; k < 2; ++k) {  // emptiness, proven or not (docs/model.md §11 "Polygons")
          CableResult& cr = a.cables[static_cast<size_t>(w.on_quad[ju][static_cast<size_t>(k)])];
          cr.certified = P.certified;
          cr.corrected = P.corrected;
        }
        empty = true;
        continue;
      }
      // Per cable: the extremes of the polygon along its axis; the report at the vertex that
      // maximises t_a + t_b.
      size_t best = 0;
      for (size_t v = 1; v < qr.polygon.size(); ++v)
        if (qr.polygon[v].sum() > qr.polygon[best].sum()) best = v;
      for (int k = 0; k < 2; ++k) {
        const int i = w.on_quad[ju][static_cast<size_t>(k)];
        CableResult& cr = a.cables[static_cast<size_t>(i)];
        size_t vmax = 0;
        double lo = model::kInf;
        for (size_t v = 0; v < qr.polygon.size(); ++v) {
          lo = std::min(lo, qr.polygon[v][k]);
          if (qr.polygon[v][k] > qr.polygon[vmax][k]) vmax = v;
        }
        cr.tension_min = lo;
        cr.tension_max = qr.polygon[vmax][k];
        cr.pieces = 1;
        cr.certified = P.certified;  // the polygon's rays (docs/model.md §11 "Polygons")
        cr.corrected = P.corrected;
        const double cap = q.cable[static_cast<size_t>(k)].tension_cap;
        if (cr.tension_max >= cap - 10 * w.options.tension_tolerance) {
          cr.limit = Limit::cap;
        } else {
          Vec2 out = qr.polygon[vmax];
          out[k] += std::max(1e-6, 10 * w.options.tension_tolerance);
          cr.limit = limit_beyond(q, out.data());
        }
      }
      report_quadrotor(q, qr.polygon[best].data(), qr);
    }
  }
  report_singles();
  if (empty) {
    a.status = Status::infeasible;
    a.reason = InfeasibleReason::empty_tension_space;
    return a;
  }

  // T -> W_a.
  const model::Mat3& Rp = sys.payload.orientation;
  const double L = sys.required.moment_scale;
  for (int i = 0; i < w.m; ++i) {
    const auto iu = static_cast<size_t>(i);
    const model::Cable& c = sys.cables[iu];
    const Vec3 v = w.models[static_cast<size_t>(c.quadrotor)]
                       .cable[w.on_quad[static_cast<size_t>(c.quadrotor)][0] == i ? 0 : 1]
                       .v;
    const Vec3 xb = d == 6 ? Vec3(Rp * sys.payload.attachments[static_cast<size_t>(c.attachment)])
                           : Vec3::Zero();
    w.gens[iu] = wrench_generator_t<double>(d, v, xb, L);
  }
  WrenchSet& ws_out = a.wrench_set;
  if (w.all_single) {
    Vec6 c;
    segment_zonotope_t(w.gens.data(), w.tmin.data(), w.tmax.data(), w.m, c, w.half.data());
    const ZonotopeStatus zs = hyperplane_shifting(d, w.gens.data(), w.half.data(), w.m, c,
                                                  ws_out.facets, ws_out.candidate_count, w.zs);
    if (zs == ZonotopeStatus::flat) {
      a.status = Status::infeasible;
      a.reason = InfeasibleReason::flat_wrench_set;
      return a;
    }
    if (w.options.want_vertices) {
      const int vs = zonotope_vertices(d, w.gens.data(), w.half.data(), w.m, c, ws_out.facets,
                                       ws_out.vertices);
      if (vs == 1) {
        hull_vertices(d, ws_out.vertices, w.vertex_scratch);
        ws_out.vertices.swap(w.vertex_scratch);
      } else if (vs < 0) {
        ws_out.vertices.clear();
      }
    }
  } else {
    // Some s_j = 2: W_a = sum of segments and planar polygons, facets by the normal fans
    // (minkowski.hpp, docs/model.md §10a).
    MinkowskiScratch& ms = w.mink;
    ms.clear(d);
    for (int j = 0; j < w.n; ++j) {
      const auto ju = static_cast<size_t>(j);
      if (w.s[ju] == 1) {
        const auto iu = static_cast<size_t>(w.on_quad[ju][0]);
        add_segment(ms, w.gens[iu], w.tmin[iu], w.tmax[iu], j);
      } else {
        const Vec6& ga = w.gens[static_cast<size_t>(w.on_quad[ju][0])];
        const Vec6& gb = w.gens[static_cast<size_t>(w.on_quad[ju][1])];
        const std::vector<Vec2>& poly = a.quadrotors[ju].polygon;
        add_polygon(ms, ga, gb, poly.data(), static_cast<int>(poly.size()), j);
      }
    }
    // Margin only (sweeps): the limiting facet by branch and bound, docs/model.md §10c; its gamma,
    // facet and vertex are those of the full list below.
    const bool margin_only = !w.options.list_facets && !w.options.want_vertices;
    MinkowskiStatus st = MinkowskiStatus::ok;
    if (margin_only) {
      const MinkowskiMargin mm = minkowski_margin(ms, center, half);
      st = mm.status;
      ws_out.facets.clear();
      if (mm.found) ws_out.facets.push_back(mm.facet);
      ws_out.candidate_count = mm.candidates;
      ws_out.facets_listed = false;
      ws_out.facets_pruned = mm.pruned_branches + mm.pruned_candidates;
    } else {
      st = minkowski_facets(ms, ws_out.facets, ws_out.candidate_count);
    }
    if (st == MinkowskiStatus::flat) {
      a.status = Status::infeasible;
      a.reason = InfeasibleReason::flat_wrench_set;
      return a;
    }
    // Vertices for reports only (analyze --json), not on the sweep path: CGAL's pruned sum. In
    // 6-D CGAL's hull of more than kMaxHullPoints6 summed points takes from seconds to hours
    // (FlyCrane at K = 64: 262144 points), so the report then lists the exact facets alone.
    constexpr double kMaxHullPoints6 = 1000;
    double points = 1;
    for (int j = 0; j < w.n; ++j) {
      points *=
          w.s[static_cast<size_t>(j)] == 1 ? 2.0 : static_cast<double>(w.options.polygon_rays);
    }
    ws_out.vertices_omitted = w.options.want_vertices && d == 6 && points > kMaxHullPoints6;
    if (w.options.want_vertices && !ws_out.vertices_omitted) {
      for (int j = 0; j < w.n; ++j) {
        const auto ju = static_cast<size_t>(j);
        std::vector<Vec6>& set = w.sets[ju];
        set.clear();
        if (w.s[ju] == 1) {
          const auto iu = static_cast<size_t>(w.on_quad[ju][0]);
          set.push_back(w.tmin[iu] * w.gens[iu]);
          set.push_back(w.tmax[iu] * w.gens[iu]);
        } else {
          const Vec6& ga = w.gens[static_cast<size_t>(w.on_quad[ju][0])];
          const Vec6& gb = w.gens[static_cast<size_t>(w.on_quad[ju][1])];
          for (const Vec2& t : a.quadrotors[ju].polygon)
            set.push_back(t.x() * ga + t.y() * gb);
        }
      }
      if (minkowski_sum_vertices(d, w.sets, ws_out.vertices) != HullStatus::ok)
        ws_out.vertices.clear();
    }
  }

  // W_a -> gamma.
  const Margin mg = capacity_margin(d, ws_out.facets, center, half);
  if (!std::isfinite(mg.gamma)) {
    a.error = ErrorCode::invalid_parameter;
    return a;
  }
  a.capacity_margin = mg.gamma;
  a.limiting_facet = mg.facet;
  a.limiting_vertex = mg.vertex;
  a.status = Status::ok;
  return a;
}

/// The tension intervals of a Workspace's quadrotors after analyze_begin returned `b`.
void intervals_alone(Workspace::Impl& w, Begun b) {
  if (b == Begun::together) {
    tension_intervals(w.models.data(), w.n, w.options, w.intervals.data(),
                      w.options.continuation ? &w.cont : nullptr);
  } else if (b == Begun::alone && w.options.continuation) {
    w.cont.reset();  // the next row has no previous one to continue from
  }
}

}  // namespace

const Analysis& analyze(const model::System& sys, Workspace& ws) {
  Workspace::Impl& w = ws.impl();
  const Begun b = analyze_begin(sys, w);
  if (b == Begun::done) return w.result;
  intervals_alone(w, b);
  return analyze_end(sys, w, b == Begun::together);
}

std::array<const Analysis*, 2> analyze_pair(const model::System& sys_a, Workspace& ws_a,
                                            const model::System& sys_b, Workspace& ws_b) {
  Workspace::Impl& wa = ws_a.impl();
  Workspace::Impl& wb = ws_b.impl();
  const Begun ba = analyze_begin(sys_a, wa);
  const Begun bb = analyze_begin(sys_b, wb);
  // Together when both rows' quadrotors hold one cable each and fit in one group of lanes, with
  // the settings the tension intervals read alike. With continuation the two rows are
  // consecutive rows of a sweep that continue from ws_a's tracks (docs/model.md §11b): together,
  // both from the rows before the pair, the second extrapolated two rows on; otherwise one after
  // the other, the second from the first.
  const Options& oa = wa.options;
  const Options& ob = wb.options;
  const bool cont = oa.continuation;
  const bool joint = ba == Begun::together && bb == Begun::together &&
                     oa.continuation == ob.continuation &&
                     wa.n + wb.n <= FeasibilityLanes::kConfigs && (!cont || wa.n == wb.n) &&
                     oa.scan_points == ob.scan_points &&
                     oa.tension_tolerance == ob.tension_tolerance && oa.certify == ob.certify;
  if (joint) {
    std::array<const QuadStaticsModel*, FeasibilityLanes::kConfigs> q{};
    std::array<TensionInterval*, FeasibilityLanes::kConfigs> out{};
    std::size_t k = 0;
    for (Workspace::Impl* w : {&wa, &wb}) {
      for (std::size_t j = 0; j < w->models.size(); ++j, ++k) {
        q[k] = &w->models[j];
        out[k] = &w->intervals[j];
      }
    }
    if (cont) {
      tension_intervals(q.data(), wa.n + wb.n, oa, out.data(), &wa.cont, 2);
    } else {
      tension_intervals(q.data(), wa.n + wb.n, oa, out.data());
    }
  } else {
    intervals_alone(wa, ba);
    if (cont && ob.continuation) {
      std::swap(wa.cont, wb.cont);  // b continues from a's tracks
      intervals_alone(wb, bb);
      std::swap(wa.cont, wb.cont);
    } else {
      intervals_alone(wb, bb);
    }
  }
  const Analysis* ra =
      ba == Begun::done ? &wa.result : &analyze_end(sys_a, wa, ba == Begun::together);
  const Analysis* rb =
      bb == Begun::done ? &wb.result : &analyze_end(sys_b, wb, bb == Begun::together);
  return {ra, rb};
}

}  // namespace vacts::wrench
