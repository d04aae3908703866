// The batch engine (docs/sweep.md). Determinism: a row's text depends only on its index (each
// thread evaluates from its own copy of the base System, and apply_row sets every axis), and
// rows reach the file through a serial in-order stage, so the bytes are the same for any number
// of threads, chunk size, shard grouping or MPI ranks.
#include "vacts/sweep/sweep.hpp"

#include <fcntl.h>
#include <oneapi/tbb/concurrent_queue.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_pipeline.h>
#include <oneapi/tbb/task_arena.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <numbers>
#include <optional>
#include <system_error>
#include <thread>

#include "vacts/dynamics/manipulability.hpp"
#include "vacts/io/files.hpp"
#include "vacts/io/progress.hpp"
#include "vacts/optimize/best_yaw.hpp"

#ifdef VACTS_HAVE_MPI
#include <mpi.h>
#endif

namespace vacts::study {

namespace fs = std::filesystem;
using io::RowStatus;

// ---------------------------------------------------------------------------------------------
// Shards

Shard parse_shard(std::string_view text) {
  const auto bad = [&] {
    return SweepError(SweepError::Kind::bad_input,
                      "--shard: expected i/N with integers 0 <= i < N (e.g. 0/4), got '" +
                          std::string(text) + "'");
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) throw bad();
  Shard s;
  const char* b = text.data();
  const char* m = b + slash;
  const char* e = b + text.size();
  auto r1 = std::from_chars(b, m, s.index);
  auto r2 = std::from_chars(m + 1, e, s.count);
  if (r1.ec != std::errc() || r1.ptr != m || r2.ec != std::errc() || r2.ptr != e || slash == 0 ||
      s.count == 0 || s.index >= s.count)
    throw bad();
  return s;
}

io::ShardInfo shard_rows(std::uint64_t rows, Shard s) {
  // floor(i R / N) without overflow: 128-bit product (a GCC/Clang extension).
  __extension__ using u128 = unsigned __int128;
  const auto edge = [&](std::uint64_t i) {
    return static_cast<std::uint64_t>(static_cast<u128>(rows) * i / s.count);
  };
  return {s.index, s.count, edge(s.index), edge(s.index + 1)};
}

// ---------------------------------------------------------------------------------------------
// Columns, conventions, metadata

io::Columns columns_of(const Study& study) {
  return {study.axis_columns(), study.system.m(), study.system.n(),
          study.analysis.optimal_yaw ? study.system.n() : 0};
}

nlohmann::json conventions(const Study& study, const wrench::Options& analysis) {
  const model::System& s = study.system;
  std::string exit = "none (ACTS: no winch)";
  if (s.has_winch && !s.quadrotors.empty()) {
    bool tangent = false, fixed = false;
    for (const auto& q : s.quadrotors)
      (q.winch.exit == model::ExitModel::tangent ? tangent : fixed) = true;
    exit = tangent && fixed ? "mixed (per quadrotor)" : (tangent ? "tangent" : "fixed");
  }
  return {
      {"model_md",
       "shared/design/model.md sections 1 (frames: z up, gravity -g0 e3, cable unit u_i), 2 "
       "(propeller space P), 3 (winch, exit model), 4 (quasi-static equilibrium), 5 (four spaces, "
       "capacity margin), 6 (manipulability), 9 (result table)"},
      {"gravity_m_s2", s.gravity},
      {"angles", "degrees in study files and in the axis columns; radians inside"},
      {"winch_exit_model", exit},
      {"tension_tolerance_N", analysis.tension_tolerance},
      {"scan_points", analysis.scan_points},
      {"polygon_rays", analysis.polygon_rays},
      {"capacity_margin",
       "gamma = min_k min_j (d_j - n_j . w_r,k) over the facets of W_a and the required vertices; "
       "-inf with status infeasible for an empty tension space or a flat W_a"},
      {"manipulability", s.has_winch ? "VACTS: J = A^-1 [I, -U] (eq:manipulability, eq:normJ)"
                                     : "ACTS: J = A^-1 (eq:manipulability, eq:normJ)"},
      {"best_row", "largest capacity_margin among ok rows; ties go to the lowest index"},
      {"numbers",
       "shortest round-trip decimal (std::to_chars); -inf as -inf; NaN as an empty field"},
  };
}

nlohmann::json results_json(const Study& study, const SweepReport& r,
                            const wrench::Options& analysis) {
  const io::Columns cols = columns_of(study);
  nlohmann::json best = nullptr;
  if (r.best.found) {
    std::vector<double> v;
    study.row_values(r.best.index, v);
    nlohmann::json axes = nlohmann::json::object();
    for (std::size_t k = 0; k < cols.axes.size() && k < v.size(); ++k)
      axes[cols.axes[k]] = io::json_number(v[k]);
    best = {{"index", r.best.index},
            {"capacity_margin", io::json_number(r.best.capacity_margin)},
            {"axes", axes}};
  }
  nlohmann::json columns = nlohmann::json::array();
  {
    const std::string h = io::csv_header(cols);
    std::string_view rest(h.data(), h.size() - 1);
    // Header names hold no commas except quoted axis paths (not produced by the study grammar).
    std::size_t p = 0;
    while (p <= rest.size()) {
      const std::size_t q = std::min(rest.find(',', p), rest.size());
      columns.push_back(std::string(rest.substr(p, q - p)));
      p = q + 1;
    }
  }
  return {{"vacts_results", 1},
          {"program", {{"name", "vacts"}, {"version", VACTS_VERSION}}},
          {"study",
           {{"file", study.file},
            {"name", study.name},
            {"sha256", study.sha256},
            {"rows", r.study_rows}}},
          {"resolved", study.resolved},
          {"conventions", conventions(study, analysis)},
          {"columns", columns},
          {"shard",
           {{"index", r.shard.index},
            {"count", r.shard.count},
            {"row_begin", r.shard.row_begin},
            {"row_end", r.shard.row_end}}},
          {"rows",
           {{"total", r.counts.total()},
            {"ok", r.counts.ok},
            {"infeasible", r.counts.infeasible},
            {"error", r.counts.error}}},
          {"best", best},
          {"wall_time_s", r.wall_time_s},
          {"threads", r.threads},
          {"ranks", r.ranks},
          {"resumed", r.resumed_from > 0}};
}

// ---------------------------------------------------------------------------------------------
// Row evaluation

struct RowEngine::Impl {
  const Study& study;
  io::Columns columns;
  model::System sys;  // this thread's copy of the base, rows written into it by apply_row
  wrench::Workspace ws;
  std::vector<double> values;
  std::vector<io::RepeatedDouble> axis_text;  // the axes' last text, one per axis
  std::string message;
  bool variable_lengths;
  bool validate_rows;  // rows_need_validation: only when two axes meet in a cross-field rule
  const wrench::Analysis* analysis = nullptr;
  double manipulability = std::numeric_limits<double>::quiet_NaN();
  model::System yaw_sys;        // analysis: {yaw: optimal}: the row with its best yaws
  std::vector<double> yaw_deg;  // and those yaws (degrees), the yaw_<j> columns

  Impl(const Study& s, const wrench::Options& o)
      : study(s),
        columns(columns_of(s)),
        sys(s.system),
        ws(s.system, o),
        variable_lengths(s.system.has_winch),
        validate_rows(rows_need_validation(s)) {
    values.reserve(columns.axes.size());
    axis_text.resize(columns.axes.size());
    yaw_deg.resize(static_cast<std::size_t>(columns.yaw));
  }

  // A non-finite number where a finite one is expected makes the row an error (it would
  // otherwise be an empty field that reads as "not applicable").
  bool finite_or_error(double v, const char* what, int k) {
    if (std::isfinite(v)) return true;
    message = std::string("non-finite ") + what + (k >= 0 ? "_" + std::to_string(k) : "");
    return false;
  }

  RowStatus evaluate(std::uint64_t index) {
    analysis = nullptr;
    manipulability = std::numeric_limits<double>::quiet_NaN();
    try {
      study.apply_row(index, sys);
      // Axis values are validated one by one when the study is loaded; a combination can still
      // break a cross-field rule (e.g. thrust_min > thrust_max) when two axes set its fields:
      // such a row is an error row.
      if (validate_rows) {
        if (auto v = validate_system(sys)) {
          message = v->path + ": " + v->message;
          return RowStatus::error;
        }
      }
      const bool best_yaw = columns.yaw > 0;
      if (best_yaw) {  // docs/model.md §12b: maximise gamma over the yaws, analyse there
        const optimize::BestYaw b = optimize::best_yaw(sys, yaw_sys, ws);
        for (std::size_t j = 0; j < yaw_deg.size(); ++j)
          yaw_deg[j] = b.yaw[j] * 180.0 / std::numbers::pi;
      }
      const model::System& row_sys = best_yaw ? yaw_sys : sys;
      const wrench::Analysis& a = wrench::analyze(row_sys, ws);
      analysis = &a;
      if (a.status == wrench::Status::error) {
        message = wrench::message(a.error);
        return RowStatus::error;
      }
      if (a.status == wrench::Status::infeasible) {
        if (!(a.capacity_margin == -std::numeric_limits<double>::infinity())) {
          message = "infeasible analysis with a capacity margin other than -inf";
          return RowStatus::error;
        }
      } else if (!finite_or_error(a.capacity_margin, "capacity_margin", -1)) {
        return RowStatus::error;
      } else {
        for (std::size_t i = 0; i < a.cables.size(); ++i) {
          if (!finite_or_error(a.cables[i].tension_min, "tension_min", static_cast<int>(i)) ||
              !finite_or_error(a.cables[i].tension_max, "tension_max", static_cast<int>(i)))
            return RowStatus::error;
        }
        for (std::size_t j = 0; j < a.quadrotors.size(); ++j) {
          if (!finite_or_error(a.quadrotors[j].thrust_max, "thrust_max", static_cast<int>(j)))
            return RowStatus::error;
        }
      }
      manipulability = dynamics::manipulability(row_sys, variable_lengths);
      if (std::isinf(manipulability)) {  // NaN means "not applicable", infinity is a failure
        message = "non-finite manipulability";
        return RowStatus::error;
      }
      return a.status == wrench::Status::ok ? RowStatus::ok : RowStatus::infeasible;
    } catch (const std::exception& e) {
      message = e.what();
    } catch (...) {
      message = "unknown exception";
    }
    // The copy may be half-written: start the next row from the base again.
    sys = study.system;
    analysis = nullptr;
    return RowStatus::error;
  }

  RowStatus row(std::uint64_t index, io::TextBuffer& out) {
    const RowStatus st = evaluate(index);
    study.row_values(index, values);
    io::append_row(out, columns, index, values.data(), st,
                   st == RowStatus::error ? std::string_view(message) : std::string_view(),
                   st == RowStatus::error ? nullptr : analysis, manipulability, axis_text.data(),
                   columns.yaw > 0 ? yaw_deg.data() : nullptr);
    return st;
  }
};

RowEngine::RowEngine(const Study& study, const wrench::Options& analysis)
    : impl_(std::make_unique<Impl>(study, analysis)) {}
RowEngine::~RowEngine() = default;

io::RowStatus RowEngine::row(std::uint64_t index, io::TextBuffer& out) {
  return impl_->row(index, out);
}

io::RowStatus RowEngine::evaluate(std::uint64_t index, double& margin) {
  const RowStatus st = impl_->evaluate(index);
  margin = impl_->analysis != nullptr ? impl_->analysis->capacity_margin
                                      : -std::numeric_limits<double>::infinity();
  return st;
}

void RowEngine::rows(std::uint64_t begin, std::uint64_t end, io::TextBuffer& out,
                     io::StatusCounts& counts, io::BestRow& best) {
  for (std::uint64_t r = begin; r < end; ++r) {
    const RowStatus st = impl_->row(r, out);
    counts.add(st);
    if (st == RowStatus::ok) best.offer(r, impl_->analysis->capacity_margin);
  }
}

// ---------------------------------------------------------------------------------------------
// The run

namespace {

using Clock = std::chrono::steady_clock;

struct Chunk {
  std::uint64_t begin = 0;
  std::uint64_t end = 0;
  io::TextBuffer text;
  io::StatusCounts counts;
  io::BestRow best;
};

struct Paths {
  fs::path partial, final_csv, json, checkpoint;
  explicit Paths(const fs::path& dir)
      : partial(dir / "results.csv.partial"),
        final_csv(dir / "results.csv"),
        json(dir / "results.json"),
        checkpoint(dir / "results.checkpoint.json") {}
};

#ifdef VACTS_HAVE_MPI
// A chunk travels from rank r to rank 0 as a fixed-size header (its rows, statistics and text
// size) followed by its text in pieces of at most 1 GiB: MPI counts are ints, and a chunk of
// 2^24 rows can exceed 2^31 bytes. Messages from one rank with one tag arrive in the order they
// were sent (MPI's non-overtaking rule), which keeps each rank's chunks in order. The ranks are
// assumed to share the byte order and the double format (a homogeneous cluster).
struct ChunkHeader {
  std::uint64_t begin, end, ok, infeasible, error, found, best_index, text_bytes;
  double best_margin;
};
constexpr int kHeaderTag = 1;
constexpr int kTextTag = 2;
constexpr std::size_t kMaxPiece = std::size_t{1} << 30;

void send_chunk(const Chunk& c) {
  const ChunkHeader h{c.begin,
                      c.end,
                      c.counts.ok,
                      c.counts.infeasible,
                      c.counts.error,
                      c.best.found ? 1u : 0u,
                      c.best.index,
                      c.text.size(),
                      c.best.capacity_margin};
  MPI_Send(&h, static_cast<int>(sizeof h), MPI_BYTE, 0, kHeaderTag, MPI_COMM_WORLD);
  const std::string_view text = c.text.view();
  for (std::size_t off = 0; off < text.size(); off += kMaxPiece) {
    const std::size_t n = std::min(kMaxPiece, text.size() - off);
    MPI_Send(text.data() + off, static_cast<int>(n), MPI_BYTE, 0, kTextTag, MPI_COMM_WORLD);
  }
}

// Rank 0: receives the next chunk of rank `src`, which must hold the rows [begin, end).
void receive_chunk(int src, std::uint64_t begin, std::uint64_t end, Chunk& into) {
  ChunkHeader h{};
  MPI_Recv(&h, static_cast<int>(sizeof h), MPI_BYTE, src, kHeaderTag, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  if (h.begin != begin || h.end != end)
    throw SweepError(SweepError::Kind::io,
                     "MPI: rank " + std::to_string(src) + " sent rows " + std::to_string(h.begin) +
                         ".." + std::to_string(h.end) + " where rows " + std::to_string(begin) +
                         ".." + std::to_string(end) + " were expected");
  into.begin = h.begin;
  into.end = h.end;
  into.counts = {h.ok, h.infeasible, h.error};
  into.best = {};
  if (h.found != 0) into.best.offer(h.best_index, h.best_margin);
  into.text.clear();
  char* dst = into.text.room(h.text_bytes);
  for (std::uint64_t off = 0; off < h.text_bytes; off += kMaxPiece) {
    const std::size_t n = std::min<std::uint64_t>(kMaxPiece, h.text_bytes - off);
    MPI_Recv(dst + off, static_cast<int>(n), MPI_BYTE, src, kTextTag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
  }
  into.text.commit(dst + h.text_bytes);
}
#endif

SweepError bad(const std::string& what) {
  return SweepError(SweepError::Kind::bad_input, what);
}

std::string shard_text(const io::ShardInfo& s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count) + " (rows " +
         std::to_string(s.row_begin) + ".." + std::to_string(s.row_end) + ")";
}

// The output side, on the process that writes (rank 0): partial table, checkpoints, progress.
class Sink {
 public:
  Sink(const Study& study, const SweepOptions& opt, const io::ShardInfo& range)
      : study_(study), opt_(opt), paths_(opt.out_dir), range_(range) {
    header_ = io::csv_header(columns_of(study));
    ck_.study_sha256 = study.sha256;
    ck_.version = VACTS_VERSION;
    ck_.header_sha256 = io::sha256_hex(header_);
    ck_.shard = range;
  }

  /// Validates the output folder and any unfinished table; opens the partial table. Returns
  /// false when the table is already complete (only results.json was missing).
  bool open() {
    try {
      io::ensure_writable_directory(opt_.out_dir);
    } catch (const io::IoError& e) {
      throw bad(std::string("cannot write results: ") + e.what());
    }
    lock_folder();
    bool has_partial = fs::exists(paths_.partial);
    const bool has_ck = fs::exists(paths_.checkpoint);
    if (opt_.resume && has_partial && !has_ck) {
      // Killed between creating the partial table and its first checkpoint (written right after
      // the header, before any row): at most the header is there, nothing is lost by starting
      // again. A partial holding more than that without its checkpoint is still refused below.
      std::error_code ec;
      const auto size = fs::file_size(paths_.partial, ec);
      if (!ec && size <= header_.size()) {
        fs::remove(paths_.partial, ec);
        has_partial = fs::exists(paths_.partial);
      }
    }
    if ((has_partial || has_ck) && !opt_.resume) {
      throw bad(paths_.partial.string() +
                ": an unfinished sweep is there: continue it with --resume, or delete " +
                paths_.partial.string() + " and " + paths_.checkpoint.string() + " to start again");
    }
    if (opt_.resume && (has_partial || has_ck)) {
      if (!has_ck) {
        throw bad(paths_.checkpoint.string() + ": missing, so " + paths_.partial.string() +
                  " cannot be resumed safely; delete it to start again");
      }
      io::Checkpoint old;
      try {
        old = io::checkpoint_from_json(nlohmann::json::parse(io::read_file(paths_.checkpoint)));
      } catch (const std::exception& e) {
        throw bad(paths_.checkpoint.string() + ": not a valid checkpoint: " + e.what());
      }
      check_matches(old);
      if (!has_partial) {
        // Killed after the final rename, before results.json: the table is complete.
        std::error_code ec;
        if (old.rows_done == range_.row_end - range_.row_begin && fs::exists(paths_.final_csv) &&
            fs::file_size(paths_.final_csv, ec) == old.bytes) {
          ck_ = old;
          prior_elapsed_ = old.elapsed_s;
          return false;
        }
        throw bad(paths_.partial.string() + ": missing although " + paths_.checkpoint.string() +
                  " exists; delete the checkpoint to start again");
      }
      try {
        const std::string head = read_prefix(paths_.partial, header_.size());
        if (head != header_)
          throw bad(paths_.partial.string() + ": its header differs from this study's columns");
        file_.emplace(io::AppendFile::reopen_at(paths_.partial, old.bytes));
      } catch (const io::IoError& e) {
        throw bad(std::string("cannot resume: ") + e.what());
      }
      ck_ = old;
      prior_elapsed_ = old.elapsed_s;
      return true;
    }
    try {
      file_.emplace(io::AppendFile::create(paths_.partial));
      file_->write(header_);
      ck_.bytes = file_->size();
      checkpoint();
    } catch (const io::IoError& e) {
      throw bad(std::string("cannot write results: ") + e.what());
    }
    return true;
  }

  Sink(const Sink&) = delete;
  Sink& operator=(const Sink&) = delete;
  ~Sink() {
    if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the folder's lock
  }

  [[nodiscard]] std::uint64_t rows_done() const { return ck_.rows_done; }
  [[nodiscard]] const io::Checkpoint& state() const { return ck_; }
  [[nodiscard]] double elapsed() const {
    return prior_elapsed_ + std::chrono::duration<double>(Clock::now() - start_).count();
  }

  void start_progress() {
    progress_.emplace(range_.row_end - range_.row_begin, ck_.rows_done, opt_.progress);
  }

  /// Appends the rows [begin, end) of one chunk (they follow the rows already written).
  void write(std::string_view text, std::uint64_t end, const io::StatusCounts& counts,
             const io::BestRow& best) {
    file_->write(text);
    ck_.rows_done = end - range_.row_begin;
    ck_.counts.add(counts);
    ck_.best.offer(best);
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_checkpoint_).count() >= opt_.checkpoint_interval_s)
      checkpoint();
    if (progress_) progress_->update(ck_.rows_done);
  }

  /// fsync the table, then record (atomically) how much of it is complete.
  void checkpoint() {
    file_->sync();
    ck_.bytes = file_->size();
    ck_.elapsed_s = elapsed();
    io::write_file_atomic(paths_.checkpoint, to_json(ck_).dump(1) + "\n");
    last_checkpoint_ = Clock::now();
  }

  void interrupted() {
    checkpoint();
    file_->close();
    if (progress_) progress_->finish(ck_.rows_done);
  }

  /// The table is complete: rename it, write results.json, drop the checkpoint.
  void complete(const SweepReport& report) {
    if (file_) {
      checkpoint();
      file_->close();
      io::rename_durable(paths_.partial, paths_.final_csv);
    }
    if (progress_) progress_->finish(ck_.rows_done);
    io::write_file_atomic(paths_.json, results_json(study_, report, opt_.analysis).dump(2) + "\n");
    std::error_code ec;
    fs::remove(paths_.checkpoint, ec);
    io::sync_directory(opt_.out_dir);
  }

 private:
  // One writer per folder: a second `vacts sweep` into the same folder, or the ranks of an
  // mpirun killed by SIGKILL (they outlive it by about a second), would interleave rows. The
  // kernel releases a flock when its holder dies, however it dies, so a stale lock cannot stay.
  // A holder that is still there is waited for (at most 10 s: a dying job), then refused.
  void lock_folder() {
    lock_fd_ = ::open(opt_.out_dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (lock_fd_ < 0) return;  // a folder that cannot be opened for reading: no lock to take
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      if (errno == EINTR) continue;
      if (errno != EWOULDBLOCK) return;  // a file system without locks (ENOLCK, EOPNOTSUPP)
      if (Clock::now() >= deadline) {
        throw bad(opt_.out_dir.string() +
                  ": another vacts sweep is writing into this folder (still after 10 s); wait "
                  "for it to end, or use another --out");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  void check_matches(const io::Checkpoint& old) const {
    const std::string where = paths_.checkpoint.string() + ": cannot resume: ";
    if (old.study_sha256 != ck_.study_sha256) {
      throw bad(where + "the study file changed since the unfinished sweep started (sha256 " +
                ck_.study_sha256 + ", the checkpoint has " + old.study_sha256 +
                "); restore it, or delete " + paths_.partial.string() + " to start again");
    }
    if (old.shard.index != ck_.shard.index || old.shard.count != ck_.shard.count ||
        old.shard.row_begin != ck_.shard.row_begin || old.shard.row_end != ck_.shard.row_end) {
      throw bad(where + "the options differ: the unfinished sweep is --shard " +
                shard_text(old.shard) + ", this one is --shard " + shard_text(ck_.shard));
    }
    if (old.version != ck_.version) {
      throw bad(where + "it was written by vacts " + old.version + ", this is vacts " +
                ck_.version);
    }
    if (old.header_sha256 != ck_.header_sha256)
      throw bad(where + "its columns differ from this study's");
    if (old.rows_done > ck_.shard.row_end - ck_.shard.row_begin)
      throw bad(where + "it records more rows than the sweep has");
  }

  static std::string read_prefix(const fs::path& p, std::size_t n) {
    return io::read_file(p, n);  // the partial table can be gigabytes: read its header only
  }

  const Study& study_;
  const SweepOptions& opt_;
  Paths paths_;
  io::ShardInfo range_;
  std::string header_;
  io::Checkpoint ck_;
  std::optional<io::AppendFile> file_;
  std::optional<io::Progress> progress_;
  double prior_elapsed_ = 0.0;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_checkpoint_ = Clock::now();
  int lock_fd_ = -1;
};

std::uint64_t auto_chunk(std::uint64_t rows, unsigned workers) {
  // A few thousand rows amortise the pipeline's hand-offs; small sweeps still get >= 8 chunks
  // per worker so every thread has work.
  const std::uint64_t target = rows / (8ull * std::max(1u, workers)) + 1;
  return std::clamp<std::uint64_t>(target, 64, 4096);
}

bool stop_requested(const SweepOptions& opt) {
  return opt.stop != nullptr && opt.stop->load(std::memory_order_relaxed);
}

}  // namespace

SweepReport run_sweep(const Study& study, const SweepOptions& opt) {
  const auto t0 = Clock::now();
  SweepReport report;
  report.study_rows = study.row_count();
  check_row_limit(study, opt.force, opt.row_limit);
  if (opt.shard.count == 0 || opt.shard.index >= opt.shard.count)
    throw bad("--shard: expected i/N with 0 <= i < N");
  if (!(std::isfinite(opt.checkpoint_interval_s) && opt.checkpoint_interval_s >= 0))
    throw bad("--checkpoint-interval: expected a finite number of seconds >= 0");
  if (!(std::isfinite(opt.chunk_delay_s) && opt.chunk_delay_s >= 0 && opt.chunk_delay_s <= 10)) {
    throw bad(
        "chunk delay (VACTS_TEST_CHUNK_DELAY_MS): expected a finite number of seconds in "
        "[0, 10]");
  }
  const io::ShardInfo range = shard_rows(report.study_rows, opt.shard);
  report.shard = range;
  const unsigned threads =
      opt.threads > 0 ? opt.threads : static_cast<unsigned>(tbb::info::default_concurrency());
  report.threads = threads;

  int rank = 0, ranks = 1;
#ifdef VACTS_HAVE_MPI
  if (opt.use_mpi) {
    // PMPI_Comm_rank: the sequential MUMPS under Ipopt exports a dummy MPI_Comm_rank (always 0)
    // that shadows the real one (cmd_sweep.cpp).
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  }
#endif
  report.rank = rank;
  report.ranks = ranks;

  // Rank 0 validates the output side and finds where to start; the others learn it from it, so a
  // refusal ends every rank the same way (SweepError bad_input on all: no rank waits forever).
  std::optional<Sink> sink;
  std::uint64_t start_row = range.row_begin;
  bool table_complete = false;
  std::exception_ptr refusal;
  if (rank == 0) {
    sink.emplace(study, opt, range);
    try {
      table_complete = !sink->open();
      start_row = range.row_begin + sink->rows_done();
    } catch (...) {
      if (ranks == 1) throw;
      refusal = std::current_exception();
    }
  }
  const std::uint64_t total_rows = range.row_end - range.row_begin;
  std::uint64_t chunk =
      opt.chunk_rows > 0 ? opt.chunk_rows : auto_chunk(total_rows, threads * ranks);
#ifdef VACTS_HAVE_MPI
  if (ranks > 1) {
    std::uint64_t msg[4] = {refusal ? 0u : 1u, start_row, chunk, table_complete ? 1u : 0u};
    MPI_Bcast(msg, 4, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    if (msg[0] == 0) {
      if (rank == 0) std::rethrow_exception(refusal);
      throw bad("rank 0 refused the sweep");
    }
    start_row = msg[1];
    chunk = msg[2];
    table_complete = msg[3] != 0;
  }
#endif
  report.resumed_from = start_row - range.row_begin;

  if (!table_complete) {
    if (sink) sink->start_progress();
    // Chunk c covers [start_row + c chunk, ...); with MPI, rank r evaluates chunks c = r mod K.
    const std::uint64_t nchunks = (range.row_end - start_row + chunk - 1) / chunk;
    const auto chunk_begin = [&](std::uint64_t c) { return start_row + c * chunk; };
    const auto chunk_end = [&](std::uint64_t c) {
      return std::min(range.row_end, start_row + (c + 1) * chunk);
    };
    tbb::enumerable_thread_specific<std::unique_ptr<RowEngine>> engines;
    const std::size_t tokens = 2 * static_cast<std::size_t>(threads) + 1;
    std::vector<std::unique_ptr<Chunk>> pool;
    tbb::concurrent_queue<Chunk*> free_chunks;
    std::uint64_t next = static_cast<std::uint64_t>(rank);
    bool stopped = false;
#ifdef VACTS_HAVE_MPI
    Chunk incoming;  // rank 0: a chunk received from another rank
#endif

    // Stage 1 (serial): hands out this rank's chunks in order. Only the writing process obeys a
    // stop request; with MPI, rank 0 then ends the job after its checkpoint (docs/sweep.md).
    const auto take = [&](tbb::flow_control& fc) -> Chunk* {
      if (next >= nchunks || (rank == 0 && stop_requested(opt))) {
        stopped = next < nchunks;
        fc.stop();
        return nullptr;
      }
      Chunk* c = nullptr;
      if (!free_chunks.try_pop(c)) {
        pool.push_back(std::make_unique<Chunk>());
        c = pool.back().get();
      }
      c->begin = chunk_begin(next);
      c->end = chunk_end(next);
      next += static_cast<std::uint64_t>(ranks);
      return c;
    };
    // Stage 2 (parallel): evaluates and formats the rows of a chunk.
    const auto evaluate = [&](Chunk* c) {
      std::unique_ptr<RowEngine>& e = engines.local();
      if (!e) e = std::make_unique<RowEngine>(study, opt.analysis);
      c->text.clear();
      c->counts = {};
      c->best = {};
      e->rows(c->begin, c->end, c->text, c->counts, c->best);
      if (opt.chunk_delay_s > 0)
        std::this_thread::sleep_for(std::chrono::duration<double>(opt.chunk_delay_s));
      return c;
    };
    // Stage 3 (serial, in order): rank 0 writes its chunk c, then receives and writes the chunks
    // c+1 .. c+K-1 of the other ranks, so the file grows in index order; the other ranks send.
    // This stage is the only one that calls MPI (MPI_THREAD_SERIALIZED is enough).
    const auto output = [&](Chunk* c) {
      if (rank == 0) {
        sink->write(c->text.view(), c->end, c->counts, c->best);
#ifdef VACTS_HAVE_MPI
        const std::uint64_t own = (c->begin - start_row) / chunk;
        const std::uint64_t last = std::min(nchunks, own + static_cast<std::uint64_t>(ranks));
        for (std::uint64_t k = own + 1; k < last; ++k) {
          receive_chunk(static_cast<int>(k % static_cast<std::uint64_t>(ranks)), chunk_begin(k),
                        chunk_end(k), incoming);
          sink->write(incoming.text.view(), incoming.end, incoming.counts, incoming.best);
        }
#endif
      } else {
#ifdef VACTS_HAVE_MPI
        send_chunk(*c);
#endif
      }
      free_chunks.push(c);
    };

    tbb::task_arena arena(static_cast<int>(threads));
    try {
      arena.execute([&] {
        tbb::parallel_pipeline(
            tokens, tbb::make_filter<void, Chunk*>(tbb::filter_mode::serial_in_order, take) &
                        tbb::make_filter<Chunk*, Chunk*>(tbb::filter_mode::parallel, evaluate) &
                        tbb::make_filter<Chunk*, void>(tbb::filter_mode::serial_in_order, output));
      });
    } catch (const io::IoError& e) {
      throw SweepError(
          SweepError::Kind::io,
          std::string(e.what()) +
              " (the rows up to the last checkpoint are kept: run again with --resume)");
    } catch (const SweepError&) {
      throw;
    } catch (const std::exception& e) {
      // With several ranks only this one knows: the caller must end the job (MPI_Abort), which
      // a SweepError of kind io tells it.
      if (ranks == 1) throw;
      throw SweepError(SweepError::Kind::io,
                       std::string("rank ") + std::to_string(rank) + ": " + e.what());
    }
    if (stopped && rank == 0) {
      sink->interrupted();
      report.outcome = SweepOutcome::interrupted;
    }
  }

  report.run_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (rank == 0) {
    report.counts = sink->state().counts;
    report.best = sink->state().best;
    report.rows_done = sink->state().rows_done;
    report.wall_time_s = sink->elapsed();
    if (report.outcome == SweepOutcome::complete) {
      try {
        sink->complete(report);
      } catch (const io::IoError& e) {
        throw SweepError(SweepError::Kind::io, e.what());
      }
    }
  }
#ifdef VACTS_HAVE_MPI
  if (ranks > 1 && report.outcome == SweepOutcome::complete) {
    // Every rank reports the same counts (its exit status depends on the error count).
    std::uint64_t c[4] = {report.counts.ok, report.counts.infeasible, report.counts.error,
                          report.rows_done};
    MPI_Bcast(c, 4, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    report.counts = {c[0], c[1], c[2]};
    report.rows_done = c[3];
  }
#endif
  return report;
}

}  // namespace vacts::study
