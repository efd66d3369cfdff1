# Hostile submissions (tests/hostile/hostile.json): the solution with one hostile edit
# each, built as course modules; test_hostile grades each as its own test case.
if(CG_HAVE_SOLUTIONS)
  cg_add_edited_course_modules("${CMAKE_CURRENT_SOURCE_DIR}/hostile/hostile.json" hostile hostile CG_HOSTILE_TARGETS)
  cg_add_catch_test(test_hostile)
  add_dependencies(test_hostile cg-grade cg_course_solution ${CG_HOSTILE_TARGETS})
  # The test cases come from the JSON file: rebuild (and so rediscover) when it changes.
  set_source_files_properties(test_hostile.cpp PROPERTIES
    OBJECT_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/hostile/hostile.json")
endif()
