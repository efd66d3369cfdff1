#pragma once
// An offscreen OpenGL 3.3 core context for headless rendering: OSMesa (llvmpipe),
// or EGL surfaceless (llvmpipe here, a GPU where there is one). GL functions come
// through the glad loader, so the same binary works with either, and with GLFW.
#include "cg/error.h"

#include <memory>
#include <string>

namespace cg::gl {

enum class Backend { Auto, OSMesa, EGL };

// No headless GL on this machine (no libOSMesa, no EGL with a usable device). The
// grader reports image tests as skipped on this error, not as failed.
class NoHeadlessGL : public Error {
public:
    using Error::Error;
};

// "auto", "osmesa", "egl"; throws cg::Error for another word.
Backend parseBackend(const std::string& text);
const char* toString(Backend backend);

class OffscreenContext {
public:
    // Creates a context and makes it current on this thread. Auto tries the backend
    // named by $CG_GL_BACKEND, else OSMesa, then EGL. Throws NoHeadlessGL when none
    // can be created, saying what each backend answered.
    static std::unique_ptr<OffscreenContext> create(Backend backend = Backend::Auto);
    virtual ~OffscreenContext() = default;

    virtual Backend backend() const = 0;
    // GL_RENDERER and GL_VERSION, and the backend, e.g.
    // "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile) Mesa 22.3.6 (OSMesa)".
    std::string description() const;

protected:
    // Loads GL's functions through the backend's GetProcAddress; throws NoHeadlessGL.
    static void loadGl(void* (*getProcAddress)(const char*), const char* backendName);
};

// Keeps every shared library loaded so far loaded for good (dlopen with RTLD_NODELETE).
// Called once a GL driver is up: eglTerminate or glfwTerminate would unload Mesa's
// driver, and what it still holds at exit would have no code left to name it, which
// LeakSanitizer can then neither attribute nor suppress (the asan preset).
void pinLoadedLibraries();

// Backends; each throws NoHeadlessGL with the reason when it cannot run here.
std::unique_ptr<OffscreenContext> createOSMesaContext();
std::unique_ptr<OffscreenContext> createEglContext();

}  // namespace cg::gl
