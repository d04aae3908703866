#include "support/finite_difference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace vacts::testing {

Eigen::MatrixXd numerical_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                   const Eigen::VectorXd& x, double step) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  Eigen::VectorXd xp = x, xm = x;
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const double h = step * std::max(1.0, std::abs(x[k]));
    xp[k] = x[k] + h;
    xm[k] = x[k] - h;
    J.col(k) = (f(xp) - f(xm)) / (xp[k] - xm[k]);
    xp[k] = x[k];
    xm[k] = x[k];
  }
  return J;
}

::testing::AssertionResult jacobian_matches(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    const Eigen::MatrixXd& analytic, double rel_tol, double abs_tol, double step) {
  const Eigen::MatrixXd fd = numerical_jacobian(f, x, step);
  if (fd.rows() != analytic.rows() || fd.cols() != analytic.cols()) {
    return ::testing::AssertionFailure() << "shape " << analytic.rows() << "x" << analytic.cols()
                                         << " vs finite differences " << fd.rows() << "x"
                                         << fd.cols();
  }
  double worst = 0.0;
  Eigen::Index wi = 0, wj = 0;
  for (Eigen::Index i = 0; i < fd.rows(); ++i) {
    for (Eigen::Index j = 0; j < fd.cols(); ++j) {
      const double a = analytic(i, j), n = fd(i, j);
      if (!std::isfinite(a) || !std::isfinite(n)) {
        return ::testing::AssertionFailure() << "non-finite entry (" << i << "," << j << "): " << a
                                             << " vs " << n;
      }
      const double excess =
          std::abs(a - n) - (abs_tol + rel_tol * std::max(std::abs(a), std::abs(n)));
      if (excess > worst) {
        worst = excess;
        wi = i;
        wj = j;
      }
    }
  }
  if (worst > 0.0) {
    std::ostringstream os;
    os << "entry (" << wi << "," << wj << "): analytic " << analytic(wi, wj)
       << " vs finite difference " << fd(wi, wj) << " (rel_tol " << rel_tol << ", abs_tol "
       << abs_tol << ")";
    return ::testing::AssertionFailure() << os.str();
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult gradient_matches(const std::function<double(const Eigen::VectorXd&)>& f,
                                            const Eigen::VectorXd& x,
                                            const Eigen::VectorXd& analytic, double rel_tol,
                                            double abs_tol, double step) {
  auto vf = [&f](const Eigen::VectorXd& y) {
    Eigen::VectorXd r(1);
    r[0] = f(y);
    return r;
  };
  return jacobian_matches(vf, x, analytic.transpose(), rel_tol, abs_tol, step);
}

unsigned test_seed(unsigned fallback) {
  if (const char* s = std::getenv("VACTS_SEED")) return static_cast<unsigned>(std::strtoul(s, nullptr, 10));
  return fallback;
}

}  // namespace vacts::testing
