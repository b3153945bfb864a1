# Install and export rules: an outside project does
#   find_package(biped7 CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE biped7::biped7)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(BIPED7_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/biped7")

install(TARGETS biped7
  EXPORT biped7Targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/biped7 DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${PROJECT_BINARY_DIR}/include/biped7/version.hpp"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/biped7)
install(FILES urdf/biped7.urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/biped7/urdf)
if(TARGET biped7-cli)
  install(TARGETS biped7-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The scripts and assets of `biped7-cli plot` and `animate` (apps/biped7-cli/bundled_tools.cpp
  # finds them here).
  install(DIRECTORY tools/plot tools/animate DESTINATION ${CMAKE_INSTALL_DATADIR}/biped7/tools
    PATTERN "__pycache__" EXCLUDE)
endif()

install(EXPORT biped7Targets
  NAMESPACE biped7::
  DESTINATION ${BIPED7_CMAKE_DIR})

get_target_property(_biped7_type biped7 TYPE)
if(_biped7_type STREQUAL "STATIC_LIBRARY")
  set(BIPED7_STATIC ON)
else()
  set(BIPED7_STATIC OFF)
endif()
configure_package_config_file(cmake/biped7Config.cmake.in
  "${PROJECT_BINARY_DIR}/biped7Config.cmake"
  INSTALL_DESTINATION ${BIPED7_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/biped7ConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/biped7Config.cmake"
  "${PROJECT_BINARY_DIR}/biped7ConfigVersion.cmake"
  DESTINATION ${BIPED7_CMAKE_DIR})
