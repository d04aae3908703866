#pragma once
// Closed-loop simulation of a VACTS (or ACTS) with a point-mass or a rigid (6-DOF) payload: the
// plant (quadrotor rigid bodies with clipped propellers, winch drums with inertia and a
// speed-torque limited motor, unilateral stiff spring-damper cables, the payload as a point mass
// or a rigid body), a fixed-step integrator (classic RK4, order 4, or semi-implicit Euler, order
// 1) and the paper's controller run at its own rates (main loop: measurement,
// eq:vactscontrollaw1 extended to the payload pose with the tension distribution of
// docs/model.md §13, eq:vactscontrollaw2; attitude loop: Lee et al.). The `simulate:` section of a
// study file is described in docs/simulation.md. Sources: hover.cpp (start equilibrium),
// plant.cpp (derivative, energy, steps), reference.cpp, scheduler.cpp (the loops and the
// summary), state.hpp (state access, error statistics).

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vacts/control/control.hpp"
#include "vacts/control/tension_distribution.hpp"
#include "vacts/dynamics/dynamics.hpp"
#include "vacts/kinematics/kinematics.hpp"
#include "vacts/model/system.hpp"

namespace vacts::sim {

using kinematics::Mat3;
using kinematics::MatrixXd;
using kinematics::Vec3;
using kinematics::VectorXd;

/// rk4: classic Runge-Kutta, order 4; euler: semi-implicit Euler, order 1; implicit_midpoint:
/// order 2, A-stable and symplectic, for stiff cables (its Newton matrix I - h/2 J is sparse:
/// each quadrotor couples only with the payload and its own winches; factorised by SuiteSparse
/// SPQR, docs/simulation.md).
enum class Integrator { rk4, euler, implicit_midpoint };

struct ImplicitWork;  // Newton workspace of the implicit integrator (plant_implicit.cpp)

/// The end of one reference segment: at `time` (s) the reference reaches these values, from the
/// previous waypoint's, along a rest-to-rest quintic. Absent fields hold their previous value.
struct Waypoint {
  double time = 0.0;
  std::optional<Vec3> payload;          ///< x_p (m, F_0)
  std::optional<Vec3> attitude;         ///< roll, pitch, yaw of F_p (rad), R_p = R_z R_y R_x; rigid
  std::optional<VectorXd> lengths;      ///< l (m), m values
  std::optional<VectorXd> azimuth;      ///< phi (rad), m values
  std::optional<VectorXd> inclination;  ///< theta (rad), m values
};

/// Everything `simulate:` sets, typed and in SI units (defaults are docs/simulation.md's); parsed
/// from a study by the loader (src/study/simulate_section.cpp; Study::simulate), so that the
/// simulation itself depends on no file format.
struct SimulateSpec {
  Integrator integrator = Integrator::rk4;
  double step = 1e-3;       ///< integrator step h (s)
  int jacobian_every = 20;  ///< implicit: steps between Jacobian refreshes (modified Newton)
  double newton_tolerance = 1e-10;  ///< implicit: Newton stops at |dx| <= tol (1 + |x|), inf-norm
  double main_rate = 50.0;          ///< main loop (Hz): measurement, thrust law, winch loop
  double attitude_rate = 200.0;     ///< attitude loop (Hz)
  double duration = 0.0;            ///< simulated time (s); 0: the last waypoint's time
  double cutoff = 2.0;              ///< omega of the task error dynamics (rad/s): k_p = w^2
  double damping = 1.0;             ///< zeta of the task error dynamics: k_d = 2 zeta w
  double winch_gain = 2.0;          ///< k_c of eq:vactscontrollaw2 (1/s)
  double speed_fraction = 0.7;      ///< safety fraction of the winch speed range
  double attitude_cutoff = 25.0;    ///< omega_a of the attitude loop (rad/s)
  double attitude_damping = 1.0;    ///< zeta_a of the attitude loop
  bool moment_feedforward = false;  ///< add the expected cable and gravity moments (Lee et al.)
  double tension_min = 1.0;         ///< floor of the tension distribution (N), rigid payloads; the
                                    ///< larger of it and each cable's tension_min is used
  double cable_stiffness = 2.0e4;   ///< k (N/m) of the taut cable
  double cable_damping = 20.0;      ///< c (N s/m) of the taut cable
  double servo_gain = 0.5;          ///< winch servo speed loop, proportional gain (N m s/rad)
  double servo_integral = 5.0;      ///< winch servo speed loop, integral gain (N m/rad)
  double drum_inertia = 2.0e-5;     ///< used when the System's winch.drum_inertia is 0 (kg m^2)
  double speed_max = 6.5;           ///< used when the System's winch.speed_max is 0 (rad/s)
  double noise_position = 0.0;      ///< MoCap position noise, standard deviation (m)
  double noise_velocity = 0.0;      ///< velocity estimate noise, standard deviation (m/s)
  double latency = 0.0;             ///< measurement latency (s), a multiple of the step
  unsigned seed = 1;                ///< noise seed
  int output_every = 10;            ///< one trajectory row every k steps
  Vec3 start = Vec3::Zero();        ///< initial payload position (m); hover equilibrium
  Vec3 start_attitude = Vec3::Zero();  ///< initial roll, pitch, yaw of a rigid payload (rad)
  std::vector<Waypoint> waypoints;     ///< increasing times
};

using Options = SimulateSpec;  ///< the name the simulation's code and tests use

/// Run summary (docs/simulation.md): tracking errors sampled at the main-loop rate as a MoCap
/// would (actual - desired), per payload axis and per cable, in metres.
struct Summary {
  Vec3 payload_error_mean = Vec3::Zero(), payload_error_std = Vec3::Zero();
  Vec3 payload_error_rms = Vec3::Zero(), payload_error_max = Vec3::Zero();
  /// Rigid payloads: attitude error, the rotation vector of R_p R_p,d^T (rad, F_0) per axis.
  Vec3 attitude_error_mean = Vec3::Zero(), attitude_error_std = Vec3::Zero();
  Vec3 attitude_error_rms = Vec3::Zero(), attitude_error_max = Vec3::Zero();
  double tension_infeasible_time = 0.0;  ///< rigid: time the distribution found no t >= t_min (s)
  int tension_iterations_max = 0;        ///< rigid: most NNLS passive-set changes in one solve
  VectorXd length_error_mean, length_error_std, length_error_max;  ///< m values
  VectorXd winch_saturation_time;          ///< time the speed limit was active, per winch (s)
  double propeller_saturation_time = 0.0;  ///< time any propeller was clipped (s)
  VectorXd tension_min, tension_max;       ///< over the run, per cable (N)
  double simulated_time = 0.0;             ///< s
  double wall_time = 0.0;                  ///< s
  long steps = 0;
  bool diverged = false;  ///< a non-finite state or a payload error above 10 m stopped the run
};

/// One output row (every output_every steps).
struct Row {
  double t = 0.0;
  Vec3 x_p, v_p, x_p_desired;
  Eigen::Vector4d q_p = Eigen::Vector4d(1, 0, 0, 0);  ///< rigid: payload quaternion (w, x, y, z)
  Vec3 w_p = Vec3::Zero();                            ///< rigid: angular velocity (rad/s, F_0)
  Vec3 attitude_desired = Vec3::Zero();               ///< rigid: reference roll, pitch, yaw (rad)
  std::vector<Vec3> x_q, v_q;
  std::vector<Eigen::Vector4d> q_q;             ///< quaternions (w, x, y, z)
  VectorXd l, l_desired, tension, winch_speed;  ///< l: geometric B-I distance (m); winch rad/s
  VectorXd thrust;                              ///< f_z per quadrotor (N)
};

/// Plant and controller of one run.
class Simulation {
 public:
  /// Checks that the system can be simulated (winch parameters; a rigid payload needs W of full
  /// rank 6 and a feasible tension distribution) and places it in hover equilibrium at
  /// options.start (and options.start_attitude for a rigid payload). Throws
  /// std::invalid_argument with a reason.
  Simulation(const model::System& sys, Options options);

  /// Runs to the end; `on_row` receives every output row (may be empty).
  Summary run(const std::function<void(const Row&)>& on_row);

  // ---- plant (public for tests) ---------------------------------------------------------------
  /// State: [payload, (x_j, v_j, q_j (w,x,y,z), omega_j (F_0)) per quadrotor,
  /// (l_w, omega_r, integral of the servo speed error) per winch]: p + 13 n + 3 m. The payload
  /// block is [x_p, v_p] (p = 6) for a point mass, [x_p, v_p, q_p, omega_p (F_0)] (p = 13) for a
  /// rigid payload (x_p: the origin P of F_p, not its COM). l_w is the unstretched cable length
  /// (m), omega_r the drum speed (rad/s; positive pays out).
  [[nodiscard]] const VectorXd& state() const { return x_; }
  VectorXd& mutable_state() { return x_; }
  /// Time derivative of the plant state with the held inputs (propeller forces, winch speed
  /// commands); writes the cable tensions (N) into `tension` when non-null.
  void derivative(const VectorXd& x, VectorXd& dx, VectorXd* tension = nullptr) const;
  /// Offset of quadrotor j's block in the state.
  [[nodiscard]] int quad_offset(int j) const { return np_ + 13 * j; }
  /// Offset of cable i's winch block in the state.
  [[nodiscard]] int winch_offset(int i) const { return np_ + 13 * n_ + 3 * i; }
  /// Total mechanical energy (J): kinetic (payload, quadrotor bodies about J, drums) plus
  /// gravitational plus cable strain energy. Conserved by the free plant (no propellers, servo
  /// gain 0, cable damping 0).
  [[nodiscard]] double energy(const VectorXd& x) const;
  /// Advances the plant alone by one step h with the held inputs; writes the tensions at the start
  /// of the step (N) into `tension` when non-null.
  void step_plant(VectorXd* tension = nullptr);
  /// Implicit integrator counters: Jacobian evaluations (each N derivative calls plus one sparse
  /// factorisation), Newton iterations, steps whose Newton iteration did not converge.
  struct ImplicitStats {
    long jacobians = 0, newton_iterations = 0, unconverged = 0;
  };
  [[nodiscard]] ImplicitStats implicit_stats() const;
  /// Held inputs.
  std::vector<Eigen::Vector4d>& propellers() { return f_p_; }
  VectorXd& winch_speed_command() { return omega_cmd_; }
  [[nodiscard]] const dynamics::Model& model() const { return dyn_; }
  [[nodiscard]] const Options& options() const { return opt_; }
  /// Hover propeller forces per quadrotor at the initial equilibrium (N).
  [[nodiscard]] const std::vector<Eigen::Vector4d>& hover_propellers() const { return hover_fp_; }

 private:
  model::System sys_;
  Options opt_;
  dynamics::Model dyn_;
  int n_ = 0, m_ = 0, np_ = 6;
  bool rigid_ = false;
  dynamics::QuadrotorModel payload_body_;   // rigid payload as a body about P (mass, x_C, I_P)
  VectorXd t_floor_;                        // tension floor per cable (N)
  control::TensionData qp_;                 // tension distribution workspace
  std::shared_ptr<ImplicitWork> implicit_;  // allocated on the first implicit step
  void step_implicit(VectorXd* tension);
  void implicit_jacobian(const VectorXd& xm);
  VectorXd x_, k1_, k2_, k3_, k4_, tmp_;
  std::vector<Eigen::Vector4d> f_p_, hover_fp_;
  VectorXd omega_cmd_;
  VectorXd l_start_;  // initial cable lengths (reference start)
};

}  // namespace vacts::sim
