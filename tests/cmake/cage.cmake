# The compiler's cage (tests/test_cage.cpp): attacks on the compile step, from
# tests/hostile/compile/attacks.json, each its own test case. They build submissions made
# from solutions/, so they need it.
if(CG_HAVE_SOLUTIONS)
  cg_add_catch_test(test_cage)
  add_dependencies(test_cage cg-build-submission cg-grade)
  # The precompiled headers' own checks (grader/src/submission/pch.h) are called directly.
  target_link_libraries(test_cage PRIVATE cg_grader)
  set_source_files_properties(test_cage.cpp PROPERTIES
    OBJECT_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/hostile/compile/attacks.json")
endif()
