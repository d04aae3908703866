// The design model of `vacts optimize` (include/vacts/optimize/design.hpp, docs/optimize.md):
// construction (row layout, design derivatives of the parameters), evaluation of designs, and the
// smooth constraint rows with their Jacobians. The rows themselves are DesignModel::Impl::rows
// (design_impl.hpp); the Ipopt problem is epigraph.cpp, the pipeline pipeline.cpp.
#include <memory>
#include <stdexcept>

#include "design_impl.hpp"

namespace vacts::optimize {

const char* to_string(Quantity q) {
  switch (q) {
    case Quantity::tension_min:
      return "tension_min";
    case Quantity::tension_max:
      return "tension_max";
    case Quantity::thrust_max:
      return "thrust_max";
    case Quantity::footprint:
      return "footprint";
  }
  return "?";
}

DesignModel::DesignModel(DesignSpec spec) : impl_(nullptr) {
  // Owned until the body has validated everything: a throw below must not leak the Impl (the
  // destructor does not run for a constructor that throws; found by LeakSanitizer).
  auto owner = std::make_unique<Impl>();
  Impl& I = *owner;
  I.spec = std::move(spec);
  const model::System& base = I.spec.base;
  I.nx = static_cast<int>(I.spec.variables.size());
  I.m = base.m();
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (I.nx < 1) bad("optimize: at least one design variable is needed");
  if (I.nx > kMaxDesignVariables)
    bad("optimize: at most " + std::to_string(kMaxDesignVariables) + " design variables");
  I.d = base.payload.type == model::PayloadType::rigid ? 6 : 3;
  if (I.d == 3 && (I.m < 3 || I.m > 64)) bad("optimize: needs 3 to 64 cables (3-D wrench space)");
  if (I.d == 6 && (I.m < 6 || I.m > 12))
    bad("optimize: a rigid payload needs 6 to 12 cables (6-D wrench space)");
  if (I.d == 6) {
    for (const model::Cable& c : base.cables) {
      if (c.attachment < 0 || c.attachment >= static_cast<int>(base.payload.attachments.size()))
        bad("optimize: a cable names a payload attachment that does not exist");
    }
    if (!(std::isfinite(base.required.moment_scale) && base.required.moment_scale > 0))
      bad("optimize: required.moment_scale must be positive");
  }
  if (I.d == 6 && !(base.required.disturbance_moment.array() == 0.0).all())
    bad("optimize: a disturbance moment box is not in the smooth formulation");
  if (base.n() != I.m) bad("optimize: needs one cable per quadrotor (s_j = 1)");
  I.cable_of_quad.assign(static_cast<std::size_t>(base.n()), -1);
  for (int i = 0; i < I.m; ++i) {
    const int j = base.cables[static_cast<std::size_t>(i)].quadrotor;
    if (j < 0 || j >= base.n() || I.cable_of_quad[static_cast<std::size_t>(j)] >= 0)
      bad("optimize: needs one cable per quadrotor (s_j = 1)");
    I.cable_of_quad[static_cast<std::size_t>(j)] = i;
  }
  for (const DesignVariable& v : I.spec.variables) {
    if (!(std::isfinite(v.lower) && std::isfinite(v.upper) && v.lower <= v.upper))
      bad("optimize: variable " + v.path + ": bounds must be finite with lower <= upper");
  }
  I.C = I.spec.operating.empty() ? 1 : static_cast<int>(I.spec.operating.size());
  // Facets: generator pairs (3-D) or 5-subsets (6-D) in the lexicographic order of the wrench
  // area's hyperplane shifting (wrench::next_combination), so facet j names the same subset.
  if (I.m >= 2) {
    int c[2] = {0, 1};
    do {
      I.pair_index.emplace_back(c[0], c[1]);
    } while (wrench::next_combination(c, 2, I.m));
  }
  for (int a = 0; a < base.n(); ++a) {
    for (int b = a + 1; b < base.n(); ++b)
      I.qpair_index.emplace_back(a, b);
  }
  I.pairs = static_cast<int>(I.pair_index.size());
  if (I.d == 6) {
    std::array<int, 5> c{0, 1, 2, 3, 4};
    do {
      I.subset_index.push_back(c);
    } while (wrench::next_combination(c.data(), 5, I.m));
  }
  I.facets = I.d == 3 ? I.pairs : static_cast<int>(I.subset_index.size());
  I.qpairs = static_cast<int>(I.qpair_index.size());

  Eigen::VectorXd x0(I.nx);
  for (int k = 0; k < I.nx; ++k)
    x0[k] = I.spec.variables[static_cast<std::size_t>(k)].initial;

  // Per configuration: a System to write into, and the constant derivative of the leg parameters
  // with respect to the design variables (setters are affine in the file value: one unit probe).
  I.cfg.resize(static_cast<std::size_t>(I.C));
  bool any_disturbance = false;
  std::vector<bool> has_effect(static_cast<std::size_t>(I.nx), false);
  for (int c = 0; c < I.C; ++c) {
    Impl::Config& K = I.cfg[static_cast<std::size_t>(c)];
    K.sys = base;
    K.shape.resize(static_cast<std::size_t>(I.m));
    K.pd.resize(static_cast<std::size_t>(I.m));
    K.pa.resize(static_cast<std::size_t>(I.m));
    K.md.resize(static_cast<std::size_t>(I.m));
    K.ma.resize(static_cast<std::size_t>(I.m));
    K.iv.resize(static_cast<std::size_t>(I.m));
    K.tmin_d.resize(static_cast<std::size_t>(I.m));
    K.tmax_d.resize(static_cast<std::size_t>(I.m));
    K.tmin_a.resize(static_cast<std::size_t>(I.m));
    K.tmax_a.resize(static_cast<std::size_t>(I.m));
    K.dleg.assign(static_cast<std::size_t>(I.m), Eigen::MatrixXd::Zero(kStaticsParamCount, I.nx));
    K.dpay = Eigen::MatrixXd::Zero(kPayloadCount, I.nx);
    model::System s0 = base;
    I.set_design(s0, x0, c);
    if (s0.payload.type != base.payload.type || s0.m() != I.m || s0.n() != base.n())
      bad("optimize: an operating configuration changes the system's shape");
    std::vector<StaticsParams<double>> p0(static_cast<std::size_t>(I.m));
    std::array<double, kPayloadCount> q0{};
    StaticsShape sh;
    for (int i = 0; i < I.m; ++i) {
      wrench::extract_statics_params(s0, s0.cables[static_cast<std::size_t>(i)].quadrotor, i, p0[i],
                                     K.shape[i]);
    }
    extract_payload(s0, q0);
    if (q0[kDistForce] != 0.0 || q0[kDistForce + 1] != 0.0 || q0[kDistForce + 2] != 0.0)
      any_disturbance = true;
    for (int k = 0; k < I.nx; ++k) {
      Eigen::VectorXd x1 = x0;
      x1[k] += 1.0;
      model::System s1 = base;
      I.set_design(s1, x1, c);
      for (int i = 0; i < I.m; ++i) {
        StaticsParams<double> p1;
        wrench::extract_statics_params(s1, s1.cables[static_cast<std::size_t>(i)].quadrotor, i, p1,
                                       sh);
        for (int e = 0; e < kStaticsParamCount; ++e) {
          const double d =
              (std::isfinite(p1[e]) && std::isfinite(p0[i][e])) ? p1[e] - p0[i][e] : 0.0;
          K.dleg[i](e, k) = d;
          if (d != 0.0) has_effect[k] = true;
        }
      }
      std::array<double, kPayloadCount> q1{};
      extract_payload(s1, q1);
      for (int e = 0; e < kPayloadCount; ++e) {
        K.dpay(e, k) = q1[e] - q0[e];
        if (K.dpay(e, k) != 0.0) has_effect[k] = true;
      }
    }
  }
  for (int k = 0; k < I.nx; ++k) {
    if (!has_effect[static_cast<std::size_t>(k)]) {
      bad("optimize: variable " + I.spec.variables[static_cast<std::size_t>(k)].path +
          " changes nothing the capacity margin depends on (or every operating configuration "
          "overrides it)");
    }
  }
  I.V = any_disturbance ? 8 : 1;

  // Row layout per configuration: epigraph, footprint, distance, bounds.
  I.epi_rows = I.facets * 2 * I.V;
  I.foot_rows = std::isfinite(I.spec.constraints.footprint_radius) ? base.n() : 0;
  I.dist_rows = I.spec.constraints.min_distance > 0.0 ? I.qpairs : 0;
  for (int b = 0; b < static_cast<int>(I.spec.constraints.bounds.size()); ++b) {
    const QuantityBound& qb = I.spec.constraints.bounds[static_cast<std::size_t>(b)];
    const int count = (qb.quantity == Quantity::tension_min || qb.quantity == Quantity::tension_max)
                          ? I.m
                          : base.n();
    if (qb.index >= count) bad("optimize: bound " + qb.label + ": index out of range");
    for (int e = 0; e < count; ++e) {
      if (qb.index >= 0 && e != qb.index) continue;
      if (std::isfinite(qb.lower)) I.bound_rows.push_back({b, e, false});
      if (std::isfinite(qb.upper)) I.bound_rows.push_back({b, e, true});
    }
  }
  I.rows_per_config =
      I.epi_rows + I.foot_rows + I.dist_rows + static_cast<int>(I.bound_rows.size());
  I.lifted_rows = I.m * 2 * kLegConstraints + 2 * I.m;
  I.lifted_per_config = I.rows_per_config + I.lifted_rows;
  if (I.nx + 1 + 2 * I.m > kDirections) {
    bad("optimize: too many design variables and cables for the lifted formulation (need "
        "variables + 1 + 2 x cables <= 32)");
  }
  for (int c = 0; c < I.C; ++c) {
    Impl::Config& K = I.cfg[static_cast<std::size_t>(c)];
    K.rows_d.resize(static_cast<std::size_t>(I.rows_per_config));
    K.rows_a.resize(static_cast<std::size_t>(I.lifted_per_config));
    K.tlo_a.resize(static_cast<std::size_t>(I.m));
    K.thi_a.resize(static_cast<std::size_t>(I.m));
    const std::string cs = "c" + std::to_string(c) + " ";
    for (int fi = 0; fi < I.facets; ++fi) {
      std::string set;
      if (I.d == 3) {
        set = std::to_string(I.pair_index[static_cast<std::size_t>(fi)].first) + "," +
              std::to_string(I.pair_index[static_cast<std::size_t>(fi)].second);
      } else {
        for (int e : I.subset_index[static_cast<std::size_t>(fi)])
          set += (set.empty() ? "" : ",") + std::to_string(e);
      }
      for (const char* sg : {"+", "-"}) {
        std::string facet = cs;
        facet.append("margin facet(").append(set).append(",").append(sg).append(") vertex ");
        for (int k = 0; k < I.V; ++k) {
          I.names.push_back(facet + std::to_string(k));
        }
      }
    }
    const std::size_t epi_end = I.names.size();
    for (std::size_t r = epi_end - static_cast<std::size_t>(I.epi_rows); r < epi_end; ++r)
      I.lifted_names.push_back(I.names[r]);
    static const char* kLegNames[kLegConstraints] = {"propeller 0 <= f_max", "propeller 1 <= f_max",
                                                     "propeller 2 <= f_max", "propeller 3 <= f_max",
                                                     "propeller 0 >= f_min", "propeller 1 >= f_min",
                                                     "propeller 2 >= f_min", "propeller 3 >= f_min",
                                                     "winch torque",         "tension cap"};
    for (int i = 0; i < I.m; ++i) {
      for (const char* end : {"tension_lo", "tension_hi"}) {
        for (int k = 0; k < kLegConstraints; ++k) {
          I.lifted_names.push_back(cs + "leg cable " + std::to_string(i) + " " + end + ": " +
                                   kLegNames[k]);
        }
      }
    }
    for (int i = 0; i < I.m; ++i)
      I.lifted_names.push_back(cs + "leg cable " + std::to_string(i) + " tension_lo <= tension_hi");
    for (int i = 0; i < I.m; ++i) {
      I.lifted_names.push_back(cs + "leg cable " + std::to_string(i) +
                               " tension_lo >= tension_min");
    }
    const std::size_t side_begin = I.names.size();
    for (int j = 0; j < I.foot_rows; ++j)
      I.names.push_back(cs + "footprint_radius quadrotor " + std::to_string(j));
    if (I.dist_rows > 0) {
      for (const auto& [a, b] : I.qpair_index) {
        I.names.push_back(cs + "min_distance quadrotors " + std::to_string(a) + "," +
                          std::to_string(b));
      }
    }
    for (const auto& br : I.bound_rows) {
      const QuantityBound& qb = I.spec.constraints.bounds[static_cast<std::size_t>(br.bound)];
      I.names.push_back(cs + qb.label + " [" + std::to_string(br.element) + "] " +
                        (br.upper ? "max" : "min"));
    }
    for (std::size_t r = side_begin; r < I.names.size(); ++r)
      I.lifted_names.push_back(I.names[r]);
  }
  impl_ = owner.release();
}

DesignModel::~DesignModel() {
  delete impl_;
}
DesignModel::DesignModel(DesignModel&& o) noexcept : impl_(o.impl_) {
  o.impl_ = nullptr;
}
DesignModel& DesignModel::operator=(DesignModel&& o) noexcept {
  std::swap(impl_, o.impl_);
  return *this;
}
const DesignSpec& DesignModel::spec() const {
  return impl_->spec;
}
int DesignModel::variable_count() const {
  return impl_->nx;
}
const char* DesignModel::formulation() const {
  return impl_->d == 6 ? "smooth_6d" : "smooth_3d";
}
int DesignModel::config_count() const {
  return impl_->C;
}
int DesignModel::constraint_count() const {
  return impl_->C * impl_->rows_per_config;
}
const std::vector<std::string>& DesignModel::constraint_names() const {
  return impl_->names;
}

model::System DesignModel::system_at(const Eigen::VectorXd& x, int c) const {
  model::System s = impl_->spec.base;
  impl_->set_design(s, x, c);
  return s;
}

bool DesignModel::evaluate(const Eigen::VectorXd& x, std::vector<ConfigEvaluation>& out) {
  Impl& I = *impl_;
  I.load(x);
  out.assign(static_cast<std::size_t>(I.C), ConfigEvaluation{});
  bool all = true;
  for (int c = 0; c < I.C; ++c) {
    Impl::Config& K = I.cfg[static_cast<std::size_t>(c)];
    ConfigEvaluation& ev = out[static_cast<std::size_t>(c)];
    const bool ok = I.intervals(K, x);
    ev.limit.resize(static_cast<std::size_t>(I.m));
    ev.limit_min.resize(static_cast<std::size_t>(I.m));
    for (int i = 0; i < I.m; ++i) {
      ev.limit[i] = K.iv[i].ok ? limit_name(K.iv[i].hi_active) : "empty";
      ev.limit_min[i] = K.iv[i].ok ? limit_name(K.iv[i].lo_active) : "empty";
    }
    if (!ok) {
      all = false;
      ev.tension_min = K.tmin_d;
      ev.tension_max = K.tmax_d;
      continue;
    }
    ev.feasible = I.rows(K, K.pd, K.md, K.qd, K.tmin_d, K.tmax_d, 0.0, K.rows_d.data(), &ev);
    // keep limit names (rows() does not touch them)
    if (!ev.feasible) all = false;
  }
  return all;
}

bool DesignModel::constraints(const Eigen::VectorXd& x, double s, Eigen::VectorXd& g,
                              Eigen::MatrixXd* jac) {
  Impl& I = *impl_;
  I.load(x);
  const int R = I.rows_per_config;
  g.resize(Eigen::Index{I.C} * R);
  if (jac) jac->resize(Eigen::Index{I.C} * R, I.nx + 1);
  for (int c = 0; c < I.C; ++c) {
    Impl::Config& K = I.cfg[static_cast<std::size_t>(c)];
    if (!I.intervals(K, x)) return false;
    if (!jac) {
      if (!I.rows(K, K.pd, K.md, K.qd, K.tmin_d, K.tmax_d, s, K.rows_d.data(), nullptr))
        return false;
      for (int r = 0; r < R; ++r)
        g[c * R + r] = K.rows_d[r];
      continue;
    }
    if (!I.seed(K)) return false;
    Der ds = Der::Zero();
    ds[I.nx] = 1.0;
    const AD sa = make_ad(s, ds);
    if (!I.rows(K, K.pa, K.ma, K.qa, K.tmin_a, K.tmax_a, sa, K.rows_a.data(), nullptr))
      return false;
    for (int r = 0; r < R; ++r) {
      g[c * R + r] = K.rows_a[r].value();
      jac->row(c * R + r) = K.rows_a[r].derivatives().head(I.nx + 1).transpose();
    }
  }
  return true;
}

int DesignModel::lifted_constraint_count() const {
  return impl_->C * impl_->lifted_per_config;
}
int DesignModel::tension_variable_count() const {
  return impl_->C * 2 * impl_->m;
}
const std::vector<std::string>& DesignModel::lifted_constraint_names() const {
  return impl_->lifted_names;
}

bool DesignModel::lifted_constraints(const Eigen::VectorXd& x, double s, const Eigen::VectorXd& tau,
                                     Eigen::VectorXd& g, Eigen::MatrixXd* jac) {
  Impl& I = *impl_;
  I.load(x);
  const int R = I.lifted_per_config, m = I.m, nx = I.nx;
  const bool reduced = !I.bound_rows.empty();  // bound rows need the true tension intervals
  g.resize(Eigen::Index{I.C} * R);
  if (jac) jac->setZero(Eigen::Index{I.C} * R, nx + 1 + I.C * 2 * m);
  for (int c = 0; c < I.C; ++c) {
    Impl::Config& K = I.cfg[static_cast<std::size_t>(c)];
    if (reduced) {
      if (!I.intervals(K, x)) return false;
      if (!I.seed(K)) return false;
    } else {
      // Only the parameters' seeds are needed; the reduced tensions are unused placeholders.
      K.iv_x.resize(0);  // the placeholders overwrite the cached intervals
      for (int i = 0; i < m; ++i) {
        K.tmin_d[i] = K.tmax_d[i] = 0.0;
        K.iv[i].lo_active = -1;
        K.iv[i].hi_active = 9;
      }
      I.seed_parameters(K);
      for (int i = 0; i < m; ++i)
        K.tmin_a[i] = K.tmax_a[i] = AD(0.0, Der::Zero());
    }
    for (int i = 0; i < m; ++i) {
      Der dl = Der::Zero(), dh = Der::Zero();
      dl[nx + 1 + i] = 1.0;
      dh[nx + 1 + m + i] = 1.0;
      K.tlo_a[i] = make_ad(tau[c * 2 * m + i], dl);
      K.thi_a[i] = make_ad(tau[c * 2 * m + m + i], dh);
    }
    Der ds = Der::Zero();
    ds[nx] = 1.0;
    const AD sa = make_ad(s, ds);
    if (!I.rows(K, K.pa, K.ma, K.qa, K.tmin_a, K.tmax_a, sa, K.rows_a.data(), nullptr, &K.tlo_a,
                &K.thi_a))
      return false;
    for (int r = 0; r < R; ++r) {
      const AD& a = K.rows_a[static_cast<std::size_t>(r)];
      g[c * R + r] = a.value();
      if (!jac) continue;
      const Der& d = a.derivatives();
      for (int k = 0; k <= nx; ++k)
        (*jac)(c * R + r, k) = d[k];
      for (int k = 0; k < 2 * m; ++k)
        (*jac)(c * R + r, nx + 1 + c * 2 * m + k) = d[nx + 1 + k];
    }
  }
  return true;
}

}  // namespace vacts::optimize
