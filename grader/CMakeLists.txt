# The grader: cg-grade (scores, writes the results) and cg-grade-worker (runs one
# test of a course module in a child process). cg-grade never loads student code.
add_library(cg_grader STATIC
  src/albedo.cpp
  src/child.cpp
  src/grading.cpp
  src/image_explain.cpp
  src/image_test.cpp
  src/lobe.cpp
  src/numeric.cpp
  src/numeric_test.cpp
  src/probes.cpp
  src/probes_a1.cpp
  src/probes_a2.cpp
  src/probes_a3.cpp
  src/probes_a3_glsl.cpp
  src/property_test.cpp
  src/protocol.cpp
  src/report.cpp
  src/rubric.cpp
  src/sandbox.cpp
  src/stage.cpp
  src/text.cpp
  src/worker_client.cpp
)
target_include_directories(cg_grader PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(cg_grader PUBLIC cg Threads::Threads)
cg_warnings(cg_grader)

add_executable(cg-grade src/grade_main.cpp)
target_link_libraries(cg-grade PRIVATE cg_grader CLI11::CLI11)
cg_warnings(cg-grade)

add_executable(cg-grade-worker src/worker_main.cpp src/worker_glsl.cpp src/glsl_stage.cpp)
target_link_libraries(cg-grade-worker PRIVATE cg_grader)
cg_warnings(cg-grade-worker)
# cg-grade runs the worker; building one builds the other.
add_dependencies(cg-grade cg-grade-worker)

# Builds a submission's module in a cage (scripts/grade-class.sh, Gradescope's
# run_autograder, a staff build with -DCG_SUBMISSION_DIR outside the tree).
add_executable(cg-build-submission src/build_main.cpp)
target_link_libraries(cg-build-submission PRIVATE cg_grader CLI11::CLI11)
cg_warnings(cg-build-submission)
add_dependencies(cg-build-submission ${CG_CAGE_GLUE})

# The HTML report (grader/src/html_report.cpp), in its own file.
include("${CMAKE_CURRENT_SOURCE_DIR}/html_report.cmake" OPTIONAL)
