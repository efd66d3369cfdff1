# cg-view's tests (tests/test_viewer.cpp): the viewer started under Xvfb (GLX on
# llvmpipe), its screenshots compared with cg-render's offscreen renders. Only where
# cg-view is built (it needs GLFW and Dear ImGui); without xvfb-run they warn and pass.
if(TARGET cg-view)
  cg_add_catch_test(test_viewer)
  add_dependencies(test_viewer cg-view cg-render cg_course cg_course_stubs)
  # The "compare" cases render the right side's matched material as cg-view computes it.
  target_sources(test_viewer PRIVATE "${CMAKE_SOURCE_DIR}/framework/apps/cg-view/material_match.cpp")
  target_include_directories(test_viewer PRIVATE "${CMAKE_SOURCE_DIR}/framework/apps/cg-view")
  if(CG_HAVE_SOLUTIONS)
    add_dependencies(test_viewer cg_course_solution)
    # The 3D lobe's samples (lobe3d.cpp, compiled in; ImGui, through the backends target, only to link its drawing) on
    # the solution module, and its window under Xvfb.
    cg_add_catch_test(test_lobe3d "${CMAKE_SOURCE_DIR}/framework/apps/cg-view/lobe3d.cpp")
    target_include_directories(test_lobe3d PRIVATE "${CMAKE_SOURCE_DIR}/framework/apps/cg-view")
    target_link_libraries(test_lobe3d PRIVATE cg_imgui_backends)
    add_dependencies(test_lobe3d cg-view cg_course_solution)
    # The lecture demo: the Mach-band profile (profile_plot.cpp compiled in, ImGui and GL
    # only to link its window), affine interpolation and every slide against docs/slides/.
    cg_add_catch_test(test_demo_view "${CMAKE_SOURCE_DIR}/framework/apps/cg-view/profile_plot.cpp"
                      "${CMAKE_SOURCE_DIR}/framework/apps/cg-view/demo_list.cpp")
    target_include_directories(test_demo_view PRIVATE "${CMAKE_SOURCE_DIR}/framework/apps/cg-view")
    target_link_libraries(test_demo_view PRIVATE cg_imgui_backends)
    add_dependencies(test_demo_view cg-view cg-render cg_course_solution)
  endif()
endif()
