#pragma once
// One way to draw a scene, for every program that draws one (cg-render, the grader's
// worker, cg-view): the scene becomes a Frame (cg/frame.h) once, and the path the
// settings name draws it, GL with the student's shaders or the software rasterizer
// with the module's C++ stages. The result carries one list of the CG_TODOs reached,
// C++ and GLSL alike. docs/ARCHITECTURE.md ("Rendering a scene") shows the flow.
#include "cg/course.h"
#include "cg/frame.h"
#include "cg/gl/context.h"
#include "cg/gl/shader.h"
#include "cg/image.h"
#include "cg/raster/pipeline.h"
#include "cg/scene.h"

#include <memory>
#include <string>
#include <vector>

namespace cg {

namespace gl {
class SceneRenderer;
}

enum class RenderPath { GL, Software };
const char* toString(RenderPath path);  // "GL", "software"

struct RenderSettings {
    RenderPath path = RenderPath::GL;
    // GL path: the headless context renderScene creates, where the student shaders
    // are found, and one program per scene (specialize) or the uber-shader.
    gl::Backend backend = gl::Backend::Auto;
    gl::ShaderSearch shaders;
    bool specialize = true;
    // Software path: threads and interpolation.
    raster::PipelineOptions pipeline;
    // Told each step as it starts, with a fixed text ("creating the GL context",
    // "rendering"), for a caller that reports where a crash happened; may be null.
    void (*onStage)(const char* stage) = nullptr;
};

struct RenderResult {
    Image image;
    std::string device;          // the GL renderer's description, or "the software rasterizer"
    std::vector<TodoHit> todos;  // the module's C++ hits reached, then the student shaders' (function empty)
};

// The renderer of one implementation on one path, kept between frames: its GL programs
// and meshes (or the rasterizer's threads) stay. renderScene uses it for a single frame;
// cg-view keeps one per implementation and path.
class FrameRenderer {
public:
    // `module` must outlive the renderer; the GL path runs none of its code but reports
    // its CG_TODOs with the shaders'.
    FrameRenderer(const CourseModule& module, RenderSettings settings);
    ~FrameRenderer();
    FrameRenderer(const FrameRenderer&) = delete;
    FrameRenderer& operator=(const FrameRenderer&) = delete;

    const RenderSettings& settings() const { return settings_; }

    // Renders the frame at its size and hands the image back. The GL path needs a
    // current context and throws gl::ShaderError for shaders that do not compile.
    Image render(const Frame& frame);
    // GL path only: draws into the bound framebuffer with the current viewport (the
    // viewer's window), no read-back.
    void draw(const Frame& frame);

    // The CG_TODOs: the module's reached so far, then those in the student shaders of
    // the programs compiled so far.
    std::vector<TodoHit> todos() const;

private:
    const CourseModule& module_;
    RenderSettings settings_;
    std::unique_ptr<gl::SceneRenderer> gl_;
    std::unique_ptr<raster::SoftwareRenderer> software_;
};

// Renders `scene` at its image size on the path the settings name; the GL path creates
// its headless context (throws gl::NoHeadlessGL where there is none).
RenderResult renderScene(const Scene& scene, const CourseModule& module, const RenderSettings& settings);

}  // namespace cg
