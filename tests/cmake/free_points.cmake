# No points without work (tests/test_free_points.cpp): the stubs of assignments/ with
# every CG_TODO line deleted, the laziest "submission" there is, built as a course
# module. Every function still returns its placeholder, so cg-grade must give it 0
# points, saying on each test why.
#
# The folder is made at configure time from the stubs themselves, so that it follows
# them as they change: every file of assignments/student-files.txt (C++ and GLSL),
# less the lines that hold nothing but a CG_TODO(...) statement.
set(_no_todo_dir "${CMAKE_BINARY_DIR}/stubs_no_todo")
file(STRINGS "${CMAKE_SOURCE_DIR}/assignments/student-files.txt" _no_todo_lines)
foreach(_line IN LISTS _no_todo_lines)
  string(STRIP "${_line}" _file)
  if(_file STREQUAL "" OR _file MATCHES "^#")
    continue()
  endif()
  set(_source "${CMAKE_SOURCE_DIR}/assignments/${_file}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_source}")
  file(READ "${_source}" _text)
  # C++: CG_TODO("A2T1");  GLSL: CG_TODO(A2G1);  (comments that name CG_TODO stay)
  string(REGEX REPLACE "\n[ \t]*CG_TODO\\([^)\n]*\\);[ \t]*" "" _edited "${_text}")
  if(_edited MATCHES "\n[ \t]*CG_TODO\\(")
    message(FATAL_ERROR "tests/cmake/free_points.cmake: assignments/${_file} has a CG_TODO line this "
                        "pattern does not remove; update the pattern to the stubs' current form")
  endif()
  # Written only when different, so that a reconfigure rebuilds nothing.
  file(WRITE "${_no_todo_dir}/${_file}.new" "${_edited}")
  file(COPY_FILE "${_no_todo_dir}/${_file}.new" "${_no_todo_dir}/${_file}" ONLY_IF_DIFFERENT)
  file(REMOVE "${_no_todo_dir}/${_file}.new")
endforeach()
cg_add_course_module(cg_course_stubs_no_todo "${_no_todo_dir}")

cg_add_catch_test(test_free_points)
add_dependencies(test_free_points cg-grade cg-grade-worker cg_course_stubs_no_todo)
