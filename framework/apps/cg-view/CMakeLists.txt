# ImGui's GLFW and OpenGL 3 backends, as Debian ships them. The OpenGL 3 backend is told
# to use our glad loader (IMGUI_IMPL_OPENGL_LOADER_CUSTOM with glad/gl.h forced in), so
# the viewer calls GL through one loader only, as the rest of the framework does.
add_library(cg_imgui_backends STATIC
  "${CG_IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp"
  "${CG_IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp")
target_include_directories(cg_imgui_backends SYSTEM PUBLIC "${CG_IMGUI_BACKENDS_INCLUDE_DIR}")
target_compile_definitions(cg_imgui_backends PUBLIC IMGUI_IMPL_OPENGL_LOADER_CUSTOM GLFW_INCLUDE_NONE)
target_compile_options(cg_imgui_backends PRIVATE -include glad/gl.h)
target_link_libraries(cg_imgui_backends PUBLIC PkgConfig::IMGUI glfw cg_glad)

add_executable(cg-view
  main.cpp
  app.cpp
  demo_list.cpp
  display.cpp
  incidence_panel.cpp
  lobe3d.cpp
  lobe_plot.cpp
  material_match.cpp
  orbit_camera.cpp
  panel.cpp
  profile_plot.cpp
  scene_view.cpp
  sh_panel.cpp
  shader_watch.cpp
  table_library.cpp
  window.cpp)
target_link_libraries(cg-view PRIVATE cg cg_imgui_backends CLI11::CLI11)
cg_warnings(cg-view)
# The modules cg-view loads at run time (the software path and the plots call their C++
# functions); defined later in the top-level CMakeLists.txt, resolved when generating.
add_dependencies(cg-view cg_course cg_course_stubs)
if(EXISTS "${CMAKE_SOURCE_DIR}/solutions")
  add_dependencies(cg-view cg_course_solution)
endif()
