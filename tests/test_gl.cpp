// Headless GL: contexts on OSMesa and EGL, read-back orientation, the lit sphere of
// assignment 1 rendered with the solution's shaders, and a measured table as the 3D
// texture of assignment 4.
#include "cg/brdf_table.h"
#include "cg/gl/context.h"
#include "cg/gl/renderer.h"
#include "cg/image_compare.h"
#include "cg/runtime_config.h"
#include "cg/scene.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <glad/gl.h>

using Catch::Matchers::Contains;

namespace {

bool needGl() {
    std::string why;
    if (cg::test::headlessGl(&why)) return true;
    WARN("skipped: " << why);
    return false;
}

cg::gl::ShaderLibrary solutionShaders() {
    const cg::RuntimeConfig config = cg::RuntimeConfig::loadFile(std::string(CG_TEST_BINARY_DIR) + "/cg-config.json");
    return cg::gl::ShaderLibrary(cg::gl::shaderSearch(config, config.module("solution")));
}

cg::Image renderSphere(cg::gl::Backend backend) {
    auto context = cg::gl::OffscreenContext::create(backend);
    cg::gl::SceneRenderer renderer(solutionShaders());
    return renderer.render(cg::loadScene(cg::test::sourcePath("meshes/scenes/a1_sphere.json")));
}

}  // namespace

TEST_CASE("an OSMesa context offers OpenGL 3.3 core", "[gl]") {
    try {
        auto context = cg::gl::OffscreenContext::create(cg::gl::Backend::OSMesa);
        CHECK(context->backend() == cg::gl::Backend::OSMesa);
        GLint major = 0, minor = 0;
        glGetIntegerv(GL_MAJOR_VERSION, &major);
        glGetIntegerv(GL_MINOR_VERSION, &minor);
        CHECK(major * 10 + minor >= 33);
        CHECK_FALSE(context->description().empty());
    } catch (const cg::gl::NoHeadlessGL& e) {
        WARN("skipped: " << e.what());
    }
}

TEST_CASE("an EGL surfaceless context offers OpenGL 3.3 core", "[gl]") {
    try {
        auto context = cg::gl::OffscreenContext::create(cg::gl::Backend::EGL);
        CHECK(context->backend() == cg::gl::Backend::EGL);
        GLint major = 0, minor = 0;
        glGetIntegerv(GL_MAJOR_VERSION, &major);
        glGetIntegerv(GL_MINOR_VERSION, &minor);
        CHECK(major * 10 + minor >= 33);
    } catch (const cg::gl::NoHeadlessGL& e) {
        WARN("skipped: " << e.what());
    }
}

TEST_CASE("the backend names parse, and a wrong one is refused", "[gl]") {
    CHECK(cg::gl::parseBackend("osmesa") == cg::gl::Backend::OSMesa);
    CHECK(cg::gl::parseBackend("egl") == cg::gl::Backend::EGL);
    CHECK(cg::gl::parseBackend("auto") == cg::gl::Backend::Auto);
    CHECK_THROWS_WITH(cg::gl::parseBackend("glx"), Contains("expected auto, osmesa or egl"));
}

TEST_CASE("a framebuffer reads back upright, in linear float", "[gl]") {
    if (!needGl()) return;
    auto context = cg::gl::OffscreenContext::create();
    cg::gl::Framebuffer target(8, 4);
    target.bind();
    glClearColor(0.25f, 0.5f, 0.75f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    // The top row (GL's y = 3) in another colour.
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, 3, 8, 1);
    glClearColor(1.5f, 0.0f, 0.0f, 1.0f);  // above 1: a float target keeps it
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    const cg::Image image = target.read();
    REQUIRE(image.width == 8);
    REQUIRE(image.height == 4);
    CHECK(image.at(0, 0).r == Approx(1.5f));
    CHECK(image.at(7, 0).g == Approx(0.0f));
    CHECK(image.at(3, 3).r == Approx(0.25f));
    CHECK(image.at(3, 3).b == Approx(0.75f));
}

TEST_CASE("the lit sphere renders: lit in the middle, background in the corners", "[gl]") {
    if (!needGl()) return;
    const cg::Image image = renderSphere(cg::gl::Backend::Auto);
    REQUIRE(image.width == 256);
    const cg::Scene scene = cg::loadScene(cg::test::sourcePath("meshes/scenes/a1_sphere.json"));
    for (auto [x, y] : {std::pair{0, 0}, std::pair{255, 0}, std::pair{0, 255}, std::pair{255, 255}}) {
        CHECK(image.at(x, y).r == Approx(scene.background.r).margin(1e-6));
    }
    const glm::vec3 centre = image.at(128, 128);
    CHECK(centre.r + centre.g + centre.b > 0.3f);
    // The environment's sky is above the horizon: the top of the sphere reflects blue.
    const glm::vec3 top = image.at(128, 60);
    CHECK(top.b > top.r);
}

TEST_CASE("OSMesa and EGL render the same sphere", "[gl]") {
    cg::Image osmesa, egl;
    try {
        osmesa = renderSphere(cg::gl::Backend::OSMesa);
        egl = renderSphere(cg::gl::Backend::EGL);
    } catch (const cg::gl::NoHeadlessGL& e) {
        WARN("skipped: " << e.what());
        return;
    }
    const cg::ImageComparison cmp = cg::compareImages(egl, osmesa);
    CHECK(cmp.rmse < 1e-3);
}

TEST_CASE("a measured table uploads as a 3D texture of every node, the i > j half by reciprocity", "[gl]") {
    if (!needGl()) return;
    auto context = cg::gl::OffscreenContext::create();
    const cg::MeasuredBrdf table = cg::MeasuredBrdf::fromFunction(
        4, 5, [](float ti, float to, float dp) { return glm::vec3(ti, 10.0f * to, 100.0f * dp + ti * to); });
    const cg::BrdfTable view = table.view();
    const GLuint texture = cg::gl::uploadBrdfTable(view);
    glActiveTexture(GL_TEXTURE0 + cg::gl::kBrdfTableUnit);
    GLint width = 0, height = 0, depth = 0;
    glGetTexLevelParameteriv(GL_TEXTURE_3D, 0, GL_TEXTURE_WIDTH, &width);
    glGetTexLevelParameteriv(GL_TEXTURE_3D, 0, GL_TEXTURE_HEIGHT, &height);
    glGetTexLevelParameteriv(GL_TEXTURE_3D, 0, GL_TEXTURE_DEPTH, &depth);
    CHECK(width == 5);   // Δφ
    CHECK(height == 4);  // θo
    CHECK(depth == 4);   // θi
    std::vector<float> texels(4 * 4 * 5 * 3);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTexImage(GL_TEXTURE_3D, 0, GL_RGB, GL_FLOAT, texels.data());
    glActiveTexture(GL_TEXTURE0);
    glDeleteTextures(1, &texture);
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            for (int k = 0; k < 5; ++k) {
                INFO("node " << i << ", " << j << ", " << k);
                const size_t at = ((static_cast<size_t>(i) * 4 + j) * 5 + k) * 3;
                const glm::vec3 texel(texels[at], texels[at + 1], texels[at + 2]);
                CHECK(texel == table.symmetric(i, j, k));  // finite everywhere: i > j is node (j, i, k)
            }
        }
    }
}

TEST_CASE("a table under 2 x 2 nodes is refused before it reaches GL", "[gl]") {
    if (!needGl()) return;
    auto context = cg::gl::OffscreenContext::create();
    const glm::vec3 one(1.0f);
    const cg::BrdfTable tooSmall{1, 2, &one};
    CHECK_THROWS_WITH(cg::gl::uploadBrdfTable(tooSmall), Contains("it needs at least 2 x 2"));
}

TEST_CASE("a kept program is linked once, and comes back with its uniforms at zero", "[gl]") {
    std::string why;
    if (!cg::test::headlessGl(&why)) {
        WARN("skipped: " << why);
        return;
    }
    auto context = cg::gl::OffscreenContext::create();
    const std::string root = cg::test::tempDir("kept-programs");
    const cg::gl::ShaderLibrary library(cg::gl::ShaderSearch{{root + "/student"}, root + "/stubs", root + "/framework", {}});
    const cg::gl::ShaderSource vs = library.assembleText(
        "in vec3 aPosition;\nuniform vec3 uOffset;\nvoid main() { gl_Position = vec4(aPosition + uOffset, 1.0); }\n",
        "<test vertex>");
    const cg::gl::ShaderSource fs = library.assembleText(
        "uniform vec4 uColour[2];\nuniform int uMode;\nuniform sampler2D uTable;\nout vec4 c;\n"
        "void main() { c = uColour[uMode] + texture(uTable, vec2(0.5)); }\n",
        "<test fragment>");
    cg::gl::keepPrograms(true);
    const unsigned first = cg::gl::compileProgram(vs, fs);
    glUseProgram(first);
    glUniform3f(glGetUniformLocation(first, "uOffset"), 1.0f, 2.0f, 3.0f);
    glUniform4f(glGetUniformLocation(first, "uColour[1]"), 4.0f, 5.0f, 6.0f, 7.0f);
    glUniform1i(glGetUniformLocation(first, "uMode"), 1);
    glUniform1i(glGetUniformLocation(first, "uTable"), 3);
    glUseProgram(0);
    cg::gl::releaseProgram(first);  // kept: not deleted
    const int linked = cg::gl::compileTimeSoFar().programs;

    // The same two sources: the same program, linked no more, as a fresh link leaves it.
    const unsigned again = cg::gl::compileProgram(vs, fs);
    CHECK(again == first);
    CHECK(glIsProgram(again) == GL_TRUE);
    CHECK(cg::gl::compileTimeSoFar().programs == linked);
    float offset[3] = {9, 9, 9}, colour[4] = {9, 9, 9, 9};
    GLint mode = 9, table = 9;
    glGetUniformfv(again, glGetUniformLocation(again, "uOffset"), offset);
    glGetUniformfv(again, glGetUniformLocation(again, "uColour[1]"), colour);
    glGetUniformiv(again, glGetUniformLocation(again, "uMode"), &mode);
    glGetUniformiv(again, glGetUniformLocation(again, "uTable"), &table);
    CHECK(offset[0] == 0.0f);
    CHECK(offset[2] == 0.0f);
    CHECK(colour[0] == 0.0f);
    CHECK(colour[3] == 0.0f);
    CHECK(mode == 0);
    CHECK(table == 0);

    // Another source is another program; with keeping off, a release deletes.
    const cg::gl::ShaderSource other = library.assembleText("out vec4 c;\nvoid main() { c = vec4(1.0); }\n", "<other>");
    const unsigned different = cg::gl::compileProgram(vs, other);
    CHECK(different != first);
    cg::gl::keepPrograms(false);
    const unsigned loose = cg::gl::compileProgram(vs, other);
    CHECK(loose != different);
    cg::gl::releaseProgram(loose);
    CHECK(glIsProgram(loose) == GL_FALSE);
}
