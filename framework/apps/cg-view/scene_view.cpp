#include "scene_view.h"

#include <glad/gl.h>

namespace cg::view {

const char* toString(RenderPath path) { return path == RenderPath::GL ? "GL" : "software"; }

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
    : config_(config), module_(module), shaderDir_(std::move(shaderDir)), threads_(threads) {}

const CourseModule& Implementation::course() {
    if (!course_) course_ = std::make_unique<CourseModule>(CourseModule::load(module_.library));
    return *course_;
}

gl::ShaderLibrary Implementation::library() const {
    if (shaderDir_.empty()) return gl::ShaderLibrary::forModule(config_, module_);
    std::vector<std::string> dirs{shaderDir_};
    dirs.insert(dirs.end(), module_.shaderDirs.begin(), module_.shaderDirs.end());
    std::set<std::string> names;
    const std::string prefix = "shaders/";
    for (const std::string& file : config_.studentFiles()) {
        if (file.rfind(prefix, 0) == 0) names.insert(file.substr(prefix.size()));
    }
    return gl::ShaderLibrary(dirs, config_.stubShaderDir(), config_.frameworkShaderDir(), names);
}

std::vector<std::string> Implementation::shaderFolders() const {
    std::vector<std::string> folders;
    if (!shaderDir_.empty()) folders.push_back(shaderDir_);
    folders.insert(folders.end(), module_.shaderDirs.begin(), module_.shaderDirs.end());
    folders.push_back(config_.stubShaderDir());
    folders.push_back(config_.frameworkShaderDir());
    return folders;
}

std::string Implementation::draw(RenderPath path, const Scene& scene, RenderTarget& target, int width, int height) {
    return path == RenderPath::GL ? drawGl(scene, target, width, height) : drawSoftware(scene, target, width, height);
}

std::string Implementation::drawGl(const Scene& scene, RenderTarget& target, int width, int height) {
    if (!gl_) gl_ = std::make_unique<gl::SceneRenderer>(library());
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    target.bind(width, height);
    const std::string key = programKey(scene);
    std::string error = brokenKey_ == key ? brokenError_ : std::string();
    if (error.empty()) {
        try {
            gl_->draw(scene, aspect);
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
    if (lastGood_) {
        Scene fallback = *lastGood_;
        fallback.camera = scene.camera;
        fallback.lights = scene.lights;
        try {
            gl_->draw(fallback, aspect);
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
        if (!software_) {
            raster::PipelineOptions options;
            options.threads = threads_;
            software_ = std::make_unique<raster::SoftwareRenderer>(course(), options);
        }
        target.upload(software_->render(scene, width, height));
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
    auto candidate = std::make_unique<gl::SceneRenderer>(library());
    RenderTarget scratch;
    scratch.bind(8, 8);
    try {
        candidate->draw(scene, 1.0f);
        gl_ = std::move(candidate);
        reloadError_.clear();
    } catch (const Error& e) {
        reloadError_ = e.what();
    }
}

std::vector<gl::GlslTodo> Implementation::glslTodos() const { return gl_ ? gl_->todos() : std::vector<gl::GlslTodo>{}; }

}  // namespace cg::view
