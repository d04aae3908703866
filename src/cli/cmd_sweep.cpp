// `vacts sweep STUDY`: the batch engine (docs/sweep.md). Parses options, wires signals and MPI,
// runs study::run_sweep and maps its outcome to the exit status: 0 every row ok or infeasible,
// 1 some row has status error (or writing failed mid-run), 2 bad input, 130 interrupted.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "vacts/study/study.hpp"
#include "vacts/study/sweep.hpp"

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
};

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

int run_sweep_command(const Args& a) {
  int rank = 0;
  [[maybe_unused]] int ranks = 1;
  bool mpi = false;
#ifdef VACTS_HAVE_MPI
  struct MpiSession {
    bool active = false;
    ~MpiSession() {
      if (active) PMPI_Finalize();  // PMPI_: see PMPI_Comm_rank below
    }
  } session;
  if (launched_by_mpi()) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    session.active = true;
    if (provided < MPI_THREAD_SERIALIZED) {
      std::cerr << "vacts sweep: the MPI library does not provide MPI_THREAD_SERIALIZED\n";
      MPI_Abort(MPI_COMM_WORLD, 2);
    }
    // PMPI_, not MPI_: Debian's Ipopt links the sequential MUMPS, whose libmpiseq exports dummy
    // MPI_Init, MPI_Comm_rank and MPI_Finalize (rank 0 of 1) that come first in the symbol search
    // order; the profiling names exist only in the real library (docs/sweep.md, MPI caveats).
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    mpi = true;
  }
  // With several ranks an error must end the whole job, or the others would wait forever.
  const auto fail = [&](int code) {
    if (ranks > 1) MPI_Abort(MPI_COMM_WORLD, code);
    return code;
  };
#else
  const auto fail = [](int code) { return code; };
#endif
  const bool speak = rank == 0;
  try {
    const study::Study s = study::load(a.study);
    study::SweepOptions opt;
    if (!a.shard.empty()) opt.shard = study::parse_shard(a.shard);
    if (!a.out.empty())
      opt.out_dir = a.out;
    else if (opt.shard.count > 1)
      opt.out_dir =
          std::filesystem::path("results") / s.name /
          ("shard-" + std::to_string(opt.shard.index) + "-of-" + std::to_string(opt.shard.count));
    else
      opt.out_dir = std::filesystem::path("results") / s.name;
    opt.threads = a.threads;
    opt.resume = a.resume;
    opt.force = a.force;
    opt.chunk_rows = a.chunk_rows;
    opt.checkpoint_interval_s = a.checkpoint_interval;
    opt.progress = (!a.no_progress && speak && ::isatty(STDERR_FILENO)) ? stderr : nullptr;
    opt.stop = &g_stop;
    opt.use_mpi = mpi;
    SignalGuard signals;
    const study::SweepReport r = study::run_sweep(s, opt);
    if (r.outcome == study::SweepOutcome::interrupted) {
      if (speak)
        std::cerr << "vacts sweep: interrupted after " << r.rows_done << " of "
                  << (r.shard.row_end - r.shard.row_begin) << " rows; the partial table is in "
                  << opt.out_dir.string() << ": continue with `vacts sweep " << a.study << " --out "
                  << opt.out_dir.string() << (a.shard.empty() ? "" : " --shard " + a.shard)
                  << " --resume`\n";
      return fail(130);
    }
    if (speak)
      std::cout << r.counts.total() << " rows (ok " << r.counts.ok << ", infeasible "
                << r.counts.infeasible << ", error " << r.counts.error << ") in " << r.run_time_s
                << " s with " << r.threads << " threads" << (r.ranks > 1 ? " x " : "")
                << (r.ranks > 1 ? std::to_string(r.ranks) + " ranks" : "") << " -> "
                << (opt.out_dir / "results.csv").string() << '\n';
    return r.counts.error > 0 ? 1 : 0;
  } catch (const study::Error& e) {
    if (speak) std::cerr << e.what() << '\n';
    return fail(2);
  } catch (const study::SweepError& e) {
    if (speak) std::cerr << "vacts sweep: " << e.what() << '\n';
    return fail(e.kind() == study::SweepError::Kind::bad_input ? 2 : 1);
  } catch (const std::exception& e) {
    std::cerr << "vacts sweep: error: " << e.what() << '\n';
    return fail(1);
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
  cmd->callback([&run, args] { run = [args] { return run_sweep_command(*args); }; });
}

}  // namespace vacts::cli
