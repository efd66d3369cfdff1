// EGL without a window: Mesa's surfaceless platform (llvmpipe, or a GPU through its
// render node), else the first EGL device. libEGL is opened at run time by glad's
// loader, so the binary still starts where it is missing.
#include "cg/gl/context.h"

#ifdef CG_WITH_EGL
#include <glad/egl.h>
#include <glad/gl.h>

#include <cstring>
#endif

namespace cg::gl {

#ifdef CG_WITH_EGL
namespace {

std::string eglErrorName(EGLint error) {
    switch (error) {
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        default: return "EGL error " + std::to_string(error);
    }
}

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)); p += n) {
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    }
    return false;
}

// eglGetPlatformDisplay is EGL 1.5; before a display is open glad may only have the
// extension's spelling of it.
EGLDisplay platformDisplay(EGLenum platform, void* native) {
    if (eglGetPlatformDisplay) return eglGetPlatformDisplay(platform, native, nullptr);
    if (eglGetPlatformDisplayEXT) return eglGetPlatformDisplayEXT(platform, native, nullptr);
    return EGL_NO_DISPLAY;
}

class EglContextImpl final : public OffscreenContext {
public:
    EglContextImpl() {
        if (!gladLoaderLoadEGL(EGL_NO_DISPLAY)) {
            throw NoHeadlessGL("libEGL.so.1 is not installed (Debian: libegl1 and libegl-mesa0)");
        }
        const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        if (hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
            display_ = platformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY);
        }
        if (display_ == EGL_NO_DISPLAY && hasExtension(clientExtensions, "EGL_EXT_platform_device") &&
            eglQueryDevicesEXT) {
            EGLDeviceEXT devices[8];
            EGLint count = 0;
            if (eglQueryDevicesEXT(8, devices, &count) && count > 0) {
                display_ = platformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[0]);
            }
        }
        if (display_ == EGL_NO_DISPLAY) {
            throw NoHeadlessGL("no surfaceless or device EGL display (" + eglErrorName(eglGetError()) + ")");
        }
        EGLint major = 0, minor = 0;
        if (!eglInitialize(display_, &major, &minor)) {
            throw NoHeadlessGL("eglInitialize failed (" + eglErrorName(eglGetError()) + ")");
        }
        pinLoadedLibraries();  // context.h
        // Reload now that a display is known: that is when glad finds the display's
        // extensions and the 1.5 entry points.
        gladLoaderLoadEGL(display_);
        if (!eglBindAPI(EGL_OPENGL_API)) {
            terminate();
            throw NoHeadlessGL("this EGL has no desktop OpenGL (" + eglErrorName(eglGetError()) + ")");
        }
        const EGLint configAttributes[] = {
            EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
            EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
            EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
            EGL_NONE,
        };
        EGLConfig config = nullptr;
        EGLint configs = 0;
        const bool haveConfig = eglChooseConfig(display_, configAttributes, &config, 1, &configs) && configs > 0;
        const EGLint contextAttributes[] = {
            EGL_CONTEXT_MAJOR_VERSION, 3,
            EGL_CONTEXT_MINOR_VERSION, 3,
            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
            EGL_NONE,
        };
        // Surfaceless contexts need no config where EGL_KHR_no_config_context is there.
        context_ = eglCreateContext(display_, haveConfig ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT,
                                    contextAttributes);
        if (context_ == EGL_NO_CONTEXT) {
            const EGLint error = eglGetError();
            terminate();
            throw NoHeadlessGL("eglCreateContext failed for a 3.3 core context (" + eglErrorName(error) + ")");
        }
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
            const EGLint error = eglGetError();
            terminate();
            throw NoHeadlessGL("eglMakeCurrent without a surface failed (" + eglErrorName(error) + ")");
        }
        loadGl(reinterpret_cast<void* (*)(const char*)>(eglGetProcAddress), "EGL");
    }

    ~EglContextImpl() override { terminate(); }
    Backend backend() const override { return Backend::EGL; }

private:
    void terminate() {
        if (display_ == EGL_NO_DISPLAY) return;
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
        eglTerminate(display_);
        display_ = EGL_NO_DISPLAY;
        context_ = EGL_NO_CONTEXT;
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<OffscreenContext> createEglContext() { return std::make_unique<EglContextImpl>(); }

#else

std::unique_ptr<OffscreenContext> createEglContext() {
    throw NoHeadlessGL("this build has no EGL backend (CG_GL_BACKEND excluded it)");
}

#endif

}  // namespace cg::gl
