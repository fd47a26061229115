# uavnav_find_python(MODULE OUT TRIED): the first of UAVNAV_PYTHON, python3 on PATH and
# /usr/bin/python3 that imports MODULE, in OUT ("" when none), and the candidates tried in
# TRIED. python3 on PATH may be another installation than Debian's /usr/bin/python3, where
# python3-numpy and python3-pytest live.
function(uavnav_find_python module out tried)
  set(candidates ${UAVNAV_PYTHON})
  find_program(uavnav_path_python3 NAMES python3 NO_CACHE)
  list(APPEND candidates ${uavnav_path_python3} /usr/bin/python3)
  set(found "")
  foreach(candidate IN LISTS candidates)
    if(candidate AND EXISTS "${candidate}" AND NOT found)
      execute_process(COMMAND "${candidate}" -c "import ${module}"
                      RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
      if(status EQUAL 0)
        set(found "${candidate}")
      endif()
    endif()
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
  set(${tried} "${candidates}" PARENT_SCOPE)
endfunction()
