# The plain `cmake -S . -B build && cmake --build build` (README, course staff), with the default
# generator (Unix Makefiles), testing on (tests/cmake/default_generator_check.cmake).
# Ninja makes the folder of every output before its command runs, and Make does not, so a
# custom command that writes into a folder nobody made passes under the presets (Ninja)
# and fails there.
#
# Quick, in every run: a fresh configure, then the steps that write into folders of their
# own: the glad loader, the generated GLSL dispatch, and one fuzzer object where the
# fuzzers are on. A custom command added elsewhere belongs in the TARGETS or RULES of
# this test.
# Slow (label slow, `ctest --preset slow`): the whole tree built that way.
set(_cg_dg_script "${CMAKE_CURRENT_LIST_DIR}/default_generator_check.cmake")
set(_cg_dg_targets cg_glad)
# The GLSL model dispatch, generated at build time from the list of reflection models
# (framework/CMakeLists.txt), where the tree has it.
if(TARGET cg_brdf_dispatch_glsl)
  list(APPEND _cg_dg_targets cg_brdf_dispatch_glsl)
endif()
# One fuzzer object is enough: they share one folder, made at configure time
# (bad_inputs.cmake). The fresh build has the fuzzers on (the default) whatever this
# build has; without a clang++ that links them the check says so and skips it.
set(_cg_dg_rules "tests/CMakeFiles/cg_fuzzers.dir/build.make:fuzz/obj/error.o")
# Commas between items: a ';' would split the argument on its way through CTest.
string(REPLACE ";" "," _cg_dg_targets_arg "${_cg_dg_targets}")
string(REPLACE ";" "," _cg_dg_rules_arg "${_cg_dg_rules}")

add_test(NAME "default generator: a fresh Unix Makefiles configure builds the steps that write into folders"
  COMMAND "${CMAKE_COMMAND}" -DSOURCE=${CMAKE_SOURCE_DIR}
          -DBUILD=${CMAKE_BINARY_DIR}/test-tmp/default-generator-quick -DMODE=quick
          "-DTARGETS=${_cg_dg_targets_arg}" "-DRULES=${_cg_dg_rules_arg}"
          -P "${_cg_dg_script}")
set_tests_properties("default generator: a fresh Unix Makefiles configure builds the steps that write into folders"
  PROPERTIES TIMEOUT 600)

add_test(NAME "default generator: cmake -S . -B build && cmake --build build builds everything, and it grades"
  COMMAND "${CMAKE_COMMAND}" -DSOURCE=${CMAKE_SOURCE_DIR}
          -DBUILD=${CMAKE_BINARY_DIR}/test-tmp/default-generator-full -DMODE=full
          -P "${_cg_dg_script}")
set_tests_properties("default generator: cmake -S . -B build && cmake --build build builds everything, and it grades"
  PROPERTIES TIMEOUT 3600 LABELS slow)
