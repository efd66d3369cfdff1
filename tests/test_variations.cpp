// The image tests' tolerances against llvmpipe's code paths and the seeded shading bugs:
// the solutions pass under every variation the issue names (CPU features, vector width,
// thread count), every seeded bug fails, and the margin between the worst passing
// variation and the best-scoring bug is printed.
#include "grade_support.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

namespace {

struct Run {
    int exitCode;
    nlohmann::json results;  // the staff's report: hidden tests with their metrics
};

Run grade(const std::string& impl, const std::string& only, const std::string& environment, const std::string& name) {
    const cg::test::Graded g = cg::test::grade(impl, name, "--only '" + only + "'", environment);
    return {g.exitCode, g.staffResults};
}

// How far a test is from failing: the larger of FLIP / its tolerance and RMSE / its tolerance.
double ratio(const nlohmann::json& test) {
    const nlohmann::json& m = test["extra_data"]["metrics"];
    return std::max(m["flip_mean"].get<double>() / m["flip_mean_tolerance"].get<double>(),
                    m["rmse"].get<double>() / m["rmse_tolerance"].get<double>());
}

}  // namespace

TEST_CASE("image tolerances hold across llvmpipe's code paths and fail every seeded shading bug", "[variations][slow]") {
    std::string why;
    if (!cg::test::headlessGl(&why)) {
        WARN("skipped: " << why);
        return;
    }
    const char* variations[][2] = {
        {"defaults", ""},
        {"GALLIUM_OVERRIDE_CPU_CAPS=sse4.1", "GALLIUM_OVERRIDE_CPU_CAPS=sse4.1"},
        {"LP_NATIVE_VECTOR_WIDTH=128", "LP_NATIVE_VECTOR_WIDTH=128"},
        {"LP_NATIVE_VECTOR_WIDTH=256", "LP_NATIVE_VECTOR_WIDTH=256"},
        {"LP_NUM_THREADS=0", "LP_NUM_THREADS=0"},
        {"LP_NUM_THREADS=1", "LP_NUM_THREADS=1"},
        {"LP_NUM_THREADS=2", "LP_NUM_THREADS=2"},
    };
    double worstPass = 0.0;
    std::string worstPassWhere;
    for (const auto& v : variations) {
        INFO(v[0]);
        const Run run = grade("solution", "A3.*.gl,A1G1.lit_sphere.gl", v[1],
                              std::string("variation-") + std::to_string(&v - variations));
        REQUIRE(run.exitCode == 0);
        REQUIRE(run.results["tests"].size() == 11);
        for (const auto& t : run.results["tests"]) {
            INFO(t["extra_data"]["id"].get<std::string>() << ": " << t["output"].get<std::string>());
            CHECK(t["status"] == "passed");
            if (ratio(t) > worstPass) {
                worstPass = ratio(t);
                worstPassWhere = std::string(v[0]) + ", " + t["extra_data"]["id"].get<std::string>();
            }
        }
    }

    // The seeded shading bugs: each must fail the image tests it names; the best-scoring
    // one (the one closest to passing) sets the margin.
    const nlohmann::json mutants =
        nlohmann::json::parse(cg::test::readText(cg::test::sourcePath("tests/mutants/mutants.json")));
    double bestBug = INFINITY;
    std::string bestBugWhere;
    int shadingBugs = 0;
    for (const nlohmann::json& mutant : mutants["mutants"]) {
        std::string only;
        for (const nlohmann::json& id : mutant["fails"]) {
            const std::string s = id;
            if (s.rfind("A3.", 0) == 0) only += (only.empty() ? "" : ",") + s;
        }
        if (only.empty()) continue;
        ++shadingBugs;
        const std::string name = mutant["name"];
        INFO("mutant " << name);
        const Run run = grade("mutant_" + name, only, "", "variation-bug-" + name);
        REQUIRE(run.exitCode == 0);
        for (const auto& t : run.results["tests"]) {
            CHECK(t["status"] == "failed");
            if (ratio(t) < bestBug) {
                bestBug = ratio(t);
                bestBugWhere = name + ", " + t["extra_data"]["id"].get<std::string>();
            }
        }
    }
    CHECK(shadingBugs >= 10);
    std::cout << "image tolerance margin: the worst passing variation reaches " << worstPass
              << " of its tolerance (" << worstPassWhere << "); the best-scoring of " << shadingBugs
              << " seeded shading bugs reaches " << bestBug << " (" << bestBugWhere << "): a margin of "
              << (worstPass > 0 ? bestBug / worstPass : INFINITY) << "x\n";
    CHECK(worstPass < 1.0);
    CHECK(bestBug > 1.0);
}

TEST_CASE("the EGL backend passes every GL image test against references made with OSMesa, and without OSMesa auto takes EGL",
          "[variations][egl]") {
    const std::string only = "A1G1.lit_sphere.gl,A3.*.gl";
    const Run osmesa = grade("solution", only, "", "backend-osmesa");
    const Run egl = grade("solution", only, "CG_GL_BACKEND=egl", "backend-egl");
    REQUIRE(osmesa.exitCode == 0);
    REQUIRE(egl.exitCode == 0);
    REQUIRE(egl.results["tests"].size() >= 9);
    bool ranEgl = false;
    double worst = 0.0;
    for (const nlohmann::json& t : egl.results["tests"]) {
        const std::string id = t["extra_data"]["id"];
        INFO(id << ": " << t["output"].get<std::string>());
        if (t["extra_data"]["result"] == "skipped") continue;  // no EGL device here
        ranEgl = true;
        CHECK(t["status"] == "passed");
        CHECK_THAT(t["extra_data"]["metrics"]["renderer"].get<std::string>(), Catch::Matchers::EndsWith("(EGL)"));
        worst = std::max(worst, ratio(t));
    }
    if (!ranEgl) {
        WARN("skipped: no EGL device on this machine");
        return;
    }
    std::cout << "EGL against OSMesa references: worst image test at " << worst
              << " of its tolerance (1 = failing)" << std::endl;
    // A Mesa without OSMesa (25.1 and later): auto falls back to EGL, and grades the same.
    const Run fallback = grade("solution", "A1G1.lit_sphere.gl", "CG_OSMESA_LIBRARY=/nonexistent/libOSMesa.so.8",
                               "backend-fallback");
    REQUIRE(fallback.exitCode == 0);
    const nlohmann::json& t = fallback.results["tests"][0];
    CHECK(t["status"] == "passed");
    CHECK_THAT(t["extra_data"]["metrics"]["renderer"].get<std::string>(), Catch::Matchers::EndsWith("(EGL)"));
}
