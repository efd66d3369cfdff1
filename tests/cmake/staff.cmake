# The course staff's workflow (tests/test_staff.cpp): bless, the student release, the
# Gradescope bundle, the GitHub Classroom workflow, grading a class. The release and
# Gradescope cases build the project again from scratch, hence the long timeout; they and
# the class case (it grades with this build's programs, a cage build per submission) are
# tagged [slow]: label slow, `ctest --preset slow`, nightly and before a release, not in
# the quick suite. Staff only: it needs solutions/.
if(CG_HAVE_SOLUTIONS)
  cg_add_catch_test(test_staff TIMEOUT 2400 SLOW)
  # cg-build-submission: the class test grades with this build's programs.
  add_dependencies(test_staff cg-grade cg-build-submission cg_course_solution cg_course_stubs)
endif()
