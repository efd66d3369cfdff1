#pragma once
// Draws a Frame (cg/frame.h) with OpenGL 3.3 core. Each object's program is chosen by
// its reflection model and shading mode and specialised for the frame's lights
// (framework/shaders/cg/README.md documents what the shaders are fed).
#include "cg/frame.h"
#include "cg/gl/shader.h"
#include "cg/image.h"
#include "cg/scene.h"

#include <map>
#include <memory>

namespace cg::gl {

// An offscreen render target: linear float colour (no quantisation before the grader
// sees it) and a 24-bit depth buffer.
class Framebuffer {
public:
    Framebuffer(int width, int height);
    ~Framebuffer();
    Framebuffer(const Framebuffer&) = delete;
    Framebuffer& operator=(const Framebuffer&) = delete;

    void bind() const;
    Image read() const;  // upright (row 0 at the top)
    int width() const { return width_; }
    int height() const { return height_; }

private:
    int width_, height_;
    unsigned framebuffer_ = 0, colour_ = 0, depth_ = 0;
};

struct RendererOptions {
    // Compile each program for what the scene uses: its reflection model, its light
    // counts (a scene pays only for what it uses). false: one "uber-shader" per shading mode that carries every
    // model and up to kMaxDynamicLights lights of each kind, chosen by uniforms at run
    // time (what bench/ compares against).
    bool specialize = true;
};

inline constexpr int kMaxDynamicLights = 8;

class SceneRenderer {
public:
    explicit SceneRenderer(ShaderLibrary library, RendererOptions options = {});
    ~SceneRenderer();
    SceneRenderer(const SceneRenderer&) = delete;
    SceneRenderer& operator=(const SceneRenderer&) = delete;

    // Renders the frame at its size into an offscreen framebuffer and reads it back.
    // Needs a current context. Throws ShaderError for a shader that does not compile,
    // cg::Error for what the GL path cannot draw.
    Image render(const Frame& frame);
    // The frame of the scene at its own image size.
    Image render(const Scene& scene) { return render(makeFrame(scene)); }

    // Draws into the bound framebuffer with the current viewport (for the viewer).
    void draw(const Frame& frame);

    // The CG_TODOs in the student shaders of the programs used so far.
    std::vector<TodoHit> todos() const;
    // Forgets every compiled program (a shader file changed on disk).
    void reloadShaders();

private:
    struct Program;
    struct GpuMesh;
    const Program& program(const Frame& frame, const FrameObject& object);
    const GpuMesh& mesh(const std::shared_ptr<const Mesh>& mesh, bool perTriangle);

    ShaderLibrary library_;
    RendererOptions options_;
    std::map<std::string, std::unique_ptr<Program>> programs_;
    std::map<std::pair<const Mesh*, bool>, std::unique_ptr<GpuMesh>> meshes_;
};

}  // namespace cg::gl
