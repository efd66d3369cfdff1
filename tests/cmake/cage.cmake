# The compiler's cage (tests/test_cage.cpp): attacks on the compile step, from
# tests/hostile/compile/attacks.json, each its own test case. They build submissions made
# from solutions/, so they need it.
if(CG_HAVE_SOLUTIONS)
  cg_add_catch_test(test_cage)
  add_dependencies(test_cage cg-build-submission cg-grade)
  set_source_files_properties(test_cage.cpp PROPERTIES
    OBJECT_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/hostile/compile/attacks.json")
endif()
