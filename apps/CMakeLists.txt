find_package(CLI11 REQUIRED)

# biped7-cli: thin, one subcommand per file (STYLE.md, point 7).
add_executable(biped7-cli
  biped7-cli/main.cpp
  biped7-cli/cli_common.cpp
  biped7-cli/cmd_model.cpp
  biped7-cli/cmd_config.cpp
  biped7-cli/cmd_trajectory.cpp
  biped7-cli/cmd_walk.cpp
  biped7-cli/cmd_dynamics.cpp)
target_link_libraries(biped7-cli PRIVATE biped7::biped7 CLI11::CLI11)
set_target_properties(biped7-cli PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}"
  CXX_EXTENSIONS OFF)
