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
  src/environment.cpp
  src/lobe.cpp
  src/parallel.cpp
  src/raster/pipeline.cpp
  src/raster/rasterizer.cpp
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
  PRIVATE tinyobjloader PkgConfig::STB Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(cg PRIVATE $<$<BOOL:${CG_WITH_OSMESA}>:CG_WITH_OSMESA=1> $<$<BOOL:${CG_WITH_EGL}>:CG_WITH_EGL=1>)
if(CG_WITH_OSMESA)
  # Only the header: libOSMesa itself is opened at run time (see context_osmesa.cpp).
  target_include_directories(cg PRIVATE ${OSMESA_INCLUDE_DIRS})
endif()
cg_warnings(cg)

add_subdirectory(apps)
