// libFuzzer target: vacts::study::compile_path on arbitrary path strings against valid studies
// (docs/reliability.md). The first byte picks one of three base studies (VACTS with a point mass,
// VACTS with a rigid payload and two cables on one quadrotor with per-quadrotor overrides, ACTS);
// the rest is the path. A path either compiles into a setter/getter pair that writes and reads
// back the same numbers of the System, or throws vacts::study::Error with a one-line message.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "path_bases.hpp"
#include "study_checks.hpp"
#include "vacts/study/study.hpp"

namespace {

[[noreturn]] void broken(const std::string& what) {
  std::fprintf(stderr, "study_path_fuzz: broken promise: %s\n", what.c_str());
  std::abort();
}

const std::vector<vacts::study::Study>& bases() {
  static const std::vector<vacts::study::Study> studies = [] {
    std::vector<vacts::study::Study> s;
    try {
      for (const char* text : vacts::fuzzcheck::kPathBases)
        s.push_back(vacts::study::load_text(text, "base.yaml"));
    } catch (const std::exception& e) {
      // The base studies are valid by docs/model.md §8: refusing one is a loader bug.
      broken(std::string("a valid base study was refused: ") + e.what());
    }
    return s;
  }();
  return studies;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const vacts::study::Study& st = bases()[data[0] % vacts::fuzzcheck::kPathBaseCount];
  const std::string path(reinterpret_cast<const char*>(data + 1), size - 1);
  if (std::string e = vacts::fuzzcheck::check_path(st, path); !e.empty()) broken(e);
  return 0;
}
