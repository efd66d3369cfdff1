# The grader: cg-grade (scores, writes the results) and cg-grade-worker (runs one
# test of a course module in a child process). cg-grade never loads student code.
# Its folders follow a grading from start to end (docs/ARCHITECTURE.md, "The grader"):
# the rubric names the tests; grading/ runs them; each test kind (kinds/) asks a worker
# for raw results (worker/: the client in cg-grade, the protocol, the sandbox, the child
# process) and scores them against the probes' references (probes/); reports/ writes
# what came out. submission/ stages and builds a submission in the same cage.
add_library(cg_grader STATIC
  src/rubric/rubric.cpp
  src/grading/grading.cpp
  src/kinds/numeric.cpp
  src/kinds/numeric_test.cpp
  src/kinds/image_test.cpp
  src/kinds/image_explain.cpp
  src/kinds/property_test.cpp
  src/kinds/property_a4.cpp
  src/kinds/fit_test.cpp
  src/probes/probes.cpp
  src/probes/probes_a1.cpp
  src/probes/probes_a2.cpp
  src/probes/probes_a2_lobes.cpp
  src/probes/probes_a2_microfacet.cpp
  src/probes/probes_a2_fresnel.cpp
  src/probes/probes_a3.cpp
  src/probes/probes_a3_glsl.cpp
  src/probes/probes_a4.cpp
  src/probes/probes_a4_sh.cpp
  src/probes/probes_a4_fit.cpp
  src/probes/probes_a4_glsl.cpp
  src/probes/albedo.cpp
  src/probes/lobe.cpp
  src/worker/client.cpp
  src/worker/protocol.cpp
  src/worker/sandbox.cpp
  src/worker/child.cpp
  src/worker/pool.cpp
  src/reports/results.cpp
  src/reports/terminal.cpp
  src/reports/gradescope.cpp
  src/reports/junit.cpp
  src/common/text.cpp
  src/submission/stage.cpp
  src/submission/pch.cpp
)
target_include_directories(cg_grader PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(cg_grader PUBLIC cg Threads::Threads)
cg_warnings(cg_grader)

add_executable(cg-grade src/grade_main.cpp)
target_link_libraries(cg-grade PRIVATE cg_grader CLI11::CLI11)
cg_warnings(cg-grade)

add_executable(cg-grade-worker src/worker/main.cpp src/worker/glsl.cpp src/worker/glsl_stage.cpp)
target_link_libraries(cg-grade-worker PRIVATE cg_grader)
cg_warnings(cg-grade-worker)
# cg-grade runs the worker; building one builds the other.
add_dependencies(cg-grade cg-grade-worker)

# Builds a submission's module in a cage (scripts/grade-class.sh, Gradescope's
# run_autograder, a staff build with -DCG_SUBMISSION_DIR outside the tree).
add_executable(cg-build-submission src/submission/build_main.cpp)
target_link_libraries(cg-build-submission PRIVATE cg_grader CLI11::CLI11)
cg_warnings(cg-build-submission)
add_dependencies(cg-build-submission ${CG_CAGE_GLUE})

# The headers the stubs' and solutions' student files begin with, precompiled once per
# build for the cage's compiles (src/submission/pch.h): building cg-build-submission
# makes them. Remade when the compiler's flags (cg-config.json), a stub, a solution or a
# contract header changes; cg-build-submission also checks them against the system's
# headers before each use, and compiles without them where they are out of date.
add_executable(cg-cage-pch src/submission/pch_main.cpp)
target_link_libraries(cg-cage-pch PRIVATE cg_grader CLI11::CLI11)
cg_warnings(cg-cage-pch)
set(_cg_pch_inputs "${CMAKE_BINARY_DIR}/cg-config.json")
file(GLOB _cg_contract_headers CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/assignments/include/cg/*.h")
list(APPEND _cg_pch_inputs ${_cg_contract_headers})
foreach(_file IN LISTS CG_STUDENT_CPP)
  foreach(_tree assignments solutions)
    if(EXISTS "${CMAKE_SOURCE_DIR}/${_tree}/${_file}")
      list(APPEND _cg_pch_inputs "${CMAKE_SOURCE_DIR}/${_tree}/${_file}")
    endif()
  endforeach()
endforeach()
add_custom_command(OUTPUT "${CMAKE_BINARY_DIR}/cage-pch/manifest.json"
  COMMAND cg-cage-pch --out "${CMAKE_BINARY_DIR}/cage-pch"
  DEPENDS cg-cage-pch ${_cg_pch_inputs}
  COMMENT "cg: precompiling the contract's headers for the compiler's cage"
  VERBATIM)
add_custom_target(cg_cage_pch DEPENDS "${CMAKE_BINARY_DIR}/cage-pch/manifest.json")
add_dependencies(cg-build-submission cg_cage_pch)

# The HTML report (grader/src/reports/html_report.cpp), in its own file.
include("${CMAKE_CURRENT_SOURCE_DIR}/html_report.cmake" OPTIONAL)
