find_package(GTest REQUIRED)
include(GoogleTest)

# Every test runs with TMPDIR in the build tree's test-tmp/, which the fixture test_tmp_setup
# empties first and test_tmp_litter checks is empty again after the last test: a test that
# leaves anything in its temporary directory, pass or fail, fails the suite by name.
set(BIPED7_TEST_TMPDIR "${CMAKE_CURRENT_BINARY_DIR}/test-tmp")
set(BIPED7_TEST_PROPERTIES ENVIRONMENT "TMPDIR=${BIPED7_TEST_TMPDIR}" FIXTURES_REQUIRED test_tmp)

# biped7_add_test(LAYER/NAME [extra sources...]): tests/LAYER/NAME.cpp mirrors
# include/biped7/LAYER/<concept>.hpp. Each test sees tests/ on its include path (support/ and
# witness/), the source tree's urdf/ and tests/data/ through compile definitions, and the
# CLI's path when the CLI is built.
function(biped7_add_test path)
  get_filename_component(name "${path}" NAME)
  add_executable(${name} ${path}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE biped7::biped7 GTest::gmock GTest::gtest_main)
  # GoogleTest's TYPED_TEST_SUITE and INSTANTIATE_TEST_SUITE_P leave their variadic argument
  # empty, which Clang's -Wpedantic reports (the sanitize preset builds with Clang).
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_compile_options(${name} PRIVATE -Wno-gnu-zero-variadic-macro-arguments)
  endif()
  if(BIPED7_SANITIZER_BUILD)
    target_compile_definitions(${name} PRIVATE BIPED7_SANITIZER_BUILD=1)
  endif()
  target_compile_definitions(${name} PRIVATE
    BIPED7_TEST_URDF="${PROJECT_SOURCE_DIR}/urdf/biped7.urdf"
    BIPED7_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    BIPED7_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET biped7-cli)
    target_compile_definitions(${name} PRIVATE BIPED7_CLI="$<TARGET_FILE:biped7-cli>")
    add_dependencies(${name} biped7-cli)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${BIPED7_TEST_PROPERTIES})
endfunction()

# One test per header, in the folder of its layer (include/biped7/<layer>/<concept>.hpp).
biped7_add_test(core/test_atan2_pair)
biped7_add_test(core/test_error)
biped7_add_test(core/test_planar)
biped7_add_test(model/test_model)
biped7_add_test(model/test_gait_params)
biped7_add_test(model/test_contact_state)
biped7_add_test(motion/test_spline)
biped7_add_test(motion/test_vandermonde)
biped7_add_test(motion/test_breakpoints)
biped7_add_test(motion/test_gait_plan)
biped7_add_test(motion/test_sample_times)
biped7_add_test(motion/test_ik)
biped7_add_test(motion/test_kinematics)
biped7_add_test(motion/test_curve)
biped7_add_test(motion/test_terrain)
biped7_add_test(motion/test_gait_sample)
# Under the sanitizers test_dynamics (1000-state witness comparisons instantiated for double,
# long double and AutoDiff over the generated closed forms) takes minutes and gigabytes to
# compile; the same closed forms run under the sanitizers in test_walk_evaluator, test_impact,
# test_realtime and test_dynamics_no_malloc. The sanitize preset sets BIPED7_SANITIZER_BUILD.
if(NOT BIPED7_SANITIZER_BUILD)
  biped7_add_test(dynamics/test_dynamics)
endif()
biped7_add_test(dynamics/test_dynamics_no_malloc)
biped7_add_test(dynamics/test_impact)
biped7_add_test(dynamics/test_dynamics_parameters)
biped7_add_test(walk/test_zmp)
biped7_add_test(walk/test_support_polygon)
biped7_add_test(walk/test_walk_evaluator)
biped7_add_test(walk/test_feasibility)
biped7_add_test(walk/test_torso_balance)
biped7_add_test(walk/test_fixed_zmp)
biped7_add_test(walk/test_hip_balance)
biped7_add_test(walk/test_stability)
biped7_add_test(walk/test_contacts)
biped7_add_test(walk/test_walk_summary)
biped7_add_test(walk/test_walk)
# Every per-sample API noexcept and allocation-free, under Eigen's malloc guard and a counting
# operator new.
biped7_add_test(walk/test_realtime)
biped7_add_test(control/test_control_config)
biped7_add_test(control/test_controller)
biped7_add_test(control/test_adaptive_control)
biped7_add_test(control/test_simulate)
biped7_add_test(control/test_contact_plant)
biped7_add_test(control/test_feedforward_pd)
biped7_add_test(optimize/test_gait_objective)
biped7_add_test(optimize/test_optimize)
biped7_add_test(io/test_gait_config)
biped7_add_test(io/test_atomic_file)
biped7_add_test(io/test_input_file)
biped7_add_test(io/test_gait_csv)
biped7_add_test(io/test_walk_csv)
biped7_add_test(io/test_simulate_csv)
biped7_add_test(io/test_urdf_loader)
# The same CSV tests on the number formatter's portable fallback (no SSE2): this copy of
# src/io/gait_csv.cpp, built with BIPED7_GAIT_CSV_SCALAR, takes the place of the library's.
add_executable(test_gait_csv_scalar_fallback io/test_gait_csv.cpp ${PROJECT_SOURCE_DIR}/src/io/gait_csv.cpp)
target_include_directories(test_gait_csv_scalar_fallback PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(test_gait_csv_scalar_fallback PRIVATE biped7::biped7 fmt::fmt GTest::gmock GTest::gtest_main)
target_compile_definitions(test_gait_csv_scalar_fallback PRIVATE BIPED7_GAIT_CSV_SCALAR)
gtest_discover_tests(test_gait_csv_scalar_fallback DISCOVERY_TIMEOUT 60 TEST_PREFIX "ScalarFallback."
                     PROPERTIES ${BIPED7_TEST_PROPERTIES})
# The recursive Newton-Euler witness of the closed-form dynamics (tests/witness/rnea.hpp).
biped7_add_test(witness/test_rnea)

# No header includes a header of a layer above its own (cmake/check_layers.cmake).
add_test(NAME header_layers
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)

# The regeneration check of the generated headers (skipped, exit 77, without SymPy).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME dynamics_codegen_regeneration
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/codegen/check_generated.py)
  set_tests_properties(dynamics_codegen_regeneration PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
if(TARGET biped7-cli)
  biped7_add_test(cli/test_cli)
  biped7_add_test(cli/test_cli_trajectory)
  biped7_add_test(cli/test_cli_optimize)
  biped7_add_test(cli/test_cli_simulate)
  # docs/errors.md: every row's status and exact error line.
  biped7_add_test(cli/test_errors_table)
  # Behaviour kept: every bundled scenario's outputs against their recorded hashes
  # (tests/golden/bundled_outputs.cmake says how to record them anew).
  add_test(NAME bundled_outputs_unchanged
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:biped7-cli> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/golden/bundled_outputs.cmake
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bundled_outputs_unchanged PROPERTIES TIMEOUT 300)
  # Figures: every panel of every scenario, a reference image, the errors; skipped
  # (exit 77) when no Python 3 here has matplotlib.
  if(Python3_Interpreter_FOUND)
    add_test(NAME plot_panels COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_plot.py
      --cli $<TARGET_FILE:biped7-cli> --source ${PROJECT_SOURCE_DIR})
    set_tests_properties(plot_panels PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
    # plot's gait CSV reader under 3000 seeded mutations of a walk's CSV (fuzz_gait_csv's twin
    # for the Python reader); skipped (exit 77) when no Python 3 here has NumPy.
    add_test(NAME plot_reader_mutations COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_plot_reader.py
      --cli $<TARGET_FILE:biped7-cli> --source ${PROJECT_SOURCE_DIR})
    set_tests_properties(plot_reader_mutations PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
    # The animated page: self-contained, the errors (standard library only); then in headless
    # Chromium, skipped (exit 77) without it: no console error, the robot drawn and moving.
    add_test(NAME animate_page COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_animate.py
      page --cli $<TARGET_FILE:biped7-cli> --source ${PROJECT_SOURCE_DIR})
    add_test(NAME animate_chromium COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_animate.py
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

# The tests above added with add_test (scripts, Python, the consumer) get the same TMPDIR and
# fixture as the GoogleTest cases.
get_property(biped7_script_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${biped7_script_tests} PROPERTIES ${BIPED7_TEST_PROPERTIES})
add_test(NAME test_tmp_setup COMMAND ${CMAKE_COMMAND} -DDIR=${BIPED7_TEST_TMPDIR} -DMODE=setup
                                     -P ${CMAKE_CURRENT_SOURCE_DIR}/test_tmp.cmake)
add_test(NAME test_tmp_litter COMMAND ${CMAKE_COMMAND} -DDIR=${BIPED7_TEST_TMPDIR} -DMODE=check
                                      -P ${CMAKE_CURRENT_SOURCE_DIR}/test_tmp.cmake)
set_tests_properties(test_tmp_setup PROPERTIES FIXTURES_SETUP test_tmp)
set_tests_properties(test_tmp_litter PROPERTIES FIXTURES_CLEANUP test_tmp)

# The Python module's tests (tests/python, pytest) against the module of this build, when it is
# built (BIPED7_BUILD_PYTHON) and its interpreter has pytest and NumPy.
if(TARGET _biped7)
  execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pytest, numpy"
                  RESULT_VARIABLE biped7_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(biped7_no_pytest)
    message(WARNING "${Python_EXECUTABLE} lacks pytest or NumPy: the Python module's tests are left out")
  else()
    add_test(NAME python_module
             COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                     "--basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-tmp" "${CMAKE_CURRENT_SOURCE_DIR}/python")
    set_tests_properties(python_module PROPERTIES
      FIXTURES_REQUIRED test_tmp TIMEOUT 600
      ENVIRONMENT "TMPDIR=${BIPED7_TEST_TMPDIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python;BIPED7_CLI=$<TARGET_FILE:biped7-cli>")
  endif()
endif()
