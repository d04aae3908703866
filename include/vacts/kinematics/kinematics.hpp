#pragma once
// Geometric and kinematic models of a (V)ACTS (paper section 2: eq:GM, eq:KM, eq:1KM to eq:a,
// eq:2KM, eq:bi). Model/Data split: `Model` is the immutable description extracted once from a
// System; `Data` holds every matrix, sized once by `Data(model)`, so that the per-step functions
// allocate nothing (dense path).
//
// Task vector (eq:Xdot), dimension nt = 3 + 3 r + 3 m with r = 1 for a rigid payload, 0 for a point
// mass (a point mass has no orientation, so the omega_p block is dropped):
//   xdot_t = [xdot_p (m/s, F_0), omega_p (rad/s, F_0; rigid only),
//             phidot_1, thetadot_1, ldot_1, ..., phidot_m, thetadot_m, ldot_m]  (rad/s, m/s)
// Joint vector (eq:qadot), dimension 3n: qdot_a = [xdot_1, ..., xdot_n] (m/s, F_0), the
// velocities of the quadrotor frame origins J.
//
// Coincident points x_I are constant in F_j (the paper's experimental assumption: a guide hole,
// or the ACTS attachment), so xdot_I = xddot_I = 0 in eq:a and eq:bi. For the tangent exit model,
// Model evaluates x_I once, at the System's cable directions with a level quadrotor (R_j = I).

#include <Eigen/Core>
#include <Eigen/QR>
#include <vector>

#include "vacts/model/system.hpp"

namespace vacts::kinematics {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using model::Mat3;
using model::Vec3;

/// Immutable kinematic description of a System.
struct Model {
  int n = 0;                   ///< quadrotors
  int m = 0;                   ///< cables
  bool rigid = false;          ///< rigid payload (orientation in the task) or point mass
  std::vector<int> quad_of;    ///< cable i -> quadrotor j
  std::vector<int> cables_on;  ///< s_j, cables per quadrotor
  std::vector<Vec3> x_B;       ///< attachment B_i in F_p (m)
  std::vector<Vec3> x_I;       ///< coincident point I_i in F_j of its quadrotor (m)

  [[nodiscard]] int nt() const { return 3 + (rigid ? 3 : 0) + 3 * m; }  ///< task dimension
  [[nodiscard]] int nq() const { return 3 * n; }                        ///< joint dimension
  [[nodiscard]] int payload_dofs() const { return rigid ? 6 : 3; }
  /// Column of phidot_i in xdot_t (thetadot_i and ldot_i follow).
  [[nodiscard]] int cable_col(int i) const { return payload_dofs() + 3 * i; }
};

/// Builds the Model (x_I per docs/model.md §3). Throws std::invalid_argument when a cable names
/// a quadrotor or attachment that does not exist.
Model make_model(const model::System& sys);

/// Coincident point x_I of cable i in F_j (m), docs/model.md §3: model::coincident_point (the
/// geometry is the model area's, so that the study loader can place quadrotors with it too).
using model::coincident_point;

/// Task-space configuration: payload pose and cable parameters (each of size m).
struct Configuration {
  Vec3 x_p = Vec3::Zero();      ///< P in F_0 (m)
  Mat3 R_p = Mat3::Identity();  ///< F_p in F_0 (identity for a point mass)
  VectorXd phi, theta, l;       ///< azimuth, inclination (rad, in F_p), length (m)
  explicit Configuration(int m = 0)
      : phi(VectorXd::Zero(m)), theta(VectorXd::Zero(m)), l(VectorXd::Ones(m)) {}
};

/// Quadrotor poses and rates (each of size n).
struct Quadrotors {
  std::vector<Vec3> x;      ///< J in F_0 (m)
  std::vector<Mat3> R;      ///< F_j in F_0
  std::vector<Vec3> v;      ///< xdot_j in F_0 (m/s)
  std::vector<Vec3> omega;  ///< angular velocity in F_0 (rad/s)
  std::vector<Vec3> alpha;  ///< angular acceleration in F_0 (rad/s^2), used by eq:bi only
  explicit Quadrotors(int n = 0)
      : x(n, Vec3::Zero()),
        R(n, Mat3::Identity()),
        v(n, Vec3::Zero()),
        omega(n, Vec3::Zero()),
        alpha(n, Vec3::Zero()) {}
};

/// Workspace of the kinematic models, sized once from a Model.
struct Data {
  MatrixXd A;      ///< forward Jacobian (eq:A), 3m x nt
  MatrixXd B;      ///< inverse Jacobian (eq:B), 3m x 3n
  MatrixXd Bpinv;  ///< B^+ (3n x 3m): averages the s_j rows of each quadrotor
  MatrixXd J;      ///< A^+ B (eq:1KM), nt x 3n
  VectorXd a;      ///< drift of eq:a (nt)
  VectorXd rhs;    ///< eq:a's bracket (3m)
  VectorXd b;      ///< eq:bi stacked (3m)
  Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod;  ///< of A, for A^+
  explicit Data(const Model& model);
};

/// Geometric model eq:GM, forward: quadrotor positions x_j (F_0, m) from the task configuration
/// and the quadrotor attitudes R_j: x_j = x_p + R_p x_B + l R_p u - R_j x_I, using the first cable
/// of each quadrotor (for s_j = 2 the second cable's closure is a constraint on the task).
void quadrotor_positions(const Model& model, const Configuration& cfg, Quadrotors& quads);

/// Geometric model eq:GM, inverse (what a motion-capture pipeline does): cable parameters phi,
/// theta (rad, F_p) and l (m) from the measured payload pose (cfg.x_p, cfg.R_p; written back
/// unchanged) and quadrotor poses. Returns false if a cable has zero length.
bool cable_parameters(const Model& model, const Quadrotors& quads, Configuration& cfg);

/// Task velocity from measured rates, exact differentiation of eq:GM cable by cable (eq:KM):
/// xdot_t (nt) from the payload velocity v_p (m/s, F_0), omega_p (rad/s, F_0; ignored for a point
/// mass) and the quadrotor rates. `cfg` must hold the cable parameters of the same instant.
void task_velocity(const Model& model, const Configuration& cfg, const Vec3& v_p,
                   const Vec3& omega_p, const Quadrotors& quads, VectorXd& xdot_t);

/// Forward Jacobian A (eq:A, eq:C) and B (eq:B), B^+, into data.
void jacobians(const Model& model, const Configuration& cfg, Data& data);

/// First-order model eq:1KM: data.A, data.B, data.J = A^+ B and data.a (eq:a), from the
/// configuration and the quadrotor attitudes and angular velocities. Returns false when A is rank
/// deficient (a vertical cable in F_p: phi undefined); J and a are then the pseudo-inverse ones.
bool first_order(const Model& model, const Configuration& cfg, const Quadrotors& quads, Data& data);

/// The same as first_order (A, B, a, J) by the sparse path for large systems: A is assembled as
/// a sparse matrix and the minimum-norm solution A^+ = A^T (A A^T)^{-1} uses CHOLMOD on A A^T
/// (A has full row rank whenever no cable is vertical). Allocates: meant for large n, m.
bool first_order_sparse(const Model& model, const Configuration& cfg, const Quadrotors& quads,
                        Data& data);

/// Second-order term b (eq:bi), into data.b (3m), given the task velocity xdot_t (nt) and the
/// quadrotor angular velocities and accelerations. Then eq:2KM reads
/// qddot_a = B^+ (A xddot_t + b).
void second_order(const Model& model, const Configuration& cfg, const VectorXd& xdot_t,
                  const Quadrotors& quads, Data& data);

}  // namespace vacts::kinematics
