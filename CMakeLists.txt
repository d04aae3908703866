cmake_minimum_required(VERSION 3.22)
project(vacts VERSION 0.1.0 DESCRIPTION "Design-space exploration of Variable Aerial Cable Towed Systems"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VACTS_TESTS "Build the GoogleTest suite" ON)
option(VACTS_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VACTS_MPI "Distributed sweeps with MPI (OpenMPI)" OFF)
option(VACTS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VACTS_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

if(VACTS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: all from Debian 12 (scripts/setup.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
find_package(NLopt REQUIRED)
# {fmt} (header-only, in src/io/text.cpp only): Dragonbox's shortest digits of a double.
find_package(fmt 9 REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 of study files (provenance of result tables)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(SuiteSparse QUIET CONFIG)
if(NOT SuiteSparse_FOUND)
  find_library(SPQR_LIBRARY spqr REQUIRED)
  find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
  find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
  add_library(vacts_suitesparse INTERFACE)
  target_include_directories(vacts_suitesparse INTERFACE /usr/include/suitesparse)
  target_link_libraries(vacts_suitesparse INTERFACE ${SPQR_LIBRARY} ${CHOLMOD_LIBRARY}
                                                    ${SUITESPARSECONFIG_LIBRARY})
endif()

# The library: one folder per area of the paper (see docs/architecture in README).
set(VACTS_AREAS model wrench kinematics dynamics control sim study io sweep optimize)
set(VACTS_CORE_SOURCES)
foreach(area IN LISTS VACTS_AREAS)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/*.cpp)
  list(APPEND VACTS_CORE_SOURCES ${_srcs})
endforeach()

# CGAL needs -frounding-math (its interval filters); that flag also disables floating-point
# optimisations, so it is confined to the one file that includes CGAL (src/wrench/hull.cpp) instead of
# reaching the hot path (statics, tension intervals, zonotopes) through the library's usage flags.
set(VACTS_CGAL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/wrench/hull.cpp)
list(REMOVE_ITEM VACTS_CORE_SOURCES ${VACTS_CGAL_SOURCES})
add_library(vacts_cgal STATIC ${VACTS_CGAL_SOURCES})
target_include_directories(vacts_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(vacts_cgal PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(vacts_cgal PRIVATE Eigen3::Eigen CGAL::CGAL)
set_target_properties(vacts_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(vacts_core STATIC ${VACTS_CORE_SOURCES})
add_library(vacts::core ALIAS vacts_core)
# The interval enclosures of certified tension intervals (docs/model.md §11) run with the rounding
# mode set upward: that one file must not be compiled under the round-to-nearest assumption.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/wrench/tension_certify.cpp
                            PROPERTIES COMPILE_OPTIONS -frounding-math)
target_include_directories(vacts_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(vacts_core PUBLIC VACTS_VERSION="${PROJECT_VERSION}")
# -fno-math-errno: nothing in vacts reads errno after a math call, and without it GCC may not
# vectorise sqrt (the batched statics kernel of the tension scan, src/wrench/tension_space.cpp).
target_compile_options(vacts_core PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno)
# -fno-trapping-math for the batched kernel only: vacts never reads floating-point exception
# flags, and with the default GCC will not turn the kernel's selects (a degenerate attitude, a
# cable that leaves the drum axially) into vector blends, so two of its four passes stayed scalar.
# The flag permits no value-changing transformation (no reassociation, no contraction): the
# tables are bitwise the same.
set_source_files_properties(src/wrench/tension_space.cpp PROPERTIES COMPILE_OPTIONS
                            -fno-trapping-math)
# {fmt} in the one file that formats numbers, header-only (its Dragonbox inlines there).
get_target_property(VACTS_FMT_INCLUDE fmt::fmt-header-only INTERFACE_INCLUDE_DIRECTORIES)
# Debian's is /usr/include, which must not become an -I (it would break libstdc++'s include_next).
list(REMOVE_ITEM VACTS_FMT_INCLUDE ${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES})
set_source_files_properties(src/io/text.cpp PROPERTIES INCLUDE_DIRECTORIES "${VACTS_FMT_INCLUDE}"
                            COMPILE_DEFINITIONS FMT_HEADER_ONLY=1)
target_link_libraries(vacts_core
  PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json TBB::tbb Threads::Threads
  PRIVATE NLopt::nlopt PkgConfig::IPOPT OpenSSL::Crypto
          vacts_cgal
          $<IF:$<TARGET_EXISTS:vacts_suitesparse>,vacts_suitesparse,SuiteSparse::SPQR>)
set_target_properties(vacts_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(VACTS_MPI)
  # `mpirun -np K vacts sweep` (docs/sweep.md, MPI): only src/sweep/run.cpp, transport.cpp and
  # src/cli/cmd_sweep.cpp call MPI, through its C API (so the C++ bindings are skipped).
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI REQUIRED COMPONENTS CXX)
  message(STATUS "vacts: MPI sweeps with MPI ${MPI_CXX_VERSION}, tests run ${MPIEXEC_EXECUTABLE}")
  target_compile_definitions(vacts_core PUBLIC VACTS_HAVE_MPI=1)
  target_link_libraries(vacts_core PUBLIC MPI::MPI_CXX)
endif()

# The program: the CLI only parses and wires.
file(GLOB VACTS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(vacts ${VACTS_CLI_SOURCES})
target_compile_options(vacts PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(vacts PRIVATE vacts::core CLI11::CLI11)
set_target_properties(vacts PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(VACTS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VACTS_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(VACTS_FUZZ)
  add_subdirectory(fuzz)
endif()
