find_package(benchmark REQUIRED)
# One Google Benchmark program per file: benchmarks/<name>_bench.cpp.
file(GLOB VACTS_BENCH_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(bench_file IN LISTS VACTS_BENCH_FILES)
  get_filename_component(bench_name ${bench_file} NAME_WE)
  add_executable(${bench_name} ${bench_file})
  target_link_libraries(${bench_name} PRIVATE vacts::core benchmark::benchmark)
  target_compile_definitions(${bench_name} PRIVATE VACTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # tests/support/case_study.hpp (header-only, no GoogleTest): the case study shared with the tests.
  target_include_directories(${bench_name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endforeach()
