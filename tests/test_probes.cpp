// The grader's probes and samplers: GLSL probes generated for every function that has a
// GLSL twin, lobe plots, the samplers the energy test relies on, and the rubric's kinds.
#include "probes/albedo.h"
#include "cg/error.h"
#include "cg/scene.h"
#include "probes/lobe.h"
#include "probes/probes.h"
#include "rubric/rubric.h"
#include "test_support.h"
#include "worker/glsl.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <glm/glm.hpp>

using Catch::Matchers::Contains;
using namespace cg::grader;

TEST_CASE("every probe makes inputs of its own width, and its suspects answer finitely", "[probes]") {
    REQUIRE(allProbes().size() == 28);  // 21 of assignments 1 to 3, 7 of assignment 4
    for (const Probe& probe : allProbes()) {
        INFO(probe.function);
        Rng rng(3);
        const auto inputs = probe.random(rng, 50);
        REQUIRE(inputs.size() == 50);
        for (const ProbeInput& in : inputs) CHECK(in.values.size() == static_cast<size_t>(probe.inputWidth()));
        for (const ProbeInput& in : probe.extreme()) CHECK(in.values.size() == static_cast<size_t>(probe.inputWidth()));
        if (probe.lobe) CHECK(probe.lobe().size() == 362);
        std::vector<float> out(static_cast<size_t>(probe.outputWidth));
        for (const Suspect& s : probe.suspects) {
            s.candidate(inputs[7].values.data(), out.data());
            // A mistake whose answer is NaN (a table node read as stored) says so in its hint.
            if (std::string(s.hint).find("NaN") != std::string::npos) continue;
            for (float x : out) CHECK(std::isfinite(x));
        }
    }
}

TEST_CASE("GLSL probes call the student's function with every field in place", "[probes]") {
    const std::string lambert = glslProbeSource(findProbe("lambert"));
    CHECK_THAT(lambert, Contains("#include \"brdf.glsl\""));
    CHECK_THAT(lambert, Contains("Material m;"));
    CHECK_THAT(lambert, Contains("m.kd = vec3(cgIn(base + 3), cgIn(base + 4), cgIn(base + 5));"));
    CHECK_THAT(lambert, Contains("vec3 v = vec3(cgIn(base + 25), cgIn(base + 26), cgIn(base + 27));"));
    CHECK_THAT(lambert, Contains("cgOut = vec4(lambert(m, n, l, v), 0.0);"));
    const std::string beckmann = glslProbeSource(findProbe("beckmann"));
    CHECK_THAT(beckmann, Contains("float m = float(cgIn(base + 1));"));
    CHECK_THAT(beckmann, Contains("cgOut = vec4(beckmann(cosThetaH, m), 0.0, 0.0, 0.0);"));
    CHECK(findProbe("faceNormal").glslFile.empty());  // C++ only
}

TEST_CASE("lobe samples sweep the plane of incidence and plots show both lobes", "[probes]") {
    const auto samples = cg::lobeSamples({30.0f}, 5);
    REQUIRE(samples.size() == 5);
    CHECK(samples[0].viewDegrees == Approx(-90.0f));
    CHECK(samples[4].viewDegrees == Approx(90.0f));
    CHECK(samples[2].v.z == Approx(1.0f));
    CHECK(samples[0].l.x == Approx(-0.5f));
    CHECK(samples[3].label() == "lobe:30:45");
    const Probe& phong = findProbe("phong");
    const auto inputs = phong.lobe();
    std::vector<std::string> labels;
    std::vector<float> expected, actual;
    for (size_t i = 0; i < inputs.size(); ++i) {
        labels.push_back(inputs[i].label);
        const float x = std::exp(-0.01f * static_cast<float>((i % 181) - 150) * static_cast<float>((i % 181) - 150));
        expected.insert(expected.end(), {x, x, x});
        actual.insert(actual.end(), {2 * x, 2 * x, 2 * x});
    }
    const std::string path = cg::test::tempDir("lobe") + "/phong.svg";
    writeLobePlot(path, phong, labels, expected, actual);
    const std::string svg = cg::test::readText(path);
    CHECK_THAT(svg, Contains("<svg"));
    CHECK_THAT(svg, Contains("light at 30"));
    CHECK_THAT(svg, Contains("light at 60"));
    CHECK_THAT(svg, Contains("yours reaches 2.0"));
}

TEST_CASE("the energy test's samplers are normalized densities", "[probes]") {
    // E over uniform directions on the sphere of pdf * 4 pi is 1 for a normalized density.
    Rng rng(9);
    const glm::dvec3 l = glm::normalize(glm::dvec3(0.5, 0.0, 0.8));
    for (LobeShape shape : {LobeShape{Lobe::Phong, 10.0, 0.0}, LobeShape{Lobe::BlinnPhong, 10.0, 0.0},
                            LobeShape{Lobe::Beckmann, 0.0, 0.5}}) {
        double sum = 0.0;
        const int n = 400000;
        for (int i = 0; i < n; ++i) {
            const double z = 2.0 * openUniform(rng) - 1.0, phi = 6.283185307179586 * openUniform(rng);
            const double r = std::sqrt(1.0 - z * z);
            sum += lobePdf(shape, l, glm::dvec3(r * std::cos(phi), r * std::sin(phi), z));
        }
        CHECK(sum / n * 4.0 * 3.141592653589793 == Approx(1.0).epsilon(0.03));
        // Samples follow the density: their mean direction leans where it is large.
        glm::dvec3 mean(0.0);
        for (int i = 0; i < 2000; ++i) mean += sampleLobe(shape, l, rng);
        CHECK(glm::normalize(mean).x < 0.0);  // towards the mirror side of l
    }
    double cosine = 0.0;
    for (int i = 0; i < 10000; ++i) cosine += sampleCosine(rng).z;
    CHECK(cosine / 10000 == Approx(2.0 / 3.0).epsilon(0.02));  // E[cos] under cos/pi
}

TEST_CASE("property and GLSL tests parse, and bad ones are reported per test", "[rubric]") {
    const std::string dir = cg::test::tempDir("rubric-kinds");
    cg::test::writeText(dir + "/rubric.json", R"({"tests": [
      {"id": "A2T1.lambert.random", "kind": "numeric", "function": "lambert", "inputs": "random", "count": 10, "points": 1},
      {"id": "A2G1.lambert.glsl", "kind": "numeric", "function": "lambert", "language": "glsl", "reference": "A2T1.lambert.random", "points": 1},
      {"id": "A2T2.phong.energy", "kind": "property", "function": "phong", "property": "energy", "expect": "violated", "points": 0},
      {"id": "bad.glsl", "kind": "numeric", "function": "faceNormal", "language": "glsl", "reference": "x", "points": 1},
      {"id": "bad.reference", "kind": "numeric", "function": "lambert", "language": "glsl", "reference": "nonesuch", "points": 1},
      {"id": "bad.expect", "kind": "property", "function": "phong", "property": "energy", "expect": "maybe", "points": 0}
    ]})");
    const Rubric rubric = loadRubric(dir + "/rubric.json", CG_TEST_SOURCE_DIR);
    REQUIRE(rubric.tests.size() == 6);
    CHECK(rubric.tests[1].problem.empty());
    CHECK(rubric.tests[1].tasks == std::vector<std::string>{"A2G1"});
    CHECK(rubric.tests[1].inputs == "random");
    CHECK_THAT(rubric.tests[1].reference, Contains("A2T1.lambert.random.json"));
    CHECK(rubric.tests[2].kind == TestKind::Property);
    CHECK_FALSE(rubric.tests[2].expectHolds);
    CHECK_THAT(rubric.tests[3].problem, Contains("faceNormal has no GLSL version"));
    CHECK_THAT(rubric.tests[4].problem, Contains("no numeric test \"nonesuch\""));
    CHECK_THAT(rubric.tests[5].problem, Contains("expected \"holds\" or \"violated\""));
}

TEST_CASE("scene materials take published indices of refraction from presets", "[scene]") {
    const std::string dir = cg::test::tempDir("scene-preset");
    cg::test::writeText(dir + "/s.json", R"({"materials": {
        "gold": {"model": "cook-torrance", "preset": "gold", "roughness": 0.2},
        "glass": {"model": "cook-torrance", "preset": "glass", "kd": 0.1}},
      "objects": [{"mesh": "cube", "material": "gold"}, {"mesh": "cube", "material": "glass"}]})");
    const cg::Scene scene = cg::loadScene(dir + "/s.json");
    auto named = [&](const std::string& name) {
        for (const cg::SceneMaterial& m : scene.materials) {
            if (m.name == name) return m.params;
        }
        FAIL("no material " << name);
        return cg::Material{};
    };
    const cg::Material gold = named("gold");
    CHECK(gold.k.r > 3.0f);
    CHECK(gold.kd == glm::vec3(0.0f));
    CHECK(gold.ks == glm::vec3(1.0f));
    CHECK(gold.roughness == Approx(0.2f));
    const cg::Material glass = named("glass");
    CHECK(glass.eta.g == Approx(1.5185f));
    CHECK(glass.kd == glm::vec3(0.1f));
    cg::test::writeText(dir + "/bad.json", R"({"materials": {"x": {"model": "lambert", "preset": "unobtainium"}},
      "objects": [{"mesh": "cube", "material": "x"}]})");
    CHECK_THAT(cg::test::errorOf([&] { cg::loadScene(dir + "/bad.json"); }),
               Contains("materials.x.preset: no preset \"unobtainium\"; the presets are: gold, silver"));
}
