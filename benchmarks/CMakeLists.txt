# Google Benchmark target `bench` (preset `bench`): long measurements live here, not in tests.
find_package(benchmark REQUIRED)

add_executable(bench bench_dynamics.cpp bench_motion.cpp bench_walk.cpp bench_pipeline.cpp bench_simulate.cpp
  bench_optimize.cpp)
target_link_libraries(bench PRIVATE biped7::biped7 benchmark::benchmark benchmark::benchmark_main)
# tests/ for the recursive witness of the dynamics (tests/witness/rnea.hpp) that the dynamics
# benchmarks time beside the closed forms.
target_include_directories(bench PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_compile_definitions(bench PRIVATE BIPED7_BENCH_URDF="${PROJECT_SOURCE_DIR}/urdf/biped7.urdf"
  BIPED7_BENCH_SOURCE="${PROJECT_SOURCE_DIR}"
  BIPED7_BENCH_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios")

# Optional: the side-by-side comparison with Pinocchio (BENCHMARKS.md). The PyPI package `pin`
# (pip install pin) ships the headers, and the Boost headers they need, under
# <site-packages>/cmeel.prefix/include; they are used header-only (libpinocchio is not linked),
# in one translation unit. Found or not found; the library never needs it.
option(BIPED7_BENCH_PINOCCHIO "Compare with Pinocchio in 'bench' when its headers are found" ON)
if(BIPED7_BENCH_PINOCCHIO)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(_biped7_pin_hint "")
  if(Python3_FOUND)
    execute_process(
      COMMAND "${Python3_EXECUTABLE}" -c "import sysconfig; print(sysconfig.get_paths()['purelib'])"
      OUTPUT_VARIABLE _biped7_purelib OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    set(_biped7_pin_hint "${_biped7_purelib}/cmeel.prefix/include")
  endif()
  find_path(BIPED7_PINOCCHIO_INCLUDE_DIR pinocchio/algorithm/aba.hpp HINTS ${_biped7_pin_hint})
  if(BIPED7_PINOCCHIO_INCLUDE_DIR)
    message(STATUS "bench: comparing with Pinocchio (headers in ${BIPED7_PINOCCHIO_INCLUDE_DIR})")
    add_library(bench_pinocchio OBJECT bench_pinocchio.cpp)
    target_link_libraries(bench_pinocchio PRIVATE biped7::biped7 benchmark::benchmark)
    target_include_directories(bench_pinocchio SYSTEM PRIVATE "${BIPED7_PINOCCHIO_INCLUDE_DIR}")
    target_include_directories(bench_pinocchio PRIVATE "${PROJECT_SOURCE_DIR}/tests")
    # The definitions of pinocchio::pinocchio_headers in the package's CMake config.
    target_compile_definitions(bench_pinocchio PRIVATE
      BIPED7_BENCH_URDF="${PROJECT_SOURCE_DIR}/urdf/biped7.urdf"
      BOOST_MPL_LIMIT_LIST_SIZE=30 BOOST_MPL_LIMIT_VECTOR_SIZE=30
      BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS BOOST_FUSION_INVOKE_MAX_ARITY=12)
    target_link_libraries(bench PRIVATE bench_pinocchio)
  else()
    message(STATUS "bench: Pinocchio headers not found (pip install pin): no comparison")
  endif()
endif()
