// cg-grade end to end, through its command line as CI runs it: the solutions score
// full marks, the stubs zero ("not implemented"), and a submission that crashes, hangs,
// aborts or exits loses exactly the tests of the functions that do so.
#include "grade_support.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>

using Catch::Matchers::Contains;

using cg::test::grade;
using cg::test::Graded;
using cg::test::maxScore;

TEST_CASE("the solutions score full marks", "[grading]") {
    const Graded g = grade("solution", "solution");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    REQUIRE(g.results["tests"].size() >= 9);
    CHECK(g.results["score"].get<double>() == maxScore(g.results));
    for (const auto& t : g.results["tests"]) {
        INFO(t.dump(2));
        const std::string result = t["extra_data"]["result"];
        CHECK((result == "passed" || result == "skipped"));
    }
    CHECK_THAT(g.output, Contains("total"));
}

TEST_CASE("a correct implementation written differently loses no points", "[grading]") {
    // tests/submissions/alt_correct: double precision inside, powers by exp/log, G's
    // terms in another order, the conductor's Fresnel by complex arithmetic, the SH basis
    // as Cartesian polynomials, ...
    const Graded g = grade("alt_correct", "alt-correct",
                           "--only A1,A2,A4T1.tableLookup,A4T1.tabulatedBrdf,A4T2.fitResidual,A4T3,A4G1,A4T1.image");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    for (const auto& [id, t] : g.byId) {
        INFO(id << ": " << t["output"].get<std::string>());
        const std::string result = t["extra_data"]["result"];
        CHECK((result == "passed" || result == "skipped"));
    }
}

TEST_CASE("the untouched stubs score zero, each test saying not implemented", "[grading]") {
    const Graded g = grade("stubs", "stubs");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    CHECK(g.results["score"].get<double>() == 0.0);
    for (const auto& t : g.results["tests"]) {
        INFO(t.dump(2));
        CHECK(t["status"] == "failed");
        const std::string result = t["extra_data"]["result"];
        CHECK((result == "not implemented" || result == "skipped"));
        if (result == "not implemented") CHECK_THAT(t["output"].get<std::string>(), Contains("not implemented: CG_TODO("));
    }
}

TEST_CASE("a segfault in one function costs only the tests that run it", "[grading]") {
    // Assignments 1 and 2 (assignment 3's renders light every phong material through
    // reflection() too, and crash there as they should).
    const Graded g = grade("segfault_reflection", "segfault", "--only A1,A2");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    // reflection's own tests crash; phong and phongNormalized call it, so theirs crash
    // too, and say why; everything else is untouched.
    auto callsReflection = [](const std::string& id) {
        return id.find(".phong.") != std::string::npos || id.find(".phongNormalized.") != std::string::npos;
    };
    for (const auto& [id, t] : g.byId) {
        INFO(id);
        const std::string output = t["output"].get<std::string>();
        if (id.rfind("A1T1.", 0) == 0) {
            CHECK(t["score"].get<double>() == 0.0);
            CHECK(t["extra_data"]["result"] == "crashed");
            CHECK_THAT(output, Contains("SIGSEGV"));
            CHECK_THAT(output, Contains("while evaluating reflection at input #0"));
        } else if (callsReflection(id) && t["extra_data"]["result"] != "passed") {
            CHECK_THAT(output, Contains("calls your reflection, whose own tests fail"));
        } else if (id.rfind("A1G1", 0) == 0 || id.find(".glsl") != std::string::npos) {
            CHECK(t["score"].get<double>() == t["max_score"].get<double>());  // the GLSL is the solution's
        } else {
            CHECK(t["score"].get<double>() == t["max_score"].get<double>());
        }
    }
}

TEST_CASE("a hostile submission loses each test with its own reason, the rest still graded", "[grading]") {
    // Time limits cut to a fifth: the endless loop costs 2 s of CPU time, not 10.
    const Graded g = grade("hostile_a1", "hostile", "--timeout-scale 0.2 --only A1");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    auto outputOf = [&](const std::string& id) { return g.byId.at(id)["output"].get<std::string>(); };
    auto resultOf = [&](const std::string& id) { return g.byId.at(id)["extra_data"]["result"].get<std::string>(); };
    CHECK(resultOf("A1T1.reflection.random") == "crashed");
    CHECK(resultOf("A1T2.halfway.random") == "timed out");
    // 2 s, or 6 s in a sanitizer build (its limits are 3 times longer).
    CHECK_THAT(outputOf("A1T2.halfway.random"),
               Catch::Matchers::Matches("(.|\n)*timed out: used more than its [26] s of CPU time(.|\n)*"));
    CHECK_THAT(outputOf("A1T2.halfway.random"), Contains("while evaluating halfway at input #0"));
    CHECK(resultOf("A1T3.faceNormal.extreme") == "crashed");
    CHECK_THAT(outputOf("A1T3.faceNormal.extreme"), Contains("SIGABRT"));
    CHECK(resultOf("A1T4.interpolate.random") == "crashed");
    CHECK_THAT(outputOf("A1T4.interpolate.random"), Contains("exit() call"));
    // Its GLSL is the solution's: those tests still pass (or are skipped without GL).
    for (const auto& [id, t] : g.byId) {
        INFO(id);
        const bool glsl = id.rfind("A1G1", 0) == 0 || id.rfind("A1G2", 0) == 0;
        if (glsl) {
            const std::string result = t["extra_data"]["result"];
            CHECK((result == "passed" || result == "skipped"));
        } else {
            CHECK(t["score"].get<double>() == 0.0);
        }
    }
}

TEST_CASE("only the tests asked for are graded", "[grading]") {
    const Graded g = grade("solution", "only", "--only A1T2");
    REQUIRE(g.exitCode == 0);
    CHECK(g.results["tests"].size() == 2);
    CHECK(g.byId.count("A1T2.halfway.random") == 1);
    CHECK(g.byId.count("A1T2.halfway.extreme") == 1);
    // A prefix ends where a number ends: A2T1 is lambert's tests, not A2T10's to A2T12's.
    const Graded lambert = grade("solution", "only-number", "--only A2T1");
    REQUIRE(lambert.exitCode == 0);
    CHECK_FALSE(lambert.byId.empty());
    for (const auto& [id, t] : lambert.byId) CHECK_THAT(id, Catch::Matchers::StartsWith("A2T1."));
    const Graded none = grade("solution", "only-none", "--only A9");
    CHECK(none.exitCode == 2);
    CHECK_THAT(none.output, Contains("no test matches \"A9\""));
}

TEST_CASE("results.json has the fields Gradescope reads, and a copy goes where asked", "[grading]") {
    // One test or two of each kind (numeric C++ and GLSL, property, image on both paths, a
    // hidden one, fit): each kind writes its own entries. The whole rubric is graded by
    // "the solutions score full marks".
    const Graded g = grade("solution", "fields",
                           "--only A1T1,A1G1,A2T1.lambert.nonnegative,A3.torus,A4T2.fit.blinn_phong");
    REQUIRE(g.exitCode == 0);
    for (const char* id : {"A1T1.reflection.random", "A1G1.lit_sphere.gl", "A2T1.lambert.nonnegative", "A3.torus.gl",
                           "A3.torus.software", "A4T2.fit.blinn_phong"}) {
        INFO(id);
        CHECK(g.byId.count(id) == 1);
    }
    for (const char* key : {"score", "execution_time", "output", "tests"}) CHECK(g.results.contains(key));
    for (const auto& t : g.results["tests"]) {
        for (const char* key : {"name", "score", "max_score", "status", "output", "visibility"}) {
            INFO(key);
            CHECK(t.contains(key));
        }
    }
    const std::string dir = std::string(CG_TEST_BINARY_DIR) + "/test-tmp/grade-fields";
    CHECK(cg::test::readText(dir + "/copy.json") == cg::test::readText(dir + "/results.json"));
    CHECK_THAT(cg::test::readText(dir + "/junit.xml"), Contains("<testsuites"));
}

TEST_CASE("cg-grade exits non-zero, with the reason, only when it cannot grade", "[grading]") {
    const Graded unknown = grade("nonesuch", "unknown-impl");
    CHECK(unknown.exitCode == 2);
    CHECK_THAT(unknown.output, Contains("cannot grade"));
    CHECK_THAT(unknown.output, Contains("no course module \"nonesuch\""));
    const std::string dir = cg::test::tempDir("grade-bad-rubric");
    cg::test::writeText(dir + "/rubric.json", "{\"tests\": [}\n");
    const Graded bad = grade("solution", "bad-rubric-run", "--rubric " + dir + "/rubric.json");
    CHECK(bad.exitCode == 2);
    CHECK_THAT(bad.output, Contains("rubric.json:1:"));
}
