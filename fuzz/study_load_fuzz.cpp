// libFuzzer target: vacts::study::load_text on arbitrary bytes (docs/reliability.md).
// Every input must either load into a study that keeps the contract's promises
// (fuzz/study_checks.hpp) or throw vacts::study::Error with a one-line message. Anything else
// (another exception, a crash, a sanitizer report, a broken promise) aborts, so libFuzzer keeps the
// input as a crash file.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "study_checks.hpp"
#include "vacts/study/study.hpp"

namespace {

[[noreturn]] void broken(const std::string& what) {
  std::fprintf(stderr, "study_load_fuzz: broken promise: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = "fuzz.yaml";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // Any exception other than study::Error escapes check_load: libFuzzer reports it
  // (std::terminate -> abort) as a crash, because the CLI would turn it into exit status 1
  // instead of the bad-input status 2.
  if (std::string e = vacts::fuzzcheck::check_load(text, file); !e.empty()) broken(e);
  return 0;
}
