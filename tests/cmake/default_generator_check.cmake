# The plain build, `cmake -S . -B build && cmake --build build` (README, course staff), with CMake's
# default generator (Unix Makefiles on Linux), testing on. Run by CTest in script mode
# (tests/cmake/default_generator.cmake):
#
#   cmake -DSOURCE=<tree> -DBUILD=<folder> -DMODE=quick|full [-DTARGETS=a,b]
#         [-DRULES=makefile:output,...] [-DJOBS=n] -P default_generator_check.cmake
#
# It configures a fresh BUILD folder with no -G and no CMAKE_GENERATOR in the
# environment, then
#   quick: builds TARGETS and the single outputs of RULES (a custom command's output,
#          made through the Makefile of its target, where that target is configured):
#          the steps that write into folders of their own, which Ninja makes for its
#          commands and Make does not;
#   full:  builds everything, and grades the solutions' assignment 1 with what it built.

foreach(_var SOURCE BUILD MODE)
  if(NOT DEFINED ${_var})
    message(FATAL_ERROR "default_generator_check: -D${_var}=... is required")
  endif()
endforeach()
if(NOT DEFINED JOBS)
  set(JOBS 2)
endif()
string(REPLACE "," ";" TARGETS "${TARGETS}")
string(REPLACE "," ";" RULES "${RULES}")

function(_run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
  if(NOT _rc EQUAL 0)
    # The end of the log is where make says what failed.
    string(LENGTH "${_out}" _length)
    if(_length GREATER 6000)
      math(EXPR _from "${_length} - 6000")
      string(SUBSTRING "${_out}" ${_from} -1 _out)
    endif()
    message(FATAL_ERROR "default generator: ${what} failed (exit ${_rc}):\n${_out}")
  endif()
  message(STATUS "default generator: ${what}: ok")
endfunction()

# A folder that never held a build: a leftover one would hide a folder no rule makes.
file(REMOVE_RECURSE "${BUILD}")
_run("cmake -S ${SOURCE} -B ${BUILD}"
  "${CMAKE_COMMAND}" -E env --unset=CMAKE_GENERATOR
  "${CMAKE_COMMAND}" -S "${SOURCE}" -B "${BUILD}" -DBUILD_TESTING=ON)
file(STRINGS "${BUILD}/CMakeCache.txt" _generator REGEX "^CMAKE_GENERATOR:INTERNAL=")
if(NOT _generator STREQUAL "CMAKE_GENERATOR:INTERNAL=Unix Makefiles")
  message(FATAL_ERROR "default generator: expected Unix Makefiles, the cache says ${_generator}")
endif()

if(MODE STREQUAL "quick")
  foreach(_target IN LISTS TARGETS)
    _run("cmake --build ${BUILD} --target ${_target}"
      "${CMAKE_COMMAND}" --build "${BUILD}" --target "${_target}" -j ${JOBS})
  endforeach()
  foreach(_rule IN LISTS RULES)
    string(REPLACE ":" ";" _parts "${_rule}")
    list(GET _parts 0 _makefile)
    list(GET _parts 1 _output)
    if(NOT EXISTS "${BUILD}/${_makefile}")
      # The fuzzers' target exists only where a clang++ can link them (bad_inputs.cmake).
      message(STATUS "default generator: ${_makefile} is not in this build (its target is off here): "
                     "${_output} not checked")
      continue()
    endif()
    # Make runs a target's rules from the top of the build, as CMake's own Makefile does.
    _run("make -f ${_makefile} ${_output}"
      "${CMAKE_COMMAND}" -E chdir "${BUILD}" make -f "${_makefile}" "${_output}")
    if(NOT EXISTS "${BUILD}/${_output}")
      message(FATAL_ERROR "default generator: make said yes but ${BUILD}/${_output} is not there")
    endif()
  endforeach()
elseif(MODE STREQUAL "full")
  _run("cmake --build ${BUILD}" "${CMAKE_COMMAND}" --build "${BUILD}" -j ${JOBS})
  _run("cg-grade --impl solution --only A1 --fail-if-lost"
    "${BUILD}/bin/cg-grade" --no-colour --impl solution --only A1 --fail-if-lost
    --report-dir "${BUILD}/report")
else()
  message(FATAL_ERROR "default_generator_check: MODE is quick or full, not ${MODE}")
endif()
