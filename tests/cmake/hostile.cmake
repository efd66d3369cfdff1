# Hostile submissions (tests/hostile/*.json, one file per kind of attack, each with a
# "hostile" list): the solution with one hostile edit each, built as course modules;
# test_hostile grades each as its own test case. Names are unique across the files.
if(CG_HAVE_SOLUTIONS)
  file(GLOB _hostile_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/hostile/*.json")
  set(CG_HOSTILE_TARGETS "")
  foreach(_hostile_file IN LISTS _hostile_files)
    cg_add_edited_course_modules("${_hostile_file}" hostile hostile _targets)
    list(APPEND CG_HOSTILE_TARGETS ${_targets})
  endforeach()
  cg_add_catch_test(test_hostile)
  add_dependencies(test_hostile cg-grade cg_course_solution ${CG_HOSTILE_TARGETS})
  # The test cases come from the JSON files: rebuild (and so rediscover) when one changes.
  set_source_files_properties(test_hostile.cpp PROPERTIES OBJECT_DEPENDS "${_hostile_files}")
endif()

# The walls between workers beside another grading (tests/test_isolation.cpp).
if(CG_HAVE_SOLUTIONS)
  cg_add_catch_test(test_isolation)
  add_dependencies(test_isolation cg-grade cg_course_solution cg_course_hostile_fork_hog cg_course_hostile_shm_leftover)
endif()

# The solutions graded beside 4 busy loops per core score full marks in 5 of 5 runs
# (bench/grade_under_load.sh). Slow (minutes) and it loads the machine: label load, left
# out of the default run; `ctest --preset load` runs it.
if(CG_HAVE_SOLUTIONS)
  add_test(NAME "load: full marks under 4x load"
    COMMAND "${CMAKE_SOURCE_DIR}/bench/grade_under_load.sh" "${CMAKE_BINARY_DIR}" --runs 5 --load 4)
  set_tests_properties("load: full marks under 4x load" PROPERTIES LABELS load TIMEOUT 3600 RUN_SERIAL TRUE)
endif()
