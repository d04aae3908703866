#pragma once
// Output files of `vacts simulate` (docs/simulation.md): trajectory.csv (one row per output
// step, SI units, shortest round-trip numbers) and summary.json (tracking errors, saturation
// times, tensions, timing). A point-mass run writes exactly the columns and keys it always did;
// a rigid payload adds its attitude, angular velocity and attitude error (docs/model.md §13).

#include <filesystem>
#include <string>

#include "vacts/sim/simulation.hpp"

namespace vacts::io {

/// trajectory.csv, built in memory and written at the end.
class TrajectoryWriter {
 public:
  /// n quadrotors, m cables; `rigid` adds the payload attitude columns.
  TrajectoryWriter(int n, int m, bool rigid);
  /// Appends one row. Columns: t (s), x_p, v_p, x_p desired (m, m/s, F_0); rigid: q_p (w, x, y,
  /// z), omega_p (rad/s, F_0), roll/pitch/yaw actual and desired (rad, R_z R_y R_x); per
  /// quadrotor position, velocity, quaternion, thrust f_z (N); per cable geometric length and its
  /// reference (m), tension (N), drum speed (rad/s).
  void add(const sim::Row& row);
  [[nodiscard]] const std::string& text() const { return csv_; }

 private:
  int n_, m_;
  bool rigid_;
  std::string csv_;
};

/// What summary.json records besides the run's Summary.
struct SimulationInfo {
  std::string study;         ///< study file
  std::string study_sha256;  ///< of its text
  bool rigid = false;        ///< a rigid payload: attitude error and the tension distribution
};

/// summary.json's text (2-space indented, newline-terminated). Attitude errors are written in
/// degrees (`payload_attitude_error`), everything else in SI units.
std::string summary_json(const SimulationInfo& info, const sim::Options& options,
                         const sim::Summary& summary);

/// Writes dir/trajectory.csv and dir/summary.json atomically (temporary file and rename),
/// creating dir. Throws IoError.
void write_simulation(const std::filesystem::path& dir, const TrajectoryWriter& trajectory,
                      const std::string& summary);

}  // namespace vacts::io
