// A sweep into memory: chunks of rows evaluated by one RowEngine per worker thread (TBB), each
// into its own buffer, then appended in row order, so the bytes do not depend on the thread count
// (docs/model.md §15). Batches of a few chunks per worker bound the memory held outside the table
// and the time between two progress calls.
#include "vacts/sweep/memory.hpp"

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string_view>
#include <vector>

#include "vacts/io/output_plan.hpp"
#include "vacts/io/results.hpp"
#include "vacts/io/text.hpp"
#include "vacts/sweep/metadata.hpp"

namespace vacts::sweep {

MemorySweep run_sweep_in_memory(const Study& study, const MemorySweepOptions& opt) {
  study::check_row_limit(study, opt.force, opt.row_limit);
  // The study's `analysis:` section applied, as run_sweep does (polygon_rays, certify).
  const wrench::Options analysis = sweep_analysis(study, opt.analysis);
  // What is kept (docs/model.md §14), resolved as run_sweep resolves it: a bad column is bad
  // input before any row. The text is the table itself, never compressed.
  io::OutputPlan plan = output_plan(study, analysis, opt.output.get());
  plan.compress = io::Compression::none;
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t rows = study.row_count();
  const unsigned threads =
      opt.threads > 0 ? opt.threads : static_cast<unsigned>(tbb::info::default_concurrency());
  const std::uint64_t chunk = chunk_rows(opt.chunk_rows, rows, threads, analysis.continuation);
  const std::uint64_t batch_chunks = 4ull * threads;

  MemorySweep out;
  SweepReport& r = out.report;
  r.shard = shard_rows(rows, Shard{});
  r.study_rows = rows;
  r.threads = threads;
  r.analysis = analysis;
  out.csv = plan.header;

  tbb::task_arena arena(static_cast<int>(threads));
  tbb::enumerable_thread_specific<std::unique_ptr<RowEngine>> engines;
  struct Piece {
    io::TextBuffer text, spare;
    std::vector<std::string_view> fields;
    std::uint64_t kept = 0;  // rows in `text` after the selection
    io::StatusCounts counts;
    io::BestRow best;
  };
  std::vector<Piece> pieces(static_cast<std::size_t>(batch_chunks));
  io::TopRows top(plan.top_n, plan.top_max);
  std::vector<std::string_view> fields;
  std::uint64_t done = 0, written = 0;
  while (done < rows) {
    if (opt.stop != nullptr && opt.stop->load(std::memory_order_relaxed)) break;
    const std::uint64_t n_chunks = std::min(batch_chunks, (rows - done + chunk - 1) / chunk);
    arena.execute([&] {
      tbb::parallel_for(std::uint64_t{0}, n_chunks, [&](std::uint64_t k) {
        std::unique_ptr<RowEngine>& e = engines.local();
        // --digits as run_sweep: rounded as the rows are formatted, unless a filter or top-N
        // must see the full values first (select_rows then rounds the rows it keeps).
        if (!e) e = std::make_unique<RowEngine>(study, analysis, plan.row_digits());
        Piece& p = pieces[static_cast<std::size_t>(k)];
        p.text.clear();
        p.counts = {};
        p.best = {};
        const std::uint64_t begin = done + k * chunk;
        e->rows(begin, std::min(rows, begin + chunk), p.text, p.counts, p.best);
        if (plan.selects()) {  // filter, columns, the chunk's best N, as run_sweep's stage 2
          p.kept = io::select_rows(plan, p.text.view(), p.spare, p.fields);
          std::swap(p.text, p.spare);
        }
      });
    });
    for (std::uint64_t k = 0; k < n_chunks; ++k) {
      const Piece& p = pieces[static_cast<std::size_t>(k)];
      if (plan.top_n > 0) {
        io::offer_top_rows(plan, p.text.view(), top, fields);
      } else {
        out.csv.append(p.text.view());
        written += p.kept;  // read only where the plan selects (add_output_metadata)
      }
      r.counts.add(p.counts);
      r.best.offer(p.best);
    }
    done = std::min(rows, done + n_chunks * chunk);
    if (opt.progress && !opt.progress(done, rows)) break;
  }
  if (plan.top_n > 0) {  // the best N of the rows done, in sweep order
    io::TextBuffer text;
    io::put_top_rows(plan, top, text, fields);
    out.csv.append(text.view());
    written = top.size();
  }
  r.rows_done = done;
  r.outcome = done == rows ? SweepOutcome::complete : SweepOutcome::interrupted;
  r.run_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.wall_time_s = r.run_time_s;
  out.metadata = results_json(study, r);
  add_output_metadata(plan, done, written, out.metadata);
  return out;
}

}  // namespace vacts::sweep
