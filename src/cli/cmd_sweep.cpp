// `vacts sweep STUDY`: the batch engine (docs/sweep.md). Parses options, wires signals and MPI,
// runs sweep::run_sweep and maps its outcome to the exit status: 0 every row ok or infeasible,
// 1 some row has status error (or writing failed mid-run), 2 bad input, 130 interrupted.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "vacts/io/output_plan.hpp"
#include "vacts/model/system.hpp"
#include "vacts/study/output.hpp"
#include "vacts/study/study.hpp"
#include "vacts/sweep/metadata.hpp"
#include "vacts/sweep/sweep.hpp"

#ifdef VACTS_HAVE_MPI
#include <mpi.h>
#endif

namespace vacts::cli {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int sig) {
  // First SIGINT/SIGTERM: finish the rows in flight, checkpoint, exit 130. A second one: die now
  // (the last checkpoint still allows --resume).
  if (g_stop.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

struct SignalGuard {
  struct sigaction old_int {
  }, old_term{};
  SignalGuard() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR and are retried by the engine
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

struct Args {
  std::string study;
  std::string out;
  unsigned threads = 0;
  std::string shard;
  bool resume = false;
  bool force = false;
  std::uint64_t chunk_rows = 0;
  double checkpoint_interval = 2.0;
  bool no_progress = false;
  bool certify = false;
  bool continuation = false;
  // Output options (docs/model.md §14): each overrides the study's `output:` key of that name.
  study::OutputOverrides output;
};

// The study's `output:` section with the command line's options over it (study::override_output).
// A bad option is bad input located in the option itself ("--filter:1:COLUMN: output.filter:
// ...", exit 2).
std::shared_ptr<const study::OutputSpec> output_options(const Args& a, const study::Study& s) {
  return std::make_shared<study::OutputSpec>(study::override_output(s.output.get(), a.output));
}

#ifdef VACTS_HAVE_MPI
// Launched by mpirun/srun? (MPI is initialised only then, so a plain run never touches MPI and
// behaves exactly like the build without MPI.) OpenMPI's mpirun sets OMPI_COMM_WORLD_SIZE and
// PMIX_RANK, Slurm's srun PMI_SIZE (pmi2) or PMIX_RANK (pmix), MPICH's hydra MPI_LOCALNRANKS.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}
#endif

// One MPI session per process (only when launched by mpirun/srun); without MPI: one rank.
struct Ranks {
  int rank = 0;
  int count = 1;
  bool mpi = false;
#ifdef VACTS_HAVE_MPI
  Ranks() {
    if (!launched_by_mpi()) return;
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    mpi = true;
    // PMPI_, not MPI_: Debian's Ipopt links the sequential MUMPS, whose libmpiseq exports dummy
    // MPI_Init, MPI_Comm_rank and MPI_Finalize (rank 0 of 1) that come first in the symbol search
    // order; the profiling names exist only in the real library (docs/sweep.md, MPI caveats).
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &count);
    if (provided < MPI_THREAD_SERIALIZED) {
      if (rank == 0)
        std::cerr << "vacts sweep: the MPI library does not provide MPI_THREAD_SERIALIZED\n";
      MPI_Abort(MPI_COMM_WORLD, 2);
    }
  }
  ~Ranks() {
    if (mpi) PMPI_Finalize();  // PMPI_: see PMPI_Comm_rank above
  }
#else
  Ranks() = default;
#endif
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  /// Ends this process's part with `code`. A failure that only this rank knows of must end the
  /// whole job (MPI_Abort), or the other ranks would wait for it forever; failures every rank
  /// meets the same way (`collective`) return normally, so that MPI_Finalize is reached and
  /// mpirun reports the status without an abort.
  int fail(int code, [[maybe_unused]] bool collective) const {
#ifdef VACTS_HAVE_MPI
    if (count > 1 && !collective) {
      std::cerr.flush();
      MPI_Abort(MPI_COMM_WORLD, code);
    }
#endif
    return code;
  }
};

// Everything before the first row: the study file and the options. Every rank reads the study
// itself; with MPI the ranks then agree (they must all have read the same bytes, and one rank's
// failure is everybody's), so that a bad input ends every rank with status 2 and one message.
struct Prepared {
  std::optional<study::Study> study;
  sweep::SweepOptions opt;
  std::string table;  // the table's file name (results.csv, or results.csv.gz)
  int code = 0;       // 0 ready, else the exit status
  std::string message;
};

// VACTS_TEST_CHUNK_DELAY_MS (milliseconds, in [0, 10000]): the tests' fault-injection hook
// (sweep::SweepOptions::chunk_delay_s). Unset or empty: 0. Anything else is bad input.
double chunk_delay_from_environment() {
  const char* v = std::getenv("VACTS_TEST_CHUNK_DELAY_MS");
  if (v == nullptr || *v == '\0') return 0.0;
  char* end = nullptr;
  const double ms = std::strtod(v, &end);
  if (*end != '\0' || !(std::isfinite(ms) && ms >= 0 && ms <= 10000)) {
    throw sweep::SweepError(sweep::SweepError::Kind::bad_input,
                            std::string("VACTS_TEST_CHUNK_DELAY_MS: expected milliseconds in "
                                        "[0, 10000] (a test hook), got '") +
                                v + "'");
  }
  return ms / 1000.0;
}

Prepared prepare(const Args& a, const Ranks& ranks) {
  Prepared p;
  try {
    p.study.emplace(study::load(a.study));
    const study::Study& s = *p.study;
    sweep::SweepOptions& opt = p.opt;
    if (!a.shard.empty()) opt.shard = sweep::parse_shard(a.shard);
    if (!a.out.empty()) {
      opt.out_dir = a.out;
    } else if (opt.shard.count > 1) {
      opt.out_dir =
          std::filesystem::path("results") / s.name /
          ("shard-" + std::to_string(opt.shard.index) + "-of-" + std::to_string(opt.shard.count));
    } else {
      opt.out_dir = std::filesystem::path("results") / s.name;
    }
    opt.threads = a.threads;
    opt.resume = a.resume;
    opt.force = a.force;
    opt.chunk_rows = a.chunk_rows;
    opt.checkpoint_interval_s = a.checkpoint_interval;
    opt.analysis.certify = a.certify;
    opt.analysis.continuation = a.continuation;
    // The study's `analysis:` section (polygon_rays, certify) applied here too, so that the
    // header checked below is the one the sweep writes.
    opt.analysis = sweep::sweep_analysis(s, opt.analysis);
    opt.output = output_options(a, s);
    // Resolved here too, so that a bad column is refused before any rank opens its folder.
    p.table = sweep::output_plan(s, opt.analysis, opt.output.get()).file_name();
    opt.progress =
        (!a.no_progress && ranks.rank == 0 && ::isatty(STDERR_FILENO)) ? stderr : nullptr;
    opt.stop = &g_stop;
    opt.use_mpi = ranks.mpi;
    opt.chunk_delay_s = chunk_delay_from_environment();
  } catch (const study::Error& e) {
    p.code = 2;
    p.message = e.what();
  } catch (const sweep::SweepError& e) {
    p.code = e.kind() == sweep::SweepError::Kind::bad_input ? 2 : 1;
    p.message = std::string("vacts sweep: ") + e.what();
  } catch (const std::exception& e) {
    p.code = 1;
    p.message = std::string("vacts sweep: error: ") + e.what();
  }
#ifdef VACTS_HAVE_MPI
  if (ranks.count > 1) {
    char sha[65] = {};  // rank 0's study sha256 (hex), empty when it failed to read it
    if (ranks.rank == 0 && p.code == 0) p.study->sha256.copy(sha, 64);
    MPI_Bcast(sha, 65, MPI_CHAR, 0, MPI_COMM_WORLD);
    if (p.code == 0 && sha[0] != '\0' && p.study->sha256 != sha) {
      p.code = 2;
      p.message = "vacts sweep: " + a.study + ": rank " + std::to_string(ranks.rank) +
                  " read other bytes than rank 0 (sha256 " + p.study->sha256 + ", rank 0 has " +
                  sha + "): every rank must see the same study file";
    }
    int worst = 0;
    MPI_Allreduce(&p.code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    // Only the lowest rank that failed speaks (rank 0 when it failed), so one message appears.
    int mine = p.code != 0 ? ranks.rank : ranks.count, speaker = ranks.count;
    MPI_Allreduce(&mine, &speaker, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (ranks.rank != speaker) p.message.clear();
    p.code = worst;
  }
#endif
  return p;
}

// The options of this run that its checkpoint holds, for the --resume hint (a resume must repeat
// them): the analysis flags, then the output options.
std::string resume_options(const Args& a) {
  std::string s;
  if (a.certify) s += " --certify";
  if (a.continuation) s += " --continuation";
  const auto add = [&s](const char* flag, const std::optional<std::string>& v) {
    if (v) s += std::string(" ") + flag + " '" + *v + "'";
  };
  add("--columns", a.output.columns);
  add("--filter", a.output.filter);
  add("--top", a.output.top);
  add("--compress", a.output.compress);
  add("--digits", a.output.digits);
  return s;
}

int run_sweep_command(const Args& a) {
  const Ranks ranks;
  const bool speak = ranks.rank == 0;
  Prepared p = prepare(a, ranks);
  if (p.code != 0) {
    if (!p.message.empty()) std::cerr << p.message << '\n';
    return ranks.fail(p.code, true);
  }
  const sweep::SweepOptions& opt = p.opt;
  try {
    SignalGuard signals;
    const sweep::SweepReport r = sweep::run_sweep(*p.study, opt);
    if (r.outcome == sweep::SweepOutcome::interrupted) {
      if (speak) {
        std::cerr << "vacts sweep: interrupted after " << r.rows_done << " of "
                  << (r.shard.row_end - r.shard.row_begin) << " rows; the partial table is in "
                  << opt.out_dir.string() << ": continue with `vacts sweep " << a.study << " --out "
                  << opt.out_dir.string() << (a.shard.empty() ? "" : " --shard " + a.shard)
                  << resume_options(a) << " --resume`\n";
      }
      // With MPI only rank 0 stops (after its checkpoint): it ends the other ranks.
      return ranks.fail(130, false);
    }
    if (speak) {
      std::cout << r.counts.total() << " rows (ok " << r.counts.ok << ", infeasible "
                << r.counts.infeasible << ", error " << r.counts.error << ") in " << r.run_time_s
                << " s with " << r.threads << (r.threads == 1 ? " thread" : " threads")
                << (r.ranks > 1 ? " x " : "")
                << (r.ranks > 1 ? std::to_string(r.ranks) + " ranks" : "") << " -> "
                << (opt.out_dir / p.table).string() << '\n';
      // What the table proves (docs/model.md §11), said where the user looks, not only in
      // results.json: a sampled scan can miss a piece narrower than its spacing.
      const std::uint64_t analysed = r.counts.ok + r.counts.infeasible;
      // What is certified: the tension intervals of quadrotors with one cable and the polygons
      // of those with two (their rays, docs/model.md §11 "Polygons").
      const int polygons = model::polygon_quadrotors(p.study->system);
      const bool intervals = polygons < p.study->system.n();
      const char* what = polygons == 0 ? "tension intervals"
                         : intervals   ? "tension intervals and polygons"
                                       : "tension polygons";
      if (r.analysis.certify) {
        std::cout << what << " certified";
        if (r.counts.uncertified > 0) {
          std::cout << ", except in " << r.counts.uncertified << " of " << analysed
                    << " rows (certified_<i> = 0: a tangency or a degenerate attitude"
                    << (polygons > 0 ? ", or a polygon's ray undecided)" : ")");
        }
        if (r.counts.corrected > 0) {
          std::cout << "; " << r.counts.corrected << (r.counts.corrected == 1 ? " row" : " rows")
                    << " corrected (what the uncertified search missed, rows.corrected)";
        }
        std::cout << '\n';
      } else if (analysed > 0) {
        std::cout << what << " not certified (" << (polygons == 0 ? "a sampled scan" : "sampled")
                  << "; --certify proves them, docs/model.md §11)\n";
      }
    }
    return r.counts.error > 0 ? 1 : 0;
  } catch (const study::Error& e) {
    // The row limit: checked the same way on every rank before any work.
    if (speak) std::cerr << e.what() << '\n';
    return ranks.fail(2, true);
  } catch (const sweep::SweepError& e) {
    // bad_input: found before the first row, on every rank or broadcast by rank 0 (run_sweep);
    // io: a failure mid-run that only this rank knows of.
    const bool collective = e.kind() == sweep::SweepError::Kind::bad_input;
    if (speak || !collective) std::cerr << "vacts sweep: " << e.what() << '\n';
    return ranks.fail(collective ? 2 : 1, collective);
  } catch (const std::exception& e) {
    std::cerr << "vacts sweep: error: " << e.what() << '\n';
    return ranks.fail(1, false);
  }
}

}  // namespace

void add_sweep(CLI::App& app, Run& run) {
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "sweep",
      "Evaluate every configuration of a study's sweep into DIR/results.csv and results.json "
      "(parallel, resumable, shardable; see docs/sweep.md)");
  cmd->add_option("study", args->study, "Study file (YAML or JSON)")->required();
  cmd->add_option("--out", args->out,
                  "Output folder (default results/<study name>, or "
                  "results/<study name>/shard-<i>-of-<N> with --shard)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: every core)")
      ->check(CLI::Range(1u, 4096u));
  cmd->add_option("--shard", args->shard,
                  "Evaluate slice i of N (0-based, contiguous rows; join with `vacts merge`)");
  cmd->add_flag("--resume", args->resume,
                "Continue the unfinished sweep in the output folder (same study and options)");
  cmd->add_flag("--force", args->force, "Allow more rows than the row limit (10^9)");
  cmd->add_option(
         "--chunk-rows", args->chunk_rows,
         "Rows per work unit (default: automatic, at most 4096); does not change the table")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 24));
  cmd->add_option("--checkpoint-interval", args->checkpoint_interval,
                  "Seconds between checkpoints (fsync of the partial table; default 2)")
      ->check(CLI::Range(0.0, 86400.0));
  cmd->add_flag("--no-progress", args->no_progress, "No progress line even on a terminal");
  cmd->add_flag("--certify", args->certify,
                "Certify every tension interval by interval enclosures (docs/model.md §11): no "
                "feasible piece missed, whatever its width; about 2x the CPU time per row "
                "(also the study's analysis.certify)");
  cmd->add_flag("--continuation", args->continuation,
                "Start each tension boundary's refinement from the previous rows' along the "
                "fastest axis (docs/model.md §11b): faster; the ends differ from a sweep without "
                "it in their last bits, within the tension tolerance (also the study's "
                "analysis.continuation)");
  cmd->add_option("--columns", args->output.columns,
                  "Write only these columns, comma-separated, in this order (index always; "
                  "docs/model.md §14)");
  cmd->add_option("--filter", args->output.filter,
                  "Write only the rows where EXPR holds, e.g. 'capacity_margin > 0 and status "
                  "== ok' (< <= > >= == !=, joined by and)");
  cmd->add_option("--top", args->output.top,
                  "Write only the best N rows by COLUMN, in sweep order: COLUMN:N[:max|min] "
                  "(default max)");
  cmd->add_option("--compress", args->output.compress,
                  "none (default), gzip (results.csv.gz) or zstd (results.csv.zst: compressed "
                  "about 3x faster than gzip, and 16 % smaller); pandas reads either as it is");
  cmd->add_option("--digits", args->output.digits,
                  "Write the computed quantities with N significant digits (1..17), correctly "
                  "rounded; the axes stay exact (default: the shortest text that reads back to "
                  "the same double)");
  cmd->callback([&run, args] { run = [args] { return run_sweep_command(*args); }; });
}

}  // namespace vacts::cli
