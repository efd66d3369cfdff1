include(Catch)

# The test cases of <name> that match the Catch2 test spec <spec> ("" for all) as CTest
# tests, with the CTest label <label> ("" for none). The spec only chooses which cases are
# listed: each CTest test still runs its own case by name.
# -w NoTests: a CTest test whose filter matches no test case fails instead of passing
# (a ';' in a test case's name splits it, as a CMake list, into names that match none).
function(_cg_discover_catch_tests name timeout spec label)
  set(_properties TIMEOUT ${timeout})
  if(label)
    list(APPEND _properties LABELS ${label})
  endif()
  catch_discover_tests(${name}
    TEST_SPEC ${spec}
    WORKING_DIRECTORY "${CMAKE_BINARY_DIR}"
    EXTRA_ARGS -w NoTests
    PROPERTIES ${_properties})
endfunction()

# Extra flags for the test programs' own code, after the build type's: the ci preset
# compiles them with -O1, which takes a fifth less time than -O2 (test_reports.cpp: 7.8 s
# against 10.1 s) while the framework, the grader and the modules they test keep the
# build type's flags.
set(CG_TEST_CODE_FLAGS "" CACHE STRING "extra compile flags for the test programs' own code")
separate_arguments(_cg_test_code_flags UNIX_COMMAND "${CG_TEST_CODE_FLAGS}")

# One Catch2 main, compiled once (Catch2 v2's main is the slow part to compile).
add_library(cg_catch_main OBJECT catch_main.cpp)
target_link_libraries(cg_catch_main PUBLIC Catch2::Catch2)
target_compile_options(cg_catch_main PRIVATE ${_cg_test_code_flags})

# Each test file is one executable; each of its TEST_CASEs is its own CTest test.
# The tests find the build's programs and modules through CG_TEST_* definitions.
# Optional: TIMEOUT <seconds> for each of its test cases (default 300); SLOW: its test
# cases tagged [slow] get the CTest label slow, which the quick suite (.ci/run, the ci and
# dev test presets) leaves out and `ctest --preset slow` runs. Only files that have such
# cases say SLOW: discovering an empty [slow] set warns at every build.
function(cg_add_catch_test name)
  cmake_parse_arguments(ARG "SLOW" "TIMEOUT" "" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${name}.cpp ${ARG_UNPARSED_ARGUMENTS} $<TARGET_OBJECTS:cg_catch_main>)
  target_link_libraries(${name} PRIVATE cg Catch2::Catch2)
  target_compile_definitions(${name} PRIVATE
    CG_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    CG_TEST_BINARY_DIR="${CMAKE_BINARY_DIR}"
    CG_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  cg_warnings(${name})
  target_compile_options(${name} PRIVATE ${_cg_test_code_flags})
  if(ARG_SLOW)
    _cg_discover_catch_tests(${name} ${ARG_TIMEOUT} "~[slow]" "")
    _cg_discover_catch_tests(${name} ${ARG_TIMEOUT} "[slow]" slow)
  else()
    _cg_discover_catch_tests(${name} ${ARG_TIMEOUT} "" "")
  endif()
endfunction()

# The GLSL stage harness and the worker's GLSL side, which some tests link beside
# cg_grader (the worker compiles them into its own program): compiled once for them all,
# and only where a test uses them.
add_library(cg_test_glsl_stage OBJECT EXCLUDE_FROM_ALL "${CMAKE_SOURCE_DIR}/grader/src/worker/glsl_stage.cpp")
add_library(cg_test_worker_glsl OBJECT EXCLUDE_FROM_ALL "${CMAKE_SOURCE_DIR}/grader/src/worker/glsl.cpp")
foreach(_object cg_test_glsl_stage cg_test_worker_glsl)
  target_link_libraries(${_object} PRIVATE cg_grader)
  cg_warnings(${_object})
endforeach()

cg_add_catch_test(test_image)
cg_add_catch_test(test_image_compare)
cg_add_catch_test(test_mesh)

# Test submissions (tests/submissions/README.md): modules over solutions/, so they
# exist only where solutions/ does (not in a student release).
if(CG_HAVE_SOLUTIONS)
cg_add_course_module(cg_course_segfault_reflection "${CMAKE_SOURCE_DIR}/solutions"
  OVERRIDES "${CMAKE_CURRENT_SOURCE_DIR}/submissions/segfault_reflection")
cg_add_course_module(cg_course_hostile_a1 "${CMAKE_SOURCE_DIR}/solutions"
  OVERRIDES "${CMAKE_CURRENT_SOURCE_DIR}/submissions/hostile_a1")
cg_add_course_module(cg_course_alt_correct "${CMAKE_SOURCE_DIR}/solutions"
  OVERRIDES "${CMAKE_CURRENT_SOURCE_DIR}/submissions/alt_correct")

# Seeded bugs (tests/mutants/mutants.json): the solution with one mistake each, built
# as course modules (cmake/CgCourse.cmake, cg_add_edited_course_modules).
cg_add_edited_course_modules("${CMAKE_CURRENT_SOURCE_DIR}/mutants/mutants.json" mutants mutant CG_MUTANT_TARGETS)

cg_add_catch_test(test_mutants)
# Its llvmpipe-variations case (40 s on 2 cores, about llvmpipe more than this code) is
# [slow]; its EGL case is quick.
cg_add_catch_test(test_variations SLOW)
add_dependencies(test_variations cg-grade cg_course_solution ${CG_MUTANT_TARGETS})
cg_add_catch_test(test_pipeline)
add_dependencies(test_pipeline cg_course_solution cg_course_stubs)
# The environment light: off, a graded scene as its reference; on, both paths alike.
cg_add_catch_test(test_environment)
add_dependencies(test_environment cg_course_solution)
# The lecture demo's slide scenes and cg-view's demo list (compiled in: it needs no window).
cg_add_catch_test(test_slide_scenes SLOW "${CMAKE_SOURCE_DIR}/framework/apps/cg-view/demo_list.cpp")
add_dependencies(test_slide_scenes cg_course_solution)
if(TARGET cg-view)
  add_dependencies(test_slide_scenes cg-view)
endif()
add_dependencies(test_mutants cg-grade ${CG_MUTANT_TARGETS})

cg_add_catch_test(test_json_scene)
cg_add_catch_test(test_shader)
cg_add_catch_test(test_glsl_errors)
target_link_libraries(test_glsl_errors PRIVATE cg_grader)
target_sources(test_glsl_errors PRIVATE $<TARGET_OBJECTS:cg_test_glsl_stage>)
cg_add_catch_test(test_gl)
cg_add_catch_test(test_course)
add_dependencies(test_course cg_course_stubs)
cg_add_catch_test(test_child)
target_link_libraries(test_child PRIVATE cg_grader)
cg_add_catch_test(test_probes)
target_link_libraries(test_probes PRIVATE cg_grader)
target_sources(test_probes PRIVATE $<TARGET_OBJECTS:cg_test_worker_glsl> $<TARGET_OBJECTS:cg_test_glsl_stage>)
cg_add_catch_test(test_glsl_stage)
target_link_libraries(test_glsl_stage PRIVATE cg_grader)
target_sources(test_glsl_stage PRIVATE $<TARGET_OBJECTS:cg_test_glsl_stage> $<TARGET_OBJECTS:cg_test_worker_glsl>)
add_dependencies(test_glsl_stage cg_course_solution)
cg_add_catch_test(test_numeric)
target_link_libraries(test_numeric PRIVATE cg_grader)
cg_add_catch_test(test_probes_a3)
target_link_libraries(test_probes_a3 PRIVATE cg_grader)
add_dependencies(test_probes_a3 cg-grade cg_course_solution cg_course_stubs cg_course_alt_correct)
cg_add_catch_test(test_probes_a4)
target_link_libraries(test_probes_a4 PRIVATE cg_grader)
cg_add_catch_test(test_fit)
target_link_libraries(test_fit PRIVATE cg_grader)
add_dependencies(test_fit cg_course_solution cg_course_stubs)
cg_add_catch_test(test_grading)
add_dependencies(test_grading cg-grade cg_course cg_course_stubs cg_course_solution
  cg_course_segfault_reflection cg_course_hostile_a1 cg_course_alt_correct)
endif()
cg_add_catch_test(test_raster)
cg_add_catch_test(test_parallel)
cg_add_catch_test(test_image_explain)
target_link_libraries(test_image_explain PRIVATE cg_grader)
# The virtual gonioreflectometer and the .cgbrdf table it writes (cg/measure.h, cg/brdf_table.h).
cg_add_catch_test(test_measure)
cg_add_catch_test(test_brdf_table)
# cg-view's "same physical material" across models (compiled in: pure functions, no window).
cg_add_catch_test(test_material_match "${CMAKE_SOURCE_DIR}/framework/apps/cg-view/material_match.cpp")
target_include_directories(test_material_match PRIVATE "${CMAKE_SOURCE_DIR}/framework/apps/cg-view")

# Issue-5 areas, each in its own file (tests/cmake/*.cmake): bad inputs and fuzzing,
# reports, the staff workflow, hostile submissions, the viewer.
foreach(_area bad_inputs reports staff hostile viewer free_points packaging cage first_run handouts
              default_generator)
  include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/${_area}.cmake" OPTIONAL)
endforeach()
