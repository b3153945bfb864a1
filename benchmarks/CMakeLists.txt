# Google Benchmark target `bench` (preset `bench`): long measurements live here, not in tests.
find_package(benchmark REQUIRED)

add_executable(bench bench_dynamics.cpp bench_motion.cpp)
target_link_libraries(bench PRIVATE biped7::biped7 benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(bench PRIVATE BIPED7_BENCH_URDF="${PROJECT_SOURCE_DIR}/urdf/biped7.urdf")
