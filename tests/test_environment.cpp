// The environment light (cg/environment_light.h): off, a graded scene renders exactly as
// its reference; on (meshes/scenes/demo_metals_env.json), a gold sphere is bright and gold,
// a glass ball is not black, and the GL and software paths agree within the bound of the
// slide scenes (tests/test_slide_scenes.cpp); the scene key is checked like the others; the
// bake is deterministic and its levels are filtered.
#include "cg/course.h"
#include "cg/environment_light.h"
#include "cg/error.h"
#include "cg/frame.h"
#include "cg/image.h"
#include "cg/image_compare.h"
#include "cg/render.h"
#include "cg/runtime_config.h"
#include "cg/scene.h"
#include "test_support.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <glm/glm.hpp>
#include <memory>

namespace {

// The solution module, rendering a scene on either path; `module` is null (with a warning)
// where this tree has no solutions/ (a student release).
struct Solution {
    cg::RuntimeConfig config = cg::RuntimeConfig::loadFile(std::string(CG_TEST_BINARY_DIR) + "/cg-config.json");
    std::unique_ptr<cg::CourseModule> module;

    Solution() {
        if (config.hasModule("solution")) {
            module = std::make_unique<cg::CourseModule>(cg::CourseModule::load(config.module("solution").library));
        } else {
            WARN("skipped: no solutions/ in this tree");
        }
    }
    cg::Image software(const cg::Scene& scene) const {
        cg::RenderSettings settings;
        settings.path = cg::RenderPath::Software;
        return cg::renderScene(scene, *module, settings).image;
    }
    // firstDir: a folder of shader files read before the solution's (cg-render's --shader-dir).
    cg::Image gl(const cg::Scene& scene, bool specialize = true, const std::string& firstDir = "") const {
        cg::RenderSettings settings;
        settings.shaders = cg::gl::shaderSearch(config, config.module("solution"), firstDir);
        settings.specialize = specialize;
        return cg::renderScene(scene, *module, settings).image;
    }
};

// Whether a headless GL context can be made here (else a warning says why).
bool canUseGl() {
    std::string why;
    if (cg::test::headlessGl(&why)) return true;
    WARN("GL skipped: " << why);
    return false;
}

cg::Scene demoScene() { return cg::loadScene(cg::test::sourcePath("meshes/scenes/demo_metals_env.json")); }

// The pixel of an object's centre (its translation), through the scene's camera.
glm::ivec2 centrePixel(const cg::Scene& scene, const std::string& name) {
    const cg::Frame frame = cg::makeFrame(scene);
    for (const cg::SceneObject& object : scene.objects) {
        if (object.name != name) continue;
        const glm::vec4 clip = frame.viewProjection * object.modelMatrix[3];
        const glm::vec2 ndc = glm::vec2(clip) / clip.w;
        return {int((ndc.x * 0.5f + 0.5f) * float(scene.width)), int((0.5f - ndc.y * 0.5f) * float(scene.height))};
    }
    FAIL("no object named " << name);
    return {};
}

// The mean of the 5 x 5 pixels about p.
glm::vec3 around(const cg::Image& image, glm::ivec2 p) {
    glm::vec3 sum(0.0f);
    for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) sum += image.at(p.x + dx, p.y + dy);
    }
    return sum / 25.0f;
}

std::string parseError(const std::string& environment) {
    const std::string text = R"({"environment": )" + environment +
                             R"(, "objects": [{"mesh": "cube", "material": {"model": "lambert"}}]})";
    return cg::test::errorOf([&] { cg::parseScene(text, "scenes/bad.json", "."); });
}

}  // namespace

TEST_CASE("without an environment a graded scene renders as its reference", "[environment][gl]") {
    const Solution solution;
    if (!solution.module) return;
    const cg::Scene scene = cg::loadScene(cg::test::sourcePath("meshes/scenes/a3_metals.json"));
    REQUIRE(scene.environment == nullptr);
    // The software path made the blessed PNG: the same 8-bit values (here exactly; at most
    // one rounding step where another compiler's float contractions differ).
    const cg::Image software = cg::quantizeLikePng(solution.software(scene));
    const cg::Image reference =
        cg::readPng(cg::test::sourcePath("grader/references/A3.metals.software.png"), scene.width, scene.height);
    const cg::ImageComparison same = cg::compareImages(software, reference);
    INFO("software against its reference: max abs " << same.maxAbs << ", FLIP mean " << same.flipMean);
    CHECK(same.maxAbs < 1.5 / 255.0);
    CHECK(same.flipMean < 1e-4);
    if (!canUseGl()) return;
    // GL within the drivers' rounding (the bound the slide scenes' agreement test uses).
    const cg::Image gl = cg::quantizeLikePng(solution.gl(scene));
    const cg::ImageComparison cmp =
        cg::compareImages(gl, cg::readPng(cg::test::sourcePath("grader/references/A3.metals.gl.png"), scene.width,
                                          scene.height));
    CHECK(cmp.flipMean < 0.002);
    CHECK(cmp.rmse < 0.002);
}

TEST_CASE("under the environment a gold sphere is bright and gold, a glass ball is not black", "[environment]") {
    const Solution solution;
    if (!solution.module) return;
    cg::Scene scene = demoScene();
    REQUIRE(scene.environment != nullptr);
    const cg::Image lit = solution.software(scene);
    scene.environment = nullptr;
    const cg::Image dark = solution.software(scene);

    const glm::vec3 gold = around(lit, centrePixel(scene, "gold"));
    const glm::vec3 goldDark = around(dark, centrePixel(scene, "gold"));
    INFO("gold centre " << gold.r << " " << gold.g << " " << gold.b << "; without the environment " << goldDark.r
                        << " " << goldDark.g << " " << goldDark.b);
    CHECK(gold.r > 0.3f);
    CHECK(gold.r > gold.g);
    CHECK(gold.g > gold.b);
    CHECK(gold.r > 1.3f * gold.b);
    // Point lights alone leave its centre nearly black.
    CHECK(gold.r + gold.g + gold.b > 5.0f * (goldDark.r + goldDark.g + goldDark.b));

    const glm::vec3 glass = around(lit, centrePixel(scene, "glass"));
    const glm::vec3 glassDark = around(dark, centrePixel(scene, "glass"));
    INFO("glass centre " << glass.r << " " << glass.g << " " << glass.b << "; without " << glassDark.r << " "
                         << glassDark.g << " " << glassDark.b);
    CHECK(std::min({glass.r, glass.g, glass.b}) > 0.1f);
    CHECK(glass.r + glass.g + glass.b > 10.0f * (glassDark.r + glassDark.g + glassDark.b));
}

TEST_CASE("the software and GL renders under the environment agree", "[environment][gl]") {
    if (!canUseGl()) return;
    const Solution solution;
    if (!solution.module) return;
    cg::Scene scene = demoScene();
    // Every shading mode: the term is added per pixel (Phong), per vertex (Gouraud) and at
    // the centroid (flat), and both paths must add it at the same places.
    for (cg::ShadingMode mode : {cg::ShadingMode::Phong, cg::ShadingMode::Gouraud, cg::ShadingMode::Flat}) {
        for (cg::SceneObject& object : scene.objects) object.shading = mode;
        INFO("shading " << cg::toString(mode));
        const cg::Image software = cg::quantizeLikePng(solution.software(scene));
        for (bool specialize : {true, false}) {
            INFO((specialize ? "specialised shaders" : "uber-shader"));
            const cg::ImageComparison cmp =
                cg::compareImages(software, cg::quantizeLikePng(solution.gl(scene, specialize)));
            CHECK(cmp.flipMean < 0.002);
            CHECK(cmp.rmse < 0.002);
        }
    }
}

// The framework's wrapper reads none of the student's varyings and finds the fragment
// stage's output by its declaration: the solution's Phong stages with every name of their
// own changed draw the same picture.
TEST_CASE("the environment's term does not depend on the names in the student's shaders", "[environment][gl]") {
    if (!canUseGl()) return;
    const Solution solution;
    if (!solution.module) return;
    const std::string dir = cg::test::tempDir("environment_names");
    for (const char* file : {"phong.vert", "phong.frag"}) {
        std::string text = cg::test::readText(cg::test::sourcePath(std::string("solutions/shaders/") + file));
        for (const auto& [from, to] : {std::pair<std::string, std::string>{"vWorldPosition", "positionOut"},
                                       {"vWorldNormal", "normalOut"}, {"fragColour", "radiance"}}) {
            for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
                text.replace(at, from.size(), to);
            }
        }
        REQUIRE(text.find("fragColour") == std::string::npos);
        cg::test::writeText(dir + "/" + file, text);
    }
    const cg::Scene scene = demoScene();
    const cg::ImageComparison cmp = cg::compareImages(solution.gl(scene, true, dir), solution.gl(scene));
    CHECK(cmp.maxAbs == 0.0);
}

TEST_CASE("a bad environment key is an error naming the file and the key", "[environment]") {
    const std::string misspelt = parseError(R"({"type": "sky", "intensty": 2})");
    CHECK_THAT(misspelt, Catch::Contains("scenes/bad.json") && Catch::Contains("environment") &&
                             Catch::Contains("intensty"));
    const std::string type = parseError(R"({"type": "studio"})");
    CHECK_THAT(type, Catch::Contains("scenes/bad.json: environment.type") && Catch::Contains("expected sky"));
    CHECK_THAT(parseError(R"({"type": "sky", "intensity": -1})"),
               Catch::Contains("scenes/bad.json: environment.intensity"));
    CHECK_THAT(parseError(R"({"intensity": 1})"), Catch::Contains("scenes/bad.json: environment") &&
                                                      Catch::Contains("type"));
    CHECK_THAT(parseError(R"("sky")"), Catch::Contains("scenes/bad.json: environment"));
}

TEST_CASE("scenes that ask for the same environment share one bake", "[environment]") {
    const cg::Scene a = demoScene(), b = demoScene();
    CHECK(a.environment == b.environment);
    CHECK(cg::bakedSky(2.0f) != a.environment);
    CHECK(cg::bakedSky(2.0f)->intensity() == 2.0f);
}

TEST_CASE("the environment's bake is deterministic and each level is filtered more", "[environment]") {
    const cg::EnvironmentLight a(1.0f), b(1.0f), twice(2.0f);
    REQUIRE(a.mirror().texels.size() == size_t(cg::EnvironmentLight::kSharpWidth) * cg::EnvironmentLight::kSharpHeight);
    for (int level = 0; level < cg::EnvironmentLight::kLevels; ++level) {
        CHECK(a.level(level).texels == b.level(level).texels);
    }
    // The intensity scales the radiance.
    const glm::vec3 up(0.0f, 1.0f, 0.0f);
    CHECK(twice.sample(up, 0.0f).b == Approx(2.0 * a.sample(up, 0.0f).b).epsilon(1e-5));
    // The sun's peak spreads: every level's brightest texel is dimmer than the one before,
    // and the most filtered (the diffuse term) is smooth, within a factor 4 over the sphere.
    const auto brightest = [](const std::vector<glm::vec3>& texels) {
        float top = 0.0f;
        for (const glm::vec3& t : texels) top = std::max(top, t.r + t.g + t.b);
        return top;
    };
    float previous = brightest(a.mirror().texels);
    CHECK(previous > 10.0f);  // the sun disc
    for (int level = 1; level < cg::EnvironmentLight::kLevels; ++level) {
        INFO("level " << level);
        const float top = brightest(a.level(level).texels);
        CHECK(top < previous);
        previous = top;
    }
    float darkest = 1e9f;
    for (const glm::vec3& t : a.level(cg::EnvironmentLight::kLevels - 1).texels) darkest = std::min(darkest, t.r + t.g + t.b);
    CHECK(previous < 4.0f * darkest);
    // The sky above is bluer than the ground below.
    const glm::vec3 sky = a.sample(up, 2.0f), ground = a.sample(-up, 2.0f);
    CHECK(sky.b > sky.r);
    CHECK(ground.r > ground.b);
    // Levels blend linearly.
    const glm::vec3 d = glm::normalize(glm::vec3(0.3f, 0.2f, 0.9f));
    const glm::vec3 half = a.sample(d, 2.5f), lo = a.sample(d, 2.0f), hi = a.sample(d, 3.0f);
    CHECK(half.g == Approx(0.5 * (lo.g + hi.g)).epsilon(1e-5));
}
