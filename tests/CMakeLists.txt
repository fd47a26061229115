find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Unit and integration tests (default suite): every tests/<module>/*_test.cpp.
file(GLOB_RECURSE UAVNAV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER UAVNAV_TEST_SOURCES EXCLUDE REGEX "/long/")
add_executable(uavnav_tests ${UAVNAV_TEST_SOURCES})
target_link_libraries(uavnav_tests PRIVATE uavnav_lib GTest::gtest_main uavnav_glue_flags)
target_include_directories(uavnav_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/src)  # private kernel headers (env/simd)
target_compile_definitions(uavnav_tests PRIVATE
  UAVNAV_CLI_PATH="$<TARGET_FILE:uavnav>"
  UAVNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  UAVNAV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(uavnav_tests uavnav)
# Headers nearly every test parses; precompiled once instead of in each of the test files.
target_precompile_headers(uavnav_tests PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <filesystem>
                          <string> <vector>)
gtest_discover_tests(uavnav_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Long reproductions: label "long", not in the default suite (ctest -L long runs them).
file(GLOB UAVNAV_LONG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/long/*_test.cpp)
if(UAVNAV_LONG_TEST_SOURCES)
  add_executable(uavnav_long_tests ${UAVNAV_LONG_TEST_SOURCES})
  target_link_libraries(uavnav_long_tests PRIVATE uavnav_lib GTest::gtest_main uavnav_glue_flags)
  target_compile_definitions(uavnav_long_tests PRIVATE UAVNAV_CLI_PATH="$<TARGET_FILE:uavnav>")
  gtest_discover_tests(uavnav_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long TIMEOUT 3600)
endif()

# The CMake package and the relocatable program (tests/package/). Not under sanitizers: the
# consumer would need the sanitizer runtime that the installed libraries were built with.
if(NOT UAVNAV_SANITIZE)
  add_test(NAME Package.InstallMoveFindPackageAndReproduce
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/package_test.cmake)
  # COST: the longest test (a whole consumer build) starts first, not last, in a fresh build
  # whose ctest has no timings yet.
  set_tests_properties(Package.InstallMoveFindPackageAndReproduce PROPERTIES TIMEOUT 600 COST 1000)
endif()

# The seed protocol (docs/protocol.md): scripts/check_protocol.py on the source tree, and the
# pytest that shows it failing on planted cases (scripts/tests/). Standard library and pytest
# only: the first of UAVNAV_PYTHON, python3 on PATH and /usr/bin/python3 that imports pytest
# runs them. Registered whenever tests are: without pytest (python3-pytest, which
# scripts/bootstrap.sh installs) the pytest fails.
include(${PROJECT_SOURCE_DIR}/cmake/UavnavFindPython.cmake)
uavnav_find_python(pytest protocol_python protocol_candidates)
if(NOT protocol_python)
  message(WARNING "uavnav: no Python with pytest (tried: ${protocol_candidates}); "
                  "Scripts.pytest will fail. scripts/bootstrap.sh installs python3-pytest.")
  set(protocol_python python3)
endif()
add_test(NAME Scripts.check_protocol
         COMMAND "${protocol_python}" ${PROJECT_SOURCE_DIR}/scripts/check_protocol.py
                 --root ${PROJECT_SOURCE_DIR})
add_test(NAME Scripts.pytest
         COMMAND "${protocol_python}" -m pytest -q -p no:cacheprovider
                 ${PROJECT_SOURCE_DIR}/scripts/tests)
set_tests_properties(Scripts.check_protocol Scripts.pytest PROPERTIES TIMEOUT 120)
