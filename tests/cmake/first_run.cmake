# A first run a student can read (tests/test_first_run.cpp): cg-grade on the stubs
# folds the tests of unwritten code into one line per task; --verbose and a seeded bug
# still show everything.
if(CG_HAVE_SOLUTIONS)
  cg_add_catch_test(test_first_run)
  add_dependencies(test_first_run cg-grade cg_course_stubs cg_course_solution cg_course_mutant_phong_exponent_on_nl)
endif()
