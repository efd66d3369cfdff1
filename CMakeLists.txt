cmake_minimum_required(VERSION 3.22)
project(cg_shading VERSION 0.1.0 LANGUAGES C CXX)

# ---------------------------------------------------------------------------
# Which implementation of the student contract the programs run.
# assignments/ (the stubs) by default, solutions/ for staff, or any folder with
# the same layout (a student's submission). Only the files listed in
# assignments/student-files.txt are taken from it; everything else comes from
# this tree.
set(CG_SUBMISSION_DIR "${CMAKE_SOURCE_DIR}/assignments" CACHE PATH
    "Implementation of the student contract: assignments/, solutions/ or a submission folder")
set(CG_GL_BACKEND "auto" CACHE STRING "Headless GL: auto, osmesa, egl or none")
set_property(CACHE CG_GL_BACKEND PROPERTY STRINGS auto osmesa egl none)
option(CG_BUILD_VIEWER "Build cg-view (needs GLFW and Dear ImGui)" ON)
option(CG_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(BUILD_TESTING "Build the Catch2 tests" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# Programs land in <build>/bin (a machine interface CI scripts rely on).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")

# ---------------------------------------------------------------------------
# Dependencies: Debian's packages only (scripts/setup.sh installs them).
find_package(glm REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
find_program(CG_GLAD_EXECUTABLE glad REQUIRED
  DOC "glad 2 (Debian: python3-glad), generates the GL loader at build time")

# Sanitizers for every target (the asan preset: address,undefined). UBSan stops at the
# first error, so a test that triggers one fails.
set(CG_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
if(CG_SANITIZE)
  add_compile_options(-fsanitize=${CG_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${CG_SANITIZE})
endif()

include(CgWarnings)
include(CgGlad)
include(CgCourse)

if(BUILD_TESTING)
  enable_testing()
endif()

add_subdirectory(framework)
add_subdirectory(grader)

# The implementations of the contract, each a loadable module (cg-render,
# cg-grade-worker and cg-view pick one at run time, so a staff build can hold
# the submission and the solution side by side).
# A folder of the tree (assignments/, solutions/) is the course's own code; any other,
# or one inside a build folder, is a submission, built in the compiler's cage.
get_filename_component(_submission "${CG_SUBMISSION_DIR}" ABSOLUTE)
file(RELATIVE_PATH _inside "${CMAKE_SOURCE_DIR}" "${_submission}")
file(RELATIVE_PATH _in_build "${CMAKE_BINARY_DIR}" "${_submission}")
if(_inside MATCHES "^\\.\\." OR IS_ABSOLUTE "${_inside}" OR NOT (_in_build MATCHES "^\\.\\." OR IS_ABSOLUTE "${_in_build}"))
  cg_add_caged_course_module(cg_course "${_submission}")
else()
  cg_add_course_module(cg_course "${_submission}")
endif()
if(EXISTS "${CMAKE_SOURCE_DIR}/solutions")
  cg_add_course_module(cg_course_solution "${CMAKE_SOURCE_DIR}/solutions")
  set(CG_HAVE_SOLUTIONS TRUE)
else()
  set(CG_HAVE_SOLUTIONS FALSE)
endif()
cg_add_course_module(cg_course_stubs "${CMAKE_SOURCE_DIR}/assignments")

if(CG_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(BUILD_TESTING)
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()

# Last, so that it lists the modules tests/ adds too (seeded bugs, hostile submissions).
cg_write_runtime_config()

message(STATUS "cg: submission  ${CG_SUBMISSION_DIR}")
message(STATUS "cg: headless GL ${CG_GL_BACKEND_RESOLVED}")
