// The GLSL stage harness (grader/src/worker/glsl_stage.h) on hand-made probes: the solution's
// shading.glsl, flat.vert, gouraud.vert, phong.vert and phong.frag agree with the C++
// solution on seeded inputs, the stubs report their CG_TODO at file:line, and a compile
// error in a student's file is reported there. Also the function harness's measured
// tables (worker/glsl.cpp, A4G1): each input's table bound as a 3D texture.
#include "cg/course.h"
#include "cg/gl/context.h"
#include "cg/runtime_config.h"
#include "probes/probes_a4.h"
#include "worker/glsl.h"
#include "worker/glsl_stage.h"
#include "test_support.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <set>

using namespace cg::grader;
using Catch::Matchers::Contains;

namespace {

namespace fs = std::filesystem;

// The uniforms of cg/common.glsl as the probes pack them, after two vec3 of the stage's own
// (position and normal, or for flat shading the triangle's three corners: 9 floats).
std::vector<GlslField> uniformFields() {
    return {{"uCameraPosition", "vec3"},
            {"uAmbient", "vec3"},
            {"uMaterial.ka", "vec3"},
            {"uMaterial.kd", "vec3"},
            {"uMaterial.ks", "vec3"},
            {"uMaterial.shininess", "float"},
            {"uMaterial.roughness", "float"},
            {"uMaterial.eta", "vec3"},
            {"uMaterial.k", "vec3"},
            {"uMaterial.alpha", "vec2"},
            {"uReflectionModel", "int"},
            {"uPointLightCount", "int"},
            {"uPointLightPosition[0]", "vec3"},
            {"uPointLightIntensity[0]", "vec3"},
            {"uPointLightPosition[1]", "vec3"},
            {"uPointLightIntensity[1]", "vec3"},
            {"uDirLightCount", "int"},
            {"uDirLightDirection[0]", "vec3"},
            {"uDirLightIrradiance[0]", "vec3"},
            {"uModel", "mat4"},
            {"uNormalMatrix", "mat3"},
            {"uViewProjection", "mat4"}};
}
constexpr int kUniformWidth = 87;

struct Uniforms {
    cg::PointLight points[2];
    cg::DirectionalLight directional[1];
    cg::ShadingUniforms u;
};

glm::vec3 v3(const float* p) { return {p[0], p[1], p[2]}; }

// The C++ uniforms of the packed block at `g`.
Uniforms uniformsAt(const float* g) {
    Uniforms s;
    s.u.eye = v3(g);
    s.u.ambient = v3(g + 3);
    s.u.material = materialAt(g + 6);
    s.u.reflectionModel = static_cast<cg::ReflectionModel>(static_cast<int>(g[25]));
    s.u.pointLightCount = static_cast<int>(g[26]);
    for (int k = 0; k < 2; ++k) s.points[k] = {v3(g + 27 + 6 * k), v3(g + 30 + 6 * k)};
    s.u.directionalLightCount = static_cast<int>(g[39]);
    s.directional[0] = {v3(g + 40), v3(g + 43)};
    s.u.model = glm::make_mat4(g + 46);
    s.u.normalMatrix = glm::make_mat3(g + 62);
    s.u.viewProjection = glm::make_mat4(g + 71);
    s.u.pointLights = s.points;
    s.u.directionalLights = s.directional;
    return s;
}

void push(std::vector<float>& out, glm::vec3 v) { out.insert(out.end(), {v.x, v.y, v.z}); }

// `count` inputs: `own` floats of the stage (a point near the origin and a unit normal,
// or three corners), then the uniforms: up to two point lights and one directional, every
// reflection model, a model matrix with a non-uniform scale.
std::vector<float> randomInputs(int count, int own, unsigned seed) {
    cg::grader::Rng rng(seed);
    std::vector<float> in;
    for (int i = 0; i < count; ++i) {
        for (int k = 0; k < own / 3; ++k) push(in, k == 1 && own == 6 ? rng.unitVector() : 0.5f * rng.unitVector());
        const glm::vec3 eye = 4.0f * rng.unitVector();
        push(in, eye);
        push(in, glm::vec3(rng.uniform(0, 0.3f), rng.uniform(0, 0.3f), rng.uniform(0, 0.3f)));
        cg::Material m;
        m.ka = glm::vec3(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1));
        m.kd = glm::vec3(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1));
        m.ks = glm::vec3(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1));
        m.shininess = rng.uniform(1, 60);
        m.roughness = rng.uniform(0.1f, 0.6f);
        m.eta = glm::vec3(rng.uniform(1.2f, 2.5f));
        m.k = glm::vec3(rng.uniform(0, 3));
        m.alpha = glm::vec2(rng.uniform(0.1f, 0.5f), rng.uniform(0.1f, 0.5f));
        appendMaterial(m, in);
        in.push_back(static_cast<float>(i % 7));
        in.push_back(static_cast<float>(i % 3));
        for (int k = 0; k < 2; ++k) {
            push(in, rng.uniform(1.5f, 4) * rng.unitVector());
            push(in, glm::vec3(rng.uniform(0, 5)));
        }
        in.push_back(static_cast<float>((i / 3) % 2));
        push(in, rng.unitVector());
        push(in, glm::vec3(rng.uniform(0, 2)));
        glm::mat4 model = glm::translate(glm::mat4(1.0f), 0.3f * rng.unitVector());
        model = glm::rotate(model, rng.uniform(0, 6), rng.unitVector());
        model = glm::scale(model, glm::vec3(rng.uniform(0.5f, 2), rng.uniform(0.5f, 2), rng.uniform(0.5f, 2)));
        const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(model)));
        const glm::mat4 viewProjection = glm::perspective(0.8f, 1.5f, 0.1f, 20.0f) *
                                         glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
        in.insert(in.end(), glm::value_ptr(model), glm::value_ptr(model) + 16);
        in.insert(in.end(), glm::value_ptr(normalMatrix), glm::value_ptr(normalMatrix) + 9);
        in.insert(in.end(), glm::value_ptr(viewProjection), glm::value_ptr(viewProjection) + 16);
    }
    return in;
}

Probe stageProbe(GlslStage stage, const char* file, std::vector<GlslField> own, int outputWidth) {
    Probe p;
    p.function = file;
    p.glslFile = file;
    p.glslStage = stage;
    p.outputWidth = outputWidth;
    int ownWidth = 0;
    for (const GlslField& f : own) ownWidth += f.width();
    p.fields = {{"own", ownWidth}, {"uniforms", kUniformWidth}};
    p.glslFields = own;
    for (const GlslField& f : uniformFields()) p.glslFields.push_back(f);
    return p;
}

// flat.vert's attributes from the triangle's corners: the first corner, the face normal
// and the centroid (object space).
void flatInputs(const float* in, float* out) {
    const glm::vec3 p0 = v3(in), p1 = v3(in + 3), p2 = v3(in + 6);
    const glm::vec3 n = glm::normalize(glm::cross(p1 - p0, p2 - p0)), c = (p0 + p1 + p2) / 3.0f;
    const float own[9] = {p0.x, p0.y, p0.z, n.x, n.y, n.z, c.x, c.y, c.z};
    std::copy(own, own + 9, out);
    std::copy(in + 9, in + 9 + kUniformWidth, out + 9);
}

cg::gl::ShaderLibrary library(const std::string& studentDir) {
    std::set<std::string> names;
    for (const std::string& f : cg::test::studentFiles()) {
        if (f.rfind("shaders/", 0) == 0) names.insert(f.substr(8));
    }
    std::vector<std::string> dirs;
    if (!studentDir.empty()) dirs.push_back(studentDir);
    return cg::gl::ShaderLibrary(cg::gl::ShaderSearch{dirs, cg::test::sourcePath("assignments/shaders"),
                                                      cg::test::sourcePath("framework/shaders"), names});
}

std::string solutionShaders() { return cg::test::sourcePath("solutions/shaders"); }

const cg::CourseModule& solution() {
    static const cg::CourseModule module = cg::CourseModule::load(
        cg::RuntimeConfig::loadFile(std::string(CG_TEST_BINARY_DIR) + "/cg-config.json").module("solution").library);
    return module;
}

// The rubric's tolerance for the GLSL twins: rel 2e-3, abs 1e-5 (A4G1: abs 0.03).
void compare(const std::vector<float>& gpu, const std::vector<float>& cpu, int width, float abs = 1e-5f) {
    REQUIRE(gpu.size() == cpu.size());
    int bad = 0;
    for (size_t i = 0; i < cpu.size(); ++i) {
        if (std::isnan(cpu[i]) && std::isnan(gpu[i])) continue;
        if (!(std::abs(gpu[i] - cpu[i]) <= 2e-3f * std::abs(cpu[i]) + abs)) {
            if (++bad <= 3) {
                const size_t input = i / static_cast<size_t>(width);
                UNSCOPED_INFO("input " << input << " component " << i % static_cast<size_t>(width) << ": GLSL "
                                       << gpu[i] << ", C++ " << cpu[i]);
            }
        }
    }
    CHECK(bad == 0);
}

bool haveGl() {
    std::string why;
    if (cg::test::headlessGl(&why)) return true;
    WARN("skipped: " << why);
    return false;
}

constexpr int kCount = 300;

}  // namespace

TEST_CASE("the GLSL stage harness runs the solution's shaders as the C++ solution computes them",
          "[glsl-stage][gl]") {
    if (!haveGl() || !fs::is_directory(solutionShaders())) return;
    auto context = cg::gl::OffscreenContext::create();
    const cg::gl::ShaderLibrary shaders = library(solutionShaders());
    const cg::CourseApi& api = solution().api();
    std::vector<cg::TodoHit> todos;

    SECTION("illuminate in shading.glsl, with the uniforms as globals") {
        Probe p = stageProbe(GlslStage::Uniforms, "shading.glsl",
                             {{"position", "vec3", GlslField::Local}, {"n", "vec3", GlslField::Local}}, 3);
        p.glslCall = "illuminate(position, n)";
        const std::vector<float> in = randomInputs(kCount, 6, 11);
        std::vector<float> cpu;
        for (int i = 0; i < kCount; ++i) {
            const float* x = &in[static_cast<size_t>(i * p.inputWidth())];
            const Uniforms s = uniformsAt(x + 6);
            push(cpu, api.illuminate(s.u, v3(x), v3(x + 3)));
        }
        compare(evaluateGlslStage(p, in.data(), kCount, shaders, todos), cpu, 3);
    }
    SECTION("flat.vert's colour, from the corners made attributes") {
        Probe p = stageProbe(GlslStage::Vertex, "flat.vert",
                             {{"aPosition", "vec3", GlslField::Attribute},
                              {"aFaceNormal", "vec3", GlslField::Attribute},
                              {"aCentroid", "vec3", GlslField::Attribute}},
                             7);
        p.glslInputs = flatInputs;
        p.glslOutputs = {{"gl_Position", 4}, {"vColour", 3}};
        const std::vector<float> in = randomInputs(kCount, 9, 12);
        std::vector<float> cpu;
        for (int i = 0; i < kCount; ++i) {
            const float* x = &in[static_cast<size_t>(i * p.inputWidth())];
            const Uniforms s = uniformsAt(x + 9);
            const glm::vec4 clip = s.u.viewProjection * s.u.model * glm::vec4(v3(x), 1.0f);
            cpu.insert(cpu.end(), {clip.x, clip.y, clip.z, clip.w});
            push(cpu, api.flatColour(s.u, v3(x), v3(x + 3), v3(x + 6)));
        }
        compare(evaluateGlslStage(p, in.data(), kCount, shaders, todos), cpu, 7);
    }
    SECTION("gouraud.vert and phong.vert, each output captured") {
        for (const char* file : {"gouraud.vert", "phong.vert"}) {
            INFO(file);
            const bool gouraud = std::string(file) == "gouraud.vert";
            Probe p = stageProbe(GlslStage::Vertex, file,
                                 {{"aPosition", "vec3", GlslField::Attribute}, {"aNormal", "vec3", GlslField::Attribute}},
                                 gouraud ? 7 : 10);
            p.glslOutputs = gouraud ? std::vector<GlslOutput>{{"gl_Position", 4}, {"vColour", 3}}
                                    : std::vector<GlslOutput>{{"gl_Position", 4}, {"vWorldPosition", 3}, {"vWorldNormal", 3}};
            const std::vector<float> in = randomInputs(kCount, 6, 13);
            std::vector<float> cpu;
            for (int i = 0; i < kCount; ++i) {
                const float* x = &in[static_cast<size_t>(i * p.inputWidth())];
                const Uniforms s = uniformsAt(x + 6);
                const cg::Varyings v = (gouraud ? api.gouraudVertex : api.phongVertex)(s.u, {v3(x), v3(x + 3)});
                cpu.insert(cpu.end(), {v.clipPosition.x, v.clipPosition.y, v.clipPosition.z, v.clipPosition.w});
                if (gouraud) {
                    push(cpu, v.colour);
                } else {
                    push(cpu, v.worldPosition);
                    push(cpu, v.worldNormal);
                }
            }
            compare(evaluateGlslStage(p, in.data(), kCount, shaders, todos), cpu, p.outputWidth);
        }
    }
    SECTION("phong.frag's colour, from the varyings of a generated vertex shader") {
        Probe p = stageProbe(GlslStage::Fragment, "phong.frag",
                             {{"vWorldPosition", "vec3", GlslField::Varying}, {"vWorldNormal", "vec3", GlslField::Varying}},
                             3);
        std::vector<float> in = randomInputs(kCount, 6, 14);
        std::vector<float> cpu;
        for (int i = 0; i < kCount; ++i) {
            float* x = &in[static_cast<size_t>(i * p.inputWidth())];
            for (int c = 3; c < 6; ++c) x[c] *= 0.5f + 0.01f * static_cast<float>(i % 100);  // not unit: interpolated
            const Uniforms s = uniformsAt(x + 6);
            cg::Varyings v;
            v.worldPosition = v3(x);
            v.worldNormal = v3(x + 3);
            push(cpu, api.phongFragment(s.u, v));
        }
        compare(evaluateGlslStage(p, in.data(), kCount, shaders, todos), cpu, 3);
    }
    CHECK(todos.empty());
}

TEST_CASE("the A3 GLSL twins on the solution's shaders agree with the C++ solution on the graded inputs",
          "[glsl-stage][gl]") {
    if (!haveGl() || !fs::is_directory(solutionShaders())) return;
    auto context = cg::gl::OffscreenContext::create();
    const cg::gl::ShaderLibrary shaders = library(solutionShaders());
    for (const char* function : {"illuminate", "flatColour", "gouraudVertex", "phongVertex", "phongFragment"}) {
        const Probe& p = findProbe(function);
        INFO(function);
        REQUIRE(p.glslStage != GlslStage::Function);
        Rng rng(41);
        std::vector<ProbeInput> inputs = p.random(rng, 500);
        // The rubric grades illuminate's extreme cases in GLSL too.
        if (std::string(function) == "illuminate") {
            for (const ProbeInput& in : p.extreme()) inputs.push_back(in);
        }
        std::vector<float> in, cpu(inputs.size() * static_cast<size_t>(p.outputWidth));
        for (size_t i = 0; i < inputs.size(); ++i) {
            in.insert(in.end(), inputs[i].values.begin(), inputs[i].values.end());
            p.evaluate(solution().api(), inputs[i].values.data(), &cpu[i * static_cast<size_t>(p.outputWidth)]);
        }
        std::vector<cg::TodoHit> todos;
        compare(evaluateGlslStage(p, in.data(), inputs.size(), shaders, todos), cpu, p.outputWidth);
        CHECK(todos.empty());
    }
}

TEST_CASE("the A3 GLSL twins report the stub shaders' CG_TODO at their file and line", "[glsl-stage][gl]") {
    if (!haveGl()) return;
    auto context = cg::gl::OffscreenContext::create();
    const cg::gl::ShaderLibrary stubs = library("");
    for (const char* function : {"illuminate", "flatColour", "gouraudVertex", "phongVertex", "phongFragment"}) {
        const Probe& p = findProbe(function);
        INFO(function);
        Rng rng(1);
        std::vector<float> in;
        for (const ProbeInput& x : p.random(rng, 4)) in.insert(in.end(), x.values.begin(), x.values.end());
        std::vector<cg::TodoHit> todos;
        const std::vector<float> out = evaluateGlslStage(p, in.data(), 4, stubs, todos);
        CHECK(out.size() == static_cast<size_t>(4 * p.outputWidth));
        // The stub's own CG_TODO line, found in its text.
        const std::string stub = cg::test::readText(cg::test::sourcePath("assignments/shaders/" + p.glslFile));
        const size_t at = stub.find("CG_TODO(" + p.glslTask + ")");
        REQUIRE(at != std::string::npos);
        const int line = 1 + static_cast<int>(std::count(stub.begin(), stub.begin() + static_cast<long>(at), '\n'));
        bool found = false;
        for (const cg::TodoHit& t : todos) {
            found = found || (t.tag == p.glslTask && fs::path(t.file).filename() == p.glslFile && t.line == line);
        }
        CHECK(found);
    }
}

TEST_CASE("a vertex shader without the output the stage test reads is told which one, at its file",
          "[glsl-stage][gl]") {
    if (!haveGl() || !fs::is_directory(solutionShaders())) return;
    auto context = cg::gl::OffscreenContext::create();
    const std::string dir = cg::test::tempDir("glsl-stage-renamed-output");
    std::string text = cg::test::readText(solutionShaders() + "/gouraud.vert");
    for (size_t at = text.find("vColour"); at != std::string::npos; at = text.find("vColour", at)) {
        text.replace(at, 7, "vColor");
    }
    cg::test::writeText(dir + "/gouraud.vert", text);
    const Probe& p = findProbe("gouraudVertex");
    Rng rng(2);
    const std::vector<float> in = p.random(rng, 1).front().values;
    std::vector<cg::TodoHit> todos;
    const std::string message = cg::test::errorOf([&] { evaluateGlslStage(p, in.data(), 1, library(dir), todos); });
    CHECK_THAT(message, Contains("/gouraud.vert: error: the grader reads the outputs gl_Position, vColour"));
    CHECK_THAT(message, Contains("keep the stub's output declarations"));
}

TEST_CASE("a stage shader without main() is told so at its own file, never at the grader's code",
          "[glsl-stage][gl]") {
    if (!haveGl() || !fs::is_directory(solutionShaders())) return;
    auto context = cg::gl::OffscreenContext::create();
    for (const char* function : {"gouraudVertex", "phongFragment"}) {
        const Probe& p = findProbe(function);
        const std::string dir = cg::test::tempDir(std::string("glsl-stage-no-main-") + function);
        std::string text = cg::test::readText(solutionShaders() + "/" + p.glslFile);
        const size_t at = text.find("void main()");
        REQUIRE(at != std::string::npos);
        text.replace(at, 11, "void mian()");
        cg::test::writeText(dir + "/" + p.glslFile, text);
        Rng rng(3);
        const std::vector<float> in = p.random(rng, 1).front().values;
        std::vector<cg::TodoHit> todos;
        const std::string message = cg::test::errorOf([&] { evaluateGlslStage(p, in.data(), 1, library(dir), todos); });
        INFO(function << ": " << message);
        CHECK_THAT(message, Contains("/" + p.glslFile + ": error: this shader has no `void main()`"));
        CHECK_THAT(message, !Contains("<grader"));
    }
}

// A4G1's twin reads the table its input names; the harness draws once per table with it
// bound as uBrdfTable. The inputs span every built-in table, so a table bound to the wrong
// inputs, or the same one for all, shows.
TEST_CASE("the A4G1 twin runs the solution's measured.glsl on each input's own table as the C++ solution does",
          "[glsl-stage][gl]") {
    if (!haveGl() || !fs::is_directory(solutionShaders())) return;
    auto context = cg::gl::OffscreenContext::create();
    const Probe& p = findProbe("tabulatedBrdf");
    REQUIRE(p.glslTable != nullptr);
    REQUIRE(p.glslFile == "measured.glsl");
    Rng rng(47);
    std::vector<ProbeInput> inputs = p.random(rng, 400);
    for (const ProbeInput& in : p.extreme()) inputs.push_back(in);
    std::vector<float> in, cpu(inputs.size() * 3);
    std::set<int> tables;
    for (size_t i = 0; i < inputs.size(); ++i) {
        in.insert(in.end(), inputs[i].values.begin(), inputs[i].values.end());
        p.evaluate(solution().api(), inputs[i].values.data(), &cpu[i * 3]);
        tables.insert(static_cast<int>(inputs[i].values[0]));
    }
    CHECK(tables.size() == static_cast<size_t>(a4::kTableCount));
    std::vector<cg::TodoHit> todos;
    compare(evaluateGlsl(p, in.data(), inputs.size(), library(solutionShaders()), todos), cpu, 3, 0.03f);
    CHECK(todos.empty());
}

TEST_CASE("the A4G1 twin of the stub reports its CG_TODO at its file and line and answers 0", "[glsl-stage][gl]") {
    if (!haveGl()) return;
    auto context = cg::gl::OffscreenContext::create();
    const Probe& p = findProbe("tabulatedBrdf");
    Rng rng(3);
    std::vector<float> in;
    for (const ProbeInput& x : p.random(rng, 8)) in.insert(in.end(), x.values.begin(), x.values.end());
    std::vector<cg::TodoHit> todos;
    const std::vector<float> out = evaluateGlsl(p, in.data(), 8, library(""), todos);
    REQUIRE(out.size() == 8 * 3);
    for (float x : out) CHECK(x == 0.0f);
    const std::string stub = cg::test::readText(cg::test::sourcePath("assignments/shaders/measured.glsl"));
    const size_t at = stub.find("CG_TODO(A4G1)");
    REQUIRE(at != std::string::npos);
    const int line = 1 + static_cast<int>(std::count(stub.begin(), stub.begin() + static_cast<long>(at), '\n'));
    bool found = false;
    for (const cg::TodoHit& t : todos) {
        found = found || (t.tag == "A4G1" && fs::path(t.file).filename() == "measured.glsl" && t.line == line);
    }
    CHECK(found);
}
