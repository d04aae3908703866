// Geometric and kinematic models (eq:GM, eq:A, eq:B, eq:1KM, eq:a, eq:2KM, eq:bi) against finite
// differences of the geometric model, and the sparse path against the dense one.
#include "vacts/kinematics/kinematics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <random>

#include "support/finite_difference.hpp"
#include "vacts/model/frames.hpp"
#include "vacts/model/geometry.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using vacts::kinematics::Configuration;
using vacts::kinematics::Data;
using vacts::kinematics::Model;
using vacts::kinematics::Quadrotors;
using vacts::model::Mat3;
using vacts::model::Vec3;

Mat3 expmap(const Vec3& w) {
  const double a = w.norm();
  return a > 0 ? Eigen::AngleAxisd(a, w / a).toRotationMatrix() : Mat3::Identity();
}

struct Random {
  std::mt19937 rng;
  explicit Random(unsigned seed) : rng(seed) {}
  double u(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  Vec3 v(double s) { return Vec3(u(-s, s), u(-s, s), u(-s, s)); }
};

// A random model: n quadrotors, the first `pairs` of them with two cables, rigid or point mass.
Model random_model(Random& r, int n, int pairs, bool rigid) {
  Model k;
  k.n = n;
  k.rigid = rigid;
  k.cables_on.assign(static_cast<size_t>(n), 0);
  for (int j = 0; j < n; ++j) {
    for (int s = 0; s < (j < pairs ? 2 : 1); ++s) {
      k.quad_of.push_back(j);
      ++k.cables_on[static_cast<size_t>(j)];
      k.x_B.push_back(rigid ? r.v(0.3) : Vec3::Zero());
      k.x_I.push_back(r.v(0.08));
    }
  }
  k.m = static_cast<int>(k.quad_of.size());
  return k;
}

Configuration random_configuration(Random& r, const Model& k) {
  Configuration c(k.m);
  c.x_p = r.v(1.0);
  c.R_p = k.rigid ? expmap(r.v(0.5)) : Mat3::Identity();
  for (int i = 0; i < k.m; ++i) {
    c.phi[i] = r.u(-3.0, 3.0);
    c.theta[i] = r.u(0.3, 1.3);
    c.l[i] = r.u(0.5, 2.0);
  }
  return c;
}

Quadrotors random_quadrotors(Random& r, int n) {
  Quadrotors q(n);
  for (int j = 0; j < n; ++j) {
    q.R[static_cast<size_t>(j)] = expmap(r.v(0.4));
    q.omega[static_cast<size_t>(j)] = r.v(1.0);
    q.alpha[static_cast<size_t>(j)] = r.v(2.0);
    q.v[static_cast<size_t>(j)] = r.v(1.0);
  }
  return q;
}

// The point I_i of every cable seen from the payload side of eq:GM (3m): x_p + R_p (x_B + l u),
// as a function of the task coordinates [x_p, delta (rotation vector applied to R_p; rigid only),
// (phi, theta, l) per cable].
VectorXd payload_side(const Model& k, const Configuration& c0, const VectorXd& x) {
  VectorXd out(3 * k.m);
  const Mat3 Rp = k.rigid ? Mat3(expmap(x.segment<3>(3)) * c0.R_p) : c0.R_p;
  for (int i = 0; i < k.m; ++i) {
    const int col = k.cable_col(i);
    out.segment<3>(3 * Eigen::Index{i}) =
        x.head<3>() + Rp * (k.x_B[static_cast<size_t>(i)] +
                            x[col + 2] * vacts::model::cable_unit(x[col], x[col + 1]));
  }
  return out;
}

VectorXd task_coordinates(const Model& k, const Configuration& c) {
  VectorXd x = VectorXd::Zero(k.nt());
  x.head<3>() = c.x_p;
  for (int i = 0; i < k.m; ++i) {
    x[k.cable_col(i)] = c.phi[i];
    x[k.cable_col(i) + 1] = c.theta[i];
    x[k.cable_col(i) + 2] = c.l[i];
  }
  return x;
}

class Kinematics : public ::testing::Test {
 protected:
  void SetUp() override {
    seed_ = vacts::testing::test_seed(4242u);
    std::printf("seed %u\n", seed_);
  }
  unsigned seed_ = 0;
};

TEST_F(Kinematics, GeometricModelMatchesTemplatedPosition) {
  // The optimiser's quadrotor position (model::quadrotor_offset_t, eq:GM with every vector in
  // F_0) against quadrotor_positions (the same model, arithmetic in F_p): 1e-12 m, round-off of
  // O(1) m positions.
  Random r(seed_);
  for (bool rigid : {false, true}) {
    const Model k = random_model(r, 4, rigid ? 2 : 0, rigid);
    Configuration c = random_configuration(r, k);
    Quadrotors q = random_quadrotors(r, k.n);
    vacts::kinematics::quadrotor_positions(k, c, q);
    std::vector<bool> seen(static_cast<size_t>(k.n), false);
    for (int i = 0; i < k.m; ++i) {
      const auto j = static_cast<size_t>(k.quad_of[static_cast<size_t>(i)]);
      if (seen[j]) continue;  // quadrotor_positions closes the loop on the first cable
      seen[j] = true;
      const Vec3 xb = c.R_p * k.x_B[static_cast<size_t>(i)];
      const Vec3 v = c.R_p * vacts::model::cable_unit(c.phi[i], c.theta[i]);
      const Vec3 off =
          vacts::model::quadrotor_offset_t(xb, c.l[i], v, q.R[j], k.x_I[static_cast<size_t>(i)]);
      EXPECT_LT((c.x_p + off - q.x[j]).norm(), 1e-12) << "cable " << i;
    }
  }
}

TEST_F(Kinematics, GeometricModelBothWays) {
  Random r(seed_);
  for (bool rigid : {false, true}) {
    const Model k = random_model(r, 4, rigid ? 2 : 0, rigid);
    // Build consistent poses from quadrotor poses (two cables on one quadrotor must both close):
    // measured poses -> cable parameters -> quadrotor positions must give the poses back.
    Quadrotors q = random_quadrotors(r, k.n);
    Configuration c = random_configuration(r, k);
    for (int j = 0; j < k.n; ++j)
      q.x[static_cast<size_t>(j)] = c.x_p + Vec3(0, 0, 1.0) + r.v(0.8);
    ASSERT_TRUE(vacts::kinematics::cable_parameters(k, q, c));
    Quadrotors back = q;
    for (auto& x : back.x)
      x.setZero();
    vacts::kinematics::quadrotor_positions(k, c, back);
    for (int j = 0; j < k.n; ++j)  // round-off only: 1e-12 m on O(1) m positions
      EXPECT_LT((back.x[static_cast<size_t>(j)] - q.x[static_cast<size_t>(j)]).norm(), 1e-12);
    // And the other way round: parameters -> positions -> the same parameters.
    const Model k1 = random_model(r, 3, 0, rigid);
    Configuration c1 = random_configuration(r, k1);
    Quadrotors q1 = random_quadrotors(r, k1.n);
    vacts::kinematics::quadrotor_positions(k1, c1, q1);
    Configuration c2 = c1;
    c2.phi.setZero();
    c2.theta.setZero();
    c2.l.setZero();
    ASSERT_TRUE(vacts::kinematics::cable_parameters(k1, q1, c2));
    EXPECT_LT((c2.l - c1.l).norm(), 1e-12);
    EXPECT_LT((c2.theta - c1.theta).norm(), 1e-12);
    for (int i = 0; i < k1.m; ++i)
      EXPECT_NEAR(std::remainder(c2.phi[i] - c1.phi[i], 2 * M_PI), 0.0, 1e-12);
  }
}

TEST_F(Kinematics, ForwardJacobianAgainstFiniteDifferences) {
  Random r(seed_ + 1);
  for (bool rigid : {false, true}) {
    const Model k = random_model(r, 4, 2, rigid);
    const Configuration c = random_configuration(r, k);
    Data d(k);
    vacts::kinematics::jacobians(k, c, d);
    const VectorXd x = task_coordinates(k, c);
    // Tolerances: those of support/finite_difference.hpp (central differences, smooth functions).
    EXPECT_TRUE(vacts::testing::jacobian_matches(
        [&](const VectorXd& v) { return payload_side(k, c, v); }, x, d.A));
    // B: the quadrotor side x_j + R_j x_I moves with x_j one for one (eq:B).
    Quadrotors q = random_quadrotors(r, k.n);
    VectorXd xq(3 * k.n);
    for (int j = 0; j < k.n; ++j)
      xq.segment<3>(3 * Eigen::Index{j}) = r.v(1.0);
    auto quad_side = [&](const VectorXd& v) {
      VectorXd out(3 * k.m);
      for (int i = 0; i < k.m; ++i) {
        const int j = k.quad_of[static_cast<size_t>(i)];
        out.segment<3>(3 * Eigen::Index{i}) =
            v.segment<3>(3 * Eigen::Index{j}) +
            q.R[static_cast<size_t>(j)] * k.x_I[static_cast<size_t>(i)];
      }
      return out;
    };
    EXPECT_TRUE(vacts::testing::jacobian_matches(quad_side, xq, d.B));
    EXPECT_LT(
        (d.Bpinv * d.B - MatrixXd::Identity(3 * Eigen::Index{k.n}, 3 * Eigen::Index{k.n})).norm(),
        1e-14);
  }
}

TEST_F(Kinematics, FirstOrderModel) {
  Random r(seed_ + 2);
  for (bool rigid : {false, true}) {
    const Model k = random_model(r, 3, 0, rigid);
    Configuration c = random_configuration(r, k);
    Quadrotors q = random_quadrotors(r, k.n);
    vacts::kinematics::quadrotor_positions(k, c, q);
    Data d(k);
    ASSERT_TRUE(vacts::kinematics::first_order(k, c, q, d));
    // A is wide with full row rank, so A A^+ = I: A J = B exactly, A a = the eq:a bracket.
    EXPECT_LT((d.A * d.J - d.B).norm(), 1e-10);
    // The exact task velocity (task_velocity, by differentiating eq:GM cable by cable) satisfies
    // eq:KM: A xdot_t = B qdot + omega_j x R_j x_I; J qdot + a is its minimum-norm solution.
    const Vec3 vp = r.v(1.0), wp = r.v(1.0);
    VectorXd xdot(k.nt());
    vacts::kinematics::task_velocity(k, c, vp, wp, q, xdot);
    VectorXd qdot(3 * k.n);
    for (int j = 0; j < k.n; ++j)
      qdot.segment<3>(3 * Eigen::Index{j}) = q.v[static_cast<size_t>(j)];
    const VectorXd mn = d.J * qdot + d.a;
    EXPECT_LT((d.A * (xdot - mn)).norm(), 1e-10);
    EXPECT_LE(mn.norm(), xdot.norm() + 1e-12);
    // task_velocity against finite differences of the inverse geometric model along a motion:
    // quadrotors and payload move with their velocities, the quadrotors rotate at omega_j.
    auto params_at = [&](double s) {
      Quadrotors qs = q;
      for (int j = 0; j < k.n; ++j) {
        qs.x[static_cast<size_t>(j)] += s * q.v[static_cast<size_t>(j)];
        qs.R[static_cast<size_t>(j)] =
            expmap(s * q.omega[static_cast<size_t>(j)]) * q.R[static_cast<size_t>(j)];
      }
      Configuration cs = c;
      cs.x_p += s * vp;
      if (k.rigid) cs.R_p = expmap(s * wp) * c.R_p;
      vacts::kinematics::cable_parameters(k, qs, cs);
      VectorXd out = task_coordinates(k, cs);
      if (k.rigid) out.segment<3>(3) = s * wp;  // the rotation vector of the motion
      return out;
    };
    VectorXd s0(1);
    s0[0] = 0.0;
    EXPECT_TRUE(vacts::testing::jacobian_matches([&](const VectorXd& s) { return params_at(s[0]); },
                                                 s0, xdot));
  }
}

TEST_F(Kinematics, SecondOrderModelAgainstSecondDifferences) {
  Random r(seed_ + 3);
  for (bool rigid : {false, true}) {
    const Model k = random_model(r, 4, 1, rigid);
    const Configuration c = random_configuration(r, k);
    Quadrotors q = random_quadrotors(r, k.n);
    const VectorXd x0 = task_coordinates(k, c);
    VectorXd v(k.nt()), acc(k.nt());
    for (int i = 0; i < k.nt(); ++i) {
      v[i] = r.u(-1.0, 1.0);
      acc[i] = r.u(-1.0, 1.0);
    }
    // Task motion x_t(s) = x0 + s v + s^2/2 acc (rotation vector for R_p) and quadrotor
    // rotations exp(s w + s^2/2 alpha) R_j: velocities v, omega_j and accelerations acc, alpha_j at
    // 0.
    auto closure = [&](double s) {
      const VectorXd xs = x0 + s * v + 0.5 * s * s * acc;
      VectorXd out = payload_side(k, c, xs);
      for (int i = 0; i < k.m; ++i) {
        const auto j = static_cast<size_t>(k.quad_of[static_cast<size_t>(i)]);
        const Mat3 Rj = expmap(s * q.omega[j] + 0.5 * s * s * q.alpha[j]) * q.R[j];
        out.segment<3>(3 * Eigen::Index{i}) -= Rj * k.x_I[static_cast<size_t>(i)];  // = x_j(s)
      }
      return out;
    };
    const double hs = 1e-4;
    const VectorXd qdd = (closure(hs) - 2.0 * closure(0.0) + closure(-hs)) / (hs * hs);
    Data d(k);
    vacts::kinematics::jacobians(k, c, d);
    vacts::kinematics::second_order(k, c, v, q, d);
    // Second differences: truncation O(h^2 f'''') ~ 1e-8, round-off O(eps |f| / h^2) ~ 2e-8.
    EXPECT_LT((d.A * acc + d.b - qdd).lpNorm<Eigen::Infinity>(), 1e-6) << "rigid " << rigid;
  }
}

TEST_F(Kinematics, SparsePathAgreesWithDense) {
  Random r(seed_ + 4);
  for (bool rigid : {false, true}) {
    const Model k = random_model(r, 12, 6, rigid);  // 12 quadrotors, 18 cables
    const Configuration c = random_configuration(r, k);
    const Quadrotors q = random_quadrotors(r, k.n);
    Data dense(k), sparse(k);
    ASSERT_TRUE(vacts::kinematics::first_order(k, c, q, dense));
    ASSERT_TRUE(vacts::kinematics::first_order_sparse(k, c, q, sparse));
    // Two factorisations (COD of A; Cholesky of A A^T): agree to the conditioning of A A^T
    // (random configurations: ~1e4) times machine epsilon.
    EXPECT_LT((dense.J - sparse.J).norm(), 1e-9 * (1.0 + dense.J.norm()));
    EXPECT_LT((dense.a - sparse.a).norm(), 1e-9 * (1.0 + dense.a.norm()));
  }
}

TEST_F(Kinematics, VerticalCableIsSingular) {
  Random r(seed_ + 5);
  const Model k = random_model(r, 3, 0, false);
  Configuration c = random_configuration(r, k);
  // One vertical cable is not enough (x_p supplies the missing direction); two vertical cables
  // with the same azimuth leave the same horizontal direction uncovered: A loses a row.
  c.theta[1] = c.theta[2] = 0.0;
  c.phi[2] = c.phi[1];
  const Quadrotors q(3);
  Data d(k);
  EXPECT_FALSE(vacts::kinematics::first_order(k, c, q, d));
}

}  // namespace
