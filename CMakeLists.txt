cmake_minimum_required(VERSION 3.22)

project(biped7
  VERSION 0.1.0
  DESCRIPTION "Gait planning, dynamics and control of a planar seven-link biped robot"
  LANGUAGES CXX)

# Warning flags live in CMakePresets.json (cmake-init style), not here, so that a consumer who
# adds biped7 with add_subdirectory does not inherit our -Werror.
option(BIPED7_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(BIPED7_BUILD_APPS "Build biped7-cli" ${PROJECT_IS_TOP_LEVEL})
option(BIPED7_BUILD_BENCHMARKS "Build the Google Benchmark target 'bench'" OFF)
option(BIPED7_BUILD_FUZZERS "Build the libFuzzer targets (Clang; the sanitize preset)" OFF)
option(BIPED7_BUILD_PYTHON "Build the Python module biped7._biped7 (nanobind; pip install . sets it)" OFF)
option(BIPED7_SANITIZER_BUILD "A sanitizer build: leave out the tests too heavy to compile under it" OFF)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache makes rebuilds on the 2-core CI machine cheap; optional.
find_program(BIPED7_CCACHE ccache)
if(BIPED7_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${BIPED7_CCACHE}")
endif()

# The math functions as pure functions: without errno to set, GCC and Clang may merge sin and
# cos of one angle into one sincos, reuse a repeated call, and inline sqrt. biped7 never reads
# errno (bad input is checked before the math), so results are unchanged. For this project's
# targets only; a consumer compiling the headers may add it too (README, performance).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-fno-math-errno)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# NLopt (the optimizer, src/optimize/). Debian 12 ships two package configs named NLopt:
# lib/<arch>/cmake/nlopt (libnlopt-dev, target NLopt::nlopt) and .../cmake/nlopt_cxx
# (libnlopt-cxx-dev, target NLopt::nlopt_cxx, which also holds the C++-only algorithms); either
# may be found first. nlopt.hpp wraps the C API, and biped7 uses only C algorithms, so either will do.
find_package(NLopt 2.7 CONFIG REQUIRED)
if(TARGET NLopt::nlopt)
  set(BIPED7_NLOPT_TARGET NLopt::nlopt)
else()
  set(BIPED7_NLOPT_TARGET NLopt::nlopt_cxx)
endif()

# ---- Library: headers in include/biped7, a small compiled part in src/ ----
# The compiled part holds what touches urdfdom and yaml-cpp (URDF and YAML loading) and file
# output, so that those types stay out of the public headers.
add_library(biped7
  src/model/gait_params.cpp
  src/motion/gait_plan.cpp
  src/walk/walk_evaluator.cpp
  src/walk/walk_summary.cpp
  src/walk/feasibility.cpp
  src/walk/fixed_zmp.cpp
  src/walk/zmp_region.cpp
  src/walk/hip_balance.cpp
  src/optimize/design_evaluation.cpp
  src/optimize/nlopt_problem.cpp
  src/optimize/optimize.cpp
  src/io/atomic_file.cpp
  src/io/input_file.cpp
  src/io/urdf_loader.cpp
  src/io/gait_config.cpp
  src/io/gait_csv.cpp
  src/io/walk_csv.cpp
  src/io/simulate_csv.cpp)
add_library(biped7::biped7 ALIAS biped7)

configure_file(cmake/version.hpp.in "${PROJECT_BINARY_DIR}/include/biped7/version.hpp" @ONLY)

target_compile_features(biped7 PUBLIC cxx_std_17)
set_target_properties(biped7 PROPERTIES
  CXX_EXTENSIONS OFF
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(biped7 PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
  "$<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(biped7
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model yaml-cpp fmt::fmt Threads::Threads ${BIPED7_NLOPT_TARGET})
# Where the bundled robot lives, for the default of --urdf (build tree and install tree).
include(GNUInstallDirs)
target_compile_definitions(biped7 PRIVATE
  BIPED7_SOURCE_URDF="${PROJECT_SOURCE_DIR}/urdf/biped7.urdf"
  BIPED7_INSTALLED_URDF="${CMAKE_INSTALL_FULL_DATADIR}/biped7/urdf/biped7.urdf")

# libFuzzer's coverage instrumentation for the code the fuzz targets (tests/fuzz) feed: the
# loaders and the validation behind them (and, in apps/, the CLI's option parsing and CSV
# reading). Not for the numerics: there its comparison hooks would slow the sanitized suites
# that share this build several times over (an optimize run took minutes instead of seconds).
set(BIPED7_FUZZ_COVERAGE -fsanitize=fuzzer-no-link)
if(BIPED7_BUILD_FUZZERS)
  set_source_files_properties(src/io/urdf_loader.cpp src/io/gait_config.cpp src/io/input_file.cpp
    src/model/gait_params.cpp PROPERTIES COMPILE_OPTIONS "${BIPED7_FUZZ_COVERAGE}")
endif()

if(BIPED7_BUILD_APPS)
  add_subdirectory(apps)
endif()

# Before tests/, which runs the module's Python tests when it is built.
if(BIPED7_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(BIPED7_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(BIPED7_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

if(BIPED7_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# A wheel (scikit-build-core) installs only the Python package (python/CMakeLists.txt).
if(NOT SKBUILD)
  include(cmake/install-rules.cmake)
endif()
