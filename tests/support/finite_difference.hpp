#pragma once
// A reusable finite-difference checker for every Jacobian and gradient of the project.
//
// Central differences with step h_k = step * max(1, |x_k|): truncation error O(h^2 f''') and
// round-off O(eps f / h); with step = 1e-6 both are around 1e-10 relative for smooth O(1) functions,
// so a relative tolerance of 1e-6 leaves three orders of margin.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <functional>
#include <string>

namespace vacts::testing {

/// Numerical Jacobian (rows = outputs, cols = inputs) of f at x by central differences.
Eigen::MatrixXd numerical_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                   const Eigen::VectorXd& x, double step = 1e-6);

/// Compares an analytic Jacobian with the numerical one entry by entry:
/// |J - J_fd| <= abs_tol + rel_tol * max(|J|, |J_fd|). Reports the worst entry on failure.
::testing::AssertionResult jacobian_matches(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    const Eigen::MatrixXd& analytic, double rel_tol = 1e-6, double abs_tol = 1e-8,
    double step = 1e-6);

/// Scalar-function convenience: gradient (as a row) against central differences.
::testing::AssertionResult gradient_matches(const std::function<double(const Eigen::VectorXd&)>& f,
                                            const Eigen::VectorXd& x,
                                            const Eigen::VectorXd& analytic, double rel_tol = 1e-6,
                                            double abs_tol = 1e-8, double step = 1e-6);

/// Seed for random tests: VACTS_SEED from the environment, or `fallback`. Printed by the caller.
unsigned test_seed(unsigned fallback);

}  // namespace vacts::testing
