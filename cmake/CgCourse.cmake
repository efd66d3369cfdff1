# Course modules: one implementation of the student contract (assignments/include/cg)
# built as a loadable module that exports a single symbol, cg_course_api().
#
# The files a student edits are listed once, in assignments/student-files.txt. From
# an implementation folder only those are taken; a file it lacks falls back to the
# stub in assignments/ (and so scores zero), with a warning at configure time.

file(STRINGS "${CMAKE_SOURCE_DIR}/assignments/student-files.txt" _cg_lines)
set(CG_STUDENT_CPP "")
foreach(_line IN LISTS _cg_lines)
  string(STRIP "${_line}" _line)
  if(_line STREQUAL "" OR _line MATCHES "^#")
    continue()
  endif()
  if(_line MATCHES "\\.cpp$")
    list(APPEND CG_STUDENT_CPP "${_line}")
  endif()
endforeach()

# Headers students include: the contract, GLM, and nothing of the framework's
# internals (so a submission cannot depend on them).
add_library(cg_contract INTERFACE)
target_include_directories(cg_contract INTERFACE "${CMAKE_SOURCE_DIR}/assignments/include")
target_link_libraries(cg_contract INTERFACE glm::glm)

set_property(GLOBAL PROPERTY CG_COURSE_MODULES "")

# How a module's own code is compiled; the shared objects below get the same flags.
# Only cg_course_api() is visible: two modules (submission and solution) can be loaded
# into one process without their symbols interposing each other.
function(_cg_course_compile_options target plain)
  target_link_libraries(${target} PRIVATE cg_contract)
  target_include_directories(${target} PRIVATE "${CMAKE_SOURCE_DIR}/framework/include")
  if(plain)
    target_compile_options(${target} PRIVATE -fno-sanitize=all)
  endif()
  set_target_properties(${target} PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
endfunction()

# The object library that compiles <source> once for every module that takes it
# unchanged (one for instrumented modules, one for plain ones under CG_SANITIZE).
function(_cg_shared_course_object out source plain)
  file(RELATIVE_PATH _relative "${CMAKE_SOURCE_DIR}" "${source}")
  string(MAKE_C_IDENTIFIER "cg_course_object_${_relative}" _target)
  if(plain)
    string(APPEND _target "_plain")
  endif()
  if(NOT TARGET ${_target})
    add_library(${_target} OBJECT "${source}")
    _cg_course_compile_options(${_target} ${plain})
  endif()
  set(${out} ${_target} PARENT_SCOPE)
endfunction()

# The framework's glue in every module (the exported function table, the model
# dispatch, the record of CG_TODOs), compiled once for all of them; the caged builds
# of submissions (grader/src/submission/build_main.cpp) link these same objects.
function(_cg_add_glue name plain)
  add_library(${name} OBJECT
    "${CMAKE_SOURCE_DIR}/framework/module_glue/dispatch.cpp"
    "${CMAKE_SOURCE_DIR}/framework/module_glue/export.cpp"
    "${CMAKE_SOURCE_DIR}/framework/module_glue/todo.cpp")
  _cg_course_compile_options(${name} ${plain})
endfunction()
_cg_add_glue(cg_course_glue OFF)
if(CG_SANITIZE)
  # For the uninstrumented modules (below) and the caged builds.
  _cg_add_glue(cg_course_glue_plain ON)
  set(CG_CAGE_GLUE cg_course_glue_plain)
else()
  set(CG_CAGE_GLUE cg_course_glue)
endif()

function(cg_add_course_module name dir)
  # Optional: OVERRIDES <dir>: files found there replace those of <dir> (seeded bugs
  # and hostile submissions in tests/ are small folders over solutions/).
  cmake_parse_arguments(ARG "" "OVERRIDES" "" ${ARGN})
  get_filename_component(dir "${dir}" ABSOLUTE)
  set(_sources "")
  foreach(_file IN LISTS CG_STUDENT_CPP)
    if(ARG_OVERRIDES AND EXISTS "${ARG_OVERRIDES}/${_file}")
      list(APPEND _sources "${ARG_OVERRIDES}/${_file}")
    elseif(EXISTS "${dir}/${_file}")
      list(APPEND _sources "${dir}/${_file}")
    else()
      message(WARNING "${dir}/${_file} is missing: ${name} uses the stub from assignments/ instead, "
                      "and the tests of that file will score zero.")
      list(APPEND _sources "${CMAKE_SOURCE_DIR}/assignments/${_file}")
    endif()
  endforeach()
  set(_glue cg_course_glue)
  # Deliberately broken code (seeded bugs, hostile and crashing test submissions: modules
  # with OVERRIDES) is not instrumented under CG_SANITIZE: its null pointer must stay a
  # SIGSEGV for the grader to report, not a sanitizer's report and exit 1.
  set(_plain OFF)
  if(CG_SANITIZE AND ARG_OVERRIDES)
    set(_glue cg_course_glue_plain)
    set(_plain ON)
  endif()
  # A file of solutions/ or assignments/ that a module takes unchanged is compiled once
  # for every module that takes it (_cg_shared_course_object); only a module's own files
  # (its overrides, its edited copies) are compiled for it alone. ~45 seeded bugs and
  # hostile submissions each change one file: this saves most of their compile time.
  set(_own "")
  set(_shared "")
  foreach(_source IN LISTS _sources)
    string(FIND "${_source}" "${CMAKE_SOURCE_DIR}/solutions/" _in_solutions)
    string(FIND "${_source}" "${CMAKE_SOURCE_DIR}/assignments/" _in_stubs)
    if(_in_solutions EQUAL 0 OR _in_stubs EQUAL 0)
      _cg_shared_course_object(_object "${_source}" ${_plain})
      list(APPEND _shared "$<TARGET_OBJECTS:${_object}>")
    else()
      list(APPEND _own "${_source}")
    endif()
  endforeach()
  add_library(${name} MODULE ${_own} ${_shared} $<TARGET_OBJECTS:${_glue}>)
  _cg_course_compile_options(${name} ${_plain})
  set_target_properties(${name} PROPERTIES PREFIX "lib")
  set(_shaders "${dir}/shaders")
  if(ARG_OVERRIDES)
    set(_shaders "${ARG_OVERRIDES}/shaders|${_shaders}")
  endif()
  set_property(GLOBAL APPEND PROPERTY CG_COURSE_MODULES
    "${name}|$<TARGET_FILE:${name}>|${dir}|${_shaders}")
endfunction()

# A submission from outside the tree (a staff build with -DCG_SUBMISSION_DIR=/path/to/alice):
# its code is the student's, so it is built by cg-build-submission in its cage
# (grader/src/submission/build_main.cpp), never by this build's own compiler rules. The module and
# the staged shaders land in <build>/caged/<name>/. A file that does not compile fails
# the build with the compiler's messages.
function(cg_add_caged_course_module name dir)
  get_filename_component(dir "${dir}" ABSOLUTE)
  set(_out "${CMAKE_BINARY_DIR}/caged/${name}")
  file(STRINGS "${CMAKE_SOURCE_DIR}/assignments/student-files.txt" _lines)
  set(_inputs "")
  foreach(_line IN LISTS _lines)
    string(STRIP "${_line}" _line)
    if(NOT _line STREQUAL "" AND NOT _line MATCHES "^#" AND EXISTS "${dir}/${_line}")
      list(APPEND _inputs "${dir}/${_line}")
    endif()
  endforeach()
  add_custom_command(OUTPUT "${_out}/module.json"
    COMMAND cg-build-submission --submission "${dir}" --out "${_out}" --name "${name}" --quiet
    DEPENDS cg-build-submission ${CG_CAGE_GLUE} ${_inputs}
    COMMENT "cg: building ${dir} in the compiler's cage"
    VERBATIM)
  add_custom_target(${name} ALL DEPENDS "${_out}/module.json")
  set_property(GLOBAL APPEND PROPERTY CG_COURSE_MODULES
    "${name}|${_out}/obj/libcg_course.so|${dir}|${_out}/src/shaders")
endfunction()

# <build>/cg-config.json tells the programs where the source tree and each module
# are, so they need no rebuild when only a module changes.
function(cg_write_runtime_config)
  get_property(_modules GLOBAL PROPERTY CG_COURSE_MODULES)
  set(_json "{\n  \"source_dir\": \"${CMAKE_SOURCE_DIR}\",\n  \"binary_dir\": \"${CMAKE_BINARY_DIR}\",\n")
  string(APPEND _json "  \"submission_dir\": \"${CG_SUBMISSION_DIR}\",\n  \"modules\": {")
  set(_sep "")
  foreach(_entry IN LISTS _modules)
    string(REPLACE "|" ";" _parts "${_entry}")
    list(GET _parts 0 _name)
    list(GET _parts 1 _file)
    list(GET _parts 2 _dir)
    list(SUBLIST _parts 3 -1 _shader_dirs)
    set(_shader_json "")
    set(_ssep "")
    foreach(_s IN LISTS _shader_dirs)
      string(APPEND _shader_json "${_ssep}\"${_s}\"")
      set(_ssep ", ")
    endforeach()
    string(APPEND _json "${_sep}\n    \"${_name}\": {\"library\": \"${_file}\", \"dir\": \"${_dir}\", \"shader_dirs\": [${_shader_json}]}")
    set(_sep ",")
  endforeach()
  string(APPEND _json "\n  },\n")
  # How cg-build-submission compiles a submission in its cage: this build's compiler and
  # flags for a module, and the glue objects to link.
  string(TOUPPER "${CMAKE_BUILD_TYPE}" _type)
  separate_arguments(_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_type}}")
  list(PREPEND _flags -std=c++17 -fPIC -fvisibility=hidden -fvisibility-inlines-hidden)
  set(_flag_json "")
  set(_fsep "")
  foreach(_f IN LISTS _flags)
    string(APPEND _flag_json "${_fsep}\"${_f}\"")
    set(_fsep ", ")
  endforeach()
  string(APPEND _json "  \"cage\": {\n    \"cxx\": \"${CMAKE_CXX_COMPILER}\",\n    \"flags\": [${_flag_json}],\n")
  string(APPEND _json "    \"glue_objects\": [\"$<JOIN:$<TARGET_OBJECTS:${CG_CAGE_GLUE}>,\", \">\"]\n  }\n}\n")
  file(GENERATE OUTPUT "${CMAKE_BINARY_DIR}/cg-config.json" CONTENT "${_json}")
endfunction()

# Course modules made by editing solutions/: seeded bugs (tests/mutants/mutants.json)
# and hostile submissions (tests/hostile/hostile.json). Each entry of <json_file>'s
# "<list_key>" list has a "name" and one edit ("file", "find", "replace") or a list of
# them ("edits"); several edits of one file apply in turn. In "replace", @CG_SOURCE_DIR@
# and @CG_BINARY_DIR@ stand for the source and build folders. An edit whose "find" text
# does not occur exactly once stops the configure step, so a list cannot silently go
# stale as the solution changes. Makes cg_course_<prefix>_<name> for each; their names
# go to <out_var>.
function(cg_add_edited_course_modules json_file list_key prefix out_var)
  file(READ "${json_file}" _json)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${json_file}")
  file(RELATIVE_PATH _shown "${CMAKE_SOURCE_DIR}" "${json_file}")
  string(JSON _count LENGTH "${_json}" ${list_key})
  math(EXPR _last "${_count} - 1")
  set(_targets "")
  foreach(_i RANGE ${_last})
    string(JSON _name GET "${_json}" ${list_key} ${_i} name)
    string(JSON _edit_count ERROR_VARIABLE _single LENGTH "${_json}" ${list_key} ${_i} edits)
    if(_single)
      set(_edit_count 1)
    endif()
    math(EXPR _edit_last "${_edit_count} - 1")
    set(_root "${CMAKE_BINARY_DIR}/edited/${prefix}_${_name}")
    set(_edited "")
    foreach(_e RANGE ${_edit_last})
      if(_single)
        set(_path ${list_key} ${_i})
      else()
        set(_path ${list_key} ${_i} edits ${_e})
      endif()
      string(JSON _file GET "${_json}" ${_path} file)
      string(JSON _find GET "${_json}" ${_path} find)
      string(JSON _replace GET "${_json}" ${_path} replace)
      string(REPLACE "@CG_SOURCE_DIR@" "${CMAKE_SOURCE_DIR}" _replace "${_replace}")
      string(REPLACE "@CG_BINARY_DIR@" "${CMAKE_BINARY_DIR}" _replace "${_replace}")
      set(_out "${_root}/${_file}")
      list(FIND _edited "${_file}" _seen)
      if(_seen EQUAL -1)
        set(_source "${CMAKE_SOURCE_DIR}/solutions/${_file}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_source}")
        file(READ "${_source}" _text)
        list(APPEND _edited "${_file}")
      else()
        file(READ "${_out}.new" _text)
      endif()
      string(FIND "${_text}" "${_find}" _first)
      string(FIND "${_text}" "${_find}" _final REVERSE)
      if(_first EQUAL -1 OR NOT _first EQUAL _final)
        message(FATAL_ERROR "${_shown}: ${prefix} ${_name}: its \"find\" text must occur exactly once "
                            "in solutions/${_file}; update the entry to the solution's current code")
      endif()
      string(REPLACE "${_find}" "${_replace}" _text "${_text}")
      file(WRITE "${_out}.new" "${_text}")
    endforeach()
    foreach(_file IN LISTS _edited)
      set(_out "${_root}/${_file}")
      file(COPY_FILE "${_out}.new" "${_out}" ONLY_IF_DIFFERENT)
      file(REMOVE "${_out}.new")
    endforeach()
    cg_add_course_module(cg_course_${prefix}_${_name} "${CMAKE_SOURCE_DIR}/solutions" OVERRIDES "${_root}")
    list(APPEND _targets cg_course_${prefix}_${_name})
  endforeach()
  set(${out_var} ${_targets} PARENT_SCOPE)
endfunction()
