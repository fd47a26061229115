# ctest -R Package: installs the build to a temporary prefix, moves the prefix, then
#  1. builds and runs tests/package/consumer against it with find_package(uavnav);
#  2. runs the moved `uavnav reproduce --quick` from another working directory, and checks
#     that it read the moved install's experiment files (not the source tree's).
# Arguments: -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR=
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "failed (${status}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/installed")
file(RENAME "${WORK_DIR}/installed" "${WORK_DIR}/moved")
set(prefix "${WORK_DIR}/moved")
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/package/consumer" -B "${WORK_DIR}/consumer"
    -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer")
run("${WORK_DIR}/consumer/consumer")
if(NOT last_output MATCHES "uavnav [0-9]+\\.[0-9]+\\.[0-9]+: greedy cumulative_reward = ")
  message(FATAL_ERROR "unexpected consumer output: ${last_output}")
endif()
# Mark the moved install's Table III so that the report shows which files were read.
set(table3 "${prefix}/share/uavnav/configs/experiments/table3.toml")
file(READ "${table3}" text)
string(REPLACE "title = \"" "title = \"(installed copy) " text "${text}")
file(WRITE "${table3}" "${text}")
file(MAKE_DIRECTORY "${WORK_DIR}/elsewhere")
execute_process(COMMAND "${prefix}/bin/uavnav" reproduce --quick --experiments table3 --no-plot
                        --out "${WORK_DIR}/elsewhere/out"
                WORKING_DIRECTORY "${WORK_DIR}/elsewhere" RESULT_VARIABLE status
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "moved uavnav reproduce failed (${status}):\n${out}\n${err}")
endif()
file(READ "${WORK_DIR}/elsewhere/out/report.md" report)
if(NOT report MATCHES "\\(installed copy\\)")
  message(FATAL_ERROR "the moved program did not read its installed experiment files")
endif()
message(STATUS "package test passed: ${last_output}")
