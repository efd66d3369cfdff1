# cg-view's tests (tests/test_viewer.cpp): the viewer started under Xvfb (GLX on
# llvmpipe), its screenshots compared with cg-render's offscreen renders. Only where
# cg-view is built (it needs GLFW and Dear ImGui); without xvfb-run they warn and pass.
if(TARGET cg-view)
  cg_add_catch_test(test_viewer)
  add_dependencies(test_viewer cg-view cg-render cg_course cg_course_stubs)
  if(CG_HAVE_SOLUTIONS)
    add_dependencies(test_viewer cg_course_solution)
  endif()
endif()
