#include "cg/gl/context.h"

#include <dlfcn.h>
#include <link.h>
#include <cstdlib>
#include <glad/gl.h>

namespace cg::gl {

Backend parseBackend(const std::string& text) {
    if (text == "auto" || text.empty()) return Backend::Auto;
    if (text == "osmesa") return Backend::OSMesa;
    if (text == "egl") return Backend::EGL;
    throw Error("unknown GL backend \"" + text + "\"; expected auto, osmesa or egl");
}

const char* toString(Backend backend) {
    switch (backend) {
        case Backend::OSMesa: return "osmesa";
        case Backend::EGL: return "egl";
        case Backend::Auto: break;
    }
    return "auto";
}

std::unique_ptr<OffscreenContext> OffscreenContext::create(Backend backend) {
    if (backend == Backend::Auto) {
        if (const char* env = std::getenv("CG_GL_BACKEND"); env && *env) backend = parseBackend(env);
    }
    if (backend == Backend::OSMesa) return createOSMesaContext();
    if (backend == Backend::EGL) return createEglContext();
    std::string reasons;
    try {
        return createOSMesaContext();
    } catch (const NoHeadlessGL& e) {
        reasons += std::string("OSMesa: ") + e.what();
    }
    try {
        return createEglContext();
    } catch (const NoHeadlessGL& e) {
        reasons += std::string("; EGL: ") + e.what();
    }
    throw NoHeadlessGL("no headless GL on this machine (" + reasons + ")");
}

void pinLoadedLibraries() {
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void*) {
            if (info->dlpi_name && info->dlpi_name[0] == '/') {
                dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
            }
            return 0;
        },
        nullptr);
}

std::string OffscreenContext::description() const {
    auto text = [](GLenum name) {
        const GLubyte* s = glGetString(name);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return text(GL_RENDERER) + " / " + text(GL_VERSION) + " (" + (backend() == Backend::EGL ? "EGL" : "OSMesa") + ")";
}

void OffscreenContext::loadGl(void* (*getProcAddress)(const char*), const char* backendName) {
    const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(getProcAddress));
    if (version == 0) throw NoHeadlessGL(std::string(backendName) + ": cannot load the GL functions");
    if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 33) {
        throw NoHeadlessGL(std::string(backendName) + ": OpenGL 3.3 core is needed, the context offers " +
                           std::to_string(GLAD_VERSION_MAJOR(version)) + "." +
                           std::to_string(GLAD_VERSION_MINOR(version)));
    }
}

}  // namespace cg::gl
