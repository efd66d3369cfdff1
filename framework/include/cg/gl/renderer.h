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
#include <vector>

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

// A measured table (cg::BrdfTable) as the GL_RGB32F 3D texture that cg/brdf_table.glsl
// reads: every node one texel, x over Δφ (k), y over θo (j), z over θi (i), the table's own
// order; the i > j half (NaN in the table) filled by reciprocity, so that the trilinear
// filter never mixes in a NaN; linear filtering, clamped edges, no mipmaps. Needs a current
// context; the caller deletes the texture. Throws cg::Error for a table under 2 x 2 nodes.
// The renderer and the grader's A4G1 tests upload with this one function.
inline constexpr int kBrdfTableUnit = 1;  // its texture unit: unit 0 is left to 2D textures
unsigned uploadBrdfTable(const BrdfTable& table, int unit = kBrdfTableUnit);
// Binds `texture` (of `table`) on `unit` and sets the program's uBrdfTable, uBrdfThetaCount
// and uBrdfPhiCount; the program must be in use.
void bindBrdfTable(unsigned program, unsigned texture, const BrdfTable& table, int unit = kBrdfTableUnit);

// The environment light's maps (cg/environment_light.h): the arrays of its sharp and of
// its blurred levels, on units of their own.
inline constexpr int kEnvironmentSharpUnit = 2;
inline constexpr int kEnvironmentBlurredUnit = 3;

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
    struct GpuTable;
    struct GpuEnvironment;
    const Program& program(const Frame& frame, const FrameObject& object);
    const GpuMesh& mesh(const std::shared_ptr<const Mesh>& mesh, bool perTriangle);
    // A Tabulated object's table as a 3D texture, uploaded once per table.
    const GpuTable& table(const FrameObject& object);
    // The scene's environment light as textures, uploaded once per environment.
    const GpuEnvironment& environment(const std::shared_ptr<const EnvironmentLight>& source);

    ShaderLibrary library_;
    RendererOptions options_;
    std::map<std::string, std::unique_ptr<Program>> programs_;
    std::map<std::pair<const Mesh*, bool>, std::unique_ptr<GpuMesh>> meshes_;
    std::map<const BrdfTable*, std::unique_ptr<GpuTable>> tables_;  // tables a frame object owns
    std::vector<std::unique_ptr<GpuTable>> transientTables_;       // the others, for one draw
    std::map<const EnvironmentLight*, std::unique_ptr<GpuEnvironment>> environments_;
};

}  // namespace cg::gl
