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
    const Frame frame = makeFrame(scene);
    // The GL path draws into a headless context that lives for the render.
    std::unique_ptr<gl::OffscreenContext> context;
    if (settings.path == RenderPath::GL) {
        stage("creating the GL context");
        context = gl::OffscreenContext::create(settings.backend);
    }
    FrameRenderer renderer(module, settings);
    stage(context ? "rendering" : "rendering (software)");
    RenderResult result;
    result.image = renderer.render(frame);
    result.device = context ? context->description() : "the software rasterizer";
    result.todos = renderer.todos();
    return result;
}

}  // namespace cg
