// The C++ side of the Python module `vacts` (docs/model.md §15): each function takes a study as
// the text of a study file (YAML or JSON) and a file name, or as a path, calls the same library
// functions as the `vacts` program, and returns JSON or CSV text that python/vacts/__init__.py
// turns into dicts and DataFrames. The GIL is released around the C++ work; a long sweep checks
// for Ctrl-C between batches of rows.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "vacts/io/analysis_report.hpp"
#include "vacts/io/optimize_output.hpp"
#include "vacts/io/simulate_study.hpp"
#include "vacts/io/simulation_output.hpp"
#include "vacts/sim/simulation.hpp"
#include "vacts/study/output.hpp"
#include "vacts/study/study.hpp"
#include "vacts/sweep/memory.hpp"
#include "vacts/sweep/sweep.hpp"
#include "vacts/wrench/analysis.hpp"

namespace py = pybind11;
using namespace vacts;

namespace {

/// A study given as a path (`is_path`) or as the text of a file named `name` in messages.
struct Source {
  std::string text_or_path;
  bool is_path = true;
  std::string name;
};

/// Bad input as Python sees it: ValueError with the CLI's one line. For a study given as a dict
/// (no file), line and column of its JSON text mean nothing to the caller: the message is
/// "PATH: MESSAGE" (the field's path) instead of "FILE:LINE:COLUMN: PATH: MESSAGE".
struct StudyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

study::Study load(const Source& s) {
  try {
    return s.is_path ? study::load(s.text_or_path) : study::load_text(s.text_or_path, s.name);
  } catch (const study::Error& e) {
    if (s.is_path) throw StudyError(e.what());
    throw StudyError(e.path().empty() ? e.message() : e.path() + ": " + e.message());
  }
}

/// Runs `body` without the GIL, turning a bad study into StudyError (ValueError) as `load` does.
template <class F>
auto without_gil(const Source& s, F&& body) {
  py::gil_scoped_release release;
  try {
    return body();
  } catch (const study::Error& e) {
    if (s.is_path) throw StudyError(e.what());
    throw StudyError(e.path().empty() ? e.message() : e.path() + ": " + e.message());
  } catch (const sweep::SweepError& e) {
    if (e.kind() == sweep::SweepError::Kind::bad_input) throw StudyError(e.what());
    throw;
  }
}

Source source(const std::string& text_or_path, bool is_path, const std::string& name) {
  return Source{text_or_path, is_path, name};
}

std::string analyze_json(const std::string& study, bool is_path, const std::string& name) {
  const Source s = source(study, is_path, name);
  return without_gil(s, [&] {
    const study::Study st = load(s);
    return io::StudyAnalysis(st).json().dump();  // the steps of `vacts analyze`
  });
}

std::string check_json(const std::string& study, bool is_path, const std::string& name) {
  const Source s = source(study, is_path, name);
  return without_gil(s, [&] {
    const study::Study st = load(s);
    nlohmann::json out = st.resolved;  // as `vacts check --json`
    out["sha256"] = st.sha256;
    out["rows"] = st.row_count();
    return out.dump();
  });
}

py::tuple optimize_json(const std::string& study, bool is_path, const std::string& name) {
  const Source s = source(study, is_path, name);
  auto [j, history] = without_gil(s, [&] {
    const study::Study st = load(s);
    io::OptimizeOutcome out = io::optimize_study(st);  // as `vacts optimize`
    return std::pair{out.optimum.dump(), std::move(out.history)};
  });
  return py::make_tuple(j, history);
}

py::tuple simulate(const std::string& study, bool is_path, const std::string& name) {
  const Source s = source(study, is_path, name);
  auto [j, csv] = without_gil(s, [&] {
    const study::Study st = load(s);
    io::SimulateOutcome out = io::simulate_study(st);  // as `vacts simulate`
    return std::pair{std::move(out.summary_json), out.trajectory.text()};
  });
  return py::make_tuple(j, csv);
}

/// Draws "rows done / total" on stderr (a carriage return, no new line until the end).
void draw_progress(std::uint64_t done, std::uint64_t total) {
  std::fprintf(stderr, "\rvacts.sweep: %llu / %llu rows", static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total));
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

/// In memory (out empty): returns (csv text, results.json text). With `out`: runs the program's
/// engine (run_sweep: results.csv and results.json written to `out`, as `vacts sweep --out`)
/// and returns ("", "") for Python to read the files back. Ctrl-C (SIGINT: Python's handler sets
/// a flag that PyErr_CheckSignals reports) stops the sweep and raises KeyboardInterrupt.
/// The other arguments are `vacts sweep`'s options of the same names (docs/model.md §15), the
/// output ones as the command line's text over the study's `output:` section; `resume` with
/// `out` only (the Python side checks).
py::tuple sweep_table(const std::string& study, bool is_path, const std::string& name,
                      unsigned threads, bool progress, const std::string& out, bool certify,
                      bool continuation, std::optional<std::string> columns,
                      std::optional<std::string> filter, std::optional<std::string> top,
                      std::optional<std::string> compress, std::optional<std::string> digits,
                      bool resume, bool force) {
  const Source s = source(study, is_path, name);
  study::OutputOverrides over{
      std::move(columns), std::move(filter),
      std::move(top),     std::move(compress),
      std::move(digits),  ""};  // "filter:1:COLUMN: output.filter: ...": the keyword's name
  const auto output_of = [&over](const study::Study& st) {
    return std::make_shared<const study::OutputSpec>(study::override_output(st.output.get(), over));
  };
  std::atomic<bool> stop{false};
  bool interrupted = false;
  if (out.empty()) {
    sweep::MemorySweep res = without_gil(s, [&] {
      const study::Study st = load(s);
      sweep::MemorySweepOptions opt;
      opt.threads = threads;
      opt.analysis.certify = certify;
      opt.analysis.continuation = continuation;
      opt.output = output_of(st);
      opt.force = force;
      opt.progress = [&](std::uint64_t done, std::uint64_t total) {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) {
          interrupted = true;
          return false;
        }
        if (progress) draw_progress(done, total);
        return true;
      };
      return sweep::run_sweep_in_memory(st, opt);
    });
    if (interrupted) throw py::error_already_set();
    return py::make_tuple(py::bytes(res.csv), res.metadata.dump());
  }
  // run_sweep has no callback: it runs in a worker thread while this one polls for signals.
  without_gil(s, [&] {
    const study::Study st = load(s);
    sweep::SweepOptions opt;
    opt.out_dir = out;
    opt.threads = threads;
    opt.analysis.certify = certify;
    opt.analysis.continuation = continuation;
    opt.output = output_of(st);
    opt.resume = resume;
    opt.force = force;
    opt.stop = &stop;
    opt.progress = progress ? stderr : nullptr;
    std::future<sweep::SweepReport> f =
        std::async(std::launch::async, [&] { return sweep::run_sweep(st, opt); });
    while (f.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (!interrupted && PyErr_CheckSignals() != 0) {
        interrupted = true;
        stop = true;  // run_sweep flushes the partial table and its checkpoint
      }
    }
    return f.get();
  });
  if (interrupted) throw py::error_already_set();
  return py::make_tuple(py::bytes(""), std::string());
}

}  // namespace

PYBIND11_MODULE(_vacts, m) {
  m.doc() = "C++ core of the vacts Python module (use the functions of `vacts`, not these)";
  m.attr("version") = VACTS_VERSION;
  py::register_exception<StudyError>(m, "StudyError", PyExc_ValueError);  // vacts.StudyError
  m.def("analyze_json", &analyze_json, py::arg("study"), py::arg("is_path"), py::arg("name"));
  m.def("check_json", &check_json, py::arg("study"), py::arg("is_path"), py::arg("name"));
  m.def("optimize_json", &optimize_json, py::arg("study"), py::arg("is_path"), py::arg("name"));
  m.def("simulate", &simulate, py::arg("study"), py::arg("is_path"), py::arg("name"));
  m.def("sweep", &sweep_table, py::arg("study"), py::arg("is_path"), py::arg("name"),
        py::arg("threads"), py::arg("progress"), py::arg("out"), py::arg("certify"),
        py::arg("continuation"), py::arg("columns"), py::arg("filter"), py::arg("top"),
        py::arg("compress"), py::arg("digits"), py::arg("resume"), py::arg("force"));
}
