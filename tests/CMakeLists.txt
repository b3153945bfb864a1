find_package(GTest REQUIRED)
include(GoogleTest)

# biped7_add_test(NAME [extra sources...]): tests/NAME.cpp mirrors include/biped7/<concept>.hpp.
# Each test sees the source tree's urdf/ and tests/data/ through compile definitions, and the
# CLI's path when the CLI is built.
function(biped7_add_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE biped7::biped7 GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    BIPED7_TEST_URDF="${PROJECT_SOURCE_DIR}/urdf/biped7.urdf"
    BIPED7_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    BIPED7_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET biped7-cli)
    target_compile_definitions(${name} PRIVATE BIPED7_CLI="$<TARGET_FILE:biped7-cli>")
    add_dependencies(${name} biped7-cli)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

biped7_add_test(test_model)
biped7_add_test(test_gait_config)
biped7_add_test(test_atomic_file)
biped7_add_test(test_zmp)
biped7_add_test(test_support_polygon)
# The walk (issue 5).
biped7_add_test(test_impact)
biped7_add_test(test_walk)
biped7_add_test(test_walk_csv)
biped7_add_test(test_gait_objective)
# The hip optimization (issue 6).
biped7_add_test(test_optimize)
biped7_add_test(test_gait_csv)
# The same tests on the number formatter's portable fallback (no SSE2): this copy of
# src/gait_csv.cpp, built with BIPED7_GAIT_CSV_SCALAR, takes the place of the library's.
add_executable(test_gait_csv_scalar_fallback test_gait_csv.cpp ${PROJECT_SOURCE_DIR}/src/gait_csv.cpp)
target_link_libraries(test_gait_csv_scalar_fallback PRIVATE biped7::biped7 fmt::fmt GTest::gmock GTest::gtest_main)
target_compile_definitions(test_gait_csv_scalar_fallback PRIVATE BIPED7_GAIT_CSV_SCALAR)
gtest_discover_tests(test_gait_csv_scalar_fallback DISCOVERY_TIMEOUT 60 TEST_PREFIX "ScalarFallback.")
# The fixed ZMP (issue 6): the torso's auto detector.
biped7_add_test(test_torso_balance)
# Motion (issue 3): one test per header.
biped7_add_test(test_atan2_pair)
biped7_add_test(test_spline)
biped7_add_test(test_vandermonde)
biped7_add_test(test_breakpoints)
biped7_add_test(test_ik)
biped7_add_test(test_kinematics)
# Dynamics (issue 4): the recursive witness, the closed form, the allocation-free hot path and
# the regeneration check of the generated headers (skipped, exit 77, without SymPy).
biped7_add_test(test_rnea)
# Under the sanitizers test_dynamics (1000-state witness comparisons instantiated for double,
# long double and AutoDiff over the generated closed forms) takes minutes and gigabytes to
# compile; the same closed forms run under the sanitizers in test_walk, test_impact,
# test_realtime and test_dynamics_no_malloc. The debug-asan preset sets BIPED7_SANITIZER_BUILD.
if(NOT BIPED7_SANITIZER_BUILD)
  biped7_add_test(test_dynamics)
endif()
biped7_add_test(test_dynamics_no_malloc)
# Real time (issue 7): every per-sample API noexcept and allocation-free, under Eigen's malloc
# guard and a counting operator new.
biped7_add_test(test_realtime)
# Closed-loop simulation with adaptive control (issue 9).
biped7_add_test(test_simulate)
biped7_add_test(test_control_config)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME dynamics_codegen_regeneration
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/codegen/check_generated.py)
  set_tests_properties(dynamics_codegen_regeneration PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
if(TARGET biped7-cli)
  biped7_add_test(test_cli)
  biped7_add_test(test_cli_trajectory)
  biped7_add_test(test_cli_optimize)
  biped7_add_test(test_cli_simulate)
  # Behaviour kept: every bundled scenario's outputs against their recorded hashes
  # (tests/golden/bundled_outputs.cmake says how to record them anew).
  add_test(NAME bundled_outputs_unchanged
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:biped7-cli> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/golden/bundled_outputs.cmake
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bundled_outputs_unchanged PROPERTIES TIMEOUT 300)
  # Figures (issue 8): every panel of every scenario, a reference image, the errors; skipped
  # (exit 77) when no Python 3 here has matplotlib.
  if(Python3_Interpreter_FOUND)
    add_test(NAME plot_panels COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.py
      --cli $<TARGET_FILE:biped7-cli> --source ${PROJECT_SOURCE_DIR})
    set_tests_properties(plot_panels PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
    # The animated page: self-contained, the errors (standard library only); then in headless
    # Chromium, skipped (exit 77) without it: no console error, the robot drawn and moving.
    add_test(NAME animate_page COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_animate.py
      page --cli $<TARGET_FILE:biped7-cli> --source ${PROJECT_SOURCE_DIR})
    add_test(NAME animate_chromium COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_animate.py
      chromium --cli $<TARGET_FILE:biped7-cli> --source ${PROJECT_SOURCE_DIR})
    set_tests_properties(animate_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endif()
endif()

# The installed package, used from an outside project (tests/consumer): install into a
# scratch prefix, configure and build the consumer against it, run it.
add_test(NAME installed_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBIPED7_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DCMAKE_GENERATOR=${CMAKE_GENERATOR}
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCONSUMER_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DCONSUMER_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(installed_package_consumer PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
