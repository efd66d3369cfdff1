// OSMesa: Mesa's off-screen renderer (llvmpipe). libOSMesa is opened at run time, not
// linked: it exports the gl* entry points itself, which would clash with libGL in a
// program that also opens a window, and Mesa 25.1 removed it, so a binary must run
// without it (falling back to EGL).
#include "cg/gl/context.h"

#include <cstdlib>
#include <dlfcn.h>

#ifdef CG_WITH_OSMESA
#include <GL/osmesa.h>
#endif

namespace cg::gl {

#ifdef CG_WITH_OSMESA
namespace {

struct OSMesaFunctions {
    decltype(&OSMesaCreateContextAttribs) createContextAttribs = nullptr;
    decltype(&OSMesaMakeCurrent) makeCurrent = nullptr;
    decltype(&OSMesaDestroyContext) destroyContext = nullptr;
    decltype(&OSMesaGetProcAddress) getProcAddress = nullptr;
};

const OSMesaFunctions& osmesa() {
    static const OSMesaFunctions functions = [] {
        OSMesaFunctions f;
        void* lib = nullptr;
        // $CG_OSMESA_LIBRARY names the library instead (one elsewhere; the tests name a
        // missing one to act out a Mesa without OSMesa, 25.1 and later).
        if (const char* env = std::getenv("CG_OSMESA_LIBRARY"); env && *env) {
            lib = dlopen(env, RTLD_NOW | RTLD_LOCAL);
        } else {
            for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
                if ((lib = dlopen(name, RTLD_NOW | RTLD_LOCAL))) break;
            }
        }
        if (!lib) return f;
        f.createContextAttribs =
            reinterpret_cast<decltype(f.createContextAttribs)>(dlsym(lib, "OSMesaCreateContextAttribs"));
        f.makeCurrent = reinterpret_cast<decltype(f.makeCurrent)>(dlsym(lib, "OSMesaMakeCurrent"));
        f.destroyContext = reinterpret_cast<decltype(f.destroyContext)>(dlsym(lib, "OSMesaDestroyContext"));
        f.getProcAddress = reinterpret_cast<decltype(f.getProcAddress)>(dlsym(lib, "OSMesaGetProcAddress"));
        return f;
    }();
    return functions;
}

class OSMesaContextImpl final : public OffscreenContext {
public:
    OSMesaContextImpl() {
        const OSMesaFunctions& f = osmesa();
        if (!f.createContextAttribs || !f.makeCurrent || !f.destroyContext || !f.getProcAddress) {
            throw NoHeadlessGL("libOSMesa.so.8 is not installed (Debian: libosmesa6)");
        }
        const int attributes[] = {
            OSMESA_FORMAT, OSMESA_RGBA,
            OSMESA_DEPTH_BITS, 24,
            OSMESA_STENCIL_BITS, 0,
            OSMESA_ACCUM_BITS, 0,
            OSMESA_PROFILE, OSMESA_CORE_PROFILE,
            OSMESA_CONTEXT_MAJOR_VERSION, 3,
            OSMESA_CONTEXT_MINOR_VERSION, 3,
            0,
        };
        context_ = f.createContextAttribs(attributes, nullptr);
        if (!context_) throw NoHeadlessGL("OSMesaCreateContextAttribs failed for a 3.3 core context");
        // Everything renders into framebuffer objects; the context's own buffer is a
        // token one.
        if (!f.makeCurrent(context_, buffer_, GL_UNSIGNED_BYTE, kSize, kSize)) {
            f.destroyContext(context_);
            throw NoHeadlessGL("OSMesaMakeCurrent failed");
        }
        loadGl(reinterpret_cast<void* (*)(const char*)>(f.getProcAddress), "OSMesa");
    }
    ~OSMesaContextImpl() override { osmesa().destroyContext(context_); }
    Backend backend() const override { return Backend::OSMesa; }

private:
    static constexpr int kSize = 4;
    OSMesaContext context_ = nullptr;
    unsigned char buffer_[kSize * kSize * 4] = {};
};

}  // namespace

std::unique_ptr<OffscreenContext> createOSMesaContext() { return std::make_unique<OSMesaContextImpl>(); }

#else

std::unique_ptr<OffscreenContext> createOSMesaContext() {
    throw NoHeadlessGL("this build has no OSMesa backend (configured without libosmesa6-dev)");
}

#endif

}  // namespace cg::gl
