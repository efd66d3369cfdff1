add_executable(cg-render cg-render/main.cpp)
target_link_libraries(cg-render PRIVATE cg CLI11::CLI11)
cg_warnings(cg-render)

# cg-fit: a model fitted to a measured table by Levenberg–Marquardt (cg/fit.h), with an
# implementation's fitResidual.
add_executable(cg-fit cg-fit/main.cpp)
target_link_libraries(cg-fit PRIVATE cg CLI11::CLI11)
cg_warnings(cg-fit)

# cg-measure, the virtual gonioreflectometer (cg/measure.h; data/README.md).
add_executable(cg-measure cg-measure/main.cpp)
target_link_libraries(cg-measure PRIVATE cg CLI11::CLI11)
cg_warnings(cg-measure)

# cg-view, the live window (README.md, "The viewer"): GLFW and Dear ImGui, both
# Debian packages (libglfw3-dev, libimgui-dev). Debian ships ImGui's core as a library but
# its platform and renderer backends only as example sources; they are compiled from
# there, not copied into the tree. Without these packages the rest still builds.
if(CG_BUILD_VIEWER)
  find_package(glfw3 3.3 QUIET)
  pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
  find_path(CG_IMGUI_BACKENDS_DIR imgui_impl_glfw.cpp
    PATHS /usr/share/doc/libimgui-dev/examples/backends
    DOC "Folder holding Dear ImGui's imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp (Debian: libimgui-dev)")
  find_path(CG_IMGUI_BACKENDS_INCLUDE_DIR imgui_impl_glfw.h PATHS ${IMGUI_INCLUDE_DIRS}/backends /usr/include/imgui/backends)
  if(glfw3_FOUND AND IMGUI_FOUND AND CG_IMGUI_BACKENDS_DIR AND CG_IMGUI_BACKENDS_INCLUDE_DIR)
    add_subdirectory(cg-view)
  else()
    message(WARNING "cg-view is not built: it needs GLFW 3.3 (find_package(glfw3), Debian: libglfw3-dev) and "
                    "Dear ImGui with its backend sources (pkg-config imgui, Debian: libimgui-dev). "
                    "Found: glfw3=${glfw3_FOUND} imgui=${IMGUI_FOUND} backends=${CG_IMGUI_BACKENDS_DIR}")
  endif()
endif()
