#pragma once
// Helpers shared by the study sources (not part of the contract other areas code against).

#include <optional>
#include <string>

#include "vacts/model/system.hpp"
#include "vacts/study/study.hpp"

namespace vacts::study {
class Reader;
}

namespace vacts::study::detail {

/// Radians to degrees for files and messages; snaps to 9 decimals when that is within 1e-12
/// relative, so that 50 deg read and written back prints as 50 (not 50.00000000000001).
double to_degrees(double rad);
/// Degrees (file units) to radians.
double to_radians(double deg);

/// Euler angles [roll, pitch, yaw] (rad) of R = RotZ(yaw) RotY(pitch) RotX(roll), the payload
/// attitude convention of study files; pitch in [-pi/2, pi/2], roll 0 at gimbal lock.
model::Vec3 attitude_angles(const model::Mat3& R);
/// R = RotZ(yaw) RotY(pitch) RotX(roll) from [roll, pitch, yaw] (rad).
model::Mat3 attitude_matrix(const model::Vec3& rpy);

/// Shortest decimal text that reads back to the same double.
std::string format_number(double x);

/// validate_system without the closure rule of docs/model.md §10b: the ranges and cross-field
/// rules of single fields. The loader probes each sweep value with it (a pair that one axis opens
/// another axis may close again, so closure is a per-row check).
std::optional<Violation> validate_fields(const model::System& sys);

/// The resolved `system:` section and who set which field (system_section.cpp).
struct ResolvedSystem {
  model::System sys;
  Overrides over;
};
/// Reads, resolves and validates the `system:` section; throws Error at the offending key.
ResolvedSystem read_system(const Reader& system);

/// Reads the `analysis:` section (absent or null: the defaults) into `out`; throws Error
/// (analysis_section.cpp).
void read_analysis(const Reader& analysis, AnalysisOptions& out);
/// Reads the `output:` section (absent or null: the full table, plain CSV); throws Error
/// (output_section.cpp).
void read_output(const Reader& output, OutputSpec& out);
/// The section with every default filled in, for the resolved study (results.json).
nlohmann::json analysis_json(const AnalysisOptions& a);

}  // namespace vacts::study::detail
