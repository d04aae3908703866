#include "vacts/io/merge.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <system_error>

#include "vacts/io/compression.hpp"
#include "vacts/io/files.hpp"
#include "vacts/io/output_plan.hpp"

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

// The output options shards share (docs/model.md §14), from their results.json `output`
// (absent: the full table).
struct Shape {
  std::string file = "results.csv";
  Compression compress = Compression::none;
  bool every_row = true;  // no filter, no top-N: shard k holds exactly its rows
  std::uint64_t top_n = 0;
  bool top_max = true;
  std::size_t top_field = 0;  // among the written columns
};

// Where the merged rows go: the table (plain or compressed), or the best N rows (top-N).
struct Out {
  AppendFile& file;
  Compressor* compressor;  // nullptr: plain
  TopRows* top;
  std::size_t top_field;
  std::string carry;  // top-N: a line cut by a read
  std::vector<std::string_view> fields;
  void put(std::string_view b) { write_table(compressor, b, file); }
  void line(std::string_view whole) {
    split_fields(whole.substr(0, whole.size() - 1), fields);
    double key = 0.0;
    std::uint64_t index = 0;
    if (top_field >= fields.size() || !rank_key(fields[top_field], key)) return;
    std::from_chars(fields[0].data(), fields[0].data() + fields[0].size(), index);
    top->offer(key, index, whole);
  }
  void rows(std::string_view b) {
    if (top == nullptr) {
      put(b);
      return;
    }
    std::size_t p = 0;
    if (!carry.empty()) {
      const std::size_t nl = b.find('\n');
      if (nl == std::string_view::npos) {
        carry.append(b);
        return;
      }
      carry.append(b.substr(0, nl + 1));
      line(carry);
      carry.clear();
      p = nl + 1;
    }
    while (p < b.size()) {
      const std::size_t nl = b.find('\n', p);
      if (nl == std::string_view::npos) {
        carry.assign(b.substr(p));
        return;
      }
      line(b.substr(p, nl + 1 - p));
      p = nl + 1;
    }
  }
};

// Copies the rows of `part`'s table (after its header) to `out`, checking the header, the first
// index (a table of every row) and the number of lines (one row is one line: error messages carry
// no line break): `expected` rows.
void copy_rows(const Part& part, const Shape& shape, const std::string& header,
               std::uint64_t expected, Out& out) {
  const fs::path csv = part.dir / shape.file;
  TableReader in(csv);
  std::vector<char> buf(1 << 20);
  std::string head;
  bool in_header = true;
  bool first_checked = !shape.every_row;
  std::string first;
  std::uint64_t lines = 0;
  bool ends_with_newline = true;
  for (;;) {
    const std::size_t n = in.read(buf.data(), buf.size());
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
      out.rows(std::string_view(p, static_cast<std::size_t>(e - p)));
    }
  }
  if (in_header) throw MergeError(csv.string() + ": no header line");
  if (!ends_with_newline) throw MergeError(csv.string() + ": its last row is incomplete");
  if (lines != expected) {
    throw MergeError(csv.string() + ": holds " + std::to_string(lines) +
                     " rows, results.json says " + std::to_string(expected) + " (rows " +
                     std::to_string(part.begin) + ".." + std::to_string(part.end) + ")");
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
  // The output options must be the same in every shard (rows counts aside).
  const auto options_of = [](const nlohmann::json& meta) {
    nlohmann::json o = meta.value("output", nlohmann::json());
    if (o.is_object()) {
      o.erase("rows_written");
      o.erase("rows_computed");
    }
    return o;
  };
  const nlohmann::json output = options_of(ref.meta);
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
    // --digits first, by name: rows rounded to other digits are not one table (docs/model.md §9).
    const auto digits_of = [](const nlohmann::json& o) {
      return o.is_object() && o.contains("digits") ? o.at("digits").dump() : std::string("none");
    };
    if (digits_of(options_of(p.meta)) != digits_of(output)) {
      throw MergeError(j.string() + ": its rows were written with --digits " +
                       digits_of(options_of(p.meta)) + ", " + ref_json.string() + "'s with " +
                       digits_of(output) + " (results.json /output/digits; none: shortest " +
                       "round-trip): sweep every shard with the same --digits");
    }
    // Continuation (docs/model.md §11b) gives other last bits: one table has it or not, and
    // one scheme of it (its convention's text: another build may go through the rows otherwise).
    const auto continuation_of = [&](const nlohmann::json& meta) {
      return meta.contains(P("/conventions/continuation"));
    };
    const auto scheme_of = [&](const nlohmann::json& meta) {
      const nlohmann::json& c = meta.at(P("/conventions/continuation"));
      return c.is_string() ? c.get<std::string>() : c.dump();
    };
    if (continuation_of(p.meta) && continuation_of(ref.meta) &&
        scheme_of(p.meta) != scheme_of(ref.meta)) {
      throw MergeError(j.string() + ": swept with another continuation than " + ref_json.string() +
                       " (results.json /conventions/continuation: \"" + scheme_of(p.meta) +
                       "\" against \"" + scheme_of(ref.meta) +
                       "\"; another vacts): sweep every shard with the same program");
    }
    if (continuation_of(p.meta) != continuation_of(ref.meta)) {
      throw MergeError(j.string() + ": swept " + (continuation_of(p.meta) ? "with" : "without") +
                       " --continuation, " + ref_json.string() + " " +
                       (continuation_of(ref.meta) ? "with" : "without") +
                       " (results.json /conventions/continuation; the ends differ in their last "
                       "bits): sweep every shard the same way");
    }
    if (options_of(p.meta) != output) {
      throw MergeError(j.string() + ": its output options (results.json `output`) differ from " +
                       ref_json.string() + "'s: " + options_of(p.meta).dump() + " vs " +
                       output.dump());
    }
  }
  Shape shape;
  nlohmann::json written = columns;
  if (output.is_object()) {
    try {
      shape.file = output.at("file").get<std::string>();
      const std::optional<Compression> c =
          compression_named(output.at("compress").get<std::string>());
      if (!c || shape.file != table_file_name(*c)) {
        throw MergeError(ref_json.string() +
                         ": /output/file and /output/compress: expected results.csv with none, "
                         "results.csv.gz with gzip or results.csv.zst with zstd");
      }
      shape.compress = *c;
      written = output.at("columns");
      const nlohmann::json& top = output.at("top");
      shape.every_row = output.at("filter").is_null() && top.is_null();
      if (!top.is_null()) {
        shape.top_n = top.at("n").get<std::uint64_t>();
        shape.top_max = top.at("order").get<std::string>() == "max";
        const std::string by = top.at("by").get<std::string>();
        const auto it = std::find(written.begin(), written.end(), by);
        if (it == written.end() || shape.top_n == 0)
          throw MergeError(ref_json.string() + ": /output/top: '" + by + "' is not a column");
        shape.top_field = static_cast<std::size_t>(it - written.begin());
      }
    } catch (const nlohmann::json::exception& e) {
      throw MergeError(ref_json.string() + ": /output: " + e.what());
    }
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
  for (const auto& c : written) {
    if (!c.is_string()) throw MergeError(ref_json.string() + ": /columns: expected strings");
    if (!header.empty()) header += ',';
    header += c.get<std::string>();
  }
  header += '\n';

  ensure_writable_directory(out);
  const fs::path partial = out / (shape.file + ".partial");
  MergeReport report;
  report.rows = rows;
  report.shards = parts.size();
  nlohmann::json merged_from = nlohmann::json::array();
  double wall = 0.0;
  std::uint64_t rows_written = 0;
  nlohmann::json best_meta = nullptr;
  {
    AppendFile f = AppendFile::create(partial);
    try {
      const std::unique_ptr<Compressor> packer = make_compressor(shape.compress);
      std::optional<TopRows> top;
      if (shape.top_n > 0) top.emplace(shape.top_n, shape.top_max);
      Out o{f, packer.get(), top ? &*top : nullptr, shape.top_field, {}, {}};
      o.put(header);
      for (const Part& p : parts) {
        const fs::path j = p.dir / "results.json";
        const std::uint64_t expected =
            output.is_object() ? u64_at(p.meta, P("/output/rows_written"), j) : p.end - p.begin;
        copy_rows(p, shape, header, expected, o);
        rows_written += expected;
        report.counts.add(StatusCounts{
            u64_at(p.meta, P("/rows/ok"), j), u64_at(p.meta, P("/rows/infeasible"), j),
            u64_at(p.meta, P("/rows/error"), j),
            // absent in the results.json of tables from before certification
            p.meta.contains(P("/rows/uncertified")) ? u64_at(p.meta, P("/rows/uncertified"), j) : 0,
            // absent in the results.json of uncertified tables, and of certified ones before
            p.meta.contains(P("/rows/corrected")) ? u64_at(p.meta, P("/rows/corrected"), j) : 0});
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
      if (top) {  // the best N of the shards' best N: the best N of all rows (TopRows' order)
        for (const std::string& line : top->lines_in_order())
          o.put(line);
        rows_written = top->size();
      }
      if (packer) packer->finish(f);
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
  if (ref.meta.contains(P("/rows/corrected"))) meta["rows"]["corrected"] = report.counts.corrected;
  meta["best"] = best_meta;
  meta["wall_time_s"] = wall;  // the sum of the shards' wall times (their total compute time)
  meta["resumed"] = false;
  meta["merged_from"] = merged_from;
  if (output.is_object()) {
    meta["output"]["rows_computed"] = rows;
    meta["output"]["rows_written"] = rows_written;
  }
  rename_durable(partial, out / shape.file);
  report.file = shape.file;
  report.rows_written = rows_written;
  write_file_atomic(out / "results.json", meta.dump(2) + "\n");
  return report;
}

}  // namespace vacts::io
