find_package(CLI11 REQUIRED)

# biped7-cli: thin, one subcommand per file: parse, call the library, write output.
add_executable(biped7-cli biped7-cli/main.cpp)
target_link_libraries(biped7-cli PRIVATE biped7-cli-commands)
# The subcommands as a library of their own, so that the fuzz targets (tests/fuzz) run the same
# option parsing and CSV reading as the CLI.
add_library(biped7-cli-commands STATIC
  biped7-cli/cli_app.cpp
  biped7-cli/cli_common.cpp
  biped7-cli/cmd_model.cpp
  biped7-cli/cmd_config.cpp
  biped7-cli/cmd_trajectory.cpp
  biped7-cli/cmd_walk.cpp
  biped7-cli/cmd_simulate.cpp
  biped7-cli/cmd_dynamics.cpp
  biped7-cli/bundled_tools.cpp
  biped7-cli/cmd_plot.cpp
  biped7-cli/cmd_animate.cpp
  biped7-cli/animation_frames.cpp
  biped7-cli/cmd_optimize.cpp)
target_link_libraries(biped7-cli-commands PUBLIC biped7::biped7 CLI11::CLI11)
# Where plot and animate find their bundled scripts (tools/plot, tools/animate): the source tree,
# else the install, as for the bundled URDF.
target_compile_definitions(biped7-cli-commands PRIVATE
  BIPED7_SOURCE_TOOLS="${PROJECT_SOURCE_DIR}/tools"
  BIPED7_INSTALLED_TOOLS="${CMAKE_INSTALL_FULL_DATADIR}/biped7/tools")
set_target_properties(biped7-cli-commands PROPERTIES CXX_EXTENSIONS OFF)
if(BIPED7_BUILD_FUZZERS)
  # Coverage for the fuzz targets: the option parsing (registered in each subcommand's file) and
  # the gait CSV reader; the numerics they call are in the library, uninstrumented.
  get_target_property(biped7_cli_sources biped7-cli-commands SOURCES)
  set_source_files_properties(${biped7_cli_sources} PROPERTIES COMPILE_OPTIONS "${BIPED7_FUZZ_COVERAGE}")
endif()
set_target_properties(biped7-cli PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}"
  CXX_EXTENSIONS OFF)
