// Running a sweep (docs/sweep.md). Determinism: a row's text depends only on its index (each
// thread evaluates from its own copy of the base System, and apply_row sets every axis), and
// rows reach the file through a serial in-order stage, so the bytes are the same for any number
// of threads, chunk size, shard grouping or MPI ranks.
#include "vacts/sweep/run.hpp"

#include <oneapi/tbb/concurrent_queue.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_pipeline.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "vacts/io/output_plan.hpp"
#include "vacts/sweep/metadata.hpp"
#include "vacts/sweep/row_engine.hpp"
#include "vacts/sweep/sink.hpp"
#include "vacts/sweep/transport.hpp"

#ifdef VACTS_HAVE_MPI
#include <mpi.h>
#endif

namespace vacts::sweep {

using namespace detail;
using study::check_row_limit;

namespace {

bool stop_requested(const SweepOptions& opt) {
  return opt.stop != nullptr && opt.stop->load(std::memory_order_relaxed);
}

}  // namespace

SweepReport run_sweep(const Study& study, const SweepOptions& given) {
  // The study's `analysis:` section: the polygon resolution, certification (rows, columns and
  // results.json).
  SweepOptions opt = given;
  opt.analysis = sweep_analysis(study, given.analysis);
  const auto t0 = Clock::now();
  SweepReport report;
  report.analysis = opt.analysis;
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
  // What is written (docs/model.md §14); an unknown column or a bad filter is bad input, found
  // the same way by every rank before any work.
  const io::OutputPlan plan = output_plan(study, opt.analysis, opt.output.get());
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
    sink.emplace(study, opt, range, plan);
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
      chunk_rows(opt.chunk_rows, total_rows, threads * ranks, opt.analysis.continuation);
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
    // Chunk c covers [grid + c chunk, ...) (chunk 0 from start_row); with MPI, rank r evaluates
    // chunks c = r mod K. The grid is start_row, or with continuation (docs/model.md §11b) the
    // start of start_row's block: every chunk but the first then starts a block, and only the
    // first of a shard or a resume re-evaluates rows (at most 63).
    const std::uint64_t grid =
        opt.analysis.continuation ? start_row - start_row % kContinuationBlock : start_row;
    const std::uint64_t nchunks = (range.row_end - grid + chunk - 1) / chunk;
    const auto chunk_begin = [&](std::uint64_t c) { return c == 0 ? start_row : grid + c * chunk; };
    const auto chunk_end = [&](std::uint64_t c) {
      return std::min(range.row_end, grid + (c + 1) * chunk);
    };
    tbb::enumerable_thread_specific<std::unique_ptr<RowEngine>> engines;
    const std::size_t tokens = 2 * static_cast<std::size_t>(threads) + 1;
    std::vector<std::unique_ptr<Chunk>> pool;
    // Free chunks by the thread that last filled them: a thread then formats rows into text
    // lines that its own cache holds, not lines the writing thread's core read last, each of
    // whose first stores would wait for the other core (2 threads: ~4 % of a row's CPU time,
    // docs/sweep.md "Figures"). Which buffer a chunk uses never changes its text.
    std::vector<tbb::concurrent_queue<Chunk*>> free_chunks(threads);
    const auto free_list = [&free_chunks](int thread) -> tbb::concurrent_queue<Chunk*>& {
      return free_chunks[static_cast<std::size_t>(thread >= 0 ? thread : 0) % free_chunks.size()];
    };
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
      // This thread's own free chunk (the thread that takes a chunk usually evaluates it), else
      // a new one while fewer than `tokens` exist, else another thread's: at most `tokens` in all.
      Chunk* c = nullptr;
      bool got = free_list(tbb::this_task_arena::current_thread_index()).try_pop(c);
      for (std::size_t k = 0; !got && pool.size() >= tokens && k < free_chunks.size(); ++k)
        got = free_chunks[k].try_pop(c);
      if (!got) {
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
      c->owner = tbb::this_task_arena::current_thread_index();
      // --digits: rounded as the rows are written, unless a filter or top-N must see the full
      // values first (io::OutputPlan::rounds_late: select_rows rounds the rows it keeps).
      if (!e) e = std::make_unique<RowEngine>(study, opt.analysis, plan.row_digits());
      c->text.clear();
      c->counts = {};
      c->best = {};
      if (io::Progress* p = sink ? sink->progress() : nullptr) {
        // Two rows at a time (the engine's pairs, docs/sweep.md "Determinism"), so that the
        // progress line shows the rate from the first rows on.
        for (std::uint64_t r = c->begin; r < c->end; r += 2) {
          const std::uint64_t n = std::min<std::uint64_t>(2, c->end - r);
          e->rows(r, r + n, c->text, c->counts, c->best);
          p->evaluated(n);
        }
      } else {
        e->rows(c->begin, c->end, c->text, c->counts, c->best);
      }
      if (plan.selects()) {  // filter, columns, the chunk's best N: in parallel, before rank 0
        io::select_rows(plan, c->text.view(), c->spare, c->fields);
        std::swap(c->text, c->spare);
      }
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
        const std::uint64_t own = (c->begin - grid) / chunk;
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
      free_list(c->owner).push(c);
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

}  // namespace vacts::sweep
