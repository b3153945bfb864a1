# libFuzzer targets (the sanitize preset: Clang, AddressSanitizer and UndefinedBehaviorSanitizer).
# Each runs over its seed corpus tests/fuzz/corpus/<target> (which also keeps every input that
# once broke it) as a ctest, and is run longer by .ci/run and by hand (docs/errors.md, fuzzing).
function(biped7_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE ${BIPED7_FUZZ_COVERAGE})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  # -runs=0 over directories: each input once, the regression run.
  add_test(NAME ${name}_corpus COMMAND ${name} -runs=0 "${corpus}")
endfunction()

biped7_add_fuzzer(fuzz_urdf biped7::biped7)
biped7_add_fuzzer(fuzz_gait_yaml biped7::biped7)
biped7_add_fuzzer(fuzz_gait_csv biped7-cli-commands)
target_include_directories(fuzz_gait_csv PRIVATE "${PROJECT_SOURCE_DIR}/apps/biped7-cli")
biped7_add_fuzzer(fuzz_cli_options biped7-cli-commands)
target_include_directories(fuzz_cli_options PRIVATE "${PROJECT_SOURCE_DIR}/apps/biped7-cli")
