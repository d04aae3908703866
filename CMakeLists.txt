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
option(VACTS_PYTHON "Build the Python module vacts (pybind11) into build/python" ON)

if(VACTS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Link-time optimisation of the program (GCC, Release, no sanitizers): the library's objects carry
# GCC's intermediate code beside their machine code (fat), and `vacts` alone is linked with -flto,
# so that calls across files of a sweep row's path inline (the refinement's steps, the row's
# models, the formatting: ~2-3 % of the million's CPU per row, docs/sweep.md "Figures").
# Tests, benchmarks, the Python module and the installed package's users link the machine code,
# with -fno-lto (below the umbrella; an LTO link of each would add minutes to a build). No value
# changes: the kernel's files keep -ffp-contract=off and -frounding-math per function, and nothing
# is compiled with -ffast-math.
option(VACTS_LTO "Link the vacts program with link-time optimisation (GCC Release builds)" ON)
set(VACTS_LTO_COMPILE)
if(VACTS_LTO AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT VACTS_SANITIZE AND
   CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT vacts_ipo_ok OUTPUT vacts_ipo_why LANGUAGES CXX)
  if(vacts_ipo_ok AND CMAKE_CXX_COMPILER_AR AND CMAKE_CXX_COMPILER_RANLIB)
    set(VACTS_LTO_COMPILE -flto=auto -ffat-lto-objects)
    # Archives of LTO objects need the compiler's wrappers (they load its plugin for the index).
    set(CMAKE_AR "${CMAKE_CXX_COMPILER_AR}")
    set(CMAKE_RANLIB "${CMAKE_CXX_COMPILER_RANLIB}")
    message(STATUS "vacts: the program is linked with link-time optimisation")
  else()
    message(STATUS "vacts: no link-time optimisation (${vacts_ipo_why})")
  endif()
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
find_package(ZLIB REQUIRED)     # gzip result tables (vacts sweep --compress gzip)
find_package(zstd 1.4 REQUIRED CONFIG)  # zstd result tables (vacts sweep --compress zstd)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
include(GNUInstallDirs)
find_package(SuiteSparse QUIET CONFIG)
if(NOT SuiteSparse_FOUND)
  find_library(SPQR_LIBRARY spqr REQUIRED)
  find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
  find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
  add_library(vacts_suitesparse INTERFACE)
  target_include_directories(vacts_suitesparse INTERFACE /usr/include/suitesparse)
  target_link_libraries(vacts_suitesparse INTERFACE ${SPQR_LIBRARY} ${CHOLMOD_LIBRARY}
                                                    ${SUITESPARSECONFIG_LIBRARY})
  set(VACTS_SUITESPARSE vacts_suitesparse)
else()
  set(VACTS_SUITESPARSE SuiteSparse::SPQR)
endif()
set(VACTS_MPI_TARGET)
if(VACTS_MPI)
  # `mpirun -np K vacts sweep` (docs/sweep.md, MPI): only src/sweep/run.cpp, transport.cpp and
  # src/cli/cmd_sweep.cpp call MPI, through its C API (so the C++ bindings are skipped).
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI REQUIRED COMPONENTS CXX)
  message(STATUS "vacts: MPI sweeps with MPI ${MPI_CXX_VERSION}, tests run ${MPIEXEC_EXECUTABLE}")
  set(VACTS_MPI_TARGET MPI::MPI_CXX)
endif()

# Sources compiled in a target of their own rather than in their area's (see vacts_hull below).
set(VACTS_OWN_TARGET_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/wrench/hull.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/src/io/text.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/src/io/sha256.cpp)
set(VACTS_AREAS)
# vacts_area(NAME PUBLIC deps... [PRIVATE deps...]): the static library vacts_NAME (vacts::NAME)
# of src/NAME/*.cpp. A dependency that names an area of the table means that area's target.
function(vacts_area name)
  cmake_parse_arguments(PARSE_ARGV 1 A "" "" "PUBLIC;PRIVATE")
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  if(srcs)
    list(REMOVE_ITEM srcs ${VACTS_OWN_TARGET_SOURCES})
  endif()
  set(lib vacts_${name})
  add_library(${lib} STATIC ${srcs})
  add_library(vacts::${name} ALIAS ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME vacts_${name}
                                          POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${lib} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_definitions(${lib} PUBLIC VACTS_VERSION="${PROJECT_VERSION}")
  # -fno-math-errno: nothing in vacts reads errno after a math call, and without it GCC may not
  # vectorise sqrt (the batched statics kernel of the tension scan, src/wrench/tension_kernel.cpp).
  target_compile_options(${lib} PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno
                                        ${VACTS_LTO_COMPILE})
  foreach(scope PUBLIC PRIVATE)
    foreach(dep IN LISTS A_${scope})
      if(dep MATCHES "^[a-z]+$" AND NOT TARGET ${dep})
        set(dep vacts_${dep})  # an area (defined before or after this one)
      endif()
      target_link_libraries(${lib} ${scope} ${dep})
    endforeach()
  endforeach()
  if(name STREQUAL "sweep" AND VACTS_MPI)
    target_compile_definitions(${lib} PRIVATE VACTS_HAVE_MPI=1)
  endif()
  set(VACTS_AREAS ${VACTS_AREAS} ${name} PARENT_SCOPE)
  # For vactsConfig.cmake: the areas and packages this area links (find_package COMPONENTS).
  set_property(GLOBAL APPEND_STRING PROPERTY VACTS_AREA_TABLE
               "set(_vacts_links_${name} \"${A_PUBLIC};${A_PRIVATE}\")\n")
endfunction()
# Every src/<dir>/ with sources except the program's (src/cli) needs a row of the table.
function(vacts_check_areas)
  file(GLOB dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
  foreach(dir IN LISTS dirs)
    get_filename_component(name ${dir} NAME)
    file(GLOB srcs ${dir}/*.cpp)
    if(IS_DIRECTORY ${dir} AND srcs AND NOT name STREQUAL "cli" AND NOT name IN_LIST VACTS_AREAS)
      message(FATAL_ERROR "src/${name}/ has sources but no vacts_area(${name} ...) row in "
                          "CMakeLists.txt's table of areas")
    endif()
  endforeach()
endfunction()

# The library: one static target per area of the paper (docs/architecture.md), vacts::<area>, built
# from every src/<area>/*.cpp (a new file joins its area's target on the next configure). Each area
# links PUBLIC what its public headers include (other areas, Eigen, yaml-cpp, nlohmann) and PRIVATE
# what only its sources use, so that e.g. TBB reaches the sweep engine only and Ipopt the optimiser
# only. vacts::vacts is the umbrella (every area). A new area is a new row here; configuring fails
# on a src/<area>/ without one.
#
#          area        PUBLIC (areas / packages its headers include)   PRIVATE (its sources only)
vacts_area(model       PUBLIC Eigen3::Eigen)
vacts_area(wrench      PUBLIC model                                    PRIVATE vacts_hull)
vacts_area(kinematics  PUBLIC model                                    PRIVATE ${VACTS_SUITESPARSE})
vacts_area(dynamics    PUBLIC model kinematics wrench)
vacts_area(control     PUBLIC model kinematics dynamics)
# study's headers hold the typed settings of sim and optimize (header-only structs,
# vacts/optimize/spec.hpp, vacts/sim/simulation.hpp): it links neither area, so a user of study needs
# neither NLopt nor Ipopt; io, which turns the settings into models and runs them, links both.
vacts_area(study       PUBLIC model yaml-cpp nlohmann_json::nlohmann_json vacts_text)
vacts_area(sim         PUBLIC model kinematics dynamics control         PRIVATE ${VACTS_SUITESPARSE})
vacts_area(io          PUBLIC wrench study sim optimize nlohmann_json::nlohmann_json vacts_text PRIVATE ZLIB::ZLIB zstd::libzstd_shared)
vacts_area(sweep       PUBLIC study io wrench dynamics optimize        PRIVATE TBB::tbb Threads::Threads ${VACTS_MPI_TARGET})
vacts_area(optimize    PUBLIC model wrench                             PRIVATE NLopt::nlopt PkgConfig::IPOPT)
vacts_check_areas()

# CGAL needs -frounding-math (its interval filters); that flag also disables floating-point
# optimisations, so it is confined to the one file that includes CGAL (src/wrench/hull.cpp, its own
# target vacts_hull, linked privately by vacts::wrench) instead of reaching the hot path (statics,
# tension intervals, zonotopes).
add_library(vacts_hull STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/wrench/hull.cpp)
target_include_directories(vacts_hull PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(vacts_hull PRIVATE -Wall -Wextra -Wpedantic ${VACTS_LTO_COMPILE})
target_link_libraries(vacts_hull PRIVATE Eigen3::Eigen CGAL::CGAL)
set_target_properties(vacts_hull PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The number and hash primitives of the io area (src/io/text.cpp: shortest round-trip doubles;
# src/io/sha256.cpp: SHA-256 of study files) in a target of their own, vacts_text, below `study`:
# the loader formats numbers in its messages and hashes the file it reads, and io (whose report
# writers take a study::Study) sits above study, so the two files cannot live in vacts::io.
add_library(vacts_text STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/io/text.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/io/sha256.cpp)
target_include_directories(vacts_text PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(vacts_text PRIVATE -Wall -Wextra -Wpedantic ${VACTS_LTO_COMPILE})
target_link_libraries(vacts_text PRIVATE OpenSSL::Crypto)
set_target_properties(vacts_text PROPERTIES POSITION_INDEPENDENT_CODE ON)

# -fno-trapping-math for the batched kernel only: vacts never reads floating-point exception
# flags, and with the default GCC will not turn the kernel's selects (a degenerate attitude, a
# cable that leaves the drum axially) into vector blends, so two of its four passes stayed scalar.
# The flag permits no value-changing transformation (no reassociation, no contraction): the
# tables are bitwise the same.
# (src/wrench/tension_space.cpp was split into the files below: each keeps the flag it had.)
# -ffp-contract=off: the kernel has an AVX-512 variant, and AVX-512F has fused multiply-adds, which
# GCC would otherwise contract a*b+c into (one rounding instead of two: other bits than the SSE2
# and AVX2 variants, and a table that would depend on the machine).
# -falign-functions=64: the kernel's functions start on a cache line, so that their loops keep
# their alignment when unrelated code before them in the link changes size (two builds that
# differed by 48 bytes there ran the sweep 2-5 % apart; measured builds compare like with like).
# The other files of an analysis' path are aligned too (new code before them in the link moved
# BM_AnalyzeCaseStudy from 1.49 to 1.56 us through statics.cpp, then to 1.60 us through
# zonotope.cpp's margin, whose code no change had touched).
set_source_files_properties(
  src/wrench/statics.cpp src/wrench/zonotope.cpp src/wrench/analysis.cpp
  src/wrench/capacity_margin.cpp src/wrench/hull.cpp src/wrench/minkowski.cpp
  src/wrench/minkowski_margin.cpp
  PROPERTIES COMPILE_OPTIONS "-falign-functions=64")
set_source_files_properties(src/wrench/tension_space.cpp src/wrench/tension_kernel.cpp
                            src/wrench/tension_bracketing.cpp src/wrench/tension_interval.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off;-falign-functions=64")
# The interval enclosures of certified tension intervals (docs/model.md §11) run with the rounding
# mode set upward: those files must not be compiled under the round-to-nearest assumption,
# nor contract a * b + c (AVX-512F has fused multiply-adds: one rounding where the other lane
# widths round twice).
# Aligned as the kernel's files above, for the same reason.
set_source_files_properties(src/wrench/tension_certify.cpp src/wrench/certify_kernel.cpp
                            src/wrench/certify_two_cable.cpp src/wrench/certify_tight.cpp
                            src/wrench/polygon_certify.cpp PROPERTIES COMPILE_OPTIONS
                            "-frounding-math;-ffp-contract=off;-falign-functions=64")
# {fmt} in the one file that formats numbers, header-only (its Dragonbox inlines there).
get_target_property(VACTS_FMT_INCLUDE fmt::fmt-header-only INTERFACE_INCLUDE_DIRECTORIES)
# Debian's is /usr/include, which must not become an -I (it would break libstdc++'s include_next).
list(REMOVE_ITEM VACTS_FMT_INCLUDE ${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES})
set_source_files_properties(src/io/text.cpp PROPERTIES INCLUDE_DIRECTORIES "${VACTS_FMT_INCLUDE}"
                            COMPILE_DEFINITIONS FMT_HEADER_ONLY=1)

# The umbrella: every area (the target name `vacts` is the program's, so the library target is
# vacts_all, exported as vacts::vacts). vacts::core: its old name, kept for tests and benchmarks.
add_library(vacts_all INTERFACE)
set_target_properties(vacts_all PROPERTIES EXPORT_NAME vacts)
foreach(area IN LISTS VACTS_AREAS)
  target_link_libraries(vacts_all INTERFACE vacts_${area})
endforeach()
add_library(vacts::vacts ALIAS vacts_all)
add_library(vacts::core ALIAS vacts_all)
if(VACTS_LTO_COMPILE)
  # Every program but `vacts` that links a library of vacts (the tests, the benchmarks, the Python
  # module and the installed package's users, of any area) links its machine code. Without
  # -fno-lto GCC 12 takes -flto from the fat objects' own options and optimises each such link
  # whole again: 14-96 s per test program on the CI's 2 cores instead of 0.5-1 s, most of a clean
  # build's time.
  list(TRANSFORM VACTS_AREAS PREPEND vacts_ OUTPUT_VARIABLE VACTS_LTO_LIBS)
  foreach(lib IN LISTS VACTS_LTO_LIBS ITEMS vacts_hull vacts_text)
    target_link_options(${lib} INTERFACE
                        $<$<NOT:$<STREQUAL:$<TARGET_PROPERTY:NAME>,vacts>>:-fno-lto>)
  endforeach()
endif()

# The program: the CLI only parses and wires.
file(GLOB VACTS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(vacts ${VACTS_CLI_SOURCES})
target_compile_options(vacts PRIVATE -Wall -Wextra -Wpedantic ${VACTS_LTO_COMPILE})
if(VACTS_LTO_COMPILE)
  target_link_options(vacts PRIVATE -flto=auto)
endif()
target_link_libraries(vacts PRIVATE vacts::vacts CLI11::CLI11 ${VACTS_MPI_TARGET})
if(VACTS_MPI)
  target_compile_definitions(vacts PRIVATE VACTS_HAVE_MPI=1)
endif()
set_target_properties(vacts PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(VACTS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VACTS_PYTHON)
  # Debian's interpreter (python3-pybind11, python3-pandas, python3-pytest), not one first on PATH.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  add_subdirectory(python)
endif()
add_subdirectory(examples)
if(VACTS_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(VACTS_FUZZ)
  add_subdirectory(fuzz)
endif()

# The installable package (docs/model.md §15): `cmake --install build --prefix P` puts the headers in
# P/include/vacts, the area libraries in P/lib, the program in P/bin, the Python module in
# P/lib/python3/dist-packages/vacts and the CMake package in P/lib/cmake/vacts, so that an outside
# project's find_package(vacts) gives vacts::vacts (every area) and vacts::<area>.
include(CMakePackageConfigHelpers)
set(VACTS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vacts)
set(VACTS_EXPORTED vacts_all vacts_hull vacts_text)
foreach(area IN LISTS VACTS_AREAS)
  list(APPEND VACTS_EXPORTED vacts_${area})
endforeach()
if(TARGET vacts_suitesparse)
  list(APPEND VACTS_EXPORTED vacts_suitesparse)
endif()
install(TARGETS ${VACTS_EXPORTED} EXPORT vactsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS vacts RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT program)
install(DIRECTORY include/vacts DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(EXPORT vactsTargets NAMESPACE vacts:: DESTINATION ${VACTS_CMAKE_DIR} COMPONENT dev)
get_property(VACTS_AREA_TABLE GLOBAL PROPERTY VACTS_AREA_TABLE)
configure_package_config_file(cmake/vactsConfig.cmake.in ${PROJECT_BINARY_DIR}/vactsConfig.cmake
                              INSTALL_DESTINATION ${VACTS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vactsConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vactsConfig.cmake ${PROJECT_BINARY_DIR}/vactsConfigVersion.cmake
        DESTINATION ${VACTS_CMAKE_DIR} COMPONENT dev)
include(cmake/package.cmake)
