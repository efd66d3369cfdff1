// Assignment 3's stage tests (grader/src/probes/probes_a3.cpp): the inputs a student reads, each
// suspect named for its own mistake and for no other's, the solution at full marks and
// the stubs told "not implemented" without a likely cause.
#include "grade_support.h"
#include "kinds/numeric.h"
#include "probes/probes.h"
#include "rubric/rubric.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <cmath>

using Catch::Matchers::Contains;
using namespace cg::grader;

namespace {

const char* const kStages[] = {"illuminate", "flatColour", "gouraudVertex", "phongVertex", "phongFragment"};

// The numeric tests of the rubric that grade one of the stages.
std::vector<const RubricTest*> stageTests(const Rubric& rubric) {
    std::vector<const RubricTest*> tests;
    for (const RubricTest& t : rubric.tests) {
        for (const char* stage : kStages) {
            if (t.kind == TestKind::Numeric && t.function == stage && t.language == "cpp") tests.push_back(&t);
        }
    }
    return tests;
}

}  // namespace

TEST_CASE("the stage probes read packed uniforms and print only what each function reads", "[probes_a3]") {
    const Probe& illuminate = findProbe("illuminate");
    CHECK(illuminate.inputWidth() == 87 + 6);
    CHECK(findProbe("flatColour").inputWidth() == 87 + 9);
    CHECK(findProbe("gouraudVertex").outputWidth == 7);
    CHECK(findProbe("phongVertex").outputWidth == 10);
    CHECK(findProbe("phongFragment").inputWidth() == 87 + 9);
    Rng rng(5);
    const ProbeInput in = illuminate.random(rng, 1)[0];
    const ProbeInput one = illuminate.extreme()[1];
    REQUIRE_THAT(one.label, Contains("the light alone"));
    const std::string lit = illuminate.describe(one.values.data());
    CHECK_THAT(lit, Contains("u.pointLightCount=1, u.pointLights[0].position="));
    CHECK(lit.find("u.pointLights[1]") == std::string::npos);
    CHECK_THAT(lit, Contains("u.material.kd="));
    CHECK_THAT(lit, Contains(", n=("));
    CHECK(lit.find("u.model") == std::string::npos);  // illuminate works in world space
    CHECK_THAT(in.label, Contains("light"));
    // Light slots beyond the counts are left out: here no lights at all.
    const ProbeInput dark = illuminate.extreme()[0];
    REQUIRE_THAT(dark.label, Contains("no lights"));
    const std::string unlit = illuminate.describe(dark.values.data());
    CHECK_THAT(unlit, Contains("u.pointLightCount=0"));
    CHECK(unlit.find("u.pointLights[") == std::string::npos);
    CHECK(unlit.find("u.directionalLights[") == std::string::npos);
    const Probe& phongVertex = findProbe("phongVertex");
    const std::string moved = phongVertex.describe(phongVertex.random(rng, 1)[0].values.data());
    CHECK_THAT(moved, Contains("u.normalMatrix="));
    CHECK_THAT(moved, Contains("in.normal="));
    CHECK(moved.find("u.material") == std::string::npos);  // it lights nothing
    for (const char* stage : kStages) {
        for (const ProbeInput& e : findProbe(stage).extreme()) {
            INFO(stage << ": " << e.label);
            // Labels name the stage's own parameters, never a BRDF's.
            CHECK(e.label.find("eta") == std::string::npos);
            CHECK(e.label.find("roughness") == std::string::npos);
        }
    }
}

TEST_CASE("each stage suspect is the likely cause of its own mistake, and of no other", "[probes_a3]") {
    const Rubric rubric = loadRubric(cg::test::sourcePath("grader/rubric.json"), CG_TEST_SOURCE_DIR);
    const auto tests = stageTests(rubric);
    REQUIRE(tests.size() == 9);
    int checked = 0;
    for (const RubricTest* test : tests) {
        if (test->inputs != "random") continue;
        const Probe& probe = findProbe(test->function);
        const NumericReference reference = readNumericReference(test->reference, probe);
        REQUIRE(reference.size() == 500);
        const int in = probe.inputWidth(), out = probe.outputWidth;
        for (const Suspect& suspect : probe.suspects) {
            INFO(test->id << ": " << suspect.hint);
            // A student whose function makes exactly this mistake.
            std::vector<float> actual(reference.expected.size());
            for (size_t i = 0; i < reference.size(); ++i) {
                suspect.candidate(reference.inputs.data() + i * in, actual.data() + i * out);
            }
            TestResult result;
            scoreNumeric(probe, reference, actual, test->tolerance, false, result);
            INFO(result.summary << "\n" << result.details);
            REQUIRE(result.status == Status::Failed);
            REQUIRE(result.metrics.contains("likely_cause"));
            CHECK(result.metrics["likely_cause"] == suspect.hint);
            ++checked;
        }
    }
    CHECK(checked >= 20);
}

namespace {

// cg-grade's stage tests of one implementation, every one of them reported.
cg::test::Graded gradeStages(const std::string& impl) {
    cg::test::Graded g = cg::test::grade(impl, "probes-a3-" + impl, "--only 'A3T'");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    REQUIRE(g.staffById.size() == 9);
    return g;
}

}  // namespace

TEST_CASE("the solution passes every stage test and the stubs are told to write them", "[probes_a3]") {
    // alt_correct's shading.cpp: the sums in double, the products in another order.
    for (const char* impl : {"solution", "alt_correct"}) {
        for (const auto& [id, t] : gradeStages(impl).staffById) {
            INFO(impl << " " << id << ": " << t["output"]);
            CHECK(t["score"].get<double>() == t["max_score"].get<double>());
        }
    }
    for (const auto& [id, t] : gradeStages("stubs").staffById) {
        INFO(id << ": " << t["output"]);
        CHECK(t["score"].get<double>() == 0.0);
        CHECK(t["extra_data"]["result"] == "not implemented");
        CHECK_THAT(t["output"].get<std::string>(), Contains("CG_TODO(A3T"));
        CHECK(t["output"].get<std::string>().find("likely cause") == std::string::npos);
    }
}

TEST_CASE("a vertex stage's answer is printed with its parts named", "[probes][a3]") {
    const std::vector<float> gouraud = {1, 2, 3, 4, 0.5f, 0.25f, 0.125f};
    CHECK(cg::grader::findProbe("gouraudVertex").describeOutput(gouraud.data()) ==
          "clipPosition=(1, 2, 3, 4), colour=(0.5, 0.25, 0.125)");
    const std::vector<float> phong = {1, 2, 3, 4, 5, 6, 7, 0, 0, 1};
    CHECK(cg::grader::findProbe("phongVertex").describeOutput(phong.data()) ==
          "clipPosition=(1, 2, 3, 4), worldPosition=(5, 6, 7), worldNormal (its direction)=(0, 0, 1)");
    const std::vector<float> colour = {0.5f, 0.25f, 0.125f};
    CHECK(cg::grader::findProbe("illuminate").describeOutput(colour.data()) == "(0.5, 0.25, 0.125)");
}
