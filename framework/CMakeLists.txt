# The framework library `cg`: everything the course code, the apps, the grader and
# the tests share. It never links student code: that is loaded at run time as a
# course module (framework/include/cg/course.h).

# Headless GL backend: OSMesa when its header is there, EGL surfaceless otherwise
# (Mesa removed OSMesa in 25.1). Both libraries are opened at run time, so a binary
# built with both still runs where one of them is missing.
set(_backend "${CG_GL_BACKEND}")
if(_backend STREQUAL "auto")
  set(CG_WITH_OSMESA ${OSMESA_FOUND})
  set(CG_WITH_EGL ON)
elseif(_backend STREQUAL "osmesa")
  if(NOT OSMESA_FOUND)
    message(FATAL_ERROR "CG_GL_BACKEND=osmesa, but pkg-config finds no osmesa (Debian: libosmesa6-dev)")
  endif()
  set(CG_WITH_OSMESA ON)
  set(CG_WITH_EGL OFF)
elseif(_backend STREQUAL "egl")
  set(CG_WITH_OSMESA OFF)
  set(CG_WITH_EGL ON)
else()
  set(CG_WITH_OSMESA OFF)
  set(CG_WITH_EGL OFF)
endif()
set(_resolved "")
if(CG_WITH_OSMESA)
  list(APPEND _resolved osmesa)
endif()
if(CG_WITH_EGL)
  list(APPEND _resolved egl)
endif()
if(NOT _resolved)
  set(_resolved "none (GL image tests are skipped)")
endif()
string(REPLACE ";" ", then " _resolved "${_resolved}")
set(CG_GL_BACKEND_RESOLVED "${_resolved}" PARENT_SCOPE)

# Eigen's Levenberg–Marquardt (header-only, Debian: libeigen3-dev) for the BRDF fit, src/fit.cpp.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# zlib (Debian: zlib1g-dev) for writePngFast, src/image.cpp: the grader's report images.
find_package(ZLIB REQUIRED)

add_library(cg STATIC
  src/error.cpp
  src/image.cpp
  src/image_compare.cpp
  src/material_presets.cpp
  src/mesh_obj.cpp
  src/mesh_procedural.cpp
  src/json_util.cpp
  src/scene.cpp
  src/course.cpp
  src/frame.cpp
  src/render.cpp
  src/environment.cpp
  src/environment_light.cpp
  src/lobe.cpp
  src/brdf_table.cpp
  src/measure/height_field.cpp
  src/measure/gonioreflectometer.cpp
  src/fit.cpp
  src/parallel.cpp
  src/raster/pipeline.cpp
  src/raster/rasterizer.cpp
  src/raster/clip.cpp
  src/raster/setup.cpp
  src/raster/tiles.cpp
  src/raster/shade.cpp
  src/runtime_config.cpp
  src/gl/context.cpp
  src/gl/context_osmesa.cpp
  src/gl/context_egl.cpp
  src/gl/shader.cpp
  src/gl/renderer.cpp
)
target_include_directories(cg PUBLIC
  "${CMAKE_CURRENT_SOURCE_DIR}/include"
  "${CMAKE_SOURCE_DIR}/assignments/include")
target_link_libraries(cg
  PUBLIC glm::glm nlohmann_json::nlohmann_json cg_glad
  PRIVATE tinyobjloader PkgConfig::STB ZLIB::ZLIB Threads::Threads Eigen3::Eigen ${CMAKE_DL_LIBS})
target_compile_definitions(cg PRIVATE $<$<BOOL:${CG_WITH_OSMESA}>:CG_WITH_OSMESA=1> $<$<BOOL:${CG_WITH_EGL}>:CG_WITH_EGL=1>)
if(CG_WITH_OSMESA)
  # Only the header: libOSMesa itself is opened at run time (see context_osmesa.cpp).
  target_include_directories(cg PRIVATE ${OSMESA_INCLUDE_DIRS})
endif()
cg_warnings(cg)

# GLSL's evaluateBrdf, shaders/cg/brdf_dispatch.glsl, is made from the list of reflection
# models (include/cg/reflection_models.h), as the C++ one is. The programs and the
# grader's sandbox read the checked-in copy (the shader search knows only the source
# tree), so the build writes the list's version into its own folder, the test below fails
# while the two differ, and the target update_brdf_dispatch copies it over.
add_executable(cg-brdf-dispatch-glsl src/brdf_dispatch_glsl.cpp)
target_include_directories(cg-brdf-dispatch-glsl PRIVATE
  "${CMAKE_CURRENT_SOURCE_DIR}/include"
  "${CMAKE_SOURCE_DIR}/assignments/include")
target_link_libraries(cg-brdf-dispatch-glsl PRIVATE glm::glm)
cg_warnings(cg-brdf-dispatch-glsl)
set(_cg_dispatch_checked_in "${CMAKE_CURRENT_SOURCE_DIR}/shaders/cg/brdf_dispatch.glsl")
set(_cg_dispatch_generated "${CMAKE_CURRENT_BINARY_DIR}/shaders/cg/brdf_dispatch.glsl")
# The folder is made here, not left to the generator: Unix Makefiles, unlike Ninja, does
# not create an output's folder.
add_custom_command(OUTPUT "${_cg_dispatch_generated}"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/shaders/cg"
  COMMAND cg-brdf-dispatch-glsl "${_cg_dispatch_generated}"
  DEPENDS cg-brdf-dispatch-glsl
  COMMENT "cg: cg/brdf_dispatch.glsl from the list of reflection models"
  VERBATIM)
add_custom_target(cg_brdf_dispatch_glsl ALL DEPENDS "${_cg_dispatch_generated}")
add_custom_target(update_brdf_dispatch
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${_cg_dispatch_generated}" "${_cg_dispatch_checked_in}"
  DEPENDS "${_cg_dispatch_generated}"
  COMMENT "cg: framework/shaders/cg/brdf_dispatch.glsl rewritten from the list of reflection models"
  VERBATIM)
if(BUILD_TESTING)
  add_test(NAME "brdf_dispatch.glsl is what the list of reflection models makes"
    COMMAND cg-brdf-dispatch-glsl --check "${_cg_dispatch_checked_in}")
endif()

add_subdirectory(apps)
