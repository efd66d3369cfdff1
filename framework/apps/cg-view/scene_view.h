#pragma once
// One implementation of the contract (a course module and its shaders) as the viewer
// draws it, on either path, through the framework's one render path (cg/render.h). The
// GL path keeps the last shaders that compiled: a shader saved with an error is
// reported and the previous program keeps drawing.
#include "cg/course.h"
#include "cg/render.h"
#include "cg/runtime_config.h"
#include "display.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cg::view {

class Implementation {
public:
    // shaderDir: a folder searched before the module's own for student shader files
    // (--shader-dir), or empty.
    Implementation(const RuntimeConfig& config, const ModuleInfo& module, std::string shaderDir, int threads);

    const std::string& name() const { return module_.name; }
    // The module's C++ functions (the software path, the lobe plot); loaded on first
    // use, throws cg::Error naming the library.
    const CourseModule& course();
    // The folders its shader files come from, for the hot-reload watch.
    std::vector<std::string> shaderFolders() const { return shaders_.folders(); }

    // Draws the scene into `target` at width x height; returns the error to show over
    // the view, or "" when there is none.
    std::string draw(RenderPath path, const Scene& scene, RenderTarget& target, int width, int height);

    // Shader files changed on disk: compiles them for `scene` in a fresh renderer and
    // switches to it if they compile; otherwise keeps the old one and the error.
    void shadersChanged(const Scene& scene);

    // The CG_TODOs the path's renderer has met so far (the module's C++, and on the GL
    // path the student shaders'), as cg-render lists them.
    std::vector<TodoHit> todos(RenderPath path) const;

    // The software path's interpolation: affine in screen space (slide 59's perspective
    // distortion) or perspective-correct, as graded. A change makes a fresh rasterizer.
    void setAffine(bool affine);
    bool affine() const { return affine_; }

private:
    std::unique_ptr<FrameRenderer> makeRenderer(RenderPath path);
    std::string drawGl(const Scene& scene, RenderTarget& target, int width, int height);
    std::string drawSoftware(const Scene& scene, RenderTarget& target, int width, int height);

    ModuleInfo module_;
    gl::ShaderSearch shaders_;
    int threads_;
    bool affine_ = false;
    std::unique_ptr<CourseModule> course_;
    std::unique_ptr<FrameRenderer> software_;
    std::unique_ptr<FrameRenderer> gl_;
    std::string reloadError_;        // the last hot reload's compile error, until one succeeds
    std::optional<Scene> lastGood_;  // the last scene gl_ drew without an error
    std::string brokenKey_;          // programs of this key failed; not retried every frame
    std::string brokenError_;
};

}  // namespace cg::view
