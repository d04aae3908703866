// The templated geometry core (vacts/model/geometry.hpp, model/propeller.hpp; docs/model.md §1-§4):
// the double forms are the templates' values bit for bit, the AutoDiff forms carry derivatives
// that match central differences (tests/support's checker), and the areas that use the core
// (statics, kinematics, dynamics) agree with each other on the same configuration.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <thread>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "support/finite_difference.hpp"
#include "vacts/dynamics/dynamics.hpp"
#include "vacts/kinematics/kinematics.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/model/geometry.hpp"
#include "vacts/model/propeller.hpp"
#include "vacts/wrench/statics.hpp"

using namespace vacts;
using model::Mat3;
using model::Vec3;
using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

namespace {

AD var(double v, int i, int n) {
  return AD(v, Eigen::VectorXd::Unit(n, i));
}

Eigen::VectorXd values(const Eigen::Matrix<AD, Eigen::Dynamic, 1>& y) {
  Eigen::VectorXd v(y.size());
  for (Eigen::Index k = 0; k < y.size(); ++k)
    v[k] = y[k].value();
  return v;
}

Eigen::MatrixXd jac(const Eigen::Matrix<AD, Eigen::Dynamic, 1>& y, int n) {
  Eigen::MatrixXd J(y.size(), n);
  for (Eigen::Index k = 0; k < y.size(); ++k) {
    if (y[k].derivatives().size() == n) {
      J.row(k) = y[k].derivatives().transpose();
    } else {
      J.row(k).setZero();  // a constant: AutoDiff leaves its derivative vector empty
    }
  }
  return J;
}

template <class M>
Eigen::Matrix<typename M::Scalar, Eigen::Dynamic, 1> flat(const M& m) {
  Eigen::Matrix<typename M::Scalar, Eigen::Dynamic, 1> v(m.size());
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      v[c * m.rows() + r] = m(r, c);
  }
  return v;
}

// The tangent exit point and |d_perp| as functions of x = (rz, ry, rx, vb (3), a, rd).
template <class S>
Eigen::Matrix<S, Eigen::Dynamic, 1> exit_of(const Eigen::Matrix<S, Eigen::Dynamic, 1>& x,
                                            double side) {
  const model::Mat3T<S> Rw = model::mount_rotation_t(x[0], x[1], x[2]);
  const model::Vec3T<S> vb = model::Vec3T<S>(x[3], x[4], x[5]).normalized();
  const model::Vec3T<S> xw(S(0.01), S(-0.02), S(-0.03));
  S dp;
  const model::Vec3T<S> p = model::tangent_exit_point(Rw, xw, vb, x[6], x[7], S(side), dp);
  Eigen::Matrix<S, Eigen::Dynamic, 1> out(4);
  out << p, dp;
  return out;
}

}  // namespace

TEST(Geometry, DoubleFormsAreTheTemplatesBitForBit) {
  // frames.hpp's double functions and the templates instantiated with double: the tables are
  // compared byte for byte, so the two must be the same operations.
  for (int a = -8; a <= 8; ++a) {
    const double x = 0.41 * a, y = 0.29 * a + 0.1;
    EXPECT_TRUE(model::rot_x(x) == model::rot_x_t(x));
    EXPECT_TRUE(model::rot_y(x) == model::rot_y_t(x));
    EXPECT_TRUE(model::rot_z(x) == model::rot_z_t(x));
    EXPECT_TRUE(model::cable_unit(x, y) == model::cable_unit_t(x, y));
    model::WinchMount m;
    m.rot_z = x;
    m.rot_y = a % 2 ? 0.0 : y;
    m.rot_x = a % 3 ? 0.0 : -y;
    const Mat3 full = model::rot_z(x) * model::rot_y(m.rot_y) * model::rot_x(m.rot_x);
    EXPECT_TRUE(model::mount_rotation(m).isApprox(full, 1e-15));
  }
}

TEST(Geometry, RotationsAndCableUnitDerivativesMatchFiniteDifferences) {
  Eigen::VectorXd x(3);
  x << 0.7, -0.3, 0.25;
  auto f = [](const Eigen::VectorXd& y) -> Eigen::VectorXd {
    return flat(model::mount_rotation_t(y[0], y[1], y[2]));
  };
  const Eigen::Matrix<AD, Eigen::Dynamic, 1> R =
      flat(model::mount_rotation_t(var(x[0], 0, 3), var(x[1], 1, 3), var(x[2], 2, 3)));
  EXPECT_TRUE(vacts::testing::jacobian_matches(f, x, jac(R, 3)));
  // A zero angle keeps its derivative in AutoDiff (the double form skips that factor).
  Eigen::VectorXd x0(3);
  x0 << 0.7, 0.0, 0.0;
  const Eigen::Matrix<AD, Eigen::Dynamic, 1> R0 =
      flat(model::mount_rotation_t(var(0.7, 0, 3), var(0.0, 1, 3), var(0.0, 2, 3)));
  EXPECT_TRUE(vacts::testing::jacobian_matches(f, x0, jac(R0, 3)));
  EXPECT_GT(jac(R0, 3).col(1).norm(), 0.5);

  Eigen::VectorXd u(2);
  u << 2.1, 0.9;
  const model::Vec3T<AD> ua = model::cable_unit_t(var(u[0], 0, 2), var(u[1], 1, 2));
  Eigen::Matrix<AD, Eigen::Dynamic, 1> uv = ua;
  EXPECT_TRUE(jac(uv, 2).isApprox(model::cable_unit_jacobian(u[0], u[1]), 1e-15));
}

TEST(Geometry, AttitudeDerivativesMatchFiniteDifferences) {
  // R(f, psi) of Lee et al. 2010: x = (f (3), psi).
  Eigen::VectorXd x(4);
  x << 0.8, -1.3, 9.5, 0.6;
  auto f = [](const Eigen::VectorXd& y) -> Eigen::VectorXd {
    Mat3 R;
    EXPECT_TRUE(model::attitude_from_thrust(Vec3(y[0], y[1], y[2]), y[3], R));
    return flat(R);
  };
  model::Vec3T<AD> fa(var(x[0], 0, 4), var(x[1], 1, 4), var(x[2], 2, 4));
  const AD psi = var(x[3], 3, 4);
  model::Mat3T<AD> R;
  ASSERT_TRUE(model::attitude_from_thrust_t<AD>(fa, cos(psi), sin(psi), R));
  EXPECT_TRUE(vacts::testing::jacobian_matches(f, x, jac(flat(R), 4)));
}

TEST(Geometry, TangentExitDerivativesMatchFiniteDifferences) {
  // x_I and |d_perp| against (mount angles, cable direction, axial offset, drum radius), both
  // drum sides, a seeded sample away from the cable-along-the-axis singularity.
  const unsigned seed = vacts::testing::test_seed(5);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd x(8);
    x << 1.5 * U(rng), 0.3 * U(rng), 0.3 * U(rng), U(rng), U(rng), 1.0 + U(rng), 0.03 * U(rng),
        0.02 + 0.01 * U(rng);
    const double side = k % 2 ? 1.0 : -1.0;
    auto f = [side](const Eigen::VectorXd& y) -> Eigen::VectorXd { return exit_of(y, side); };
    Eigen::Matrix<AD, Eigen::Dynamic, 1> xa(8);
    for (int i = 0; i < 8; ++i)
      xa[i] = var(x[i], i, 8);
    const Eigen::Matrix<AD, Eigen::Dynamic, 1> ya = exit_of(xa, side);
    EXPECT_TRUE(values(ya).isApprox(f(x), 1e-15));
    EXPECT_TRUE(vacts::testing::jacobian_matches(f, x, jac(ya, 8), 1e-6, 1e-9)) << "case " << k;
    // The point lies on the drum circle of radius r_d about the axis, at axial position a.
    const Mat3 Rw = model::mount_rotation_t(x[0], x[1], x[2]);
    const Vec3 w = Rw.transpose() * (Vec3(values(ya).head<3>()) - Vec3(0.01, -0.02, -0.03));
    EXPECT_NEAR(w.x(), x[6], 1e-15);
    EXPECT_NEAR(std::hypot(w.y(), w.z()), x[7], 1e-15);
  }
}

TEST(Geometry, ComAndAllocationInverse) {
  // x_G of a quadrotor with two winches against the mass-weighted mean written out, and the
  // closed-form M^{-1} against Eigen's inverse of M.
  const Vec3 xQ(0.01, -0.02, -0.03), xA(0.005, 0.0, 0.01);
  const Vec3 xw[2] = {Vec3(0.03, 0.0, -0.04), Vec3(-0.03, 0.01, -0.04)};
  const Mat3 Rw[2] = {model::rot_z(0.3), model::rot_z(-1.2) * model::rot_y(0.2)};
  double mass = 0.0;
  const Vec3 xG = model::quadrotor_com_t(1.05, xQ, 0.15, xA, xw, Rw, 2, mass);
  const Vec3 ref = (1.05 * xQ + 0.15 * (xw[0] + Rw[0] * xA) + 0.15 * (xw[1] + Rw[1] * xA)) / 1.35;
  EXPECT_NEAR(mass, 1.35, 1e-15);
  EXPECT_TRUE(xG.isApprox(ref, 1e-15));
  for (double r : {0.1, 0.125, 0.3}) {
    for (double kappa : {0.005, 0.0152, 0.05}) {
      const Eigen::Matrix4d M = model::allocation_matrix(r, kappa);
      EXPECT_LT((model::allocation_inverse(r, kappa) - M.inverse()).cwiseAbs().maxCoeff(),
                1e-12 * M.inverse().cwiseAbs().maxCoeff());
      const Eigen::Vector4d w(12.0, 0.1, -0.2, 0.03);
      EXPECT_LT((model::allocation_inverse(r, kappa) * w -
                 model::propeller_forces(w[0], Eigen::Vector3d(w.tail<3>()), r, kappa))
                    .cwiseAbs()
                    .maxCoeff(),
                1e-12);
    }
  }
}

TEST(Geometry, StaticsKinematicsAndDynamicsAgreeOnTheExitPoint) {
  // The three areas call the same core: at a level attitude (R_j = I) the statics' x_I is the
  // kinematics' coincident point bit for bit, and the dynamics' winch lever is tau / t.
  model::System sys;
  sys.has_winch = true;
  sys.payload.mass = 1.0;
  for (int j = 0; j < 3; ++j) {
    model::QuadrotorSlot q;
    q.body.mass = 1.05;
    q.body.arm_length = 0.125;
    q.body.k_f = 3.55e-6;
    q.body.k_m = 5.4e-8;
    q.body.thrust_max = 4.5;
    q.winch.mass = 0.15;
    q.winch.drum_radius = 0.02;
    q.winch.torque_max = 0.6;
    q.winch.axial_offset = 0.02 * (j - 1);
    q.winch.side = j == 1 ? -1 : 1;
    sys.quadrotors.push_back(q);
    model::Cable c;
    c.quadrotor = j;
    c.azimuth = 2.0 * M_PI * j / 3.0;
    c.inclination = 0.6 + 0.2 * j;
    c.mount.offset = Vec3(0.01 * j, -0.02, -0.03);
    c.mount.rot_z = 0.4 * j - 0.3;
    c.mount.rot_y = 0.1 * j;
    sys.cables.push_back(c);
  }
  const kinematics::Model km = kinematics::make_model(sys);
  const dynamics::Model dm = dynamics::make_model(sys);
  for (int i = 0; i < 3; ++i) {
    wrench::QuadStaticsModel q;
    ASSERT_TRUE(wrench::build_statics_model(sys, i, &i, 1, q));
    q.cos_yaw = 1.0;  // level attitude: a thrust along z_0 with the cable's tension removed
    q.sin_yaw = 0.0;
    const Vec3 v = q.cable[0].v;
    const Mat3 I = Mat3::Identity();
    double dp = 0.0;
    const Vec3 xI = model::tangent_exit_point(q.cable[0].Rw, q.cable[0].xw, Vec3(I.transpose() * v),
                                              q.axial_offset, q.drum_radius, q.side, dp);
    EXPECT_TRUE(xI == km.x_I[static_cast<size_t>(i)]) << "cable " << i;
    EXPECT_EQ(dm.winches[static_cast<size_t>(i)].lever, q.drum_radius * dp) << "cable " << i;
    EXPECT_TRUE(model::quadrotor_com(sys, i) == q.xG) << "cable " << i;
  }
}

// model::sin_cos remembers its values per thread (a sweep row repeats most of its angles): it must
// return std::sin and std::cos bit for bit, for new angles, remembered ones, evicted ones (the
// table has 64 entries, so the 4000 angles below collide) and across threads, and must not cache a
// non-finite angle. The references are computed through volatile so that the compiler cannot fuse
// them into one sincos call: the separate functions are what the memo's values must equal.
TEST(ModelGeometry, SinCosMemoIsStdSinAndCosBitForBit) {
  const auto bits = [](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  const auto check = [&](double x) {
    volatile double xv = x;
    const double s_ref = std::sin(xv);
    volatile double xw = x;
    const double c_ref = std::cos(xw);
    double s = 0.0, c = 0.0;
    model::sin_cos(x, s, c);
    if (std::isnan(s_ref)) {
      EXPECT_TRUE(std::isnan(s)) << x;
      EXPECT_TRUE(std::isnan(c)) << x;
      return;
    }
    ASSERT_EQ(bits(s), bits(s_ref)) << "sin of " << x;
    ASSERT_EQ(bits(c), bits(c_ref)) << "cos of " << x;
  };
  const unsigned seed = 16;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-10.0, 10.0);
  std::vector<double> xs = {0.0, -0.0, 1e-300, -1e-17, 0.5, 1.0, M_PI, -M_PI / 2, 1e6, 1e300};
  for (int k = 0; k < 5001; k += 7)  // the sweep's inclinations: 0..80 degrees in 5001 steps
    xs.push_back((80.0 * k / 5000.0) * M_PI / 180.0);
  for (int k = 0; k < 3000; ++k)
    xs.push_back(angle(rng));
  SCOPED_TRACE("seed " + std::to_string(seed));
  for (int round = 0; round < 3; ++round) {  // new, remembered, then evicted and new again
    for (double x : xs)
      check(x);
  }
  for (double x :
       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN()}) {
    check(x);
    check(x);
  }
  std::thread other([&] {
    for (double x : xs)
      check(x);
  });
  other.join();
  // The templated forms that use it give the same values as before: u_i from four separate calls.
  const double az = 2.0943951023931953, inc = 0.87266462599716477;
  const Vec3 u = model::cable_unit_t(az, inc);
  volatile double a1 = az, i1 = inc, a2 = az, i2 = inc;
  const double st = std::sin(i1);
  EXPECT_EQ(bits(u.x()), bits(std::cos(a1) * st));
  EXPECT_EQ(bits(u.y()), bits(std::sin(a2) * st));
  EXPECT_EQ(bits(u.z()), bits(std::cos(i2)));
}
