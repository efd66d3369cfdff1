#include "app.h"
#include "material_match.h"

#include "cg/error.h"
#include "cg/reflection_models.h"

#include <GLFW/glfw3.h>
#include <algorithm>
#include <cmath>
#include <glm/trigonometric.hpp>
#include <csignal>
#include <filesystem>
#include <cstdio>
#include <glad/gl.h>
#include <imgui.h>
#include <set>

namespace cg::view {

namespace {

volatile std::sig_atomic_t stopRequested = 0;

constexpr float kRadiansPerPixel = 0.01f;
constexpr int kPanelWidth = 390;  // pixels, at the right; the views share the rest

// M steps through the models in the order of their list (cg/reflection_models.h).
ReflectionModel nextModel(ReflectionModel model, int step) {
    const int count = static_cast<int>(kReflectionModelCount);
    int i = 0;
    while (i < count && kReflectionModels[i].model != model) ++i;
    return kReflectionModels[((i + step) % count + count) % count].model;
}

Compare parseCompare(const std::string& text) {
    if (text == "models") return Compare::Models;
    if (text == "impl") return Compare::Implementations;
    if (text == "path") return Compare::Paths;
    if (text == "none") return Compare::None;
    throw Error("--compare " + text + ": expected none, models, impl or path");
}

// The light the mouse moves: the first point light, else the first directional one.
Light* movableLight(Scene& scene) {
    for (Light& light : scene.lights) {
        if (light.type == Light::Type::Point) return &light;
    }
    return scene.lights.empty() ? nullptr : &scene.lights.front();
}

}  // namespace

void requestStop(int) { stopRequested = 1; }

App::App(const Options& options)
    : options_(options),
      config_(RuntimeConfig::load()),
      loaded_(loadScene(options.scenePath)),
      scene_(loaded_),
      // --size scene (0 x 0 here): the window at the scene's image size, so that with
      // --no-ui it shows what cg-render writes, pixel for pixel.
      window_(options.width > 0 ? options.width : loaded_.width, options.height > 0 ? options.height : loaded_.height,
              "cg-view: " + displayPath(options.scenePath)),
      tables_(config_.sourceDir + "/data") {
    impl_ = config_.module(options.impl).name;  // throws, listing the known names
    path_ = options.path == "software" ? RenderPath::Software : RenderPath::GL;
    compare_ = parseCompare(options.compare);
    compareImpl_ = options.compareImpl;
    if (compare_ == Compare::Implementations && !config_.hasModule(compareImpl_)) {
        throw Error("--compare impl: this build has no \"" + compareImpl_ +
                    "\" implementation (the solutions exist only in a staff build, where solutions/ is)");
    }
    if (!options.model.empty()) {
        ReflectionModel model;
        if (!parseReflectionModel(options.model, model)) throw Error("--model " + options.model + ": no such model");
        for (SceneMaterial& m : scene_.materials) m.model = model;
    }
    if (!options.shading.empty()) {
        ShadingMode mode;
        if (!parseShadingMode(options.shading, mode)) throw Error("--shading " + options.shading + ": expected flat, gouraud or phong");
        for (SceneObject& o : scene_.objects) o.shading = mode;
    }
    if (!options.compareModel.empty()) {
        if (!parseReflectionModel(options.compareModel, compareModel_)) {
            throw Error("--compare-model " + options.compareModel + ": no such model");
        }
    } else if (!scene_.materials.empty()) {
        compareModel_ = nextModel(scene_.materials.front().model, 1);
    }
    // The right view's own parameters: a copy of the left's, then matched, then --right's.
    if ((options.match || !options.rightParams.empty()) && compare_ != Compare::Models) {
        throw Error("--match and --right set the right view's material: they need --compare models");
    }
    if (compare_ == Compare::Models) startRight();
    if (options.match) matchRight();
    if (!options.rightParams.empty()) {
        for (int m : selectedMaterials()) applyParams(options.rightParams, right_[static_cast<size_t>(m)].params);
    }
    showUi_ = !options.noUi;
    for (const std::string& panel : options.panels) {
        if (panel == "sh") sh_.open = true;
        else if (panel == "poi") poi_.open = true;
        else if (panel == "lobe3d") lobe3d_.open = true;
        else if (panel == "profile") profile_.open = true;
        else throw Error("--panel " + panel + ": expected poi, sh, lobe3d or profile");
    }
    // The scene's own tables are offered beside data/'s, and the first of them is what
    // the plane of incidence shows unless --table says otherwise.
    int sceneTable = -1;
    for (const SceneMaterial& m : loaded_.materials) {
        if (m.table) {
            const int index = tables_.add(m.table);
            if (sceneTable < 0) sceneTable = index;
        }
    }
    if (!options.table.empty()) poi_.table = findTable(options.table);
    else if (sceneTable >= 0) poi_.table = sceneTable;
    if (options.thetaI >= 0.0f) {
        if (options.thetaI > 89.0f) throw Error("--theta-i " + std::to_string(options.thetaI) + ": expected 0 to 89 degrees");
        poi_.thetaIDegrees = options.thetaI;
    }
    if (!options.fitModel.empty()) poi_.fitModel = parseFitModel(options.fitModel);
    // ImGui measures a window that sizes itself on its first frame and shows it from the
    // second: a one-frame screenshot would miss the panels.
    if (options_.frames == 1 && (poi_.open || sh_.open || lobe3d_.open || profile_.open)) options_.frames = 2;
    affine_ = options.affine;
    if (options.shOrder >= 0) {
        if (options.shOrder > kShMaxOrder) {
            throw Error("--sh-order " + std::to_string(options.shOrder) + ": expected 0 to " + std::to_string(kShMaxOrder));
        }
        sh_.order = options.shOrder;
    }
    if (!options.shEnvironment.empty() && !parseShEnvironment(options.shEnvironment, sh_.environment)) {
        throw Error("--sh-environment " + options.shEnvironment + ": expected sky or sun");
    }
    resetView();

    // Every implementation the panel offers; the watch covers all their shader folders.
    std::vector<std::string> folders;
    for (const std::string& name : implementationNames()) {
        for (const std::string& folder : implementation(name).shaderFolders()) {
            if (std::find(folders.begin(), folders.end(), folder) == folders.end()) folders.push_back(folder);
        }
    }
    watch_ = std::make_unique<ShaderWatch>(folders);
    std::printf("cg-view: %s on %s\n", displayPath(options.scenePath).c_str(), window_.glDescription().c_str());
    std::fflush(stdout);
}

// A table by the name of one in data/ ("rough_gold") or by its file; read at once, so
// that a bad file is named before the window shows anything.
int App::findTable(const std::string& nameOrPath) {
    int index = -1;
    for (size_t i = 0; i < tables_.files().size(); ++i) {
        if (TableLibrary::name(tables_.files()[i]) == nameOrPath) index = static_cast<int>(i);
    }
    if (index < 0) {
        if (!std::filesystem::is_regular_file(nameOrPath)) {
            std::string known;
            for (const std::string& file : tables_.files()) known += (known.empty() ? "" : ", ") + TableLibrary::name(file);
            throw Error("--table " + nameOrPath + ": no such file, nor a table of data/ (" +
                        (known.empty() ? std::string("it has none") : known) + ")");
        }
        index = tables_.add(nameOrPath);
    }
    tables_.table(index);
    return index;
}

// A material switched to "tabulated" (the model menu, M, --model, the right view of
// --compare models) gets the table the plane-of-incidence panel shows, so that it never
// draws black for want of one; every other model's Material::table is null, as the
// scene loader leaves it.
void App::attachTables(Scene& scene) {
    for (SceneMaterial& m : scene.materials) {
        if (m.model != ReflectionModel::Tabulated) {
            m.params.table = nullptr;
            continue;
        }
        if (!m.table && !tables_.files().empty()) {
            try {
                m.table = tables_.sceneTable(std::clamp(poi_.table, 0, static_cast<int>(tables_.files().size()) - 1));
            } catch (const Error& e) {
                // A broken file in data/: the material stays black, the message says why.
                report(0, e.what());
            }
        }
        m.params.table = m.table ? &m.table->view : nullptr;
    }
}

std::vector<std::string> App::implementationNames() const {
    std::vector<std::string> names;
    for (const char* name : {"submission", "solution", "stubs"}) {
        if (config_.hasModule(name)) names.push_back(name);
    }
    if (std::find(names.begin(), names.end(), impl_) == names.end()) names.push_back(impl_);
    return names;
}

Implementation& App::implementation(const std::string& name) {
    auto& slot = impls_[name];
    if (!slot) {
        const std::string shaderDir = name == impl_ ? options_.shaderDir : std::string();
        slot = std::make_unique<Implementation>(config_, config_.module(name), shaderDir, options_.threads);
    }
    return *slot;
}

// ---------------------------------------------------------------------------
// Editing

std::vector<int> App::selectedObjects() const {
    std::vector<int> objects;
    for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
        if (selected_ < 0 || selected_ == i) objects.push_back(i);
    }
    return objects;
}

std::vector<int> App::selectedMaterials() const {
    std::vector<int> materials;
    for (int i : selectedObjects()) {
        const int m = scene_.objects[static_cast<size_t>(i)].material;
        if (std::find(materials.begin(), materials.end(), m) == materials.end()) materials.push_back(m);
    }
    return materials;
}

void App::setModel(ReflectionModel model) {
    for (int m : selectedMaterials()) editedMaterials()[static_cast<size_t>(m)].model = model;
}

std::vector<SceneMaterial>& App::editedMaterials() {
    return compare_ == Compare::Models && editRight_ && !right_.empty() ? right_ : scene_.materials;
}

void App::startRight() {
    right_ = scene_.materials;
    for (int m : selectedMaterials()) right_[static_cast<size_t>(m)].model = compareModel_;
}

// Throws, naming the pair, where a selected material's two models have no mapping.
void App::matchRight() {
    for (int i : selectedMaterials()) {
        const SceneMaterial& left = scene_.materials[static_cast<size_t>(i)];
        SceneMaterial& right = right_[static_cast<size_t>(i)];
        right.params = matchMaterial(left.model, left.params, right.model);
    }
    // For scripts and tests: what the right side became.
    const std::vector<int> selected = selectedMaterials();
    if (!selected.empty()) {
        const SceneMaterial &left = scene_.materials[static_cast<size_t>(selected.front())],
                            &right = right_[static_cast<size_t>(selected.front())];
        std::printf("cg-view: right matched to the left: %s %s\n", toString(right.model),
                    differingParams(right.model, right.params, left.model, left.params).c_str());
        std::fflush(stdout);
    }
}

void App::setShading(ShadingMode mode) {
    for (int i : selectedObjects()) scene_.objects[static_cast<size_t>(i)].shading = mode;
}

void App::resetView() {
    scene_.camera = loaded_.camera;
    scene_.lights = loaded_.lights;
    orbit_ = Orbit::through(loaded_.camera.eye, loaded_.camera.target, loaded_.camera.up);
    cameraMoved_ = false;
    if (Light* light = movableLight(scene_)) {
        const glm::vec3 p = light->type == Light::Type::Point
                                ? light->position
                                : scene_.camera.target - glm::normalize(light->direction) * orbit_.distance;
        lightOrbit_ = Orbit::through(p, scene_.camera.target, scene_.camera.up);
    }
}

// Until the camera is dragged, exactly the scene's camera: the first frames match
// cg-render's image of the scene to the last bit the driver allows. A view narrower
// than the scene's image (side by side, a tall window) widens the vertical field of
// view, so that what the scene's author framed stays in view.
Camera App::camera(float viewAspect) const {
    Camera camera = cameraMoved_ ? orbitCamera(scene_.camera, orbit_) : scene_.camera;
    const float sceneAspect = static_cast<float>(scene_.width) / static_cast<float>(scene_.height);
    if (viewAspect < sceneAspect) {
        const float halfWidth = std::tan(glm::radians(camera.fovY) * 0.5f) * sceneAspect;
        camera.fovY = glm::degrees(2.0f * std::atan(halfWidth / viewAspect));
    }
    return camera;
}

void App::moveLight(float dx, float dy) {
    Light* light = movableLight(scene_);
    if (!light) return;
    lightOrbit_.rotate(dx, dy);
    if (light->type == Light::Type::Point) {
        light->position = lightOrbit_.position();
    } else {
        light->direction = glm::normalize(lightOrbit_.target - lightOrbit_.position());
    }
}

// ---------------------------------------------------------------------------
// Input

void App::handleMouse() {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureMouse) return;
    const bool shift = io.KeyShift;
    const float dx = io.MouseDelta.x * kRadiansPerPixel, dy = io.MouseDelta.y * kRadiansPerPixel;
    if (io.MouseDown[0] && !shift && (dx != 0.0f || dy != 0.0f)) {
        orbit_.rotate(dx, dy);
        cameraMoved_ = true;
    }
    if ((io.MouseDown[1] || (io.MouseDown[0] && shift)) && (dx != 0.0f || dy != 0.0f)) moveLight(dx, dy);
    if (io.MouseWheel != 0.0f) {
        orbit_.zoom(io.MouseWheel);
        cameraMoved_ = true;
    }
}

void App::handleKeys() {
    GLFWwindow* w = window_.handle();
    auto pressed = [&](int key) {
        const bool down = glfwGetKey(w, key) == GLFW_PRESS;
        const bool was = keyWasDown_[key];
        keyWasDown_[key] = down;
        return down && !was;
    };
    const bool typing = ImGui::GetIO().WantCaptureKeyboard;
    const bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    // Every key is polled each frame (even while typing) so that its edge is not
    // mistaken for a new press afterwards.
    const bool model = pressed(GLFW_KEY_M), shading = pressed(GLFW_KEY_S), path = pressed(GLFW_KEY_G),
               compare = pressed(GLFW_KEY_C), tab = pressed(GLFW_KEY_TAB), reset = pressed(GLFW_KEY_R),
               hide = pressed(GLFW_KEY_H), shot = pressed(GLFW_KEY_P) | pressed(GLFW_KEY_F12),
               quit = pressed(GLFW_KEY_ESCAPE) | pressed(GLFW_KEY_Q), affine = pressed(GLFW_KEY_A);
    const bool nextDemo = pressed(GLFW_KEY_PAGE_DOWN), previousDemo = pressed(GLFW_KEY_PAGE_UP);
    if (typing) return;
    const std::vector<int> materials = selectedMaterials();
    if (model && !materials.empty()) {
        setModel(nextModel(editedMaterials()[static_cast<size_t>(materials.front())].model, shift ? -1 : 1));
    }
    if (shading && !selectedObjects().empty()) {
        const ShadingMode mode = scene_.objects[static_cast<size_t>(selectedObjects().front())].shading;
        setShading(mode == ShadingMode::Flat ? ShadingMode::Gouraud
                   : mode == ShadingMode::Gouraud ? ShadingMode::Phong : ShadingMode::Flat);
    }
    if (path) path_ = path_ == RenderPath::GL ? RenderPath::Software : RenderPath::GL;
    // Affine interpolation is the rasterizer's (GL always interpolates perspective-correct):
    // turning it on shows it on the software path.
    if (affine) {
        affine_ = !affine_;
        if (affine_) path_ = RenderPath::Software;
    }
    if (compare) {
        const bool haveOther = config_.hasModule(compareImpl_) && compareImpl_ != impl_;
        compare_ = compare_ == Compare::None ? Compare::Models
                   : compare_ == Compare::Models ? (haveOther ? Compare::Implementations : Compare::Paths)
                   : compare_ == Compare::Implementations ? Compare::Paths : Compare::None;
    }
    if (tab) {
        const int count = static_cast<int>(scene_.objects.size());
        selected_ = selected_ + 1 >= count ? -1 : selected_ + 1;
    }
    if (reset) resetView();
    if (hide) showUi_ = !showUi_;
    if (shot) screenshotRequested_ = true;
    if (quit) window_.requestClose();
    // The demo list lives in main(), which opens the next scene in a fresh App.
    if (options_.demo && (nextDemo || previousDemo)) {
        demoStep_ = nextDemo ? 1 : -1;
        window_.requestClose();
    }
}

// ---------------------------------------------------------------------------
// Drawing

std::vector<App::View> App::views(int fbWidth, int fbHeight) const {
    auto* self = const_cast<App*>(this);  // implementations are made on first use
    Scene base = scene_;
    base.camera = camera(viewRect(0, compare_ == Compare::None ? 1 : 2, fbWidth, fbHeight).aspect());
    const std::string model = scene_.materials.empty() ? "" : toString(scene_.materials.front().model);
    std::vector<View> views;
    const auto pathName = [this](RenderPath path) {
        return std::string(toString(path)) + (path == RenderPath::Software && affine_ ? " (affine)" : "");
    };
    views.push_back({&self->implementation(impl_), path_, base, impl_ + " | " + pathName(path_)});
    View right = views.front();
    switch (compare_) {
        case Compare::None: return views;
        case Compare::Models:
            right.scene.materials = right_;  // run() starts it before the first such frame
            break;
        case Compare::Implementations:
            right.impl = &self->implementation(compareImpl_);
            break;
        case Compare::Paths:
            right.path = path_ == RenderPath::GL ? RenderPath::Software : RenderPath::GL;
            break;
    }
    self->attachTables(right.scene);
    right.label = right.impl->name() + " | " + pathName(right.path);
    // Each side's model and, on a second line, the parameters in which it differs from the
    // other side (of the first selected material, as the panel shows it).
    if (compare_ == Compare::Models && !selectedMaterials().empty()) {
        const size_t i = static_cast<size_t>(selectedMaterials().front());
        const SceneMaterial &l = scene_.materials[i], &r = right_[i];
        const std::string leftDiffers = differingParams(l.model, l.params, r.model, r.params),
                          rightDiffers = differingParams(r.model, r.params, l.model, l.params);
        views.front().label += std::string(" | ") + toString(l.model) + (leftDiffers.empty() ? "" : "\n" + leftDiffers);
        right.label += std::string(" | ") + toString(r.model) + (rightDiffers.empty() ? "" : "\n" + rightDiffers);
    }
    views.push_back(right);
    return views;
}

int App::panelWidth(int fbWidth) const { return showUi_ ? std::min(kPanelWidth, fbWidth / 2) : 0; }

Rect App::viewRect(int side, int sides, int fbWidth, int fbHeight) const {
    const int width = (fbWidth - panelWidth(fbWidth)) / sides;
    return Rect{side * width, 0, width, fbHeight};
}

void App::reloadIfChanged(const std::vector<View>& views) {
    if (!watch_->changed()) return;
    for (const View& view : views) {
        if (view.path == RenderPath::GL) view.impl->shadersChanged(view.scene);
    }
    std::printf("cg-view: shader files changed, recompiled\n");
    std::fflush(stdout);
}

void App::report(int side, const std::string& error) {
    errors_[side] = error;
    if (error == printed_[side]) return;
    printed_[side] = error;
    if (!error.empty()) {
        std::fprintf(stderr, "cg-view: %s\n", error.c_str());
    } else {
        std::printf("cg-view: view %d draws again without errors\n", side + 1);
        std::fflush(stdout);
    }
}

void App::drawViews(std::vector<View>& views, int fbWidth, int fbHeight) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fbWidth, fbHeight);
    glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    const int sides = static_cast<int>(views.size());
    for (int side = 0; side < sides; ++side) {
        View& view = views[static_cast<size_t>(side)];
        const Rect rect = viewRect(side, sides, fbWidth, fbHeight);
        if (rect.width <= 0 || rect.height <= 0) continue;
        view.impl->setAffine(affine_);
        // The GL path draws into the window itself where its back buffer encodes sRGB
        // (display.h); the software path's image goes through the target.
        const bool direct = view.path == RenderPath::GL && window_.srgbBackBuffer();
        if (direct) targets_[side].drawIntoWindow(rect);
        report(side, view.impl->draw(view.path, view.scene, targets_[side], rect.width, rect.height));
        times_.mark(FrameStage::Scene);
        if (direct) targets_[side].release();
        else presenter_.present(targets_[side].texture(), rect, view.path == RenderPath::Software);
        times_.mark(FrameStage::Present);
    }
    // The profile reads the left view's pixels before any panel is drawn over them.
    const Rect left = viewRect(0, sides, fbWidth, fbHeight);
    profile_.capture(left.x, left.y, left.width, left.height);
    for (int side = sides; side < 2; ++side) report(side, "");
}

void App::drawOverlays(const std::vector<View>& views) {
    int fbWidth, fbHeight;
    window_.framebufferSize(fbWidth, fbHeight);
    const ImVec2 scale(ImGui::GetIO().DisplayFramebufferScale);
    const int sides = static_cast<int>(views.size());
    for (int side = 0; side < sides; ++side) {
        const Rect rect = viewRect(side, sides, fbWidth, fbHeight);
        const ImVec2 topLeft(static_cast<float>(rect.x) / scale.x, 0.0f);
        const float width = static_cast<float>(rect.width) / scale.x;
        if (showUi_) {
            ImGui::GetForegroundDrawList()->AddText(ImVec2(topLeft.x + 8.0f, 6.0f), IM_COL32(230, 230, 230, 255),
                                                    views[static_cast<size_t>(side)].label.c_str());
        }
        // What the student is to implement, under the label; the compile error at the
        // bottom, where it hides least of the view (display.h).
        const View& view = views[static_cast<size_t>(side)];
        const float height = static_cast<float>(rect.height) / scale.y;
        // --no-ui is the picture alone.
        // Under the label, which side by side of two models is two lines.
        const float todoY = 11.0f + ImGui::CalcTextSize(view.label.c_str()).y;
        if (showUi_) drawTodoBar(view.impl->todos(view.path), topLeft.x, todoY, width, side);
        drawErrorBar(errors_[side], topLeft.x, 0.0f, width, height, errorExpanded_[side], side);
    }
    // The demo's slide and what to look at, across the views' bottom, where the audience
    // reads it with the picture (an error strip, drawn in the same place, wins: it is the
    // thing to fix).
    const bool anyError = !errors_[0].empty() || !errors_[1].empty();
    if (showUi_ && !options_.caption.empty() && !anyError) {
        const float viewsWidth = static_cast<float>(fbWidth - panelWidth(fbWidth)) / scale.x;
        const float bottom = static_cast<float>(fbHeight) / scale.y;
        ImDrawList* list = ImGui::GetForegroundDrawList();
        const float wrap = viewsWidth - 16.0f;
        const ImVec2 text = ImGui::CalcTextSize(options_.caption.c_str(), nullptr, false, wrap);
        list->AddRectFilled(ImVec2(0.0f, bottom - text.y - 12.0f), ImVec2(viewsWidth, bottom), IM_COL32(0, 0, 0, 190));
        list->AddText(nullptr, 0.0f, ImVec2(8.0f, bottom - text.y - 6.0f), IM_COL32(240, 240, 240, 255),
                      options_.caption.c_str(), nullptr, wrap);
    }
}

// Over the left view, at its bottom right, clear of the panel and of the 3D lobe.
void App::drawProfile(int fbWidth, int fbHeight, int sides) {
    if (!profile_.open) return;
    const ImVec2 scale(ImGui::GetIO().DisplayFramebufferScale);
    const Rect left = viewRect(0, sides, fbWidth, fbHeight);
    const float viewWidth = static_cast<float>(left.width) / scale.x, viewHeight = static_cast<float>(left.height) / scale.y;
    const float width = std::min(440.0f, viewWidth - 16.0f);
    profile_.draw(viewWidth - width - 8.0f, std::max(28.0f, viewHeight - 350.0f), width,
                  static_cast<float>(left.x) / scale.x, 0.0f, viewWidth, viewHeight);
}

void App::saveScreenshot(const std::string& path) {
    writePng(window_.readBackBuffer(), path);
    std::printf("cg-view: wrote %s\n", path.c_str());
    std::fflush(stdout);
}

// At the right of the views, beside the panel: the SH and plane-of-incidence panels
// start at the left. The first selected material's model, through the left view's module.
void App::drawLobe3d(int fbWidth) {
    const std::vector<int> materials = selectedMaterials();
    if (!lobe3d_.open || materials.empty()) return;
    const SceneMaterial& material = scene_.materials[static_cast<size_t>(materials.front())];
    const float scale = ImGui::GetIO().DisplayFramebufferScale.x;
    const float viewWidth = static_cast<float>(fbWidth - panelWidth(fbWidth)) / scale;
    const float width = std::min(420.0f, viewWidth - 16.0f);
    try {
        lobe3d_.draw(impl_, implementation(impl_).course(), material, incidence_, viewWidth - width - 8.0f, 28.0f,
                     width);
    } catch (const Error& e) {
        lobe3d_.open = false;
        std::fprintf(stderr, "cg-view: 3D lobe: %s\n", e.what());
    }
}

int App::run() {
    if (options_.printFrameTime) times_.timeStages([] { glFinish(); });
    while (!window_.shouldClose() && !stopRequested) {
        times_.frameStarted();
        if (options_.orbitDegrees > 0.0f) {
            orbit_.rotate(glm::radians(options_.orbitDegrees), 0.0f);
            cameraMoved_ = true;
        }
        window_.beginFrame();
        handleMouse();
        handleKeys();
        times_.mark(FrameStage::Input);
        int fbWidth, fbHeight;
        window_.framebufferSize(fbWidth, fbHeight);
        attachTables(scene_);
        if (compare_ == Compare::Models && right_.empty()) startRight();
        std::vector<View> current = views(fbWidth, fbHeight);
        reloadIfChanged(current);
        times_.mark(FrameStage::Prepare);
        drawViews(current, fbWidth, fbHeight);
        // The views' bars first: ImGui stacks windows in the order they appear, and the
        // A4 panels a lecturer opened go over them.
        drawOverlays(current);
        if (showUi_) {
            drawPanel(fbWidth, fbHeight);
            drawA4Panels(fbWidth);
            drawLobe3d(fbWidth);
            drawProfile(fbWidth, fbHeight, static_cast<int>(current.size()));
        }
        times_.mark(FrameStage::Panel);
        window_.drawUi();
        times_.mark(FrameStage::Ui);
        ++frame_;
        const bool last = options_.frames > 0 && frame_ >= options_.frames;
        if (last && !options_.screenshot.empty()) saveScreenshot(options_.screenshot);
        if (screenshotRequested_) {
            screenshotRequested_ = false;
            saveScreenshot("cg-view-" + std::to_string(++screenshots_) + ".png");
        }
        if (!todosPrinted_ && frame_ == 1) {
            todosPrinted_ = true;
            for (const TodoHit& todo : current.front().impl->todos(current.front().path)) {
                std::printf("note: %s\n", describeTodo(todo).c_str());
            }
            std::printf("cg-view: first frame drawn\n");
            std::fflush(stdout);
        }
        times_.mark(FrameStage::Readback);
        window_.swap();
        times_.mark(FrameStage::Swap);
        if (last) break;
    }
    if (options_.printFrameTime) {
        int fbWidth, fbHeight;
        window_.framebufferSize(fbWidth, fbHeight);
        std::printf("frame time: mean %.2f ms, p95 %.2f ms over %zu frames (%dx%d, %s path%s, %s)\n", times_.mean(),
                    times_.p95(), times_.count(), fbWidth, fbHeight, toString(path_),
                    compare_ == Compare::None ? "" : ", side by side", showUi_ ? "panel shown" : "no panel");
        std::printf("frame %s; GL views drawn %s\n", times_.stageLine().c_str(),
                    window_.srgbBackBuffer() ? "into the window" : "through a float target");
    }
    return 0;
}

}  // namespace cg::view
