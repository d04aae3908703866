#include "vacts/io/results.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace vacts::io {

std::string csv_header(const Columns& columns) {
  std::string h = "index";
  for (const std::string& a : columns.axes) {
    h += ',';
    if (needs_quotes(a)) {
      std::string q(field_bound(a), '\0');
      q.resize(static_cast<std::size_t>(put_field(q.data(), a) - q.data()));
      h += q;
    } else {
      h += a;
    }
  }
  h += ",status,capacity_margin";
  for (int i = 0; i < columns.cables; ++i) {
    const std::string s = std::to_string(i);
    h.append(",tension_min_")
        .append(s)
        .append(",tension_max_")
        .append(s)
        .append(",limit_")
        .append(s);
    if (columns.certified) h.append(",certified_").append(s);
  }
  for (int j = 0; j < columns.quadrotors; ++j)
    h += ",thrust_max_" + std::to_string(j);
  h += ",manipulability";
  for (int j = 0; j < columns.yaw; ++j)
    h += ",yaw_" + std::to_string(j);
  h += '\n';
  return h;
}

std::size_t field_count(const Columns& columns) {
  return 1 + columns.axes.size() + 2 +
         (columns.certified ? 4 : 3) * static_cast<std::size_t>(columns.cables) +
         static_cast<std::size_t>(columns.quadrotors) + 1 + static_cast<std::size_t>(columns.yaw);
}

const char* to_string(RowStatus s) {
  switch (s) {
    case RowStatus::ok:
      return "ok";
    case RowStatus::infeasible:
      return "infeasible";
    case RowStatus::error:
      return "error";
  }
  return "error";
}

std::string_view limit_word(wrench::Limit l) {
  switch (l) {
    case wrench::Limit::propeller:
      return "propeller";
    case wrench::Limit::winch_torque:
      return "winch_torque";
    case wrench::Limit::cap:
      return "cap";
    case wrench::Limit::none:
      break;
  }
  return {};
}

namespace {

char* put_error_status(char* p, std::string_view message) {
  // "error: <message>" as one field; line breaks become spaces (one row = one line).
  std::string_view prefix = "error: ";
  bool quote = false;
  for (char c : message)
    if (c == ',' || c == '"' || c == '\r' || c == '\n') quote = true;
  if (quote) *p++ = '"';
  for (char c : prefix)
    *p++ = c;
  for (char c : message) {
    if (c == '\r' || c == '\n') c = ' ';
    if (c == '"') *p++ = '"';
    *p++ = c;
  }
  if (quote) *p++ = '"';
  return p;
}

}  // namespace

void append_row(TextBuffer& out, const Columns& columns, std::uint64_t index,
                const double* axis_values, RowStatus status, std::string_view message,
                const wrench::Analysis* analysis, double manipulability, AxisText* axis_text,
                const std::uint64_t* axis_index, const double* yaw_deg,
                const signed char* certified, int digits) {
  const std::size_t nf = field_count(columns);
  // Every field is at most kMaxDoubleChars (limit words are shorter), plus separators.
  const std::size_t bound = nf * (kMaxDoubleChars + 1) + 2 * message.size() + 16;
  char* p = out.room(bound);
  p = put_uint(p, index);
  for (std::size_t k = 0; k < columns.axes.size(); ++k) {
    *p++ = ',';
    p = axis_text != nullptr ? axis_text[k].put(p, axis_values[k], axis_index[k])
                             : put_double(p, axis_values[k]);
  }
  *p++ = ',';
  const std::size_t rest =
      1 + (columns.certified ? 4 : 3) * static_cast<std::size_t>(columns.cables) +
      static_cast<std::size_t>(columns.quadrotors) + 1 + static_cast<std::size_t>(columns.yaw);
  if (status == RowStatus::error || analysis == nullptr) {
    p = put_error_status(p, message);
    for (std::size_t k = 0; k < rest; ++k)
      *p++ = ',';
    *p++ = '\n';
    out.commit(p);
    return;
  }
  const wrench::Analysis& a = *analysis;
  // A computed quantity: shortest, or rounded to `digits` (a well-predicted branch per field).
  const auto put_quantity = [digits](char* q, double v) {
    return digits > 0 ? put_double_digits(q, v, digits) : put_double(q, v);
  };
  p = status == RowStatus::ok ? std::copy_n("ok", 2, p) : std::copy_n("infeasible", 10, p);
  *p++ = ',';
  p = put_quantity(p, a.capacity_margin);
  for (int i = 0; i < columns.cables; ++i) {
    *p++ = ',';
    if (static_cast<std::size_t>(i) < a.cables.size()) {
      const wrench::CableResult& c = a.cables[static_cast<std::size_t>(i)];
      p = put_quantity(p, c.tension_min);
      *p++ = ',';
      p = put_quantity(p, c.tension_max);
      *p++ = ',';
      const std::string_view w = limit_word(c.limit);
      if (!w.empty()) {  // memcpy from an empty view's null data() is undefined (UBSan)
        std::memcpy(p, w.data(), w.size());
        p += w.size();
      }
    } else {
      *p++ = ',';
      *p++ = ',';
    }
    if (columns.certified) {  // docs/model.md §11: 1, 0, or empty (an error row)
      *p++ = ',';
      if (certified != nullptr && certified[i] >= 0) *p++ = certified[i] != 0 ? '1' : '0';
    }
  }
  for (int j = 0; j < columns.quadrotors; ++j) {
    *p++ = ',';
    if (static_cast<std::size_t>(j) < a.quadrotors.size())
      p = put_quantity(p, a.quadrotors[static_cast<std::size_t>(j)].thrust_max);
  }
  *p++ = ',';
  p = put_quantity(p, manipulability);
  for (int j = 0; j < columns.yaw; ++j) {
    *p++ = ',';
    if (yaw_deg != nullptr) p = put_quantity(p, yaw_deg[j]);
  }
  *p++ = '\n';
  out.commit(p);
}

nlohmann::json json_number(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  return v;  // nlohmann::json prints doubles in shortest round-trip form
}

double from_json_number(const nlohmann::json& j) {
  if (j.is_null()) return std::nan("");
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw std::runtime_error("expected a number, \"inf\", \"-inf\" or null, got " + j.dump());
}

nlohmann::json to_json(const Checkpoint& c) {
  nlohmann::json best = nullptr;
  if (c.best.found)
    best = {{"index", c.best.index}, {"capacity_margin", json_number(c.best.capacity_margin)}};
  nlohmann::json j = {{"vacts_checkpoint", 1},
                      {"study_sha256", c.study_sha256},
                      {"version", c.version},
                      {"header_sha256", c.header_sha256},
                      {"shard",
                       {{"index", c.shard.index},
                        {"count", c.shard.count},
                        {"row_begin", c.shard.row_begin},
                        {"row_end", c.shard.row_end}}},
                      {"rows_done", c.rows_done},
                      {"bytes", c.bytes},
                      {"counts",
                       {{"ok", c.counts.ok},
                        {"infeasible", c.counts.infeasible},
                        {"error", c.counts.error},
                        {"uncertified", c.counts.uncertified},
                        {"corrected", c.counts.corrected}}},
                      {"best", best},
                      {"elapsed_s", c.elapsed_s}};
  if (c.selects) j["rows_written"] = c.rows_written;
  if (c.has_top) j["top"] = c.top;
  return j;
}

namespace {
const nlohmann::json& field(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key))
    throw std::runtime_error(std::string("missing field '") + key + "'");
  return j.at(key);
}
std::uint64_t get_u64(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = field(j, key);
  if (!v.is_number_unsigned())
    throw std::runtime_error(std::string("field '") + key + "' is not a non-negative integer");
  return v.get<std::uint64_t>();
}
std::string get_str(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = field(j, key);
  if (!v.is_string()) throw std::runtime_error(std::string("field '") + key + "' is not a string");
  return v.get<std::string>();
}
}  // namespace

Checkpoint checkpoint_from_json(const nlohmann::json& j) {
  if (get_u64(j, "vacts_checkpoint") != 1)
    throw std::runtime_error("unknown checkpoint version " + field(j, "vacts_checkpoint").dump());
  Checkpoint c;
  c.study_sha256 = get_str(j, "study_sha256");
  c.version = get_str(j, "version");
  c.header_sha256 = get_str(j, "header_sha256");
  const nlohmann::json& s = field(j, "shard");
  c.shard = {get_u64(s, "index"), get_u64(s, "count"), get_u64(s, "row_begin"),
             get_u64(s, "row_end")};
  c.rows_done = get_u64(j, "rows_done");
  c.bytes = get_u64(j, "bytes");
  const nlohmann::json& k = field(j, "counts");
  c.counts = {get_u64(k, "ok"), get_u64(k, "infeasible"), get_u64(k, "error"),
              k.contains("uncertified") ? get_u64(k, "uncertified") : 0,  // absent before §11
              k.contains("corrected") ? get_u64(k, "corrected") : 0};
  const nlohmann::json& b = field(j, "best");
  if (!b.is_null()) {
    c.best.found = true;
    c.best.index = get_u64(b, "index");
    c.best.capacity_margin = from_json_number(field(b, "capacity_margin"));
  }
  const nlohmann::json& e = field(j, "elapsed_s");
  if (!e.is_number()) throw std::runtime_error("field 'elapsed_s' is not a number");
  c.elapsed_s = e.get<double>();
  if (j.contains("rows_written")) {
    c.selects = true;
    c.rows_written = get_u64(j, "rows_written");
  }
  if (j.contains("top")) {
    const nlohmann::json& t = j.at("top");
    if (!t.is_array()) throw std::runtime_error("field 'top' is not a list of rows");
    c.has_top = true;
    for (const auto& line : t) {
      if (!line.is_string()) throw std::runtime_error("field 'top' holds a non-string");
      c.top.push_back(line.get<std::string>());
    }
  }
  return c;
}

}  // namespace vacts::io
