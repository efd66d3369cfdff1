# Reports (tests/test_reports.cpp): the HTML report (and its screenshot in headless
# Chromium), JUnit XML, Gradescope's results.json, and the determinism of 20 gradings.
# They grade a seeded bug of tests/mutants, so they need solutions/.
if(CG_HAVE_SOLUTIONS)
  cg_add_catch_test(test_reports)
  target_link_libraries(test_reports PRIVATE cg_grader)
  add_dependencies(test_reports cg-grade cg_course_solution cg_course_mutant_phong_exponent_on_nl)
endif()
