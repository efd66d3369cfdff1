#include "window.h"

#include "cg/error.h"
#include "cg/gl/context.h"

#include <glad/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace cg::view {

namespace {

std::string lastGlfwError;

void rememberGlfwError(int, const char* description) { lastGlfwError = description ? description : "?"; }

}  // namespace

Window::Window(int width, int height, const std::string& title) {
    glfwSetErrorCallback(rememberGlfwError);
    // llvmpipe rasterizes on one thread per core by default. Beside a build the compilers
    // are runnable too, and the scheduler shares the cores out per thread: twice as many
    // rasterizer threads keep the viewer a larger share while it rasterizes, which is
    // when a frame waits; the work (CPU time) is the same (bench/view_frame_time.sh).
    // LP_NUM_THREADS set by the user wins.
    if (!std::getenv("LP_NUM_THREADS")) {
        const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
        setenv("LP_NUM_THREADS", std::to_string(std::min(2 * cores, 16u)).c_str(), 0);
    }
    if (!glfwInit()) {
        throw Error("cannot open a window: " + lastGlfwError +
                    " (no display? run it on a desktop, or under xvfb-run -a -s \"-screen 0 1600x1000x24\")");
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_FALSE);
    // An sRGB-capable back buffer with depth: the GL path's views are drawn into it
    // directly, without a float target and a full-view encoding pass (display.h).
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
    glfwWindowHint(GLFW_DEPTH_BITS, 24);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) {
        glfwTerminate();
        throw Error("cannot create a window with an OpenGL 3.3 core context: " + lastGlfwError);
    }
    glfwMakeContextCurrent(window_);
    // The same glad loader the offscreen contexts use, fed by GLFW: the binary calls no
    // libGL symbol directly.
    const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(glfwGetProcAddress));
    if (version == 0 || GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 33) {
        glfwDestroyWindow(window_);
        glfwTerminate();
        throw Error("the window's context does not offer OpenGL 3.3 core");
    }
    cg::gl::pinLoadedLibraries();  // GLX's driver stays loaded until exit (cg/gl/context.h)
    // Frame times are measured, not capped: no wait for the vertical blank.
    glfwSwapInterval(0);
    GLint encoding = GL_LINEAR, depthBits = 0;
    glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_BACK_LEFT, GL_FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING,
                                          &encoding);
    glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_DEPTH, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &depthBits);
    srgb_ = encoding == GL_SRGB && depthBits >= 24 && !std::getenv("CG_VIEW_FLOAT_TARGET");
    glGetError();  // a driver that rejects either query leaves srgb_ false, and no error behind

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
}

Window::~Window() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
    glfwTerminate();
}

bool Window::shouldClose() const { return glfwWindowShouldClose(window_) != 0; }
void Window::requestClose() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::framebufferSize(int& width, int& height) const { glfwGetFramebufferSize(window_, &width, &height); }

void Window::beginFrame() {
    glfwPollEvents();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
}

void Window::drawUi() {
    ImGui::Render();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    int width, height;
    framebufferSize(width, height);
    glViewport(0, 0, width, height);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void Window::swap() { glfwSwapBuffers(window_); }

Image Window::readBackBuffer() const {
    int width, height;
    framebufferSize(width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    std::vector<unsigned char> rgb(static_cast<size_t>(width) * height * 3);
    glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
    // The window holds sRGB bytes (display.cpp encodes); decode so that writePng's
    // encoding gives the same bytes back.
    Image image(width, height);
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        image.pixels[i] = srgbDecode(glm::vec3(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]) / 255.0f);
    }
    image.flipVertical();
    return image;
}

std::string Window::glDescription() const {
    auto text = [](GLenum name) {
        const GLubyte* s = glGetString(name);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return text(GL_RENDERER) + " / " + text(GL_VERSION);
}

}  // namespace cg::view
