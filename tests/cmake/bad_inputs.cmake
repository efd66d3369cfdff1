# Bad inputs and fuzzing (included by tests/CMakeLists.txt).
#
# test_bad_inputs: Catch2 tests of malformed OBJ, scene, PNG, rubric and reference files,
# through the parsers and through cg-grade, and the OBJ files of Debian's
# assimp-testmodels package.
#
# The fuzzers (tests/fuzz/fuzz_*.cpp): libFuzzer needs clang, and the project builds
# with whatever compiler it is configured with (g++ by default), so they are built
# here by a clang++ of their own, from the framework sources on the parse paths, with
# ASan and UBSan, into <build>/bin/fuzz_obj, fuzz_scene, fuzz_png and fuzz_brdf (the .cgbrdf tables); CTest runs each
# for CG_FUZZ_SECONDS on the seeds in tests/fuzz/corpus/<target>/ and fails on any
# crash, leak, UB report, slow input or memory bomb. No clang++, no fuzzers.

cg_add_catch_test(test_bad_inputs)
if(TARGET cg_course_solution)
  add_dependencies(test_bad_inputs cg-grade cg_course_solution)
  target_compile_definitions(test_bad_inputs PRIVATE CG_TEST_HAVE_SOLUTIONS=1)
else()
  target_compile_definitions(test_bad_inputs PRIVATE CG_TEST_HAVE_SOLUTIONS=0)
endif()

option(CG_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (needs clang++)" ON)
set(CG_FUZZ_SECONDS 15 CACHE STRING "How long CTest runs each fuzzer, in seconds")

if(NOT CG_BUILD_FUZZERS)
  message(STATUS "cg: fuzzers off (CG_BUILD_FUZZERS=OFF)")
  return()
endif()

if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(CG_CLANGXX "${CMAKE_CXX_COMPILER}" CACHE FILEPATH "clang++ for the fuzzers")
else()
  find_program(CG_CLANGXX NAMES clang++ clang++-14 clang++-15 clang++-16 DOC "clang++ for the fuzzers")
endif()
if(NOT CG_CLANGXX)
  message(STATUS "cg: no clang++ found: the fuzzers (tests/fuzz) are not built and not run "
                 "(Debian: apt-get install clang libclang-rt-dev)")
  return()
endif()

# Whether that clang++ can link a fuzzer (libclang-rt-N-dev holds libFuzzer), asked
# once per clang++.
if(NOT DEFINED CG_FUZZ_WORKS_FOR OR NOT CG_FUZZ_WORKS_FOR STREQUAL CG_CLANGXX)
  set(_probe_dir "${CMAKE_BINARY_DIR}/fuzz/probe")
  file(MAKE_DIRECTORY "${_probe_dir}")
  file(WRITE "${_probe_dir}/probe.cpp"
    "#include <cstddef>\n#include <cstdint>\n"
    "extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
  execute_process(
    COMMAND "${CG_CLANGXX}" -std=c++17 -fsanitize=fuzzer,address,undefined "${_probe_dir}/probe.cpp"
            -o "${_probe_dir}/probe"
    RESULT_VARIABLE _probe_result OUTPUT_QUIET ERROR_VARIABLE _probe_error)
  if(_probe_result EQUAL 0)
    set(_works TRUE)
  else()
    set(_works FALSE)
  endif()
  set(CG_FUZZ_WORKS ${_works} CACHE INTERNAL "")
  set(CG_FUZZ_WORKS_FOR "${CG_CLANGXX}" CACHE INTERNAL "")
endif()
if(NOT CG_FUZZ_WORKS)
  message(STATUS "cg: ${CG_CLANGXX} cannot link -fsanitize=fuzzer,address,undefined: the fuzzers are not built "
                 "(Debian: apt-get install libclang-rt-dev)")
  return()
endif()
message(STATUS "cg: fuzzers     ${CG_CLANGXX}, ${CG_FUZZ_SECONDS} s each under CTest")

set(_fuzz_dir "${CMAKE_BINARY_DIR}/fuzz")
set(_src "${CMAKE_SOURCE_DIR}")
set(_sanitize -fsanitize=address,undefined -fno-sanitize-recover=all)
# CMAKE_CXX_STANDARD is 17; the project's warnings, with what clang adds for third-party
# code turned off for that file only.
set(_compile_flags -std=c++17 -g -O1 -fno-omit-frame-pointer ${_sanitize} -fsanitize=fuzzer-no-link
    -I${_src}/framework/include -I${_src}/assignments/include -I/usr/include/stb)
set(_warnings -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)

# One object file per source, shared by the three fuzzers. Their folder is made here:
# Ninja makes a custom command's output folder, the Makefile generators do not.
file(MAKE_DIRECTORY "${_fuzz_dir}/obj")
set(_fuzz_objects "")
function(_cg_fuzz_object out source)
  get_filename_component(_name "${source}" NAME_WE)
  set(_obj "${_fuzz_dir}/obj/${_name}.o")
  set(_flags ${_compile_flags})
  if(NOT _name STREQUAL "third_party")
    list(APPEND _flags ${_warnings})
  endif()
  add_custom_command(
    OUTPUT "${_obj}"
    COMMAND "${CG_CLANGXX}" ${_flags} -MD -MF "${_obj}.d" -c "${source}" -o "${_obj}"
    DEPENDS "${source}"
    DEPFILE "${_obj}.d"
    COMMENT "Building fuzzer object ${_name}.o (clang, ASan, UBSan)"
    VERBATIM)
  set(${out} "${_obj}" PARENT_SCOPE)
endfunction()

foreach(_source
    framework/src/error.cpp framework/src/json_util.cpp framework/src/material_presets.cpp
    framework/src/mesh_obj.cpp framework/src/mesh_procedural.cpp framework/src/scene.cpp
    framework/src/image.cpp framework/src/brdf_table.cpp tests/fuzz/third_party.cpp
    # A scene may ask for the environment light, which the loader bakes (with the
    # gonioreflectometer's exact Fresnel, on the pool of threads).
    framework/src/environment_light.cpp framework/src/measure/gonioreflectometer.cpp
    framework/src/measure/height_field.cpp framework/src/parallel.cpp)
  _cg_fuzz_object(_obj "${_src}/${_source}")
  get_filename_component(_name "${_source}" NAME_WE)
  set(_fuzz_obj_${_name} "${_obj}")
endforeach()

set(_fuzz_needs_obj error mesh_obj third_party)
set(_fuzz_needs_scene error json_util material_presets mesh_obj mesh_procedural scene brdf_table third_party
    environment_light gonioreflectometer height_field parallel)
set(_fuzz_needs_brdf error brdf_table)
set(_fuzz_needs_png error image third_party)
# image.cpp writes the report's PNGs with zlib (writePngFast).
set(_fuzz_libs_png -lz)

set(_fuzz_binaries "")
foreach(_target obj scene png brdf)
  _cg_fuzz_object(_main "${_src}/tests/fuzz/fuzz_${_target}.cpp")
  set(_objects "${_main}")
  foreach(_name IN LISTS _fuzz_needs_${_target})
    list(APPEND _objects "${_fuzz_obj_${_name}}")
  endforeach()
  set(_binary "${CMAKE_BINARY_DIR}/bin/fuzz_${_target}")
  add_custom_command(
    OUTPUT "${_binary}"
    COMMAND "${CG_CLANGXX}" -fsanitize=fuzzer ${_sanitize} ${_objects} ${_fuzz_libs_${_target}} -o "${_binary}"
    DEPENDS ${_objects}
    COMMENT "Linking fuzzer bin/fuzz_${_target}"
    VERBATIM)
  list(APPEND _fuzz_binaries "${_binary}")
endforeach()
add_custom_target(cg_fuzzers ALL DEPENDS ${_fuzz_binaries})

# Dictionaries: the words of each format, so that mutations reach past the first check.
file(MAKE_DIRECTORY "${_fuzz_dir}/artifacts")
file(WRITE "${_fuzz_dir}/obj.dict"
  "\"v \"\n\"vn \"\n\"vt \"\n\"vp \"\n\"f \"\n\"l \"\n\"p \"\n\"o \"\n\"g \"\n\"s \"\n\"t \"\n\"vw \"\n\"usemtl \"\n\"mtllib \"\n"
  "\"/\"\n\"//\"\n\"-1\"\n\"1e-40\"\n\"3.4e38\"\n\"\\x0a\"\n\"\\x0d\"\n\"#\"\n\"\\\\\"\n\"cstype \"\n\"curv \"\n")
set(_scene_words image width height camera eye target up fov_y near far background ambient lights type point
    directional position intensity direction irradiance materials model preset ka kd ks shininess roughness eta k
    alpha objects name mesh translate rotate axis degrees scale material shading lambert phong phong-normalized
    blinn-phong blinn-phong-normalized cook-torrance ward mirror flat gouraud uv-sphere sphere icosphere plane cube
    torus obj file segments rings radius subdivisions size divisions major_radius minor_radius sides gold glass comment)
set(_dict "")
foreach(_word IN LISTS _scene_words)
  string(APPEND _dict "\"\\\"${_word}\\\"\"\n")
endforeach()
file(WRITE "${_fuzz_dir}/scene.dict" "${_dict}\"1e308\"\n\"-0\"\n\"4096\"\n\"[0,0,0]\"\n\"{}\"\n\"[]\"\n\"null\"\n\"true\"\n")
file(WRITE "${_fuzz_dir}/png.dict"
  "\"IHDR\"\n\"IDAT\"\n\"IEND\"\n\"PLTE\"\n\"tRNS\"\n\"gAMA\"\n\"sRGB\"\n\"iCCP\"\n\"CgBI\"\n"
  "\"\\x89PNG\\x0d\\x0a\\x1a\\x0a\"\n\"\\x00\\x00\\x00\\x0d\"\n\"\\x08\\x02\\x00\\x00\\x00\"\n\"\\x10\\x06\\x00\\x00\\x01\"\n")

file(WRITE "${_fuzz_dir}/brdf.dict"
  "\"CGBRDF 1\\x0a\"\n\"\\\"theta_count\\\"\"\n\"\\\"phi_count\\\"\"\n\"\\\"header\\\"\"\n\"\\\"units\\\"\"\n"
  "\"181\"\n\"361\"\n\"4294967298\"\n\"\\x00\\x00\\xc0\\x7f\"\n\"\\x00\\x00\\x80\\xbf\"\n")

# Each fuzzer: its seeds (read only) and a working corpus in the build folder (libFuzzer
# adds what it finds there, so that later runs start further on); a crash, leak, UB
# report (-fno-sanitize-recover), an input slower than 10 s or a process over 2 GB
# makes it exit non-zero, and the input lands in <build>/fuzz/artifacts/.
math(EXPR _fuzz_timeout "${CG_FUZZ_SECONDS} + 60")
foreach(_target obj scene png brdf)
  set(_work "${_fuzz_dir}/corpus-${_target}")
  file(MAKE_DIRECTORY "${_work}")
  add_test(NAME "fuzz ${_target}"
    COMMAND "${CMAKE_BINARY_DIR}/bin/fuzz_${_target}"
            -max_total_time=${CG_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10 -max_len=8192
            -dict=${_fuzz_dir}/${_target}.dict -artifact_prefix=${_fuzz_dir}/artifacts/${_target}-
            -print_final_stats=1
            "${_work}" "${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/${_target}")
  set_tests_properties("fuzz ${_target}" PROPERTIES
    TIMEOUT ${_fuzz_timeout} LABELS fuzz
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0;UBSAN_OPTIONS=print_stacktrace=1")
endforeach()
