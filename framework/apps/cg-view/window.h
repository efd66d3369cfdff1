#pragma once
// The viewer's window: GLFW with an OpenGL 3.3 core context, GL loaded through the
// framework's glad loader, and Dear ImGui on top.
#include "cg/image.h"

#include <string>

struct GLFWwindow;

namespace cg::view {

class Window {
public:
    // Opens the window and makes its context current; throws cg::Error saying why it
    // cannot (no display, no GL 3.3 core).
    Window(int width, int height, const std::string& title);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    GLFWwindow* handle() const { return window_; }
    bool shouldClose() const;
    void requestClose();
    // Framebuffer size in pixels (differs from the window size on HiDPI screens).
    void framebufferSize(int& width, int& height) const;

    void beginFrame();  // polls events, starts an ImGui frame
    void drawUi();      // draws ImGui's frame over what is drawn
    void swap();

    // The back buffer as it is now (before swap), upright, linear RGB.
    Image readBackBuffer() const;
    // "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile) Mesa 22.3.6"
    std::string glDescription() const;
    // The back buffer encodes sRGB on writes under GL_FRAMEBUFFER_SRGB (and has a depth
    // buffer): the GL path can draw a view straight into it (display.h, RenderTarget).
    bool srgbBackBuffer() const { return srgb_; }

private:
    GLFWwindow* window_ = nullptr;
    bool srgb_ = false;
};

}  // namespace cg::view
