# The Python module biped7._biped7 (nanobind), built by scikit-build-core from pyproject.toml
# (`pip install .`) or in a CMake build with BIPED7_BUILD_PYTHON=ON, where ctest runs the Python
# tests against it. The C++ library and CLI never need Python.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT nanobind_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_VARIABLE nanobind_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
find_package(nanobind CONFIG REQUIRED)

# NB_STATIC: nanobind's runtime inside the module, one shared object to install. NOMINSIZE: the
# module compiles the closed-form dynamics inline, and -Os would slow them.
nanobind_add_module(_biped7 NB_STATIC NOMINSIZE src/biped7_python.cpp)
# yaml-cpp: Config.to_dict reads the configuration's YAML back into dicts.
target_link_libraries(_biped7 PRIVATE biped7::biped7 yaml-cpp)
# nanobind's own sources and headers are not held to this project's warnings (-Werror in the
# presets): its runtime compiles without warnings, its headers are system headers to the module.
target_compile_options(nanobind-static PRIVATE -w)
get_target_property(nanobind_includes nanobind-static INTERFACE_INCLUDE_DIRECTORIES)
set_target_properties(nanobind-static PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${nanobind_includes}")

# In the build tree the package is python/biped7 with the module beside it, so that
# PYTHONPATH=<build>/python imports it; a wheel installs both into biped7/.
set(BIPED7_PYTHON_PACKAGE "${CMAKE_CURRENT_BINARY_DIR}/biped7")
set_target_properties(_biped7 PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${BIPED7_PYTHON_PACKAGE}")
file(GLOB biped7_python_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/biped7/*.py")
foreach(source ${biped7_python_sources})
  get_filename_component(name "${source}" NAME)
  configure_file("${source}" "${BIPED7_PYTHON_PACKAGE}/${name}" COPYONLY)
endforeach()

# Type stubs of the compiled module, generated from its signatures and docstrings, and the
# py.typed marker (the package's Python files carry their annotations inline). Stub generation
# imports the package, hence NumPy in pyproject.toml's build requirements.
nanobind_add_stub(_biped7_stub
  MODULE biped7._biped7
  OUTPUT "${BIPED7_PYTHON_PACKAGE}/_biped7.pyi"
  MARKER_FILE "${BIPED7_PYTHON_PACKAGE}/py.typed"
  PYTHON_PATH "${CMAKE_CURRENT_BINARY_DIR}"
  DEPENDS _biped7)

if(SKBUILD)
  install(TARGETS _biped7 LIBRARY DESTINATION biped7)
  install(FILES "${BIPED7_PYTHON_PACKAGE}/_biped7.pyi" "${BIPED7_PYTHON_PACKAGE}/py.typed" DESTINATION biped7)
  install(FILES "${PROJECT_SOURCE_DIR}/urdf/biped7.urdf" DESTINATION biped7/data)
endif()
