// What a sweep writes of its table (docs/model.md §14): resolving the output options and the row
// operations on CSV text.
#include "vacts/io/output_plan.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace vacts::io {

namespace {

bool is_word_column(std::string_view name) {
  return name == "status" || name.substr(0, 6) == "limit_";
}

std::string known(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k)
    s += (k > 0 ? ", " : "") + names[k];
  return s;
}

}  // namespace

OutputPlan compile_output(const std::string& header, const study::OutputSpec& spec) {
  OutputPlan plan;
  {
    std::string_view rest(header);
    if (!rest.empty() && rest.back() == '\n') rest.remove_suffix(1);
    std::size_t p = 0;
    while (p <= rest.size()) {
      const std::size_t q = std::min(rest.find(',', p), rest.size());
      plan.names.emplace_back(rest.substr(p, q - p));
      p = q + 1;
    }
  }
  plan.fields = plan.names.size();
  const auto find = [&](std::string_view n) -> std::size_t {
    const auto it = std::find(plan.names.begin(), plan.names.end(), n);
    return it == plan.names.end() ? plan.fields : static_cast<std::size_t>(it - plan.names.begin());
  };
  const auto unknown = [&](std::string_view n) {
    return "unknown column '" + std::string(n) +
           "'; expected one of the table's: " + known(plan.names);
  };

  if (spec.top_n > 0) {
    plan.top_field = find(spec.top_by);
    if (plan.top_field == plan.fields)
      throw study::Error(spec.top_where, "output.top.by", unknown(spec.top_by));
    if (is_word_column(spec.top_by)) {
      throw study::Error(spec.top_where, "output.top.by",
                         "expected a numeric column to rank by, found '" + spec.top_by + "'");
    }
    plan.top_n = spec.top_n;
    plan.top_max = spec.top_max;
    plan.top_by = spec.top_by;
  }

  if (!spec.columns.empty()) {
    std::vector<bool> seen(plan.fields, false);
    for (std::size_t k = 0; k < spec.columns.size(); ++k) {
      const study::Location at =
          k < spec.columns_where.size() ? spec.columns_where[k] : study::Location{};
      const std::size_t f = find(spec.columns[k]);
      if (f == plan.fields) throw study::Error(at, "output.columns", unknown(spec.columns[k]));
      if (seen[f]) {
        throw study::Error(at, "output.columns",
                           "column '" + spec.columns[k] + "' is listed twice");
      }
      seen[f] = true;
      plan.keep.push_back(f);
    }
    if (!seen[0]) plan.keep.insert(plan.keep.begin(), 0);  // index
    if (plan.top_n > 0 && !seen[plan.top_field] && plan.top_field != 0)
      plan.keep.push_back(plan.top_field);
  }
  if (plan.keep.empty() && plan.top_n > 0) {
    // Ranked rows are written whole; TopRows needs the position of the key among them.
    plan.top_kept = plan.top_field;
  } else {
    for (std::size_t k = 0; k < plan.keep.size(); ++k)
      if (plan.keep[k] == plan.top_field) plan.top_kept = k;
  }

  for (const study::Condition& c : spec.conditions) {
    study::Location at = spec.filter_where;
    at.column += c.offset;
    OutputPlan::Test t;
    t.field = find(c.column);
    if (t.field == plan.fields) throw study::Error(at, "output.filter", unknown(c.column));
    t.op = c.op;
    t.word = c.is_word;
    t.number = c.number;
    t.text = c.word;
    t.status = c.column == "status";
    if (is_word_column(c.column) && !c.is_word) {
      throw study::Error(at, "output.filter",
                         "column '" + c.column + "' holds words: compare it with == or != and " +
                             (t.status ? "ok, infeasible or error" : "a word such as propeller"));
    }
    if (!is_word_column(c.column) && c.is_word) {
      throw study::Error(
          at, "output.filter",
          "column '" + c.column + "' holds numbers: expected a number, found '" + c.word + "'");
    }
    if (t.status && c.word != "ok" && c.word != "infeasible" && c.word != "error") {
      throw study::Error(at, "output.filter",
                         "expected a status ok, infeasible or error, found '" + c.word + "'");
    }
    if (!t.status && t.word && c.word != "propeller" && c.word != "winch_torque" &&
        c.word != "cap" && c.word != "none") {
      throw study::Error(
          at, "output.filter",
          "expected a limit propeller, winch_torque, cap or none (empty), found '" + c.word + "'");
    }
    if (t.word && c.word == "none") t.text.clear();
    plan.tests.push_back(std::move(t));
  }
  plan.filter = spec.filter;
  // The study's reader and the command line accept only these words (study::output_spec).
  plan.compress = compression_named(spec.compress).value_or(Compression::none);
  if (spec.digits != 0) {
    if (!(spec.digits >= kMinDigits && spec.digits <= kMaxDigits)) {
      throw study::Error(spec.digits_where, "output.digits",
                         "expected an integer in [1, 17], found " + std::to_string(spec.digits));
    }
    plan.digits = spec.digits;
    // The computed quantities follow `status` (the last field of that name: an axis cannot be
    // named so, but the tail's layout is fixed whatever the axes are called).
    const auto status = std::find(plan.names.rbegin(), plan.names.rend(), "status");
    const std::size_t first = status == plan.names.rend()
                                  ? plan.fields
                                  : static_cast<std::size_t>(plan.names.rend() - status);
    plan.rounded.assign(plan.fields, false);
    for (std::size_t k = first; k < plan.fields; ++k) {
      const std::string& n = plan.names[k];
      plan.rounded[k] = !is_word_column(n) && n.substr(0, 10) != "certified_" &&
                        !(plan.top_n > 0 && k == plan.top_field);
    }
  }

  if (plan.keep.empty()) {
    plan.header = header;
    plan.kept_names = plan.names;
  } else {
    for (std::size_t k = 0; k < plan.keep.size(); ++k) {
      plan.header += (k > 0 ? "," : "") + plan.names[plan.keep[k]];
      plan.kept_names.push_back(plan.names[plan.keep[k]]);
    }
    plan.header += '\n';
  }
  return plan;
}

nlohmann::json output_json(const OutputPlan& plan) {
  nlohmann::json j;
  j["columns"] = plan.kept_names;
  j["filter"] = plan.filter.empty() ? nlohmann::json(nullptr) : nlohmann::json(plan.filter);
  j["top"] = plan.top_n == 0 ? nlohmann::json(nullptr)
                             : nlohmann::json{{"by", plan.top_by},
                                              {"n", plan.top_n},
                                              {"order", plan.top_max ? "max" : "min"}};
  j["compress"] = compression_name(plan.compress);
  if (plan.digits > 0) j["digits"] = plan.digits;
  j["file"] = plan.file_name();
  return j;
}

void split_fields(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t p = 0;
  const std::size_t n = line.size();
  for (;;) {
    std::size_t q = p;
    if (q < n && line[q] == '"') {  // RFC 4180: "" inside a quoted field
      ++q;
      while (q < n) {
        if (line[q] == '"') {
          if (q + 1 < n && line[q + 1] == '"') {
            q += 2;
            continue;
          }
          ++q;
          break;
        }
        ++q;
      }
      while (q < n && line[q] != ',')
        ++q;
    } else {
      const void* c = std::memchr(line.data() + q, ',', n - q);
      q = c != nullptr ? static_cast<std::size_t>(static_cast<const char*>(c) - line.data()) : n;
    }
    out.push_back(line.substr(p, q - p));
    if (q >= n) break;
    p = q + 1;
  }
}

bool rank_key(std::string_view field, double& key) {
  if (field.empty()) return false;
  if (!parse_double(field, key)) return false;
  return !std::isnan(key);
}

namespace {

bool compare(double a, study::Compare op, double b) {
  switch (op) {
    case study::Compare::lt:
      return a < b;
    case study::Compare::le:
      return a <= b;
    case study::Compare::gt:
      return a > b;
    case study::Compare::ge:
      return a >= b;
    case study::Compare::eq:
      return a == b;
    case study::Compare::ne:
      return a != b;
  }
  return false;
}

}  // namespace

bool passes(const OutputPlan& plan, const std::vector<std::string_view>& f) {
  for (const OutputPlan::Test& t : plan.tests) {
    if (t.field >= f.size()) return false;
    std::string_view v = f[t.field];
    if (t.word) {
      if (t.status) {
        if (!v.empty() && v.front() == '"') v.remove_prefix(1);
        v = v.substr(0, v.find(':'));
      }
      const bool eq = v == t.text;
      if (eq != (t.op == study::Compare::eq)) return false;
      continue;
    }
    double x = 0.0;
    if (!rank_key(v, x) || !compare(x, t.op, t.number)) return false;
  }
  return true;
}

void put_kept(const OutputPlan& plan, const std::vector<std::string_view>& f, TextBuffer& out) {
  const bool all = plan.keep.empty();
  const std::size_t count = all ? f.size() : plan.keep.size();
  const bool round = plan.rounds_late();
  std::size_t bound = 1;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = all ? k : plan.keep[k];
    bound += (i < f.size() ? f[i].size() : 0) + 1 + (round ? kMaxDoubleChars : 0);
  }
  char* p = out.room(bound);
  for (std::size_t k = 0; k < count; ++k) {
    if (k > 0) *p++ = ',';
    const std::size_t i = all ? k : plan.keep[k];
    if (i >= f.size() || f[i].empty()) continue;
    double v = 0.0;
    if (round && i < plan.rounded.size() && plan.rounded[i] && parse_double(f[i], v)) {
      p = put_double_digits(p, v, plan.digits);  // the shortest text read back: the same double
      continue;
    }
    std::memcpy(p, f[i].data(), f[i].size());
    p += f[i].size();
  }
  *p++ = '\n';
  out.commit(p);
}

void TopRows::offer(double key, std::uint64_t index, std::string_view line) {
  if (n_ == 0) return;
  const auto worse_on_top = [this](const Entry& a, const Entry& b) {
    return better(a.key, a.index, b.key, b.index);  // max-heap of "worst"
  };
  if (heap_.size() < n_) {
    heap_.push_back({key, index, std::string(line)});
    std::push_heap(heap_.begin(), heap_.end(), worse_on_top);
    return;
  }
  const Entry& worst = heap_.front();
  if (!better(key, index, worst.key, worst.index)) return;
  std::pop_heap(heap_.begin(), heap_.end(), worse_on_top);
  Entry& e = heap_.back();
  e.key = key;
  e.index = index;
  e.line.assign(line);  // reuses the evicted line's storage
  std::push_heap(heap_.begin(), heap_.end(), worse_on_top);
}

std::vector<std::string> TopRows::lines_in_order() const {
  std::vector<const Entry*> order;
  order.reserve(heap_.size());
  for (const Entry& e : heap_)
    order.push_back(&e);
  std::sort(order.begin(), order.end(),
            [](const Entry* a, const Entry* b) { return a->index < b->index; });
  std::vector<std::string> out;
  out.reserve(order.size());
  for (const Entry* e : order)
    out.push_back(e->line);
  return out;
}

void offer_top_rows(const OutputPlan& plan, std::string_view lines, TopRows& top,
                    std::vector<std::string_view>& fields) {
  std::size_t p = 0;
  while (p < lines.size()) {
    std::size_t e = lines.find('\n', p);
    if (e == std::string_view::npos) e = lines.size() - 1;
    const std::string_view whole = lines.substr(p, e + 1 - p);
    p = e + 1;
    split_fields(whole.substr(0, whole.size() - (whole.back() == '\n' ? 1 : 0)), fields);
    double key = 0.0;
    std::uint64_t index = 0;
    if (plan.top_field >= fields.size() || !rank_key(fields[plan.top_field], key)) continue;
    std::from_chars(fields[0].data(), fields[0].data() + fields[0].size(), index);
    top.offer(key, index, whole);
  }
}

void put_top_rows(const OutputPlan& plan, const TopRows& top, TextBuffer& out,
                  std::vector<std::string_view>& fields) {
  for (const std::string& line : top.lines_in_order()) {
    if (plan.keep.empty() && !plan.rounds_late()) {
      out.append(line);
    } else {
      split_fields(std::string_view(line).substr(0, line.size() - 1), fields);
      put_kept(plan, fields, out);
    }
  }
}

std::uint64_t select_rows(const OutputPlan& plan, std::string_view rows, TextBuffer& out,
                          std::vector<std::string_view>& fields) {
  out.clear();
  struct Candidate {
    double key;
    std::uint64_t index;
    std::string_view line;
  };
  std::vector<Candidate> cand;
  std::uint64_t lines = 0;
  std::size_t p = 0;
  while (p < rows.size()) {
    const std::size_t nl = rows.find('\n', p);
    const std::size_t e = nl == std::string_view::npos ? rows.size() : nl;
    const std::string_view line = rows.substr(p, e - p);
    const std::string_view whole = rows.substr(p, std::min(rows.size(), e + 1) - p);
    p = e + 1;
    split_fields(line, fields);
    if (!passes(plan, fields)) continue;
    if (plan.top_n > 0) {
      double key = 0.0;
      std::uint64_t index = 0;
      if (plan.top_field >= fields.size() || !rank_key(fields[plan.top_field], key)) continue;
      std::from_chars(fields[0].data(), fields[0].data() + fields[0].size(), index);
      cand.push_back({key, index, whole});
      continue;
    }
    if (plan.keep.empty() && !plan.rounds_late()) {
      out.append(whole);
    } else {
      put_kept(plan, fields, out);
    }
    ++lines;
  }
  if (plan.top_n == 0) return lines;
  const bool max = plan.top_max;
  const auto better = [max](const Candidate& a, const Candidate& b) {
    if (a.key != b.key) return max ? a.key > b.key : a.key < b.key;
    return a.index < b.index;
  };
  if (cand.size() > plan.top_n) {
    std::nth_element(cand.begin(), cand.begin() + static_cast<std::ptrdiff_t>(plan.top_n),
                     cand.end(), better);
    cand.resize(plan.top_n);
  }
  std::sort(cand.begin(), cand.end(),
            [](const Candidate& a, const Candidate& b) { return a.index < b.index; });
  for (const Candidate& c : cand)
    out.append(c.line);
  return cand.size();
}

}  // namespace vacts::io
