# The Python bindings (docs/python.md): the extension module uavnav._uavnav and the pure
# Python package around it, assembled in BUILD/python/uavnav (PYTHONPATH=BUILD/python).
#
# The interpreter must have numpy. `python3` on PATH may be another installation than
# Debian's /usr/bin/python3 (where python3-numpy and python3-pytest live), so the first of
# UAVNAV_PYTHON, python3 on PATH and /usr/bin/python3 that imports numpy is used, and named.
set(UAVNAV_PYTHON "" CACHE FILEPATH "Python interpreter for the bindings (must have numpy)")
include(${PROJECT_SOURCE_DIR}/cmake/UavnavFindPython.cmake)
uavnav_find_python(numpy chosen candidates)
if(NOT chosen)
  message(WARNING "uavnav: no Python interpreter with numpy (tried: ${candidates}); the "
                  "Python module is not built. scripts/bootstrap.sh installs python3-numpy.")
  return()
endif()
set(PYTHON_EXECUTABLE "${chosen}" CACHE FILEPATH "" FORCE)
set(Python_EXECUTABLE "${chosen}")
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "uavnav: pybind11 not found; the Python module is not built. "
                  "scripts/bootstrap.sh installs pybind11-dev.")
  return()
endif()
message(STATUS "uavnav: Python bindings for ${chosen} (it has numpy)")

# NO_EXTRAS: no LTO (the core is linked from its static libraries, so LTO would only re-split
# this one file, at a minute per build on a 2-core machine) and no stripping.
pybind11_add_module(uavnav_python MODULE NO_EXTRAS src/uavnav_python.cpp)
set_target_properties(uavnav_python PROPERTIES OUTPUT_NAME _uavnav
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/uavnav)
target_link_libraries(uavnav_python PRIVATE uavnav_lib)
file(GLOB UAVNAV_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/uavnav/*.py)
foreach(source IN LISTS UAVNAV_PY_SOURCES)
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${PROJECT_BINARY_DIR}/python/uavnav/${name} COPYONLY)
endforeach()

if(BUILD_TESTING AND NOT UAVNAV_SANITIZE)
  # Under the sanitizers the module would need the ASan runtime preloaded into Python.
  # Registered whenever the module is built: without pytest (python3-pytest) it fails.
  add_test(NAME Python.pytest
           COMMAND "${chosen}" -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # Gymnasium and PettingZoo for the conformance tests: the unmodified copies beside the
  # project (../shared/vendor/python) where they exist; without them those tests skip.
  set(UAVNAV_VENDOR_PYTHON "${PROJECT_SOURCE_DIR}/../shared/vendor/python" CACHE PATH
      "Folder with gymnasium/ and pettingzoo/ for the Python conformance tests")
  set(python_path "${PROJECT_BINARY_DIR}/python")
  if(EXISTS "${UAVNAV_VENDOR_PYTHON}/gymnasium")
    string(APPEND python_path ":${UAVNAV_VENDOR_PYTHON}")
    message(STATUS "uavnav: Python conformance tests use ${UAVNAV_VENDOR_PYTHON}")
  else()
    message(STATUS "uavnav: no ${UAVNAV_VENDOR_PYTHON}: the Gymnasium/PettingZoo tests skip")
  endif()
  set_tests_properties(Python.pytest PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${python_path};UAVNAV_CLI=$<TARGET_FILE:uavnav>")
  # The documented offline package install, once (a second build of the core: label slow).
  add_test(NAME Python.install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.sh "${chosen}"
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_test)
  # COST: started first, beside the rest, in a fresh build whose ctest has no timings yet.
  set_tests_properties(Python.install PROPERTIES LABELS slow TIMEOUT 900 COST 900)
endif()
