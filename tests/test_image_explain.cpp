// Tests of grader/src/kinds/image_explain.h: what an image test's difference shows in numbers
// (brighter by a factor, highlights, silhouettes, facets) on synthetic images, the nearest
// seeded bug from stored signatures (named only when close and clear, silent when stale),
// and the dependency note of an image test.
#include "grading/grading.h"
#include "kinds/image_explain.h"

#include "test_support.h"

#include <catch2/catch.hpp>
#include <glm/glm.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

using Catch::Matchers::Contains;
using namespace cg::grader;

namespace {

const glm::vec3 kBackground(0.05f, 0.05f, 0.06f);
constexpr int kSize = 128;
constexpr float kRadius = 44.0f;

glm::vec3 lightDirection() { return glm::normalize(glm::vec3(-0.5f, 0.6f, 0.8f)); }
// Ambient and diffuse, no highlight, for a surface of normal n.
glm::vec3 diffuseOnly(glm::vec3 n, float scale = 1.0f) {
    return scale * (glm::vec3(0.03f) + glm::vec3(0.30f, 0.16f, 0.10f) * std::max(0.0f, glm::dot(n, lightDirection())));
}
// The normal of the flat facet that n lies in (a coarse grid on the normal).
glm::vec3 facetOf(glm::vec3 n) { return glm::normalize(glm::floor(n * 2.5f) + 0.5f); }

// A lit sphere over the background, as the scenes show one: ambient, diffuse from the
// upper left and a highlight; `transform` changes each object pixel (the unit normal
// and the reference's colour given).
template <typename Transform>
cg::Image sphere(Transform transform) {
    cg::Image image(kSize, kSize, kBackground);
    const glm::vec3 l = lightDirection();
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            const float px = (x + 0.5f - kSize / 2.0f) / kRadius, py = (kSize / 2.0f - y - 0.5f) / kRadius;
            if (px * px + py * py >= 1.0f) continue;
            const glm::vec3 n(px, py, std::sqrt(1.0f - px * px - py * py));
            const glm::vec3 h = glm::normalize(l + glm::vec3(0, 0, 1));
            const float specular = std::pow(std::max(0.0f, glm::dot(n, h)), 60.0f);
            const glm::vec3 colour = diffuseOnly(n) + glm::vec3(0.5f) * specular;
            image.at(x, y) = transform(n, colour);
        }
    }
    return image;
}
cg::Image reference() {
    return sphere([](glm::vec3, glm::vec3 c) { return c; });
}

std::string joined(const std::vector<std::string>& lines) {
    std::string text;
    for (const std::string& line : lines) text += line + "\n";
    return text;
}

std::vector<std::string> explain(const cg::Image& render, const cg::Image& ref) {
    return describeDifference(differenceStats(cg::quantizeLikePng(render), cg::quantizeLikePng(ref), kBackground));
}

}  // namespace

TEST_CASE("image explanation: twice as bright everywhere is a factor 2", "[image][explain]") {
    const cg::Image ref = reference();
    const cg::Image render = sphere([](glm::vec3, glm::vec3 c) { return 2.0f * c; });
    const DifferenceStats s = differenceStats(cg::quantizeLikePng(render), cg::quantizeLikePng(ref), kBackground);
    CHECK(s.medianRatio == Approx(2.0).margin(0.05));
    CHECK(s.ratioAgreement > 0.9);
    const std::string text = joined(describeDifference(s));
    INFO(text);
    CHECK_THAT(text, Contains("brighter than the reference by a factor 2.0"));
    CHECK_THAT(text, !Contains("silhouettes"));
    // And half as bright: darker by a factor 2.
    const std::string darker = joined(explain(sphere([](glm::vec3, glm::vec3 c) { return 0.5f * c; }), ref));
    INFO(darker);
    CHECK_THAT(darker, Contains("darker than the reference by a factor 2.0"));
    // Unlit but for the ambient term: no factor of infinity, and a flat colour is no facet.
    const std::string unlit = joined(explain(sphere([](glm::vec3, glm::vec3) { return glm::vec3(0.002f); }), ref));
    INFO(unlit);
    CHECK_THAT(unlit, Contains("the object is almost unlit"));
    CHECK_THAT(unlit, !Contains("inf") && !Contains("piecewise constant"));
    // Twenty times too bright: clipped white, which is no facet either.
    const std::string white = joined(explain(sphere([](glm::vec3, glm::vec3 c) { return 20.0f * c; }), ref));
    INFO(white);
    CHECK_THAT(white, Contains("of the object is clipped at full brightness in your render"));
    CHECK_THAT(white, !Contains("piecewise constant"));
}

TEST_CASE("image explanation: a difference only in the highlight is said to be there", "[image][explain]") {
    const cg::Image ref = reference();
    // The highlight gone (the specular term dropped): the rest unchanged.
    const cg::Image render = sphere([](glm::vec3 n, glm::vec3) { return diffuseOnly(n); });
    const std::string text = joined(explain(render, ref));
    INFO(text);
    CHECK_THAT(text, Contains("of the difference lies in the highlights"));
    CHECK_THAT(text, !Contains("by a factor"));  // most of the object is unchanged
}

TEST_CASE("image explanation: a difference only at the edges is on the silhouettes", "[image][explain]") {
    const cg::Image ref = reference();
    const cg::Image render = sphere([](glm::vec3 n, glm::vec3 c) { return n.z < 0.25f ? glm::vec3(0.8f) : c; });
    const std::string text = joined(explain(render, ref));
    INFO(text);
    CHECK_THAT(text, Contains("of the difference lies in the silhouettes"));
}

TEST_CASE("image explanation: facets where the reference is smooth, and the reverse", "[image][explain]") {
    const cg::Image smooth = reference();
    // One colour per patch of the surface (a coarse grid on the normal): flat shading.
    const cg::Image faceted = sphere([](glm::vec3 n, glm::vec3) { return diffuseOnly(facetOf(n)); });
    const DifferenceStats s = differenceStats(cg::quantizeLikePng(faceted), cg::quantizeLikePng(smooth), kBackground);
    INFO("flat share: render " << s.flatShareRender << ", reference " << s.flatShareReference);
    CHECK(s.flatShareRender > 0.35);
    CHECK(s.flatShareReference < 0.2);
    const std::string text = joined(describeDifference(s));
    INFO(text);
    CHECK_THAT(text, Contains("piecewise constant where the reference is smooth"));
    const std::string reverse = joined(explain(smooth, faceted));
    INFO(reverse);
    CHECK_THAT(reverse, Contains("smooth where the reference is faceted"));
    // The same facets, each a little brighter: faceted like the reference, no such claim.
    const std::string same =
        joined(explain(sphere([](glm::vec3 n, glm::vec3) { return diffuseOnly(facetOf(n), 1.2f); }), faceted));
    INFO(same);
    CHECK_THAT(same, !Contains("piecewise constant") && !Contains("smooth where"));
}

TEST_CASE("image explanation: no statement without a clear difference", "[image][explain]") {
    const cg::Image ref = reference();
    CHECK(explain(ref, ref).empty());
    // Noise of one level everywhere: no factor, no region, no facets.
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> noise(-0.004f, 0.004f);
    const cg::Image noisy = sphere([&](glm::vec3, glm::vec3 c) { return c + glm::vec3(noise(rng)); });
    const std::string text = joined(explain(noisy, ref));
    INFO(text);
    CHECK_THAT(text, !Contains("factor") && !Contains("lies in") && !Contains("piecewise"));
}

namespace {

SuspectSignature suspect(const std::string& mutant, const std::string& cause, const cg::Image& render,
                         const cg::Image& ref) {
    return {mutant, cause, 0.1, 0.1, differenceSignature(cg::quantizeLikePng(render), cg::quantizeLikePng(ref))};
}

// Seeded bugs on the sphere: brighter everywhere, the highlight gone, the dark side lit.
std::vector<SuspectSignature> seeded(const cg::Image& ref) {
    const glm::vec3 l = lightDirection();
    return {suspect("bright", "kd without the 1/pi", sphere([](glm::vec3, glm::vec3 c) { return 3.0f * c; }), ref),
            suspect("no_highlight", "the specular term is missing",
                    sphere([](glm::vec3 n, glm::vec3) { return diffuseOnly(n); }), ref),
            suspect("dark_lit", "no max(N.L, 0)",
                    sphere([&](glm::vec3 n, glm::vec3 c) {
                        return c + glm::vec3(0.3f) * std::max(0.0f, -glm::dot(n, l));
                    }),
                    ref)};
}

}  // namespace

TEST_CASE("nearest seeded bug: named when close and clear, silent otherwise", "[image][explain][suspects]") {
    const cg::Image ref = reference();
    const std::vector<SuspectSignature> suspects = seeded(ref);
    // A student's render 2.5 times as bright: the pattern of the bright bug, another size.
    const DifferenceSignature brighter =
        differenceSignature(cg::quantizeLikePng(sphere([](glm::vec3, glm::vec3 c) { return 2.5f * c; })),
                            cg::quantizeLikePng(ref));
    const SuspectMatch match = nearestSuspect(brighter, suspects);
    CHECK(match.named);
    CHECK(match.cause == "kd without the 1/pi");
    CHECK(match.correlation > 0.95);
    const std::string text = describeMatch(match);
    CHECK_THAT(text, Contains("looks like: kd without the 1/pi (your difference from the reference matches that "
                              "seeded bug's at 1.00 correlation"));
    CHECK_THAT(text, Contains("the next closest"));

    // Left out, the nearest is not close: silence.
    const SuspectMatch without = nearestSuspect(brighter, suspects, "bright");
    CHECK_FALSE(without.named);
    CHECK(describeMatch(without).empty());

    // A difference like none of them (the left half darker): silence.
    const cg::Image left = sphere([](glm::vec3 n, glm::vec3 c) { return n.x < 0 ? 0.5f * c : c; });
    CHECK_FALSE(nearestSuspect(differenceSignature(cg::quantizeLikePng(left), cg::quantizeLikePng(ref)), suspects).named);

    // Two bugs of different causes that look alike: neither is clearly closer, silence;
    // twins of one cause do not compete.
    std::vector<SuspectSignature> alike = suspects;
    alike.push_back(suspect("bright2", "an intensity is 3 times too high",
                            sphere([](glm::vec3, glm::vec3 c) { return 2.9f * c; }), ref));
    CHECK_FALSE(nearestSuspect(brighter, alike).named);
    std::vector<SuspectSignature> twins = suspects;
    twins.push_back(suspect("bright_twin", "kd without the 1/pi", sphere([](glm::vec3, glm::vec3 c) { return 2.9f * c; }), ref));
    CHECK(nearestSuspect(brighter, twins).named);
}

TEST_CASE("suspect signatures: stored, and ignored when missing, malformed or stale", "[image][explain][suspects]") {
    namespace fs = std::filesystem;
    const std::string dir = cg::test::tempDir("image-explain-suspects");
    const std::string referencePath = dir + "/A3.sphere.gl.png";
    const cg::Image ref = reference();
    cg::writePng(ref, referencePath);
    CHECK(suspectsPath(referencePath) == dir + "/A3.sphere.gl.suspects.json");
    fs::remove(suspectsPath(referencePath));
    CHECK_FALSE(loadSuspects(referencePath));  // missing

    SuspectFile file;
    file.testId = "A3.sphere.gl";
    file.referenceHash = fileHash(referencePath);
    file.suspects = seeded(ref);
    REQUIRE_THAT(file.referenceHash, Contains("fnv1a64:"));
    cg::test::writeText(suspectsPath(referencePath), toJson(file).dump());
    const std::optional<SuspectFile> loaded = loadSuspects(referencePath);
    REQUIRE(loaded);
    REQUIRE(loaded->suspects.size() == 3);
    CHECK(loaded->suspects[1].cause == "the specular term is missing");
    // Stored in thousandths: the same correlations, to within rounding.
    CHECK(signatureCorrelation(loaded->suspects[0].signature, file.suspects[0].signature) > 0.999);

    // The reference blessed again (a scene changed): the signatures are stale, no message.
    cg::writePng(sphere([](glm::vec3, glm::vec3 c) { return 0.9f * c; }), referencePath);
    CHECK_FALSE(loadSuspects(referencePath));
    cg::writePng(ref, referencePath);
    CHECK(loadSuspects(referencePath));

    cg::test::writeText(suspectsPath(referencePath), "{\"reference_hash\": 3, \"suspects\": [");
    CHECK_FALSE(loadSuspects(referencePath));  // malformed: as if missing
}

TEST_CASE("suspect evaluation: self, leave-one-out and cross-path tallies", "[image][explain][suspects]") {
    const cg::Image ref = reference();
    SuspectFile gl{"h", "A3.sphere.gl", seeded(ref)}, software{"h", "A3.sphere.software", seeded(ref)};
    for (SuspectSignature& s : software.suspects) s.mutant = "cpp_" + s.mutant;
    const SuspectEvaluation e = evaluateSuspects({gl, software});
    CHECK(e.self.cases == 6);
    CHECK(e.self.right == 6);
    CHECK(e.leaveOneOut.wrong == 0);
    CHECK(e.leaveOneOut.silent == 6);  // nothing else looks like each
    CHECK(e.crossPath.right == 6);     // the twin on the other path explains each
    CHECK(e.graded.right == 6);
    CHECK_THAT(describeEvaluation(e), Contains("leave-one-out"));
}

// A numeric test of `function` in `language`, as the rubric makes it.
static RubricTest numericTest(const std::string& id, const std::string& function, const std::string& language) {
    RubricTest t;
    t.id = id;
    t.kind = TestKind::Numeric;
    t.function = function;
    t.language = language;
    return t;
}

TEST_CASE("an image test whose scene's functions fail says that first", "[image][explain][dependencies]") {
    RubricTest image;
    image.id = "A3.materials.gl";
    image.kind = TestKind::Image;
    image.scene = cg::test::sourcePath("meshes/scenes/a3_materials.json");
    image.path = "gl";
    image.tasks = {"A3G1"};
    RubricTest software = image;
    software.id = "A3.materials.software";
    software.path = "software";
    software.tasks = {"A3T1"};
    const std::vector<RubricTest> all = {image, software, numericTest("A2G1.lambert.glsl", "lambert", "glsl"),
                                         numericTest("A2T1.lambert.random", "lambert", "cpp"),
                                         numericTest("A3G1.stage.glsl", "", "glsl"),
                                         numericTest("A2G6.ward.glsl", "ward", "glsl")};
    std::vector<const RubricTest*> tests;
    for (const RubricTest& t : all) tests.push_back(&t);
    std::vector<TestResult> results(all.size());
    for (TestResult& r : results) r.status = Status::Failed;
    results[0].details = "compare the images\n";
    noteImageDependencies(tests, results);
    INFO(results[0].details);
    CHECK(results[0].details.rfind("note: this scene shades with your lambert (GLSL), whose A2G1.lambert.glsl fails: "
                                   "fix that first\n", 0) == 0);
    CHECK_THAT(results[0].details, Contains("note: this test renders with your A3G1 code, whose A3G1.stage.glsl fails"));
    CHECK_THAT(results[0].details, !Contains("A2T1") && !Contains("ward"));  // C++, and not in the scene
    INFO(results[1].details);
    CHECK_THAT(results[1].details, Contains("your lambert (C++), whose A2T1.lambert.random fails"));
    CHECK_THAT(results[1].details, !Contains("A2G1") && !Contains("A3G1"));
    // Passing tests and passing image tests: no note.
    std::vector<TestResult> passed(all.size());
    for (TestResult& r : passed) r.status = Status::Passed;
    passed[0].status = Status::Failed;
    noteImageDependencies(tests, passed);
    CHECK(passed[0].details.empty());
}

TEST_CASE("dependency notes name only the root cause, in the test's own language", "[image][explain][dependencies]") {
    RubricTest image;
    image.id = "A3.shading_modes.gl";
    image.kind = TestKind::Image;
    image.scene = cg::test::sourcePath("meshes/scenes/a3_shading_modes.json");
    image.path = "gl";
    const std::vector<RubricTest> all = {image, numericTest("A3G1.illuminate.glsl", "illuminate", "glsl"),
                                         numericTest("A3G2.flatColour.glsl", "flatColour", "glsl"),
                                         numericTest("A3T1.illuminate.random", "illuminate", "cpp"),
                                         numericTest("A3T2.flatColour.random", "flatColour", "cpp")};
    std::vector<const RubricTest*> tests;
    for (const RubricTest& t : all) tests.push_back(&t);
    std::vector<TestResult> results(all.size());
    for (TestResult& r : results) r.status = Status::Failed;
    results[1].status = results[3].status = Status::Failed;
    results[4].status = Status::Passed;  // the C++ flatColour passes: its illuminate failing is no note to it
    results[2].details = "wrong at 3 of 500 inputs\nNaN or Inf: guard the degenerate case (a zero-length vector)\n";
    noteImageDependencies(tests, results);
    INFO(results[0].details);
    // flatColour fails because illuminate does: only illuminate is named.
    CHECK_THAT(results[0].details, Contains("your illuminate (GLSL), whose A3G1.illuminate.glsl fails"));
    CHECK_THAT(results[0].details, !Contains("flatColour") && !Contains("A3T1"));
    cg::grader::noteFailedDependencies(tests, results);
    INFO(results[2].details);
    CHECK_THAT(results[2].details, Contains("flatColour calls your illuminate, whose own tests fail (A3G1.illuminate.glsl)"));
    CHECK_THAT(results[2].details, !Contains("A3T1") && !Contains("guard the degenerate case"));
    CHECK_THAT(results[2].details, Contains("wrong at 3 of 500 inputs"));
}

