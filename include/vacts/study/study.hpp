#pragma once
// Study files (docs/model.md §8): load, resolve against defaults, validate, and compile the sweep
// axes into setters so that expanding a row is a few stores into a System copy (no string
// look-ups).

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "vacts/model/schema.hpp"
#include "vacts/model/system.hpp"
#include "vacts/model/validate.hpp"
#include "vacts/optimize/spec.hpp"
#include "vacts/sim/simulation.hpp"

namespace vacts::study {

/// Where something is in a study file; line and column are 1-based, 0 when unknown.
struct Location {
  std::string file;
  int line = 0;
  int column = 0;
};

/// A bad study: what() is one line "FILE:LINE:COLUMN: PATH: MESSAGE" (the CLI exits with status 2).
class Error : public std::runtime_error {
 public:
  Error(Location where, std::string path, std::string message);
  [[nodiscard]] const Location& where() const { return where_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  Location where_;
  std::string path_;
  std::string message_;
};

/// Sets one numeric leaf of a System from a value in study-file units (angles in degrees).
/// `value` points to `width` numbers (width 3 for a whole vector such as winch.mount.offset).
using Setter = std::function<void(model::System&, const double* value)>;
/// Reads the same leaf back, in study-file units, into `width` numbers.
using Getter = std::function<void(const model::System&, double* value)>;

/// A compiled path into the System (docs/model.md §8: a.b.c, list[k].field, list[*].field,
/// vector[k]): a field of the System schema (model/schema.hpp) and the elements it reaches. A path
/// into a base section (quadrotor.*, winch.*) also reaches every quadrotor or cable that did not
/// override that field.
struct PathRef {
  std::string path;                     ///< as written, without the leading "system."
  int width = 1;                        ///< 1 for a scalar, 3 for a whole vector
  bool angle = false;                   ///< degrees in files, radians in the System
  const model::Field* field = nullptr;  ///< the field written (null: custom_set/custom_get)
  std::vector<std::size_t> targets;     ///< its elements: slots, cables, attachments ({0}: system)
  int component = -1;                   ///< the vector component named, -1 for all `width`
  /// A path the schema does not hold (the optimiser's derived quadrotor position): its own code.
  Setter custom_set;
  Getter custom_get;

  /// Writes `width` numbers in study-file units (angles in degrees) into every target; a
  /// quadrotor position also re-derives that quadrotor's cables (std::runtime_error with the
  /// reason when it cannot be placed).
  void set(model::System& sys, const double* value) const;
  /// Reads the first target back, in study-file units, into `width` numbers.
  void get(const model::System& sys, double* value) const;
  /// Checks one component in file units against the field's own range: "" when acceptable, else
  /// "expected ..., found ..." (cross-field rules are validate_system's business).
  [[nodiscard]] std::string check(double value) const;
  /// Whether it names something (a field, or a custom setter).
  explicit operator bool() const { return field != nullptr || static_cast<bool>(custom_set); }
};

/// One sweep axis: its path, its values (count x width, file units) and CSV column names.
struct Axis {
  PathRef target;
  std::vector<double> values;  ///< row-major, count() rows of target.width numbers
  /// The axis was written as a range `{from, to, count}` or `{from, to, step}` (file units):
  /// kept so that the resolved study can restate a long axis as written (kResolvedValuesMax)
  /// instead of listing every value.
  struct Range {
    double from = 0.0, to = 0.0;
    std::optional<double> step;  ///< `{from, to, step}`; without it `{from, to, count}`, count()
  };
  std::optional<Range> range;
  std::vector<std::string> columns;  ///< "path" or "path[0]", "path[1]", ...
  Location where;                    ///< of the axis in the file
  [[nodiscard]] std::size_t count() const {
    return target.width > 0 ? values.size() / static_cast<std::size_t>(target.width) : 0;
  }
};

/// Which fields each quadrotor and each cable set itself in the file, so that a path into a base
/// section (quadrotor.*, winch.*, attach) leaves them alone. Keys are dotted field names relative
/// to the element: "quadrotor.mass", "winch.drum_radius", "winch.mount.rot_z", "attach"
/// (quadrotors); "mount.offset", "mount.rot_z" (cables).
struct Overrides {
  std::vector<std::set<std::string, std::less<>>> quadrotor;  ///< one set per quadrotor
  std::vector<std::set<std::string, std::less<>>> cable;      ///< one set per cable
};

/// The `analysis:` section of a study (docs/model.md §10): how the wrench analysis of every row
/// is run. SI, typed, no YAML; callers copy it into wrench::Options. New settings are added as
/// fields here and keys in src/study/analysis_section.cpp (e.g. a yaw mode).
struct AnalysisOptions {
  static constexpr int kMinPolygonRays = 8;
  static constexpr int kMaxPolygonRays = 4096;
  /// Boundary rays of each s_j = 2 tension polygon (wrench::Options::polygon_rays), in
  /// [kMinPolygonRays, kMaxPolygonRays]; 64 reproduces the results before the key existed.
  int polygon_rays = 64;
  /// `yaw: fixed` (default) analyses the System's own yaws; `yaw: optimal` maximises the capacity
  /// margin over every quadrotor's yaw first (optimize::best_yaw, docs/model.md §12b) and adds
  /// yaw_<j> columns.
  bool optimal_yaw = false;
  /// `certify: true`: every sweep of the study certifies its tension intervals (docs/model.md
  /// §11), as `vacts sweep --certify` does; `analyze` always certifies.
  bool certify = false;
  /// `continuation: true`: every sweep of the study starts each tension boundary's refinement
  /// from the previous rows' along the fastest axis (docs/model.md §11b), as `vacts sweep
  /// --continuation` does: faster, with other last bits in the ends than without.
  bool continuation = false;
};

/// The `sweep:` section (docs/model.md §8): the axes of the Cartesian product of rows, typed
/// (compiled paths and their values in file units).
struct SweepSpec {
  std::vector<Axis> axes;  ///< Cartesian product, first axis slowest
  Location where;          ///< of the `sweep:` section (of the file when there is none)
};

/// Where the typed sections were in the file, for the errors their users raise later (a
/// DesignModel that cannot cover the system, `method: smooth` refused, a section absent): the
/// location of the section itself (file:0:0 when absent) and of `optimize.method`.
struct SectionLocations {
  Location optimize;
  Location optimize_method;
  Location simulate;
};

struct OutputSpec;  // vacts/study/output.hpp

/// The row a System was last written with by Study::apply_row: the digit of every axis (the
/// index of its value), for the next call to write only what changed.
struct AppliedRow {
  std::vector<std::uint64_t> digits;  ///< of the row written last, when `valid`
  std::uint64_t index = 0;            ///< that row's index, when `valid`
  bool valid = false;                 ///< false: unknown, every axis is written
  void forget() { valid = false; }
};

struct Study {
  std::string file;         ///< as given on the command line
  std::string name;         ///< names the output folder
  std::string sha256;       ///< of the file's bytes, hex: traces a table to its input
  model::System system;     ///< the base configuration, resolved and validated
  nlohmann::json resolved;  ///< the whole study with defaults filled in (results.json)
  Overrides overrides;      ///< fields set per quadrotor / per cable (reach of base paths)
  // ---- the typed settings of the sections (SI units; no YAML past the loader) ----
  SweepSpec sweep;           ///< the `sweep:` section (no axes: one row, the base system)
  AnalysisOptions analysis;  ///< the `analysis:` section, defaults filled in
  /// The `optimize:` section (src/study/optimize_section.cpp); nullopt when absent or null
  /// (study::optimize_spec refuses that with the message of a missing section).
  std::optional<optimize::OptimizeSpec> optimize;
  /// The `simulate:` section (src/study/simulate_section.cpp); nullopt when absent or null.
  std::optional<sim::SimulateSpec> simulate;
  SectionLocations where;  ///< of the optimize and simulate sections, for later errors
  std::shared_ptr<const OutputSpec> output;  ///< the `output:` section (never null after load)
  /// Some quadrotor is placed by `position`: apply_row re-derives its cables after the axes.
  bool any_placed = false;
  /// Every axis writes plain fields (no single attitude angle, no position) and no quadrotor is
  /// placed: apply_row with an AppliedRow may write only the axes that changed (set by the
  /// loader; false writes every axis).
  bool plain_rows = false;

  /// Number of rows: the product of the axis counts (1 without a sweep), saturating at UINT64_MAX.
  [[nodiscard]] std::uint64_t row_count() const;
  /// Writes the axis values of row `index` into `sys`, a copy of `system` (or of a previous row),
  /// then derives the cables of placed quadrotors (docs/model.md §10b); throws
  /// std::runtime_error with the reason when one cannot be placed (an `error` row).
  void apply_row(std::uint64_t index, model::System& sys) const;
  /// The same, where `sys` holds the row `last` records (from the previous call with it): only
  /// the axes from the first one whose value differs are written (every later one again too, so
  /// that where two axes overlap the later axis still wins), which leaves the same System, as
  /// every axis writes plain fields. A sweep's consecutive rows differ in the last axis alone,
  /// so most rows write one axis. Without `plain_rows` (an axis decomposes the payload's attitude
  /// or places a quadrotor, or some quadrotor is placed) every axis is written, as above.
  /// `last` then records this row; clear it (AppliedRow::forget) whenever `sys` is changed
  /// otherwise.
  void apply_row(std::uint64_t index, model::System& sys, AppliedRow& last) const;
  /// The axis values of row `index` in CSV column order (file units), appended to `out` after
  /// clear.
  void row_values(std::uint64_t index, std::vector<double>& out) const;
  /// The same, taking the digits from `applied` where it records row `index` (apply_row with it
  /// wrote that row last), so that no division is needed. `digits` (optional): also the index of
  /// the row's value in each axis (sweep.axes order).
  void row_values(std::uint64_t index, const AppliedRow& applied, std::vector<double>& out,
                  std::vector<std::uint64_t>* digits = nullptr) const;
  /// All CSV column names of the axes, in order.
  [[nodiscard]] std::vector<std::string> axis_columns() const;
};

/// Loads, resolves and validates a study file (YAML; JSON is accepted). Throws Error.
Study load(const std::string& path);
/// The same from text; `file` names it in messages.
Study load_text(std::string_view text, const std::string& file);

/// Limits on hostile or mistaken input (documented in docs/study-format.md).
inline constexpr std::size_t kMaxFileBytes = 16u << 20;  ///< 16 MiB
inline constexpr int kMaxNesting = 64;                   ///< nested lists/maps (pre-scanned)
inline constexpr int kMaxCables = model::kMaxCables;
inline constexpr std::size_t kMaxAxisValues = 10'000'000;  ///< values of one sweep axis
/// The resolved study (check --json, results.json) lists an axis's values up to this many; a
/// longer axis written as a range is restated as that range (the same doubles when read again),
/// so that a 10^7-value axis does not make 280 MB of JSON.
inline constexpr std::size_t kResolvedValuesMax = 10'000;

/// Throws Error at the sweep's location when the row count exceeds `limit` and `force` is false
/// (the sweep engine calls it before starting; `--force` lifts the limit).
void check_row_limit(const Study& study, bool force, std::uint64_t limit = 1'000'000'000);

/// A rule a System breaks (model/validate.hpp): the resolved path and what was expected and found.
using Violation = model::Violation;

/// Checks every range and cross-field rule of a resolved System (SI units inside, messages in
/// file units: degrees): model::validate, which walks the schema. The loader runs it on the base
/// system and on every swept value; other areas may run it on a System they modified (e.g. the
/// optimiser's design variables).
std::optional<Violation> validate_system(const model::System& sys);

/// validate_system without the rule that the two cables of a quadrotor meet (docs/model.md §10b),
/// model::validate_open:
/// for the optimiser's bounds, where a design whose geometry does not close is an infeasible
/// point (a constraint), not an invalid study.
std::optional<Violation> validate_system_open(const model::System& sys);

/// Whether a row of `study`'s sweep can break a rule that no single axis value breaks, so that each
/// row must be validated again. The loader checks every axis value on its own (ranges, and the
/// whole system at the axis' extremes), so a row can only fail a *cross-field* rule whose fields
/// two different axes set (thrust_min/thrust_max, tension_min/tension_max), or a rule on the cable
/// topology (cable.quadrotor, cable.attachment, payload.attachments: any axis there, since an
/// interior index value is not probed at load), or the closure of a quadrotor's two given cables
/// (docs/model.md §10b: any axis on a direction, length, mount or drum while such a pair exists;
/// the loader does not probe closure per axis). False lets a sweep skip
/// validate_system per row (~8 % of a case-study row). Keep in step with validate_system's rules.
bool rows_need_validation(const Study& study);

/// The System as the `system:` section of a study with every default filled in (file units:
/// degrees). Loading it back as a study gives the same System.
nlohmann::json system_json(const model::System& sys);

/// Compiles a numeric path of `study.system` (for sweeps and design variables). Throws Error at
/// `where` with the path when it names nothing numeric.
PathRef compile_path(const Study& study, const std::string& path, const Location& where);

/// The typed `optimize:` settings of `study`; throws Error at the section (path "optimize") when
/// the study has none.
const optimize::OptimizeSpec& optimize_spec(const Study& study);

/// The typed `simulate:` settings of `study`; throws the same Error as an empty section (no
/// duration and no waypoint) when the study has none.
sim::SimulateSpec simulate_spec(const Study& study);

}  // namespace vacts::study
