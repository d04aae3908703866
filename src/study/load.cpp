// Loading a study file (docs/model.md §8): hostile-input pre-scans, YAML parsing, the top level
// and the resolved study. The `system:` section is resolved in system_section.cpp, `analysis:` in
// analysis_section.cpp, `sweep:` in axes.cpp.
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "vacts/io/sha256.hpp"
#include "vacts/study/detail.hpp"
#include "vacts/study/output.hpp"
#include "vacts/study/reader.hpp"
#include "vacts/study/study.hpp"

namespace vacts::study {

namespace {

std::string where_text(const Location& w) {
  std::string s = w.file;
  if (w.line > 0) s += ":" + std::to_string(w.line) + ":" + std::to_string(w.column);
  return s;
}

// The message is one line whatever the input: control characters of keys or paths taken from
// the file (a quoted "x\ny" key, a NUL in a path; found by fuzzing) are written as \n, \xNN.
std::string one_line(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace

Error::Error(Location where, std::string path, std::string message)
    : std::runtime_error(one_line(where_text(where) + ": " + (path.empty() ? "(document)" : path) +
                                  ": " + message)),
      where_(std::move(where)),
      path_(std::move(path)),
      message_(std::move(message)) {}

namespace {

// ---- pre-scans of the raw bytes (before yaml-cpp sees them) -----------------------------------

// Rejects bytes that are not UTF-8 (overlong forms, surrogates and code points beyond U+10FFFF
// included) and the control characters YAML forbids. Columns count code points, like YAML marks.
void check_text(std::string_view t, const std::string& file) {
  int line = 1;
  int column = 1;
  std::size_t i = 0;
  const auto bad = [&](const std::string& what) {
    throw Error(Location{file, line, column}, "", what);
  };
  if (t.size() >= 3 && static_cast<unsigned char>(t[0]) == 0xEF &&
      static_cast<unsigned char>(t[1]) == 0xBB && static_cast<unsigned char>(t[2]) == 0xBF)
    i = 3;  // a byte order mark is allowed at the start
  while (i < t.size()) {
    const auto b = static_cast<unsigned char>(t[i]);
    if (b < 0x80) {
      if (b == '\n') {
        ++line;
        column = 1;
      } else {
        if (b < 0x20 && b != '\t' && b != '\r') {
          char hex[8];
          std::snprintf(hex, sizeof hex, "0x%02X", b);
          bad(std::string("expected text, found the control byte ") + hex);
        }
        if (b == 0x7F) bad("expected text, found the control byte 0x7F");
        ++column;
      }
      ++i;
      continue;
    }
    int len = 0;
    std::uint32_t cp = 0;
    if (b >= 0xC2 && b <= 0xDF) {
      len = 2;
      cp = b & 0x1F;
    } else if (b >= 0xE0 && b <= 0xEF) {
      len = 3;
      cp = b & 0x0F;
    } else if (b >= 0xF0 && b <= 0xF4) {
      len = 4;
      cp = b & 0x07;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", b);
      bad(std::string("expected UTF-8 text, found the byte ") + hex);
    }
    if (i + static_cast<std::size_t>(len) > t.size())
      bad("expected UTF-8 text, found a truncated sequence");
    for (int k = 1; k < len; ++k) {
      const auto c = static_cast<unsigned char>(t[i + static_cast<std::size_t>(k)]);
      if ((c & 0xC0) != 0x80) bad("expected UTF-8 text, found an invalid continuation byte");
      cp = (cp << 6) | (c & 0x3F);
    }
    if ((len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000))
      bad("expected UTF-8 text, found an overlong encoding");
    if (cp >= 0xD800 && cp <= 0xDFFF) bad("expected UTF-8 text, found an encoded surrogate");
    if (cp > 0x10FFFF) bad("expected UTF-8 text, found a code point beyond U+10FFFF");
    i += static_cast<std::size_t>(len);
    ++column;
  }
}

// yaml-cpp builds nodes recursively: a file nested 100000 deep would exhaust the stack before any
// check runs. This conservative scan estimates the nesting (flow brackets plus block indentation
// levels plus compact "- - -" entries) and stops at kMaxNesting with the position.
void check_nesting(std::string_view t, const std::string& file) {
  int line = 1;
  int column = 1;
  int flow = 0;
  std::vector<int> indents;  // block indentation levels open at this point
  bool at_line_start = true;
  char quote = 0;
  bool comment = false;
  char prev = ' ';
  const auto too_deep = [&](int depth) {
    throw Error(Location{file, line, column}, "",
                "nesting deeper than " + std::to_string(kMaxNesting) + " levels (found " +
                    std::to_string(depth) + ")");
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char ch = t[i];
    if (ch == '\n') {
      ++line;
      column = 1;
      at_line_start = true;
      comment = false;
      if (quote == '\'' && flow == 0) quote = 0;  // a plain apostrophe, not a quote
      prev = ' ';
      continue;
    }
    if (comment) {
      ++column;
      continue;
    }
    if (at_line_start && quote == 0 && flow == 0) {
      // Measure the indentation and the compact sequence entries of this line.
      std::size_t k = i;
      while (k < t.size() && t[k] == ' ')
        ++k;
      if (k < t.size() && t[k] != '\n' && t[k] != '#' && t[k] != '\r') {
        const int indent = static_cast<int>(k - i);
        while (!indents.empty() && indents.back() > indent)
          indents.pop_back();
        if (indents.empty() || indents.back() < indent) indents.push_back(indent);
        int compact = 0;
        while (k + 1 < t.size() && (t[k] == '-' || t[k] == '?') && (t[k + 1] == ' ')) {
          ++compact;
          k += 2;
          while (k < t.size() && t[k] == ' ')
            ++k;
        }
        const int depth = static_cast<int>(indents.size()) + compact;
        if (depth > kMaxNesting) {
          column += static_cast<int>(k - i);
          too_deep(depth);
        }
      }
      at_line_start = false;
    }
    if (quote != 0) {
      if (ch == quote && !(quote == '"' && prev == '\\')) quote = 0;
    } else if (ch == '#' && (prev == ' ' || prev == '\t' || column == 1)) {
      comment = true;
    } else if ((ch == '"' || ch == '\'') && (prev == ' ' || prev == '[' || prev == '{' ||
                                             prev == ',' || prev == ':' || column == 1)) {
      quote = ch;
    } else if (ch == '[' || ch == '{') {
      ++flow;
      const int depth = static_cast<int>(indents.size()) + flow;
      if (depth > kMaxNesting) too_deep(depth);
    } else if ((ch == ']' || ch == '}') && flow > 0) {
      --flow;
    }
    prev = (quote != 0 && ch == '\\' && prev == '\\') ? ' ' : ch;
    if ((static_cast<unsigned char>(ch) & 0xC0) != 0x80) ++column;
  }
}

// The raw optimize/simulate sections are kept for their areas; results.json shows them as JSON.
// A budget bounds the work (aliases can make a small file describe a huge tree).
nlohmann::json yaml_to_json(const YAML::Node& n, std::size_t& budget, const std::string& file,
                            const std::string& path, int depth = 0) {
  // An alias may point into its own anchor (`&a [*a]`): the tree is then cyclic, so depth is
  // bounded as well as size.
  if (depth > kMaxNesting) {
    throw Error(location_of(n, file), path.size() > 60 ? path.substr(0, 60) + "..." : path,
                "nesting deeper than " + std::to_string(kMaxNesting) +
                    " levels (a YAML alias inside its own anchor?)");
  }
  if (budget == 0)
    throw Error(location_of(n, file), path, "section too large (more than 100000 nodes)");
  --budget;
  if (!n.IsDefined() || n.IsNull()) return nullptr;
  if (n.IsSequence()) {
    nlohmann::json a = nlohmann::json::array();
    std::size_t k = 0;
    for (const auto& e : n)
      a.push_back(yaml_to_json(e, budget, file, path + "[" + std::to_string(k++) + "]", depth + 1));
    return a;
  }
  if (n.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
      std::string child = path;
      child.append(".").append(key);
      o[key] = yaml_to_json(kv.second, budget, file, child, depth + 1);
    }
    return o;
  }
  const std::string& s = n.Scalar();
  if (n.Tag() != "!") {
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
    Reader r(n, path, file);
    try {
      return r.as_number();
    } catch (const Error&) {
      // not a finite number: keep the text
    }
  }
  return s;
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 128 || s.front() == '.') return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  }
  return true;
}

}  // namespace

namespace {

// Counts documents and records where the second one's content starts; every other event is
// ignored (used only to count, before any node is built).
struct DocumentCounter : YAML::EventHandler {
  int documents = 0;
  bool have_second = false;
  YAML::Mark second;
  void node(const YAML::Mark& mark) {
    if (documents == 2 && !have_second) {
      second = mark;
      have_second = true;
    }
  }
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 2) second = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}
};

}  // namespace

// Parses the sweep section into axes (axes.cpp).
void read_sweep(const Reader& sweep, Study& study);
// The typed optimize: and simulate: settings (optimize_section.cpp, simulate_section.cpp).
void read_optimize(const YAML::Node& section, Study& study);
void read_simulate(const YAML::Node& section, Study& study);

Study load_text(std::string_view text, const std::string& file) {
  if (text.size() > kMaxFileBytes) {
    throw Error(Location{file, 1, 1}, "",
                "file is " + std::to_string(text.size()) + " bytes; expected at most " +
                    std::to_string(kMaxFileBytes) + " (16 MiB)");
  }
  check_text(text, file);
  check_nesting(text, file);
  std::vector<YAML::Node> docs;
  try {
    // Count the documents before building any: yaml-cpp 0.7's LoadAll never ends on some inputs
    // (a lone ',' yields null documents forever, found by fuzzing), so stop at the second one.
    const std::string owned(text);
    {
      std::istringstream in(owned);
      YAML::Parser parser(in);
      DocumentCounter counter;
      constexpr int kMaxDocuments = 64;
      int count = 0;
      while (count <= kMaxDocuments && parser.HandleNextDocument(counter))
        ++count;
      if (count > 1) {
        throw Error(Location{file, counter.second.line + 1, counter.second.column + 1}, "",
                    "expected one YAML document, found " +
                        (count > kMaxDocuments ? "more than " + std::to_string(kMaxDocuments)
                                               : std::to_string(count)) +
                        " (a '---' or stray text after the study?)");
      }
    }
    docs.push_back(YAML::Load(owned));
  } catch (const YAML::Exception& e) {
    Location loc{file, 1, 1};
    if (!e.mark.is_null()) loc = Location{file, e.mark.line + 1, e.mark.column + 1};
    throw Error(loc, "", "YAML syntax error: " + e.msg);
  }
  if (docs.size() > 1) {
    throw Error(location_of(docs[1], file), "",
                "expected one YAML document, found " + std::to_string(docs.size()));
  }
  if (docs.empty() || docs[0].IsNull()) {
    throw Error(Location{file, 1, 1}, "",
                "empty study: expected a map with at least the keys 'vacts' and 'system'");
  }
  const Reader root(docs[0], "", file, Location{file, 1, 1});
  if (!docs[0].IsMap()) {
    root.fail("expected a map with at least the keys 'vacts' and 'system', found " +
              describe_node(docs[0]));
  }

  Study st;
  st.file = file;
  st.sha256 = io::sha256_hex(text);
  if (!root.has("vacts"))
    root.fail("vacts", "missing required key 'vacts': expected 1 (the schema version)");
  const Reader ver = root.field("vacts");
  const std::int64_t v = ver.as_integer();
  if (v != 1)
    ver.fail("unsupported schema version " + std::to_string(v) + "; this program reads version 1");
  std::string stem = std::filesystem::path(file).stem().string();
  if (!valid_name(stem)) stem = "study";
  st.name = root.string("name", stem);
  if (!valid_name(st.name)) {
    root.fail("name",
              "expected a name of letters, digits, '_', '-' or '.' (not starting with '.', "
              "at most 128), found \"" +
                  st.name.substr(0, 40) + "\"");
  }
  detail::ResolvedSystem r = detail::read_system(root.required("system"));
  st.system = std::move(r.sys);
  st.overrides = std::move(r.over);
  YAML::Node optimize = root.field("optimize").node();
  YAML::Node simulate = root.field("simulate").node();
  if (!optimize.IsDefined()) optimize = YAML::Node();
  if (!simulate.IsDefined()) simulate = YAML::Node();
  for (const model::QuadrotorSlot& q : st.system.quadrotors)
    st.any_placed = st.any_placed || q.placed;
  const Reader analysis = root.field("analysis");
  detail::read_analysis(analysis, st.analysis);
  auto output = std::make_shared<OutputSpec>();  // docs/model.md §14
  detail::read_output(root.field("output"), *output);
  st.output = std::move(output);
  const Reader sweep = root.field("sweep");
  st.sweep.where = sweep.is_null() ? Location{file, 1, 1} : sweep.where();
  root.finish();
  read_sweep(sweep, st);

  // The resolved study (results.json): the system with every default, the expanded axes.
  nlohmann::json& j = st.resolved;
  j["vacts"] = 1;
  j["name"] = st.name;
  j["system"] = system_json(st.system);
  // Shown when given or when it acts (a quadrotor with two cables has a tension polygon), so the
  // resolved form of the studies before the key existed is unchanged.
  bool pairs = false;
  for (int q = 0; q < st.system.n(); ++q)
    pairs = pairs || model::cables_on(st.system, q) == 2;
  if (!analysis.is_null() || pairs) j["analysis"] = detail::analysis_json(st.analysis);
  nlohmann::json axes = nlohmann::json::array();
  for (const Axis& a : st.sweep.axes) {
    if (a.range && a.count() > kResolvedValuesMax) {
      // A long range restated as written (kResolvedValuesMax): read again, the same doubles.
      nlohmann::json r = {{"from", a.range->from}, {"to", a.range->to}};
      if (a.range->step) {
        r["step"] = *a.range->step;
      } else {
        r["count"] = a.count();
      }
      axes.push_back({{"path", a.target.path}, {"values", std::move(r)}});
      continue;
    }
    nlohmann::json vals = nlohmann::json::array();
    const auto w = static_cast<std::size_t>(a.target.width);
    for (std::size_t k = 0; k < a.count(); ++k) {
      if (w == 1) {
        vals.push_back(a.values[k]);
      } else {
        nlohmann::json e = nlohmann::json::array();
        for (std::size_t c = 0; c < w; ++c)
          e.push_back(a.values[k * w + c]);
        vals.push_back(std::move(e));
      }
    }
    axes.push_back({{"path", a.target.path}, {"values", std::move(vals)}});
  }
  if (!st.sweep.axes.empty()) j["sweep"] = std::move(axes);
  std::size_t budget = 100000;
  if (!optimize.IsNull()) j["optimize"] = yaml_to_json(optimize, budget, file, "optimize");
  if (!simulate.IsNull()) j["simulate"] = yaml_to_json(simulate, budget, file, "simulate");
  // The typed settings last, on the complete Study (their paths compile against it), so that
  // every error found before the sections existed is still the first one reported.
  read_optimize(optimize, st);
  read_simulate(simulate, st);
  return st;
}

Study load(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(Location{path, 0, 0}, "", "cannot read the study file: " + ec.message());
  if (size > kMaxFileBytes) {
    throw Error(Location{path, 1, 1}, "",
                "file is " + std::to_string(size) + " bytes; expected at most " +
                    std::to_string(kMaxFileBytes) + " (16 MiB)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(Location{path, 0, 0}, "",
                std::string("cannot open the study file: ") + std::strerror(errno));
  }
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw Error(Location{path, 0, 0}, "", "cannot read the study file: short read");
  return load_text(text, path);
}

}  // namespace vacts::study
