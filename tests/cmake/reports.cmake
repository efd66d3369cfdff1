# Reports (tests/test_reports.cpp): the HTML report (and its screenshot in headless
# Chromium), JUnit XML, Gradescope's results.json, and the determinism of 20 gradings
# (40 s on 2 cores: tagged [slow], so in `ctest --preset slow`, not the quick suite).
# They grade a seeded bug of tests/mutants, so they need solutions/.
if(CG_HAVE_SOLUTIONS)
  cg_add_catch_test(test_reports SLOW)
  target_link_libraries(test_reports PRIVATE cg_grader)
  add_dependencies(test_reports cg-grade cg_course_solution cg_course_mutant_phong_exponent_on_nl)
endif()

# Every report channel bounded and clean, and hidden tests hidden
# (tests/test_report_channels.cpp): the text cleaner's unit tests and gradings that
# check the student's and the staff's report folders.
if(CG_HAVE_SOLUTIONS)
  cg_add_catch_test(test_report_channels)
  target_link_libraries(test_report_channels PRIVATE cg_grader)
  add_dependencies(test_report_channels cg-grade cg_course_solution cg_course_mutant_phong_exponent_on_nl)
endif()
