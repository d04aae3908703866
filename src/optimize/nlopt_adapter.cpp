// The NLopt adapter for the global stage: DIRECT-L, CRS2, or a deterministic Halton sample. Every
// evaluation is recorded so that the best distinct points can seed the local (Ipopt) solves.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlopt.hpp>
#include <numeric>
#include <stdexcept>

#include "nlopt_status.hpp"
#include "vacts/optimize/solver.hpp"

namespace vacts::optimize {

const char* to_string(GlobalAlgorithm a) {
  switch (a) {
    case GlobalAlgorithm::none:
      return "none";
    case GlobalAlgorithm::direct_l:
      return "direct_l";
    case GlobalAlgorithm::crs2:
      return "crs2";
    case GlobalAlgorithm::halton:
      return "halton";
  }
  return "none";
}

bool parse_global_algorithm(const std::string& text, GlobalAlgorithm& out) {
  for (GlobalAlgorithm a : {GlobalAlgorithm::none, GlobalAlgorithm::direct_l, GlobalAlgorithm::crs2,
                            GlobalAlgorithm::halton}) {
    if (text == to_string(a)) {
      out = a;
      return true;
    }
  }
  return false;
}

void halton_point(std::uint64_t index, int dim, double* out) {
  static constexpr int kPrimes[32] = {2,  3,  5,  7,   11,  13,  17,  19,  23,  29, 31,
                                      37, 41, 43, 47,  53,  59,  61,  67,  71,  73, 79,
                                      83, 89, 97, 101, 103, 107, 109, 113, 127, 131};
  for (int d = 0; d < dim && d < 32; ++d) {
    // Radical inverse of index+1 in base p (van der Corput): skips the all-zero first point.
    const std::uint64_t p = static_cast<std::uint64_t>(kPrimes[d]);
    double f = 1.0, r = 0.0;
    for (std::uint64_t i = index + 1; i > 0; i /= p) {
      f /= static_cast<double>(p);
      r += f * static_cast<double>(i % p);
    }
    out[d] = r;
  }
}

namespace {

struct Recorder {
  const std::function<double(const Eigen::VectorXd&)>* f = nullptr;
  std::vector<Candidate> seen;
  Eigen::VectorXd x;
  double eval(const double* p, std::size_t n) {
    x = Eigen::Map<const Eigen::VectorXd>(p, static_cast<Eigen::Index>(n));
    double v = (*f)(x);
    // A non-finite value would break DIRECT's Lipschitz estimates: treat it as very bad instead.
    if (!std::isfinite(v)) v = 1e30;
    seen.push_back({x, v});
    return v;
  }
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  return static_cast<Recorder*>(data)->eval(x, n);
}

}  // namespace

GlobalResult global_search(const std::function<double(const Eigen::VectorXd&)>& objective,
                           const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           const GlobalSettings& settings) {
  GlobalResult out;
  const auto t0 = std::chrono::steady_clock::now();
  const int n = static_cast<int>(lower.size());
  if (upper.size() != n || n == 0 || !(lower.array() <= upper.array()).all() ||
      !lower.allFinite() || !upper.allFinite()) {
    out.status = "INVALID_ARGS";
    return out;
  }
  Recorder rec;
  rec.f = &objective;
  const int budget = std::max(1, settings.evaluations);
  rec.seen.reserve(static_cast<std::size_t>(budget) + 16);

  if (settings.algorithm == GlobalAlgorithm::halton ||
      settings.algorithm == GlobalAlgorithm::none) {
    std::vector<double> u(static_cast<std::size_t>(n)), p(static_cast<std::size_t>(n));
    for (int k = 0; k < budget; ++k) {
      halton_point(static_cast<std::uint64_t>(k), n, u.data());
      for (int d = 0; d < n; ++d)
        p[d] = lower[d] + u[d] * (upper[d] - lower[d]);
      rec.eval(p.data(), static_cast<std::size_t>(n));
    }
    out.status = "SAMPLED";
  } else {
    nlopt::opt opt(
        settings.algorithm == GlobalAlgorithm::direct_l ? nlopt::GN_DIRECT_L : nlopt::GN_CRS2_LM,
        static_cast<unsigned>(n));
    nlopt::srand(settings.seed);
    std::vector<double> lb(lower.data(), lower.data() + n), ub(upper.data(), upper.data() + n);
    // Degenerate (fixed) coordinates confuse DIRECT's box division: widen them invisibly.
    for (int d = 0; d < n; ++d)
      if (!(ub[d] > lb[d])) ub[d] = lb[d] + 1e-12;
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    opt.set_min_objective(nlopt_objective, &rec);
    opt.set_maxeval(budget);
    std::vector<double> x(static_cast<std::size_t>(n));
    for (int d = 0; d < n; ++d)
      x[d] = 0.5 * (lb[d] + ub[d]);
    double fx = 0.0;
    nlopt::result r = nlopt::FAILURE;
    try {
      r = opt.optimize(x, fx);
    } catch (const nlopt::roundoff_limited&) {
      r = nlopt::ROUNDOFF_LIMITED;
    } catch (const nlopt::forced_stop&) {
      r = nlopt::FORCED_STOP;
    } catch (const std::invalid_argument&) {
      r = nlopt::INVALID_ARGS;
    } catch (const std::bad_alloc&) {
      r = nlopt::OUT_OF_MEMORY;
    } catch (const std::runtime_error&) {
      r = nlopt::FAILURE;
    }
    out.status = nlopt_status_text(r);
  }
  out.evaluations = static_cast<int>(rec.seen.size());

  // Best distinct points: sort by value, keep a point if it is far from every point kept so far.
  std::vector<std::size_t> order(rec.seen.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return rec.seen[a].value < rec.seen[b].value;
  });
  const Eigen::VectorXd span = (upper - lower).cwiseMax(1e-300);
  const double min_sep = 0.05 * std::sqrt(static_cast<double>(n));
  const int starts = std::max(1, settings.starts);
  for (std::size_t k : order) {
    if (static_cast<int>(out.starts.size()) >= starts) break;
    bool distinct = true;
    for (const Candidate& c : out.starts) {
      if (((rec.seen[k].x - c.x).cwiseQuotient(span)).norm() < min_sep) {
        distinct = false;
        break;
      }
    }
    if (distinct) out.starts.push_back(rec.seen[k]);
  }
  if (!out.starts.empty()) {
    out.best_x = out.starts.front().x;
    out.best_value = out.starts.front().value;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace vacts::optimize
