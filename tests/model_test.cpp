// Model area: frames, attitude, masses and centres of mass (docs/model.md §1-§2).
#include <gtest/gtest.h>

#include <cmath>

#include "support/finite_difference.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/model/system.hpp"

using namespace vacts::model;

TEST(Frames, CableUnitIsUnitAndMatchesConvention) {
  const double phi = 2.0943951023931953, theta = 0.8726646259971648;  // 120, 50 deg
  const Vec3 u = cable_unit(phi, theta);
  EXPECT_NEAR(u.norm(), 1.0, 1e-15);
  EXPECT_NEAR(u.z(), std::cos(theta), 1e-15);
  EXPECT_NEAR(std::atan2(u.y(), u.x()), phi, 1e-14);
}

TEST(Frames, CableUnitJacobianMatchesFiniteDifferences) {
  Eigen::VectorXd x(2);
  x << 0.3, 1.1;
  auto f = [](const Eigen::VectorXd& y) -> Eigen::VectorXd { return cable_unit(y[0], y[1]); };
  EXPECT_TRUE(vacts::testing::jacobian_matches(f, x, cable_unit_jacobian(x[0], x[1])));
}

TEST(Frames, CableUnitAndJacobianTogetherAreTheSameBits) {
  // The sweep's manipulability uses the combined form: it must give exactly the separate values
  // (tables are compared byte for byte). A fixed grid of angles over every quadrant.
  for (int a = -12; a <= 12; ++a) {
    for (int b = -6; b <= 12; ++b) {
      const double phi = 0.27 * a, theta = 0.31 * b;
      Vec3 u;
      Eigen::Matrix<double, 3, 2> C;
      cable_unit_and_jacobian(phi, theta, u, C);
      EXPECT_TRUE(u == cable_unit(phi, theta)) << phi << " " << theta;
      EXPECT_TRUE(C == cable_unit_jacobian(phi, theta)) << phi << " " << theta;
    }
  }
}

TEST(Frames, AttitudeFromThrustFollowsLee2010) {
  Mat3 R;
  ASSERT_TRUE(attitude_from_thrust(Vec3(0.0, 0.0, 5.0), 0.0, R));
  EXPECT_TRUE(R.isApprox(Mat3::Identity(), 1e-15));
  const Vec3 f(1.0, -2.0, 7.0);
  ASSERT_TRUE(attitude_from_thrust(f, 0.4, R));
  EXPECT_TRUE((R.transpose() * R).isApprox(Mat3::Identity(), 1e-14));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  EXPECT_TRUE(R.col(2).isApprox(f.normalized(), 1e-14));
  // b2 is orthogonal to the desired heading b1d.
  EXPECT_NEAR(R.col(1).dot(Vec3(std::cos(0.4), std::sin(0.4), 0.0)), 0.0, 1e-14);
}

TEST(Frames, AttitudeUndefinedForZeroOrHeadingAlignedThrust) {
  Mat3 R = Mat3::Identity();
  EXPECT_FALSE(attitude_from_thrust(Vec3::Zero(), 0.0, R));
  EXPECT_FALSE(attitude_from_thrust(Vec3(1.0, 0.0, 0.0), 0.0, R));
  EXPECT_FALSE(attitude_from_thrust(Vec3(NAN, 0.0, 1.0), 0.0, R));
}

TEST(Frames, MountRotationComposesZYX) {
  WinchMount m;
  m.rot_z = 0.5;
  m.rot_y = -0.2;
  m.rot_x = 0.1;
  EXPECT_TRUE(mount_rotation(m).isApprox(rot_z(0.5) * rot_y(-0.2) * rot_x(0.1), 1e-15));
  EXPECT_TRUE((rot_z(M_PI / 2) * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-15));
}

TEST(System, MassAndComFollowModelSection2) {
  System sys;
  sys.has_winch = true;
  QuadrotorSlot q;
  q.body.mass = 1.05;
  q.body.com = Vec3(0, 0, -0.02);
  q.winch.mass = 0.15;
  q.winch.com = Vec3(0.01, 0, 0);
  sys.quadrotors = {q};
  Cable a, b;
  a.quadrotor = b.quadrotor = 0;
  a.mount.offset = Vec3(0, 0, -0.05);
  b.mount.offset = Vec3(0.03, 0, -0.05);
  b.mount.rot_z = M_PI / 2;
  sys.cables = {a, b};
  EXPECT_EQ(cables_on(sys, 0), 2);
  EXPECT_EQ(polygon_quadrotors(sys), 1);  // its tension space is a polygon (docs/model.md §11)
  EXPECT_DOUBLE_EQ(quadrotor_mass(sys, 0), 1.35);
  const Vec3 expected =
      (1.05 * Vec3(0, 0, -0.02) + 0.15 * (Vec3(0.01, 0, -0.05)) + 0.15 * Vec3(0.03, 0.01, -0.05)) /
      1.35;
  EXPECT_TRUE(quadrotor_com(sys, 0).isApprox(expected, 1e-14));
  sys.quadrotors.push_back(q);  // a second quadrotor, with one cable
  Cable c;
  c.quadrotor = 1;
  sys.cables.push_back(c);
  EXPECT_EQ(polygon_quadrotors(sys), 1);
  sys.cables.pop_back();
  sys.quadrotors.pop_back();
  sys.has_winch = false;
  EXPECT_DOUBLE_EQ(quadrotor_mass(sys, 0), 1.05);
  EXPECT_TRUE(quadrotor_com(sys, 0).isApprox(q.body.com));
}
