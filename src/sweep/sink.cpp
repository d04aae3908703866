// The output side of a sweep (docs/sweep.md): partial table, checkpoints, resume.
#include "vacts/sweep/sink.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <exception>
#include <nlohmann/json.hpp>
#include <system_error>
#include <thread>

#include "vacts/sweep/metadata.hpp"

namespace vacts::sweep::detail {

SweepError bad(const std::string& what) {
  return SweepError(SweepError::Kind::bad_input, what);
}

std::string shard_text(const io::ShardInfo& s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count) + " (rows " +
         std::to_string(s.row_begin) + ".." + std::to_string(s.row_end) + ")";
}

Sink::Sink(const Study& study, const SweepOptions& opt, const io::ShardInfo& range,
           const io::OutputPlan& plan)
    : study_(study),
      opt_(opt),
      plan_(plan),
      top_(plan.top_n, plan.top_max),
      paths_(opt.out_dir, plan.file_name()),
      range_(range) {
  header_ = plan.header;
  compressor_ = io::make_compressor(plan.compress);
  ck_.study_sha256 = study.sha256;
  ck_.version = VACTS_VERSION;
  // A table certified (--certify) and one that is not must not be resumed into each other: the
  // setting is part of what the checkpoint's header hash covers (default: the header alone, so
  // that partial tables of earlier versions still resume). So are the output options (§14).
  std::string hashed = opt.analysis.certify ? header_ + "certify" : header_;
  // Continuation gives other last bits (§11b); since its rows go in pairs, another scheme's
  // partial table (hashed "continuation" alone) is not resumed either.
  if (opt.analysis.continuation) hashed += "continuation-pairs";
  if (!plan.identity()) hashed += io::output_json(plan).dump();
  ck_.header_sha256 = io::sha256_hex(hashed);
  ck_.shard = range;
  ck_.selects = plan.selects();
  ck_.has_top = plan.top_n > 0;
}

void Sink::take_selected(std::string_view text) {
  if (plan_.top_n > 0) {
    offer_top(text);
    return;
  }
  ck_.rows_written += static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n'));
  put(text);
}

void Sink::offer_top(std::string_view lines) {
  io::offer_top_rows(plan_, lines, top_, fields_);
}

bool Sink::open() {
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
      // A compressed table's header is compressed: the checkpoint's header hash covers it.
      const std::string head = read_prefix(paths_.partial, header_.size());
      if (plan_.compress == io::Compression::none && head != header_)
        throw bad(paths_.partial.string() + ": its header differs from this study's columns");
      file_.emplace(io::AppendFile::reopen_at(paths_.partial, old.bytes));
    } catch (const io::IoError& e) {
      throw bad(std::string("cannot resume: ") + e.what());
    }
    ck_ = old;
    prior_elapsed_ = old.elapsed_s;
    for (const std::string& line : ck_.top)
      offer_top(line);
    ck_.top.clear();
    return true;
  }
  try {
    file_.emplace(io::AppendFile::create(paths_.partial));
    put(header_);
    ck_.bytes = file_->size();
    checkpoint();
  } catch (const io::IoError& e) {
    throw bad(std::string("cannot write results: ") + e.what());
  }
  return true;
}

Sink::~Sink() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the folder's lock
}

double Sink::elapsed() const {
  return prior_elapsed_ + std::chrono::duration<double>(Clock::now() - start_).count();
}

void Sink::start_progress() {
  progress_.emplace(range_.row_end - range_.row_begin, ck_.rows_done, opt_.progress);
}

void Sink::checkpoint() {
  // A gzip member or zstd frame ends here, so the bytes up to the checkpoint are a complete
  // compressed file.
  if (compressor_) compressor_->finish(*file_);
  if (plan_.top_n > 0) ck_.top = top_.lines_in_order();
  file_->sync();
  ck_.bytes = file_->size();
  ck_.elapsed_s = elapsed();
  io::write_file_atomic(paths_.checkpoint, to_json(ck_).dump(1) + "\n");
  last_checkpoint_ = Clock::now();
}

void Sink::interrupted() {
  checkpoint();
  file_->close();
  if (progress_) progress_->finish(ck_.rows_done);
}

void Sink::complete(const SweepReport& report) {
  // (Not again when a resume finds them written: killed after the last checkpoint, before the
  // rename, whose checkpoint no longer holds the best rows.)
  if (file_ && plan_.top_n > 0 && ck_.has_top) {
    // The best N rows, in sweep order, with the kept columns (docs/model.md §14).
    io::TextBuffer text;
    io::put_top_rows(plan_, top_, text, fields_);
    put(text.view());
    ck_.rows_written = top_.size();
    ck_.has_top = false;  // the rows are in the table now
  }
  if (file_) {
    checkpoint();
    file_->close();
    io::rename_durable(paths_.partial, paths_.final_csv);
  }
  if (progress_) progress_->finish(ck_.rows_done);
  nlohmann::json meta = results_json(study_, report);
  add_output_metadata(plan_, ck_.rows_done, ck_.rows_written, meta);
  io::write_file_atomic(paths_.json, meta.dump(2) + "\n");
  std::error_code ec;
  fs::remove(paths_.checkpoint, ec);
  io::sync_directory(opt_.out_dir);
}

void Sink::lock_folder() {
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

void Sink::check_matches(const io::Checkpoint& old) const {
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
    throw bad(where + "it was written by vacts " + old.version + ", this is vacts " + ck_.version);
  }
  if (old.header_sha256 != ck_.header_sha256) {
    throw bad(where +
              "its columns or output options differ from this run's (repeat the unfinished "
              "sweep's --certify, --continuation, --columns, --filter, --top, --compress and "
              "--digits)");
  }
  if (old.rows_done > ck_.shard.row_end - ck_.shard.row_begin)
    throw bad(where + "it records more rows than the sweep has");
}

std::string Sink::read_prefix(const fs::path& p, std::size_t n) {
  return io::read_file(p, n);  // the partial table can be gigabytes: read its header only
}

}  // namespace vacts::sweep::detail
