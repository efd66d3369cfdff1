// The framework's Levenberg–Marquardt fit (cg/fit.h): it recovers the parameters a table
// was made with, stops cleanly on a residual that returns NaN, recognises the stub, and
// gives the same answer every time.
#include "cg/course.h"
#include "cg/fit.h"
#include "cg/material_presets.h"
#include "cg/runtime_config.h"
#include "kinds/kinds.h"
#include "rubric/rubric.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>

namespace {

cg::CourseModule loadModule(const char* name) {
    const cg::RuntimeConfig config = cg::RuntimeConfig::loadFile(std::string(CG_TEST_BINARY_DIR) + "/cg-config.json");
    return cg::CourseModule::load(config.module(name).library);
}

cg::Material goldLike() {
    cg::Material m;
    m.kd = {0.10f, 0.08f, 0.05f};
    m.ks = {0.9f, 0.7f, 0.4f};
    m.roughness = 0.25f;
    m.shininess = 60.0f;
    const cg::MaterialPreset* gold = cg::findMaterialPreset("gold");
    REQUIRE(gold != nullptr);
    m.eta = gold->eta;
    m.k = gold->k;
    return m;
}

// The options of a fit whose Fresnel term is the material's, on `cells` cells (0: all).
cg::FitOptions withBase(const cg::Material& m, int cells = 0) {
    cg::FitOptions options;
    options.base = m;
    options.cells = cells;
    return options;
}

// The model's BRDF from the solution module, sampled at the table's nodes, l and v placed
// by the contract's Δφ convention (0: the same side, π: the mirror side).
cg::MeasuredBrdf tableFromModule(const cg::CourseApi& api, cg::FitModel model, const cg::Material& m) {
    return cg::MeasuredBrdf::fromFunction(13, 19, [&](float ti, float to, float dp) {
        const glm::vec3 n(0, 0, 1), l(std::sin(ti), 0, std::cos(ti));
        const glm::vec3 v(std::sin(to) * std::cos(dp), std::sin(to) * std::sin(dp), std::cos(to));
        return model == cg::FitModel::CookTorrance ? api.cookTorrance(m, n, l, v)
                                                   : api.lambert(m, n, l, v) + api.blinnPhongNormalized(m, n, l, v);
    });
}

void checkRecovers(const cg::FitResult& fit, const cg::Material& m, float shape, float tolerance) {
    INFO(fit.status);
    REQUIRE(fit.converged());
    for (int c = 0; c < 3; ++c) {
        CHECK(fit.params[c] == Approx(m.kd[c]).epsilon(tolerance));
        CHECK(fit.params[3 + c] == Approx(m.ks[c]).epsilon(tolerance));
    }
    CHECK(fit.params[6] == Approx(shape).epsilon(tolerance));
}

glm::vec3 nanResidual(cg::FitModel, const cg::Material&, const float* params, const cg::FitSample& s) {
    // Fine near the start (kd = 0.1), NaN once kd leaves it: the solver must stop there.
    if (s.l.z < 0.5f && std::abs(params[0] - 0.1f) > 0.01f) return glm::vec3(std::numeric_limits<float>::quiet_NaN());
    return s.l.z * (glm::vec3(params[0] / 3.14159265f) - s.measured);
}

}  // namespace

TEST_CASE("the fit recovers the parameters of a noise-free table made by the solution's models") {
    const cg::CourseModule solution = loadModule("solution");
    const cg::Material m = goldLike();
    const cg::FitOptions options = withBase(m);
    SECTION("Cook-Torrance") {
        const cg::FitResult fit = cg::fitBrdf(tableFromModule(solution.api(), cg::FitModel::CookTorrance, m),
                                              cg::FitModel::CookTorrance, solution.api(), options);
        checkRecovers(fit, m, m.roughness, 1e-3f);
        CHECK(fit.rmsResidual < 1e-5);
        CHECK(fit.iterations > 0);
        CHECK(fit.evaluations > fit.iterations);
    }
    SECTION("Blinn-Phong, normalized") {
        const cg::FitResult fit = cg::fitBrdf(tableFromModule(solution.api(), cg::FitModel::BlinnPhongNormalized, m),
                                              cg::FitModel::BlinnPhongNormalized, solution.api(), options);
        checkRecovers(fit, m, m.shininess, 1e-3f);
        CHECK(fit.rmsResidual < 1e-5);
    }
}

TEST_CASE("the synthetic tables of the framework's closed forms match the solution's models") {
    // The grader's fit test fits these tables; they must be the contract's models.
    const cg::CourseModule solution = loadModule("solution");
    const cg::Material m = goldLike();
    for (cg::FitModel model : {cg::FitModel::CookTorrance, cg::FitModel::BlinnPhongNormalized}) {
        const cg::MeasuredBrdf ours = cg::syntheticFitTable(model, m, 13, 19);
        const cg::MeasuredBrdf theirs = tableFromModule(solution.api(), model, m);
        for (const cg::FitCell& cell : cg::fitCells(ours, 89.0f)) {
            const glm::vec3 a = ours.value(cell.i, cell.j, cell.k), b = theirs.value(cell.i, cell.j, cell.k);
            INFO(cg::fitModelName(model) << " at node " << cell.i << ", " << cell.j << ", " << cell.k);
            for (int c = 0; c < 3; ++c) CHECK(a[c] == Approx(b[c]).epsilon(1e-4).margin(1e-6));
        }
    }
}

TEST_CASE("the fit with noise stays near the parameters, and the cells follow the θ cut and the count") {
    const cg::CourseModule solution = loadModule("solution");
    const cg::Material m = goldLike();
    const cg::MeasuredBrdf table = cg::syntheticFitTable(cg::FitModel::CookTorrance, m, 19, 37, 0.02f, 3);
    const cg::FitResult fit = cg::fitBrdf(table, cg::FitModel::CookTorrance, solution.api(), withBase(m));
    checkRecovers(fit, m, m.roughness, 0.02f);
    for (const cg::FitCellError& e : fit.cells) {
        CHECK(e.cell.thetaI < 80.0f * 3.14159265f / 180.0f);
        CHECK(e.cell.thetaO < 80.0f * 3.14159265f / 180.0f);
    }
    REQUIRE_FALSE(fit.perThetaI.empty());
    CHECK(fit.perThetaI.front().thetaIDegrees == Approx(0.0f));

    const std::vector<cg::FitCell> some = cg::fitCells(table, 80.0f, 200);
    CHECK(some.size() == 200);
    const cg::FitResult fewer = cg::fitBrdf(table, cg::FitModel::CookTorrance, solution.api(), withBase(m, 200));
    CHECK(fewer.cells.size() == 200);
    checkRecovers(fewer, m, m.roughness, 0.05f);
}

TEST_CASE("a residual that returns NaN stops the fit with a status that says where") {
    const cg::MeasuredBrdf table = cg::syntheticFitTable(cg::FitModel::CookTorrance, goldLike(), 13, 19);
    cg::FitOptions options;
    options.initial = cg::FitParameters{0.1f, 0.1f, 0.1f, 0.5f, 0.5f, 0.5f, 0.3f};
    const cg::FitResult fit = cg::fitBrdf(table, cg::FitModel::CookTorrance, nanResidual, options);
    CHECK(fit.outcome == cg::FitOutcome::NonFinite);
    CHECK_FALSE(fit.converged());
    CHECK_THAT(fit.status, Catch::Contains("fitResidual returned nan at the cell"));
    CHECK(fit.cells.empty());

    // Without a start, the coarse search meets the NaN first: the same clean stop.
    const cg::FitResult searched = cg::fitBrdf(table, cg::FitModel::CookTorrance, nanResidual);
    CHECK(searched.outcome == cg::FitOutcome::NonFinite);
}

TEST_CASE("the stub's residual of 0 stops the fit as not implemented, with its TODO") {
    const cg::CourseModule stubs = loadModule("stubs");
    stubs.resetTodos();
    const cg::MeasuredBrdf table = cg::syntheticFitTable(cg::FitModel::BlinnPhongNormalized, goldLike(), 13, 19);
    const cg::FitResult fit = cg::fitBrdf(table, cg::FitModel::BlinnPhongNormalized, stubs.api());
    CHECK(fit.outcome == cg::FitOutcome::NotImplemented);
    CHECK_THAT(fit.status, Catch::Contains("fitResidual returns 0 at every cell"));
    const std::vector<cg::TodoHit> todos = stubs.todos();
    REQUIRE(todos.size() == 1);
    CHECK(todos[0].tag == "A4T2");
}

TEST_CASE("the fit is deterministic") {
    const cg::CourseModule solution = loadModule("solution");
    const cg::Material m = goldLike();
    const cg::MeasuredBrdf table = cg::syntheticFitTable(cg::FitModel::BlinnPhongNormalized, m, 13, 19, 0.05f, 11);
    const cg::FitOptions options = withBase(m, 300);
    const cg::FitResult a = cg::fitBrdf(table, cg::FitModel::BlinnPhongNormalized, solution.api(), options);
    const cg::FitResult b = cg::fitBrdf(table, cg::FitModel::BlinnPhongNormalized, solution.api(), options);
    CHECK(a.params == b.params);
    CHECK(a.rmsResidual == b.rmsResidual);
    CHECK(a.iterations == b.iterations);
    CHECK(a.evaluations == b.evaluations);
    // Bit for bit, the i > j nodes' NaN included (== would call NaN unequal to itself).
    const cg::MeasuredBrdf again = cg::syntheticFitTable(cg::FitModel::BlinnPhongNormalized, m, 13, 19, 0.05f, 11);
    REQUIRE(again.values().size() == table.values().size());
    CHECK(std::memcmp(again.values().data(), table.values().data(), table.values().size() * sizeof(glm::vec3)) == 0);
}

TEST_CASE("fit tests parse from the rubric, and a bad model is reported with the test", "[rubric]") {
    const std::string dir = cg::test::tempDir("rubric-fit");
    cg::test::writeText(dir + "/rubric.json", R"({"tests": [
      {"id": "A4T2.fit.cook_torrance", "kind": "fit", "model": "cook-torrance", "points": 1, "tolerance": {"rel": 0.01, "abs": 0.002}},
      {"id": "bad.model", "kind": "fit", "model": "phong", "points": 1},
      {"id": "bad.nomodel", "kind": "fit", "points": 1}
    ]})");
    const cg::grader::Rubric rubric = cg::grader::loadRubric(dir + "/rubric.json", CG_TEST_SOURCE_DIR);
    REQUIRE(rubric.tests.size() == 3);
    const cg::grader::RubricTest& fit = rubric.tests[0];
    CHECK(fit.problem.empty());
    CHECK(fit.kind == cg::grader::TestKind::Fit);
    CHECK(fit.function == "fitResidual");
    CHECK(fit.tasks == std::vector<std::string>{"A4T2"});
    CHECK(fit.tolerance.rel == Approx(0.01));
    CHECK_THAT(fit.reference, Catch::Contains("A4T2.fit.cook_torrance.json"));
    CHECK_THAT(rubric.tests[1].problem, Catch::Contains("unknown fit model 'phong'"));
    CHECK_THAT(rubric.tests[2].problem, Catch::Contains("model"));
}

TEST_CASE("the fit tests' stored references are what the solution's fit of the built-in tables gives now") {
    // The worker fits exactly this (kinds/fit_test.cpp); a change of the driver, the tables or
    // the solution that moves the fit needs cg-grade bless --only A4T2.fit.
    const cg::CourseModule solution = loadModule("solution");
    const cg::grader::Rubric rubric =
        cg::grader::loadRubric(std::string(CG_TEST_SOURCE_DIR) + "/grader/rubric.json", CG_TEST_SOURCE_DIR);
    int checked = 0;
    for (const cg::grader::RubricTest& test : rubric.tests) {
        if (test.kind != cg::grader::TestKind::Fit) continue;
        INFO(test.id);
        const cg::FitModel model = cg::parseFitModel(test.model);
        const cg::FitResult fit = cg::fitBrdf(cg::grader::fitGradingTable(model), model, solution.api(),
                                              cg::grader::fitGradingOptions(model));
        REQUIRE(fit.converged());
        const nlohmann::json reference = nlohmann::json::parse(cg::test::readText(test.reference));
        for (int i = 0; i < cg::kFitParameterCount; ++i) {
            CHECK(fit.params[i] == Approx(reference["params"][i].get<double>()).epsilon(1e-5));
        }
        CHECK(fit.rmsResidual == Approx(reference["rms_residual"].get<double>()).epsilon(1e-5));
        ++checked;
    }
    CHECK(checked == 2);
}
