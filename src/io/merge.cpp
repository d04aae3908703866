#include "vacts/io/merge.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <nlohmann/json.hpp>
#include <system_error>

#include "vacts/io/files.hpp"

namespace vacts::io {

namespace fs = std::filesystem;

namespace {

// NOLINTNEXTLINE(bugprone-exception-escape): only through nlohmann::json's destructor (no throw)
struct Part {
  fs::path dir;
  nlohmann::json meta;
  std::uint64_t begin = 0, end = 0;
};

std::uint64_t u64_at(const nlohmann::json& j, const nlohmann::json::json_pointer& p,
                     const fs::path& file) {
  if (!j.contains(p) || !j.at(p).is_number_unsigned())
    throw MergeError(file.string() + ": " + p.to_string() + ": expected a non-negative integer");
  return j.at(p).get<std::uint64_t>();
}

std::string str_at(const nlohmann::json& j, const nlohmann::json::json_pointer& p,
                   const fs::path& file) {
  if (!j.contains(p) || !j.at(p).is_string())
    throw MergeError(file.string() + ": " + p.to_string() + ": expected a string");
  return j.at(p).get<std::string>();
}

// Copies the rows of `part`'s results.csv (after its header) to `out`, checking the header, the
// first index and the number of lines (one row is one line: error messages carry no line break).
void copy_rows(const Part& part, const std::string& header, AppendFile& out) {
  const fs::path csv = part.dir / "results.csv";
  const int fd = ::open(csv.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(csv, "cannot open", errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  std::vector<char> buf(1 << 20);
  std::string head;
  bool in_header = true;
  bool first_checked = false;
  std::string first;
  std::uint64_t lines = 0;
  bool ends_with_newline = true;
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(csv, "cannot read", errno);
    }
    if (n == 0) break;
    const char* p = buf.data();
    const char* e = p + n;
    if (in_header) {
      const char* nl =
          static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(e - p)));
      head.append(p, nl != nullptr ? nl + 1 : e);
      if (head.size() > header.size() + 1)
        throw MergeError(csv.string() + ": its header differs from the other shards'");
      if (nl == nullptr) continue;
      if (head != header)
        throw MergeError(csv.string() + ": its header differs from the other shards'");
      in_header = false;
      p = nl + 1;
    }
    if (!first_checked && p < e) {
      const char* comma =
          static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(e - p)));
      first.append(p, comma != nullptr ? comma : e);
      if (comma != nullptr) {
        first_checked = true;
        std::uint64_t idx = 0;
        auto [ptr, ec] = std::from_chars(first.data(), first.data() + first.size(), idx);
        if (ec != std::errc() || ptr != first.data() + first.size() || idx != part.begin) {
          throw MergeError(csv.string() + ": its first row is '" + first + "', expected index " +
                           std::to_string(part.begin) + " (results.json shard.row_begin)");
        }
      }
    }
    if (p < e) {
      lines += static_cast<std::uint64_t>(std::count(p, e, '\n'));
      ends_with_newline = e[-1] == '\n';
      out.write(std::string_view(p, static_cast<std::size_t>(e - p)));
    }
  }
  if (in_header) throw MergeError(csv.string() + ": no header line");
  if (!ends_with_newline) throw MergeError(csv.string() + ": its last row is incomplete");
  if (lines != part.end - part.begin) {
    throw MergeError(csv.string() + ": holds " + std::to_string(lines) +
                     " rows, results.json says " + std::to_string(part.end - part.begin) +
                     " (rows " + std::to_string(part.begin) + ".." + std::to_string(part.end) +
                     ")");
  }
}

}  // namespace

MergeReport merge_tables(const std::vector<fs::path>& dirs, const fs::path& out) {
  using P = nlohmann::json::json_pointer;
  if (dirs.empty()) throw MergeError("merge: no shard folder given");
  std::vector<Part> parts;
  std::error_code ec;
  for (const fs::path& d : dirs) {
    if (fs::exists(out, ec) && fs::equivalent(d, out, ec))
      throw MergeError(d.string() + ": is also the --out folder; merge into another folder");
    const fs::path json = d / "results.json";
    if (!fs::exists(json)) {
      if (fs::exists(d / "results.csv.partial")) {
        throw MergeError(d.string() +
                         ": this shard is unfinished (results.csv.partial): complete it "
                         "with `vacts sweep ... --resume` first");
      }
      throw MergeError(d.string() + ": no results.json: not the output folder of `vacts sweep`");
    }
    Part part;
    part.dir = d;
    try {
      part.meta = nlohmann::json::parse(read_file(json));
    } catch (const nlohmann::json::exception& e) {
      throw MergeError(json.string() + ": not valid JSON: " + e.what());
    }
    if (u64_at(part.meta, P("/vacts_results"), json) != 1)
      throw MergeError(json.string() + ": unknown results version");
    part.begin = u64_at(part.meta, P("/shard/row_begin"), json);
    part.end = u64_at(part.meta, P("/shard/row_end"), json);
    if (part.end < part.begin) throw MergeError(json.string() + ": shard row_end < row_begin");
    parts.push_back(std::move(part));
  }
  const Part& ref = parts.front();
  const fs::path ref_json = ref.dir / "results.json";
  const std::string sha = str_at(ref.meta, P("/study/sha256"), ref_json);
  const std::string version = str_at(ref.meta, P("/program/version"), ref_json);
  const std::uint64_t rows = u64_at(ref.meta, P("/study/rows"), ref_json);
  const nlohmann::json columns = ref.meta.value("columns", nlohmann::json());
  for (const Part& p : parts) {
    const fs::path j = p.dir / "results.json";
    if (str_at(p.meta, P("/study/sha256"), j) != sha) {
      throw MergeError(j.string() + ": comes from another study file (sha256 " +
                       str_at(p.meta, P("/study/sha256"), j) + ", " + ref_json.string() + " has " +
                       sha + ")");
    }
    if (str_at(p.meta, P("/program/version"), j) != version) {
      throw MergeError(j.string() + ": written by vacts " +
                       str_at(p.meta, P("/program/version"), j) + ", " + ref_json.string() +
                       " by vacts " + version);
    }
    if (u64_at(p.meta, P("/study/rows"), j) != rows ||
        p.meta.value("columns", nlohmann::json()) != columns)
      throw MergeError(j.string() + ": its rows or columns differ from " + ref_json.string());
  }
  std::stable_sort(parts.begin(), parts.end(),
                   [](const Part& a, const Part& b) { return a.begin < b.begin; });
  std::uint64_t at = 0;
  for (const Part& p : parts) {
    if (p.begin > at) {
      throw MergeError("merge: rows " + std::to_string(at) + ".." + std::to_string(p.begin) +
                       " are in no shard (missing shard before " + p.dir.string() + ")");
    }
    if (p.begin < at) {
      throw MergeError(p.dir.string() + ": its rows " + std::to_string(p.begin) + ".." +
                       std::to_string(p.end) + " overlap another shard's (rows before " +
                       std::to_string(at) + " are already covered)");
    }
    at = p.end;
  }
  if (at != rows) {
    throw MergeError("merge: rows " + std::to_string(at) + ".." + std::to_string(rows) +
                     " are in no shard (the study has " + std::to_string(rows) + " rows)");
  }

  // Header: the columns recorded in results.json, as csv_header writes them.
  std::string header;
  for (const auto& c : columns) {
    if (!c.is_string()) throw MergeError(ref_json.string() + ": /columns: expected strings");
    if (!header.empty()) header += ',';
    header += c.get<std::string>();
  }
  header += '\n';

  ensure_writable_directory(out);
  const fs::path partial = out / "results.csv.partial";
  MergeReport report;
  report.rows = rows;
  report.shards = parts.size();
  nlohmann::json merged_from = nlohmann::json::array();
  double wall = 0.0;
  nlohmann::json best_meta = nullptr;
  {
    AppendFile f = AppendFile::create(partial);
    try {
      f.write(header);
      for (const Part& p : parts) {
        copy_rows(p, header, f);
        const fs::path j = p.dir / "results.json";
        report.counts.add(StatusCounts{
            u64_at(p.meta, P("/rows/ok"), j), u64_at(p.meta, P("/rows/infeasible"), j),
            u64_at(p.meta, P("/rows/error"), j),
            // absent in the results.json of tables from before certification
            p.meta.contains(P("/rows/uncertified")) ? u64_at(p.meta, P("/rows/uncertified"), j)
                                                    : 0});
        const nlohmann::json& b = p.meta.value("best", nlohmann::json());
        if (b.is_object()) {
          const BestRow before = report.best;
          report.best.offer(u64_at(b, P("/index"), j), from_json_number(b.at("capacity_margin")));
          if (!before.found || before.index != report.best.index) best_meta = b;
        }
        const double w = p.meta.value("wall_time_s", 0.0);
        wall += w;
        merged_from.push_back({{"folder", p.dir.string()},
                               {"shard", p.meta.value("shard", nlohmann::json())},
                               {"wall_time_s", w},
                               {"threads", p.meta.value("threads", 0)},
                               {"ranks", p.meta.value("ranks", 1)}});
      }
      f.sync();
      f.close();
    } catch (...) {
      fs::remove(partial, ec);
      throw;
    }
  }
  nlohmann::json meta = ref.meta;
  meta["shard"] = {{"index", 0}, {"count", 1}, {"row_begin", 0}, {"row_end", rows}};
  meta["rows"] = {{"total", report.counts.total()},
                  {"ok", report.counts.ok},
                  {"infeasible", report.counts.infeasible},
                  {"error", report.counts.error},
                  {"uncertified", report.counts.uncertified}};
  meta["best"] = best_meta;
  meta["wall_time_s"] = wall;  // the sum of the shards' wall times (their total compute time)
  meta["resumed"] = false;
  meta["merged_from"] = merged_from;
  rename_durable(partial, out / "results.csv");
  write_file_atomic(out / "results.json", meta.dump(2) + "\n");
  return report;
}

}  // namespace vacts::io
