// capacity_margin STUDY: loads a study file with the installed vacts library, analyses its base
// configuration (the four spaces P -> H -> T -> W_a, docs/model.md §5) and prints the capacity
// margin, in N for a point-mass payload (N and N m / L for a rigid one).
#include <charconv>
#include <cstdio>
#include <exception>
#include <vacts/study/study.hpp>
#include <vacts/wrench/analysis.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s STUDY\n", argv[0]);
    return 2;
  }
  try {
    const vacts::study::Study study = vacts::study::load(argv[1]);
    vacts::wrench::Workspace workspace(study.system);
    const vacts::wrench::Analysis& a = vacts::wrench::analyze(study.system, workspace);
    char margin[32];
    *std::to_chars(margin, margin + sizeof margin - 1, a.capacity_margin).ptr = '\0';
    std::printf("%s: %s, capacity margin %s\n", study.name.c_str(),
                vacts::wrench::to_string(a.status), margin);
    return a.status == vacts::wrench::Status::error ? 1 : 0;
  } catch (const vacts::study::Error& e) {  // a bad study: FILE:LINE:COLUMN: PATH: MESSAGE
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
