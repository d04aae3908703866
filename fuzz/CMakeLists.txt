# libFuzzer targets over the study loader and the path resolver (docs/reliability.md).
#
# Configured by scripts/fuzz.sh into build-fuzz with clang++ (-DVACTS_FUZZ=ON -DVACTS_TESTS=OFF
# -DVACTS_BENCHMARKS=OFF). Only the areas the loader links are compiled here, instrumented for
# coverage (-fsanitize=fuzzer-no-link) and checked by ASan + UBSan: building the whole vacts_core
# (CGAL, Ipopt adapters) with clang would cost minutes of the 2-core CI for no extra coverage.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VACTS_FUZZ needs clang++: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# The areas `vacts::study::load_text` and `compile_path` depend on (architecture.md: study -> model).
set(VACTS_FUZZ_AREAS model study)
# A source of these areas that includes a header of another area (sweep, wrench, ...; io only
# gives them its text and sha256 primitives, compiled below)
# is left out: load_text never calls it.
set(VACTS_FUZZ_CORE_SOURCES)
foreach(area IN LISTS VACTS_FUZZ_AREAS)
  file(GLOB _srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${area}/*.cpp)
  foreach(_src IN LISTS _srcs)
    file(STRINGS ${_src} _foreign
         REGEX "#include \"vacts/(wrench|kinematics|dynamics|control|sim|sweep|optimize)/")
    if(NOT _foreign)
      list(APPEND VACTS_FUZZ_CORE_SOURCES ${_src})
    endif()
  endforeach()
endforeach()

# The loader's number and hash primitives (the vacts_text target of the top-level CMakeLists.txt).
list(APPEND VACTS_FUZZ_CORE_SOURCES ${PROJECT_SOURCE_DIR}/src/io/text.cpp
                                    ${PROJECT_SOURCE_DIR}/src/io/sha256.cpp)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/io/text.cpp PROPERTIES
                            INCLUDE_DIRECTORIES "${VACTS_FMT_INCLUDE}"
                            COMPILE_DEFINITIONS FMT_HEADER_ONLY=1)

set(VACTS_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                     -fno-omit-frame-pointer -g -O1)

add_library(vacts_fuzz_core STATIC ${VACTS_FUZZ_CORE_SOURCES})
target_include_directories(vacts_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(vacts_fuzz_core PUBLIC VACTS_VERSION="${PROJECT_VERSION}")
target_compile_options(vacts_fuzz_core PUBLIC ${VACTS_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
target_link_libraries(vacts_fuzz_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
                                             OpenSSL::Crypto Threads::Threads)

# One program per target: fuzz/<name>_fuzz.cpp -> <name>_fuzz.
file(GLOB VACTS_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(fuzz_file IN LISTS VACTS_FUZZ_TARGETS)
  get_filename_component(fuzz_name ${fuzz_file} NAME_WE)
  add_executable(${fuzz_name} ${fuzz_file})
  target_link_libraries(${fuzz_name} PRIVATE vacts_fuzz_core)
  target_compile_options(${fuzz_name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${fuzz_name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(${fuzz_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
