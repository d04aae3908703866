// Manipulability index (eq:manipulability, eq:normJ) against closed forms and against a second
// computation from the finite-difference Jacobian of the geometric model (eq:GM).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>

#include "support/finite_difference.hpp"
#include "vacts/dynamics/manipulability.hpp"
#include "vacts/model/frames.hpp"

namespace {

using vacts::model::System;
constexpr double kDeg = std::numbers::pi / 180.0;

System point_mass_system(const std::vector<double>& azimuths_deg,
                         const std::vector<double>& inclinations_deg,
                         const std::vector<double>& lengths) {
  System sys;
  sys.has_winch = true;
  sys.payload.mass = 1.0;
  sys.payload.attachments = {vacts::model::Vec3::Zero()};
  for (size_t i = 0; i < azimuths_deg.size(); ++i) {
    sys.quadrotors.emplace_back();
    vacts::model::Cable c;
    c.quadrotor = static_cast<int>(i);
    c.azimuth = azimuths_deg[i] * kDeg;
    c.inclination = inclinations_deg[i] * kDeg;
    c.length = lengths[i];
    sys.cables.push_back(c);
  }
  return sys;
}

// Geometric model eq:GM for a point mass with frozen quadrotor attitudes (the attachment offset is
// then a constant and drops out of every derivative): quadrotor points q_i = x_p + l_i u_i.
// Input [x_p, phi_1, theta_1, ..., l_1..l_m] -> output [q_1, ..., q_m].
Eigen::VectorXd geometric(const Eigen::VectorXd& x, int m) {
  Eigen::VectorXd q(3 * m);
  for (int i = 0; i < m; ++i) {
    q.segment<3>(3 * Eigen::Index{i}) =
        x.head<3>() + x[3 + 2 * m + i] * vacts::model::cable_unit(x[3 + 2 * i], x[4 + 2 * i]);
  }
  return q;
}

// Second method: from the finite-difference Jacobian [A, U] of the geometric model,
// w_s = product of the top r singular values of diag(1,1,1,l,l,...) A^+ [I, -U] (or A^+).
double manipulability_fd(const System& sys, bool variable_lengths) {
  const int m = sys.m();
  Eigen::VectorXd x(3 + 3 * m);
  x.head<3>().setZero();
  for (int i = 0; i < m; ++i) {
    x[3 + 2 * i] = sys.cables[i].azimuth;
    x[4 + 2 * i] = sys.cables[i].inclination;
    x[3 + 2 * m + i] = sys.cables[i].length;
  }
  const Eigen::MatrixXd JA = vacts::testing::numerical_jacobian(
      [m](const Eigen::VectorXd& v) { return geometric(v, m); }, x);
  const Eigen::MatrixXd A = JA.leftCols(3 + 2 * m);
  const Eigen::MatrixXd U = JA.rightCols(m);  // d q / d l = u_i in the rows of cable i
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Identity(3 * Eigen::Index{m}, 3 * Eigen::Index{m});
  if (variable_lengths) {
    rhs.conservativeResize(3 * Eigen::Index{m}, 4 * Eigen::Index{m});
    rhs.rightCols(m) = -U;
  }
  // Pseudo-inverse by SVD (a different decomposition from the code's complete orthogonal one).
  Eigen::JacobiSVD<Eigen::MatrixXd> svdA(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  Eigen::VectorXd sinv = svdA.singularValues();
  for (Eigen::Index k = 0; k < sinv.size(); ++k)
    sinv[k] = sinv[k] > 1e-9 ? 1.0 / sinv[k] : 0.0;
  Eigen::MatrixXd J = svdA.matrixV() * sinv.asDiagonal() * svdA.matrixU().transpose() * rhs;
  for (int i = 0; i < m; ++i)
    J.middleRows(3 + 2 * i, 2) *= sys.cables[i].length;
  const int r = std::min(3 * m, 3 + 2 * m);
  if (3 + 2 * m <= J.cols() && r == 3 + 2 * m)
    return std::sqrt((J * J.transpose()).determinant());  // the definition of docs/model.md §6
  Eigen::JacobiSVD<Eigen::MatrixXd> svdJ(J);
  double w = 1.0;
  for (int k = 0; k < r; ++k)
    w *= svdJ.singularValues()[k];
  return w;
}

// Closed form, m = 3 (derived by rotating each cable's rows into [e_phi, e_theta, u_i]):
// |det A| = |det [u_1 u_2 u_3]| prod l_i^2 sin(theta_i), so the ACTS index is
// w_s = prod l_i^2 / |det A| = 1 / (|det [u_1 u_2 u_3]| prod sin(theta_i)),
// and det(I + U U^T) = det(I_m + U^T U) = 2^m gives the VACTS index 2^{m/2} times the ACTS one.
TEST(Manipulability, SymmetricThreeCablesClosedForm) {
  for (double theta_deg : {20.0, 35.0, 50.0, 65.0, 80.0}) {
    const System sys =
        point_mass_system({0, 120, -120}, {theta_deg, theta_deg, theta_deg}, {1.0, 1.0, 1.0});
    const double ct = std::cos(theta_deg * kDeg), st = std::sin(theta_deg * kDeg);
    // det [u1 u2 u3] = cos(theta) sin^2(theta) * 3 sqrt(3) / 2 for azimuths 0, 120, -120 deg.
    const double acts = 1.0 / (ct * st * st * 1.5 * std::sqrt(3.0) * st * st * st);
    // Tolerance: both sides are a handful of floating-point operations on O(1) numbers; 1e-10
    // relative covers the SVD's backward error (~1e-15 times the condition number, < 1e3 here).
    EXPECT_NEAR(vacts::dynamics::manipulability(sys, false), acts, 1e-10 * acts) << theta_deg;
    EXPECT_NEAR(vacts::dynamics::manipulability(sys, true), std::pow(2.0, 1.5) * acts, 1e-10 * acts)
        << theta_deg;
  }
}

TEST(Manipulability, LengthsDoNotChangeTheThreeCableIndex) {
  // The closed form above does not depend on l_i: the normalisation of eq:normJ removes it.
  const System a = point_mass_system({10, 130, -100}, {40, 55, 62}, {1.0, 1.0, 1.0});
  const System b = point_mass_system({10, 130, -100}, {40, 55, 62}, {0.4, 2.5, 1.7});
  const double wa = vacts::dynamics::manipulability(a, true);
  EXPECT_NEAR(vacts::dynamics::manipulability(b, true), wa, 1e-10 * wa);
}

TEST(Manipulability, RandomConfigurationsAgreeWithFiniteDifferences) {
  const unsigned seed = vacts::testing::test_seed(20261214u);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> az(-180.0, 180.0), inc(15.0, 75.0), len(0.5, 2.0);
  for (int m : {1, 2, 3, 4, 6}) {
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<double> a, t, l;
      for (int i = 0; i < m; ++i) {
        a.push_back(az(rng));
        t.push_back(inc(rng));
        l.push_back(len(rng));
      }
      const System sys = point_mass_system(a, t, l);
      for (bool vl : {false, true}) {
        const double w = vacts::dynamics::manipulability(sys, vl);
        const double ref = manipulability_fd(sys, vl);
        // Finite differences of the geometric model are exact to ~1e-10 (central differences,
        // smooth trig functions, see support/finite_difference.hpp); the index is a product of up
        // to 18 singular values, each carrying that relative error times the condition number of
        // A (random configurations: below ~1e3), hence 1e-5 relative.
        EXPECT_NEAR(w, ref, 1e-5 * std::abs(ref)) << "m=" << m << " variable=" << vl;
        EXPECT_GT(w, 0.0);
      }
    }
  }
}

TEST(Manipulability, SingularConfigurationsGiveZero) {
  // Vertical cable: C_i's first column vanishes (phi undefined), A loses rank.
  EXPECT_EQ(vacts::dynamics::manipulability(
                point_mass_system({0, 120, -120}, {0, 50, 50}, {1, 1, 1}), true),
            0.0);
  // All cables horizontal: det [u1 u2 u3] = 0, the vertical payload motion is not controlled.
  EXPECT_EQ(vacts::dynamics::manipulability(
                point_mass_system({0, 120, -120}, {90, 90, 90}, {1, 1, 1}), false),
            0.0);
}

TEST(Manipulability, NotApplicableGivesNaN) {
  System rigid = point_mass_system({0, 120, -120}, {50, 50, 50}, {1, 1, 1});
  rigid.payload.type = vacts::model::PayloadType::rigid;
  EXPECT_TRUE(std::isnan(vacts::dynamics::manipulability(rigid, true)));
  System shared = point_mass_system({0, 120, -120}, {50, 50, 50}, {1, 1, 1});
  shared.cables[2].quadrotor = 1;  // s_2 = 2 and quadrotor 2 has no cable
  shared.quadrotors.pop_back();
  EXPECT_TRUE(std::isnan(vacts::dynamics::manipulability(shared, false)));
  System bad = point_mass_system({0, 120, -120}, {50, 50, 50}, {1, 1, 1});
  bad.cables[0].length = std::nan("");
  EXPECT_TRUE(std::isnan(vacts::dynamics::manipulability(bad, false)));
  EXPECT_TRUE(std::isnan(vacts::dynamics::manipulability(System{}, false)));
}

TEST(Manipulability, Counts) {
  // Comparison (iv) of the paper: 4n vs 4n + m control variables, 3n - m vs 4n - m reconfigurable.
  System sys = point_mass_system({0, 120, -120}, {50, 50, 50}, {1, 1, 1});
  EXPECT_EQ(vacts::dynamics::control_complexity(sys, false), 12);
  EXPECT_EQ(vacts::dynamics::control_complexity(sys, true), 15);
  EXPECT_EQ(vacts::dynamics::reconfigurable_variables(sys, false), 6);
  EXPECT_EQ(vacts::dynamics::reconfigurable_variables(sys, true), 9);
  sys.cables.push_back(sys.cables[0]);  // a second cable on quadrotor 0: n = 3, m = 4
  EXPECT_EQ(vacts::dynamics::control_complexity(sys, true), 16);
  EXPECT_EQ(vacts::dynamics::reconfigurable_variables(sys, false), 5);
  EXPECT_EQ(vacts::dynamics::reconfigurable_variables(sys, true), 8);
}

}  // namespace
