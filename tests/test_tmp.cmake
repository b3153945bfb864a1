# The temporary directory of the test suite (TMPDIR of every test, tests/CMakeLists.txt):
#   MODE=setup  empty it (what an earlier, interrupted run left) before the first test;
#   MODE=check  after the last test: fail, naming each entry, if any test left something, and
#               empty it for the next run.
if(NOT DIR OR NOT MODE MATCHES "^(setup|check)$")
  message(FATAL_ERROR "usage: cmake -DDIR=<dir> -DMODE=setup|check -P test_tmp.cmake")
endif()
if(MODE STREQUAL "setup")
  file(REMOVE_RECURSE "${DIR}")
  file(MAKE_DIRECTORY "${DIR}")
  return()
endif()
file(GLOB left RELATIVE "${DIR}" LIST_DIRECTORIES true "${DIR}/*" "${DIR}/.*")
list(LENGTH left count)
file(REMOVE_RECURSE "${DIR}")
file(MAKE_DIRECTORY "${DIR}")
if(count GREATER 0)
  list(JOIN left ", " names)
  message(FATAL_ERROR "the tests left ${count} entries in their temporary directory ${DIR}: ${names}")
endif()
message(STATUS "the tests left nothing in ${DIR}")
