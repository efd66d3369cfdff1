#include "scene_view.h"

#include <glad/gl.h>

namespace cg::view {

namespace {

// What decides which programs a scene needs: each object's model and shading mode, and
// the light counts. A draw that failed to compile is retried only when this changes (or
// the files do), not at every frame.
std::string programKey(const Scene& scene) {
    std::string key = std::to_string(scene.lights.size()) + ":";
    for (const SceneObject& object : scene.objects) {
        key += toString(scene.materials.at(static_cast<size_t>(object.material)).model);
        key += "/";
        key += toString(object.shading);
        key += ";";
    }
    return key;
}

void clearTo(glm::vec3 colour) {
    glClearColor(colour.r, colour.g, colour.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

}  // namespace

Implementation::Implementation(const RuntimeConfig& config, const ModuleInfo& module, std::string shaderDir,
                               int threads)
    : module_(module), shaders_(gl::shaderSearch(config, module, shaderDir)), threads_(threads) {}

const CourseModule& Implementation::course() {
    if (!course_) course_ = std::make_unique<CourseModule>(CourseModule::load(module_.library));
    return *course_;
}

std::unique_ptr<FrameRenderer> Implementation::makeRenderer(RenderPath path) {
    RenderSettings settings;
    settings.path = path;
    settings.shaders = shaders_;
    settings.pipeline.threads = threads_;
    settings.pipeline.interpolation = affine_ ? raster::Interpolation::Affine : raster::Interpolation::Perspective;
    return std::make_unique<FrameRenderer>(course(), settings);
}

void Implementation::setAffine(bool affine) {
    if (affine == affine_) return;
    affine_ = affine;
    software_.reset();
}

std::string Implementation::draw(RenderPath path, const Scene& scene, RenderTarget& target, int width, int height) {
    // The GL path draws straight into the view's target; the software path's image is
    // uploaded into it.
    return path == RenderPath::GL ? drawGl(scene, target, width, height) : drawSoftware(scene, target, width, height);
}

std::string Implementation::drawGl(const Scene& scene, RenderTarget& target, int width, int height) {
    target.bind(width, height);
    const std::string key = programKey(scene);
    std::string error = brokenKey_ == key ? brokenError_ : std::string();
    if (error.empty()) {
        try {
            if (!gl_) gl_ = makeRenderer(RenderPath::GL);
            gl_->draw(makeFrame(scene, width, height));
            lastGood_ = scene;
            return reloadError_;
        } catch (const Error& e) {
            error = e.what();
            brokenKey_ = key;
            brokenError_ = error;
        }
    }
    // The last scene that drew, seen from the current camera and lights: what the
    // student had before the change that broke.
    target.bind(width, height);
    if (gl_ && lastGood_) {
        Scene fallback = *lastGood_;
        fallback.camera = scene.camera;
        fallback.lights = scene.lights;
        try {
            gl_->draw(makeFrame(fallback, width, height));
        } catch (const Error&) {
            clearTo(scene.background);
        }
    } else {
        clearTo(scene.background);
    }
    return error;
}

std::string Implementation::drawSoftware(const Scene& scene, RenderTarget& target, int width, int height) {
    try {
        if (!software_) software_ = makeRenderer(RenderPath::Software);
        target.upload(software_->render(makeFrame(scene, width, height)));
        return "";
    } catch (const Error& e) {
        target.bind(width, height);
        clearTo(scene.background);
        return e.what();
    }
}

void Implementation::shadersChanged(const Scene& scene) {
    brokenKey_.clear();
    brokenError_.clear();
    if (!gl_) return;  // nothing compiled yet: the next draw reads the files anyway
    RenderTarget scratch;
    scratch.bind(8, 8);
    try {
        std::unique_ptr<FrameRenderer> candidate = makeRenderer(RenderPath::GL);
        candidate->draw(makeFrame(scene, 8, 8));
        gl_ = std::move(candidate);
        reloadError_.clear();
    } catch (const Error& e) {
        reloadError_ = e.what();
    }
}

std::vector<TodoHit> Implementation::todos(RenderPath path) const {
    const FrameRenderer* renderer = path == RenderPath::GL ? gl_.get() : software_.get();
    return renderer ? renderer->todos() : std::vector<TodoHit>{};
}

}  // namespace cg::view
