# The course staff's workflow (tests/test_staff.cpp): bless, the student release, the
# Gradescope bundle, the GitHub Classroom workflow, grading a class. Three of its test
# cases build the project again from scratch, hence the long timeout. Staff only: it
# needs solutions/.
if(CG_HAVE_SOLUTIONS)
  cg_add_catch_test(test_staff TIMEOUT 2400)
  add_dependencies(test_staff cg-grade cg_course_solution cg_course_stubs)
endif()
