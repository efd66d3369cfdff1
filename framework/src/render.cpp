#include "cg/render.h"

#include "cg/gl/renderer.h"

namespace cg {

const char* toString(RenderPath path) { return path == RenderPath::GL ? "GL" : "software"; }

FrameRenderer::FrameRenderer(const CourseModule& module, RenderSettings settings)
    : module_(module), settings_(std::move(settings)) {
    if (settings_.path == RenderPath::GL) {
        gl::RendererOptions options;
        options.specialize = settings_.specialize;
        gl_ = std::make_unique<gl::SceneRenderer>(gl::ShaderLibrary(settings_.shaders), options);
    } else {
        software_ = std::make_unique<raster::SoftwareRenderer>(module_, settings_.pipeline);
    }
}

FrameRenderer::~FrameRenderer() = default;

Image FrameRenderer::render(const Frame& frame) {
    return gl_ ? gl_->render(frame) : software_->render(frame);
}

void FrameRenderer::draw(const Frame& frame) {
    if (!gl_) throw Error("the software path renders an image; it does not draw into a framebuffer");
    gl_->draw(frame);
}

std::vector<TodoHit> FrameRenderer::todos() const {
    std::vector<TodoHit> all = module_.todos();
    if (gl_) {
        const std::vector<TodoHit> shaders = gl_->todos();
        all.insert(all.end(), shaders.begin(), shaders.end());
    }
    return all;
}

RenderResult renderScene(const Scene& scene, const CourseModule& module, const RenderSettings& settings) {
    auto stage = [&settings](const char* what) {
        if (settings.onStage) settings.onStage(what);
    };
    RenderResult result;
    const Frame frame = makeFrame(scene);
    if (settings.path == RenderPath::Software) {
        FrameRenderer renderer(module, settings);
        stage("rendering (software)");
        result.image = renderer.render(frame);
        result.device = "the software rasterizer";
        result.todos = renderer.todos();
        return result;
    }
    stage("creating the GL context");
    const std::unique_ptr<gl::OffscreenContext> context = gl::OffscreenContext::create(settings.backend);
    FrameRenderer renderer(module, settings);
    stage("rendering");
    result.image = renderer.render(frame);
    result.device = context->description();
    result.todos = renderer.todos();
    return result;
}

}  // namespace cg
