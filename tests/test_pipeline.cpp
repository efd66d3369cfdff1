// The two paths of assignment 3: the software pipeline (the rasterizer with a module's
// C++ stages) and the GL path (its shaders) render the same scenes alike; the software
// path is deterministic and draws nothing for the untouched stubs; affine
// interpolation differs from perspective-correct where it should; specialised shaders
// render what the uber-shader renders. Both paths are reached through cg::renderScene,
// the one render entry of cg-render, the worker and cg-view, on one Frame mapping.
#include "cg/brdf_table.h"
#include "cg/course.h"
#include "cg/error.h"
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
#include <cmath>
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

// The scene files of one assignment, by their prefix ("a3_").
std::vector<std::string> scenesOf(const std::string& prefix) {
    std::vector<std::string> scenes;
    for (const auto& entry : std::filesystem::directory_iterator(cg::test::sourcePath("meshes/scenes"))) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(prefix, 0) == 0 && entry.path().extension() == ".json") scenes.push_back(entry.path().string());
    }
    std::sort(scenes.begin(), scenes.end());
    return scenes;
}

// A glossy lobe about the mirror direction (Δφ = π, θi = θo) over a diffuse floor, coloured
// so that a swapped coordinate shows: what the assignment 4 tests draw besides the
// bundled tables of data/.
glm::vec3 analyticLobe(float thetaI, float thetaO, float deltaPhi) {
    const float dTheta = thetaI - thetaO, dPhi = 3.14159265f - deltaPhi;
    const float lobe = std::exp(-(dTheta * dTheta + 0.3f * dPhi * dPhi) / 0.05f);
    return glm::vec3(0.15f + 2.0f * lobe, 0.1f + 1.2f * lobe + 0.1f * thetaO, 0.08f + 0.5f * lobe);
}

// A scene of one tabulated sphere (and a Lambert floor), its table saved beside it.
cg::Scene tabulatedScene(const std::string& name, const std::string& shading = "phong") {
    const std::string dir = cg::test::tempDir(name);
    cg::MeasuredBrdf::fromFunction(13, 17, analyticLobe).save(dir + "/lobe.cgbrdf");
    cg::test::writeText(dir + "/scene.json", R"({
  "image": {"width": 96, "height": 96},
  "camera": {"eye": [0, 0.5, 3.4], "target": [0, 0, 0], "fov_y": 40},
  "ambient": [0.05, 0.05, 0.05],
  "lights": [{"type": "point", "position": [2, 3, 3], "intensity": [28, 25, 21]},
             {"type": "directional", "direction": [0.7, -0.2, -0.4], "irradiance": [0.25, 0.3, 0.4]}],
  "materials": {"measured": {"model": "tabulated", "table": "lobe.cgbrdf", "ka": 0.3},
                "floor": {"model": "lambert", "ka": 0.2, "kd": 0.3}},
  "objects": [{"mesh": {"type": "uv-sphere", "segments": 32, "rings": 16}, "material": "measured", "shading": ")" +
                                               shading + R"("},
              {"mesh": {"type": "plane", "size": 4}, "material": "floor", "translate": [0, -1, 0]}]
})");
    return cg::loadScene(dir + "/scene.json");
}

// The scene's material of that name (a scene file's materials are read in the order of
// their names).
cg::SceneMaterial& material(cg::Scene& scene, const std::string& name) {
    for (cg::SceneMaterial& m : scene.materials) {
        if (m.name == name) return m;
    }
    throw cg::Error("no material " + name);
}

bool hasTodo(const std::vector<cg::TodoHit>& hits, const std::string& tag) {
    for (const cg::TodoHit& hit : hits) {
        if (hit.tag == tag) return true;
    }
    return false;
}

}  // namespace

// The agreement the graders' references show, stated: both paths rasterize with the same
// rules (pixel centres, the top-left rule) and differ by float rounding in the shading.
constexpr double kPathsFlip = 0.002;
constexpr double kPathsRmse = 0.002;

namespace {

// Renders each scene with the solution on both paths and checks that they agree.
void checkPathsAgree(const std::vector<std::pair<std::string, cg::Scene>>& scenes) {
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
    for (const auto& [name, scene] : scenes) {
        INFO(name);
        const cg::ImageComparison cmp =
            cg::compareImages(cg::quantizeLikePng(cg::renderScene(scene, solution, software).image),
                              cg::quantizeLikePng(cg::renderScene(scene, solution, gl).image));
        CHECK(cmp.flipMean < kPathsFlip);
        CHECK(cmp.rmse < kPathsRmse);
    }
}

std::vector<std::pair<std::string, cg::Scene>> loaded(const std::vector<std::string>& paths) {
    std::vector<std::pair<std::string, cg::Scene>> scenes;
    for (const std::string& path : paths) scenes.emplace_back(path, cg::loadScene(path));
    return scenes;
}

}  // namespace

TEST_CASE("the software and GL renders of every assignment 3 scene agree", "[pipeline][gl]") {
    const std::vector<std::string> scenes = scenesOf("a3_");
    REQUIRE(scenes.size() >= 10);
    checkPathsAgree(loaded(scenes));
}

// Assignment 4's measured material: the software path runs the module's tabulatedBrdf
// (the exact trilinear look-up) per pixel, the GL path measured.glsl's texture() (the
// hardware's filter, whose weights a GPU may round to 8 bits), so the two differ by that
// rounding of the filter too; the same bound holds (llvmpipe, FLIP: the commit message).
TEST_CASE("the software and GL renders of the assignment 4 scenes agree", "[pipeline][gl]") {
    std::vector<std::pair<std::string, cg::Scene>> scenes = loaded(scenesOf("a4_"));
    REQUIRE(scenes.size() >= 2);
    for (const char* shading : {"flat", "gouraud", "phong"}) {
        scenes.emplace_back(std::string("an analytic table, ") + shading,
                            tabulatedScene(std::string("pipeline-a4-") + shading, shading));
    }
    checkPathsAgree(scenes);
}

TEST_CASE("a tabulated material without a table reflects nothing on either path", "[pipeline][gl]") {
    if (!needGl()) return;
    const cg::RuntimeConfig c = config();
    if (!c.hasModule("solution")) return;
    const cg::CourseModule solution = cg::CourseModule::load(c.module("solution").library);
    cg::Scene noTable = tabulatedScene("pipeline-a4-no-table");
    material(noTable, "measured").params.table = nullptr;
    material(noTable, "measured").table = nullptr;
    // The same scene with a Lambert sphere of kd = 0: only its ambient term ka · L_a.
    cg::Scene ambientOnly = noTable;
    material(ambientOnly, "measured").model = cg::ReflectionModel::Lambert;
    material(ambientOnly, "measured").params.kd = glm::vec3(0.0f);
    for (const cg::RenderPath path : {cg::RenderPath::Software, cg::RenderPath::GL}) {
        INFO((cg::toString(path)));
        cg::RenderSettings settings;
        settings.path = path;
        settings.shaders = cg::gl::shaderSearch(c, c.module("solution"));
        const cg::Image a = cg::renderScene(noTable, solution, settings).image;
        const cg::Image b = cg::renderScene(ambientOnly, solution, settings).image;
        CHECK(cg::compareImages(a, b).rmse < 1e-6);
    }
}

TEST_CASE("measured.glsl is compiled only for a material with a table", "[pipeline][gl]") {
    if (!needGl()) return;
    const cg::RuntimeConfig c = config();
    const cg::CourseModule stubs = cg::CourseModule::load(c.module("stubs").library);
    cg::RenderSettings settings;
    settings.shaders = cg::gl::shaderSearch(c, c.module("stubs"));
    // The stub's CG_TODO(A4G1) is reported where its program is compiled, and only there.
    const cg::Scene a3 = cg::loadScene(cg::test::sourcePath("meshes/scenes/a3_shading_modes.json"));
    CHECK_FALSE(hasTodo(cg::renderScene(a3, stubs, settings).todos, "A4G1"));
    cg::Scene measured = tabulatedScene("pipeline-a4-stub-todo");
    CHECK(hasTodo(cg::renderScene(measured, stubs, settings).todos, "A4G1"));
    cg::Scene noTable = measured;
    material(noTable, "measured").params.table = nullptr;
    material(noTable, "measured").table = nullptr;
    CHECK_FALSE(hasTodo(cg::renderScene(noTable, stubs, settings).todos, "A4G1"));
}

TEST_CASE("a frame carries a tabulated object's table, which outlives the scene", "[pipeline]") {
    cg::Frame frame;
    {
        const cg::Scene scene = tabulatedScene("pipeline-a4-frame");
        frame = cg::makeFrame(scene);
    }
    REQUIRE(frame.objects.size() == 2);
    const cg::FrameObject& sphere = frame.objects[0];  // the objects keep the file's order
    CHECK(sphere.reflectionModel == cg::ReflectionModel::Tabulated);
    REQUIRE(sphere.table != nullptr);
    REQUIRE(sphere.material.table == &sphere.table->view);
    // Still readable: the frame holds the table the scene loaded.
    CHECK(sphere.material.table->node(0, 12, 16) == analyticLobe(0.0f, 1.57079633f, 3.14159265f));
    CHECK(frame.objects[1].table == nullptr);
    CHECK(frame.objects[1].material.table == nullptr);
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
    // The uber-shader's tabulated branch, with the table bound as in a specialised program.
    const cg::Scene measured = tabulatedScene("pipeline-a4-uber");
    const cg::ImageComparison cmp = cg::compareImages(cg::quantizeLikePng(specialised.render(measured)),
                                                      cg::quantizeLikePng(uber.render(measured)));
    CHECK(cmp.flipMean < 0.001);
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
