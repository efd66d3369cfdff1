// The two paths of assignment 3: the software pipeline (the rasterizer with a module's
// C++ stages) and the GL path (its shaders) render the same scenes alike; the software
// path is deterministic and draws nothing for the untouched stubs; affine
// interpolation differs from perspective-correct where it should; specialised shaders
// render what the uber-shader renders. Both paths are reached through cg::renderScene,
// the one render entry of cg-render, the worker and cg-view, on one Frame mapping.
#include "cg/course.h"
#include "cg/frame.h"
#include "cg/gl/context.h"
#include "cg/gl/renderer.h"
#include "cg/image_compare.h"
#include "cg/raster/pipeline.h"
#include "cg/render.h"
#include "cg/runtime_config.h"
#include "cg/scene.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <filesystem>

namespace {

cg::RuntimeConfig config() {
    return cg::RuntimeConfig::loadFile(std::string(CG_TEST_BINARY_DIR) + "/cg-config.json");
}

// Whether there is headless GL here; says why not, for the test to skip.
bool needGl() {
    std::string why;
    if (cg::test::headlessGl(&why)) return true;
    WARN("skipped: " << why);
    return false;
}

std::vector<std::string> a3Scenes() {
    std::vector<std::string> scenes;
    for (const auto& entry : std::filesystem::directory_iterator(cg::test::sourcePath("meshes/scenes"))) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("a3_", 0) == 0 && entry.path().extension() == ".json") scenes.push_back(entry.path().string());
    }
    std::sort(scenes.begin(), scenes.end());
    return scenes;
}

}  // namespace

// The agreement the graders' references show, stated: both paths rasterize with the same
// rules (pixel centres, the top-left rule) and differ by float rounding in the shading.
constexpr double kPathsFlip = 0.002;
constexpr double kPathsRmse = 0.002;

TEST_CASE("the software and GL renders of every assignment 3 scene agree", "[pipeline][gl]") {
    if (!needGl()) return;
    const cg::RuntimeConfig c = config();
    if (!c.hasModule("solution")) {
        WARN("skipped: no solutions/ in this tree");
        return;
    }
    const cg::CourseModule solution = cg::CourseModule::load(c.module("solution").library);
    cg::RenderSettings gl;
    gl.shaders = cg::gl::shaderSearch(c, c.module("solution"));
    cg::RenderSettings software;
    software.path = cg::RenderPath::Software;
    const std::vector<std::string> scenes = a3Scenes();
    REQUIRE(scenes.size() >= 10);
    for (const std::string& path : scenes) {
        INFO(path);
        const cg::Scene scene = cg::loadScene(path);
        const cg::ImageComparison cmp =
            cg::compareImages(cg::quantizeLikePng(cg::renderScene(scene, solution, software).image),
                              cg::quantizeLikePng(cg::renderScene(scene, solution, gl).image));
        CHECK(cmp.flipMean < kPathsFlip);
        CHECK(cmp.rmse < kPathsRmse);
    }
}

TEST_CASE("the software path gives the same image whatever the number of threads", "[pipeline]") {
    const cg::RuntimeConfig c = config();
    if (!c.hasModule("solution")) return;
    const cg::CourseModule solution = cg::CourseModule::load(c.module("solution").library);
    const cg::Scene scene = cg::loadScene(cg::test::sourcePath("meshes/scenes/a3_shading_modes.json"));
    cg::raster::PipelineOptions one;
    one.threads = 1;
    cg::raster::SoftwareRenderer single(solution, one), all(solution);
    const cg::Image a = single.render(scene), b = all.render(scene);
    REQUIRE(a.pixels.size() == b.pixels.size());
    CHECK(a.pixels == b.pixels);
    CHECK(single.statistics().fragmentsShaded > 1000);
}

TEST_CASE("the untouched stubs draw black on the software path, and say why", "[pipeline]") {
    const cg::RuntimeConfig c = config();
    const cg::CourseModule stubs = cg::CourseModule::load(c.module("stubs").library);
    stubs.resetTodos();
    const cg::Scene scene = cg::loadScene(cg::test::sourcePath("meshes/scenes/a3_shading_modes.json"));
    cg::raster::SoftwareRenderer renderer(stubs);
    const cg::Image image = renderer.render(scene);
    // Only the flat sphere shows, black: its clip positions are the framework's, its
    // colour the stub's. Gouraud's and Phong's stub vertex stages put every vertex at the
    // origin of clip space, so nothing of them is drawn.
    size_t black = 0;
    for (const glm::vec3& p : image.pixels) {
        const bool isBlack = p == glm::vec3(0.0f);
        CHECK((isBlack || p == scene.background));
        black += isBlack ? 1 : 0;
    }
    CHECK(black > 100);
    CHECK(black < image.pixels.size() / 3);
    std::vector<std::string> tags;
    for (const cg::TodoHit& hit : stubs.todos()) tags.push_back(hit.tag);
    CHECK(std::find(tags.begin(), tags.end(), "A3T2") != tags.end());  // flat
    CHECK(std::find(tags.begin(), tags.end(), "A3T3") != tags.end());  // Gouraud
    CHECK(std::find(tags.begin(), tags.end(), "A3T4") != tags.end());  // Phong
}

TEST_CASE("affine interpolation moves the light pool on the grazing plane", "[pipeline]") {
    const cg::RuntimeConfig c = config();
    if (!c.hasModule("solution")) return;
    const cg::CourseModule solution = cg::CourseModule::load(c.module("solution").library);
    const cg::Scene scene = cg::loadScene(cg::test::sourcePath("meshes/scenes/a3_grazing_plane.json"));
    cg::raster::PipelineOptions affine;
    affine.interpolation = cg::raster::Interpolation::Affine;
    cg::raster::SoftwareRenderer correct(solution), distorted(solution, affine);
    const cg::ImageComparison cmp = cg::compareImages(distorted.render(scene), correct.render(scene));
    CHECK(cmp.flipMean > 0.01);  // visibly different ...
    // ... while the silhouettes (which don't depend on interpolation) are the same.
    CHECK(cmp.flipMean < 0.5);
}

TEST_CASE("specialised shaders render what the uber-shader renders", "[pipeline][gl]") {
    if (!needGl()) return;
    const cg::RuntimeConfig c = config();
    if (!c.hasModule("solution")) return;
    auto context = cg::gl::OffscreenContext::create();
    cg::gl::RendererOptions uberOptions;
    uberOptions.specialize = false;
    cg::gl::SceneRenderer specialised(cg::gl::ShaderLibrary(cg::gl::shaderSearch(c, c.module("solution"))));
    cg::gl::SceneRenderer uber(cg::gl::ShaderLibrary(cg::gl::shaderSearch(c, c.module("solution"))), uberOptions);
    for (const char* name : {"a3_materials.json", "a3_shading_modes.json", "a3_metals.json"}) {
        INFO(name);
        const cg::Scene scene = cg::loadScene(cg::test::sourcePath(std::string("meshes/scenes/") + name));
        const cg::ImageComparison cmp = cg::compareImages(cg::quantizeLikePng(specialised.render(scene)),
                                                          cg::quantizeLikePng(uber.render(scene)));
        CHECK(cmp.flipMean < 0.001);
    }
}

TEST_CASE("a frame holds the lights as the stages take them, and the mirror's own mode", "[pipeline]") {
    cg::Scene scene;
    scene.width = 200;
    scene.height = 100;
    cg::Light sun;
    sun.type = cg::Light::Type::Directional;
    sun.direction = glm::vec3(0.0f, -1.0f, 0.0f);  // travelling down
    sun.intensity = glm::vec3(2.0f);
    cg::Light bulb;
    bulb.position = glm::vec3(1.0f, 2.0f, 3.0f);
    bulb.intensity = glm::vec3(5.0f);
    scene.lights = {sun, bulb};
    cg::SceneMaterial mirror;
    mirror.model = cg::ReflectionModel::Mirror;
    scene.materials = {mirror};
    cg::SceneObject object;
    object.shading = cg::ShadingMode::Flat;
    scene.objects = {object};

    const cg::Frame frame = cg::makeFrame(scene);
    CHECK(frame.width == 200);
    CHECK(frame.height == 100);
    CHECK(frame.viewProjection == frame.projection * frame.view);
    REQUIRE(frame.directionalLights.size() == 1);
    CHECK(frame.directionalLights[0].direction == glm::vec3(0.0f, 1.0f, 0.0f));  // L, towards the light
    REQUIRE(frame.pointLights.size() == 1);
    CHECK(frame.pointLights[0].position == bulb.position);
    REQUIRE(frame.objects.size() == 1);
    CHECK(frame.objects[0].mirror);
    CHECK(frame.objects[0].shading == cg::ShadingMode::Phong);  // the framework's per-pixel stages

    const cg::ShadingUniforms u = cg::raster::shadingUniforms(frame, frame.objects[0]);
    CHECK(u.directionalLightCount == 1);
    CHECK(u.directionalLights[0].direction == frame.directionalLights[0].direction);
    CHECK(u.pointLightCount == 1);
    CHECK(u.reflectionModel == cg::ReflectionModel::Mirror);
}

TEST_CASE("one render lists the C++ and the GLSL CG_TODOs of the stubs together", "[pipeline][gl]") {
    if (!needGl()) return;
    const cg::RuntimeConfig c = config();
    const cg::CourseModule stubs = cg::CourseModule::load(c.module("stubs").library);
    const cg::Scene scene = cg::loadScene(cg::test::sourcePath("meshes/scenes/a3_shading_modes.json"));
    cg::RenderSettings settings;
    settings.shaders = cg::gl::shaderSearch(c, c.module("stubs"));

    stubs.resetTodos();
    const cg::RenderResult gl = cg::renderScene(scene, stubs, settings);
    bool glslHit = false;
    for (const cg::TodoHit& hit : gl.todos) {
        if (!hit.function.empty()) continue;  // a GLSL hit names no function
        glslHit = true;
        CHECK_THAT(cg::describeTodo(hit), Catch::Matchers::Contains("that function is not implemented yet"));
    }
    CHECK(glslHit);
    CHECK_FALSE(gl.device.empty());

    stubs.resetTodos();
    settings.path = cg::RenderPath::Software;
    const cg::RenderResult software = cg::renderScene(scene, stubs, settings);
    CHECK(software.device == "the software rasterizer");
    REQUIRE_FALSE(software.todos.empty());
    for (const cg::TodoHit& hit : software.todos) CHECK_FALSE(hit.function.empty());  // C++ hits name their function
    const std::string line = cg::describeTodo(software.todos.front());
    CHECK(line.find(": CG_TODO(" + software.todos.front().tag + ") is still there: " +
                    software.todos.front().function + " is not implemented yet") != std::string::npos);
}
