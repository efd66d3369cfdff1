// cg-view's 3D lobe (framework/apps/cg-view/lobe3d.h): its samples of f_r·cos θv over the
// hemisphere, through the solution module, have the symmetry the model has (and Ward's
// anisotropic lobe has not), and the window shows it under Xvfb.
#include "lobe3d.h"

#include "cg/brdf_table.h"
#include "cg/course.h"
#include "cg/fit.h"
#include "cg/image.h"
#include "cg/runtime_config.h"
#include "test_support.h"
#include "viewer_support.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>
#include <utility>
#include <vector>

namespace {

using cg::ReflectionModel;
using cg::view::LobeHemisphere;
using cg::view::lobeHemisphere;

const cg::CourseModule& solution() {
    static const cg::CourseModule module = cg::CourseModule::load(
        cg::RuntimeConfig::loadFile(std::string(CG_TEST_BINARY_DIR) + "/cg-config.json").module("solution").library);
    return module;
}

cg::Material glossy() {
    cg::Material m;
    m.kd = glm::vec3(0.3f);
    m.ks = glm::vec3(0.6f);
    m.shininess = 20.0f;
    m.roughness = 0.25f;
    m.alpha = glm::vec2(0.2f);
    return m;
}

// The largest spread of a θv row over φ, relative to the lobe's maximum: 0 for a lobe
// rotationally symmetric about N.
float spreadAboutNormal(const LobeHemisphere& h) {
    float spread = 0.0f;
    for (int t = 0; t < h.thetaSteps; ++t) {
        float low = h.at(t, 0), high = low;
        for (int p = 0; p < h.phiSteps; ++p) {
            low = std::min(low, h.at(t, p));
            high = std::max(high, h.at(t, p));
        }
        spread = std::max(spread, high - low);
    }
    return spread / h.maximum;
}

// f_r (the sample over cos θv) of view directions at nearly the same angle from R(L)
// (their cosines within 1e-3), the largest difference relative to the largest f_r: small
// for a lobe that depends on R(L)·v alone. Samples below 12° elevation are left out, where
// dividing by cos θv amplifies rounding.
float spreadAboutMirror(const LobeHemisphere& h, float incidence) {
    const glm::vec3 r = cg::view::lobeMirrorDirection(incidence);
    std::vector<std::pair<float, float>> samples;  // (R·v, f_r)
    float top = 0.0f;
    for (int t = 0; t < h.thetaSteps; ++t) {
        for (int p = 0; p < h.phiSteps; ++p) {
            const glm::vec3 v = LobeHemisphere::direction(t, p, h.thetaSteps, h.phiSteps);
            if (v.z < 0.2f) continue;
            samples.emplace_back(glm::dot(r, v), h.at(t, p) / v.z);
            top = std::max(top, samples.back().second);
        }
    }
    std::sort(samples.begin(), samples.end());
    float spread = 0.0f;
    for (size_t i = 0; i < samples.size(); ++i) {
        for (size_t j = i + 1; j < samples.size() && samples[j].first - samples[i].first < 1e-3f; ++j) {
            spread = std::max(spread, std::abs(samples[j].second - samples[i].second));
        }
    }
    return spread / top;
}

}  // namespace

TEST_CASE("3D lobe samples: the hemisphere grid, N first, L and R(L) in the xz plane", "[lobe3d]") {
    const LobeHemisphere h = lobeHemisphere(solution(), ReflectionModel::Lambert, glossy(), 30.0f, 7, 12);
    REQUIRE(h.values.size() == 7u * 12u);
    CHECK(LobeHemisphere::direction(0, 5, 7, 12).z == Approx(1.0f));
    CHECK(LobeHemisphere::direction(6, 0, 7, 12).z == Approx(0.0f).margin(1e-6));
    CHECK(cg::view::lobeLightDirection(30.0f).x == Approx(-0.5f));
    CHECK(cg::view::lobeMirrorDirection(30.0f).x == Approx(0.5f));
    // Lambert: f_r cos θv = kd/π cos θv, largest at N.
    CHECK(h.maximum == Approx(0.3f / 3.14159265f).epsilon(1e-4));
    CHECK(h.at(0, 0) == Approx(h.maximum));
    CHECK_THROWS(lobeHemisphere(solution(), ReflectionModel::Lambert, glossy(), 30.0f, 1, 12));
}

TEST_CASE("3D lobe of isotropic models is rotationally symmetric about N at normal incidence, Ward's is not",
          "[lobe3d]") {
    // At θi = 0, R(L) = N: an isotropic model's lobe depends on θv alone. Tolerance 1e-4
    // of the maximum: float rounding of the directions, nothing of the model.
    for (ReflectionModel model : {ReflectionModel::Lambert, ReflectionModel::Phong, ReflectionModel::BlinnPhong,
                                  ReflectionModel::PhongNormalized, ReflectionModel::CookTorrance,
                                  ReflectionModel::Ward}) {
        INFO(cg::toString(model));
        const LobeHemisphere h = lobeHemisphere(solution(), model, glossy(), 0.0f);
        REQUIRE(h.maximum > 0.0f);
        CHECK(spreadAboutNormal(h) < 1e-4f);
    }
    // Ward with alpha (0.08, 0.4): the lobe is four times as wide one way as the other,
    // so a ring of θv carries values that differ by a large part of the maximum.
    cg::Material brushed = glossy();
    brushed.alpha = glm::vec2(0.08f, 0.4f);
    const LobeHemisphere ward = lobeHemisphere(solution(), ReflectionModel::Ward, brushed, 0.0f);
    CHECK(spreadAboutNormal(ward) > 0.3f);
}

TEST_CASE("3D lobe of Phong is rotationally symmetric about R(L) at oblique incidence, Ward's is not", "[lobe3d]") {
    // Phong's specular f_r is ks (R·v)^s: a function of the angle from R(L) alone. Without
    // the diffuse part, f_r over cos θv from the samples must agree between directions at
    // the same angle from R(L) to within 5% of its peak (the 1e-3 bin of R·v moves
    // (R·v)^20 by up to 2%).
    cg::Material specular = glossy();
    specular.kd = glm::vec3(0.0f);
    const float incidence = 40.0f;
    const LobeHemisphere phong = lobeHemisphere(solution(), ReflectionModel::Phong, specular, incidence, 61, 144);
    REQUIRE(phong.maximum > 0.0f);
    CHECK(spreadAboutMirror(phong, incidence) < 0.05f);

    specular.alpha = glm::vec2(0.08f, 0.4f);
    const LobeHemisphere ward = lobeHemisphere(solution(), ReflectionModel::Ward, specular, incidence, 61, 144);
    REQUIRE(ward.maximum > 0.0f);
    CHECK(spreadAboutMirror(ward, incidence) > 0.3f);
}

TEST_CASE("3D lobe window: --panel lobe3d draws the lobe beside the panel under Xvfb", "[lobe3d][viewer]") {
    if (cg::test::run("command -v xvfb-run").exitCode != 0) {
        WARN("skipped: xvfb-run is not installed (Debian: xvfb), so cg-view cannot open a window here");
        return;
    }
    const std::string dir = cg::test::tempDir("lobe3d");
    const std::string scene = dir + "/ward.json";
    // A grey Ward sphere: the lobe's warm colours are then the only ones in the window's region.
    cg::test::writeText(scene, R"({
  "camera": {"eye": [0, 0.6, 3.6], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 38},
  "ambient": [0.02, 0.02, 0.02],
  "lights": [{"type": "point", "position": [3, 4, 4], "intensity": [30, 30, 30]}],
  "materials": {"brushed": {"model": "ward", "kd": 0.1, "ks": 0.6, "alpha": [0.08, 0.4]}},
  "objects": [{"name": "sphere", "mesh": {"type": "uv-sphere", "segments": 64, "rings": 32},
               "material": "brushed", "shading": "phong"}]
})");
    // The 3D window's region at the default 1280x720: right of the views (390-pixel panel),
    // 420 wide, from y = 28.
    auto warmPixels = [](const cg::Image& image) {
        int count = 0;
        for (int y = 28; y < 500; ++y) {
            for (int x = 462; x < 882; ++x) {
                const glm::vec3 c = image.at(x, y);
                if (c.r - c.b > 0.15f) ++count;
            }
        }
        return count;
    };
    auto shot = [&](const std::string& extra, const std::string& png) {
        const cg::test::CommandResult r = cg::test::run(
            cg::test::viewer::xvfb() + "'" + cg::test::program("cg-view") + "' '" + scene +
            "' --impl solution --frames 5 " + extra + " --screenshot '" + png + "'");
        INFO(r.output);
        REQUIRE(r.exitCode == 0);
        return cg::readPng(png);
    };
    const cg::Image with = shot("--panel lobe3d", dir + "/lobe3d.png");
    const cg::Image without = shot("", dir + "/plain.png");
    REQUIRE(with.width == 1280);
    const int lobe = warmPixels(with), plain = warmPixels(without);
    INFO("warm pixels with the 3D lobe " << lobe << ", without " << plain);
    CHECK(plain < 50);
    CHECK(lobe > 2000);
}

TEST_CASE("3D lobe of a measured table beside the model fitted to it: the two agree for a table of that model",
          "[lobe3d]") {
    // A noiseless Cook-Torrance table: the fit recovers it, so the fitted lobe the view
    // draws over the measured one lies on it, to within the table's interpolation (10% of
    // the peak, where a narrow lobe falls between the table's nodes).
    cg::Material truth;
    truth.kd = glm::vec3(0.2f);
    truth.ks = glm::vec3(0.5f);
    truth.roughness = 0.3f;
    truth.eta = glm::vec3(1.5f);
    const cg::MeasuredBrdf table = cg::syntheticFitTable(cg::FitModel::CookTorrance, truth, 16, 16);
    const cg::FitResult fit = cg::fitBrdf(table, cg::FitModel::CookTorrance, solution().api());
    INFO(fit.status);
    REQUIRE(fit.converged());
    const cg::view::FittedLobeModel fitted = cg::view::fittedLobeModel(fit, truth);
    CHECK(fitted.model == ReflectionModel::CookTorrance);
    CHECK(fitted.material.roughness == Approx(0.3f).epsilon(0.05));

    const cg::BrdfTable view = table.view();
    cg::Material measured = truth;
    measured.table = &view;
    const LobeHemisphere a = lobeHemisphere(solution(), ReflectionModel::Tabulated, measured, 30.0f);
    const LobeHemisphere b = lobeHemisphere(solution(), fitted.model, fitted.material, 30.0f);
    REQUIRE(a.maximum > 0.0f);
    float worst = 0.0f;
    for (size_t i = 0; i < a.values.size(); ++i) worst = std::max(worst, std::abs(a.values[i] - b.values[i]));
    CHECK(worst / a.maximum < 0.1f);
}

TEST_CASE("3D lobe: a fit's base takes the Fresnel term of the sample the table's header names", "[lobe3d]") {
    cg::MeasuredBrdf table(4, 4);
    cg::Material material;
    CHECK(cg::view::fitBase(table, material).eta == glm::vec3(1.5f));  // no sample: the material's own
    table.header["sample"] = {{"eta", {0.2, 0.4, 1.3}}, {"k", 3.0}};
    const cg::Material base = cg::view::fitBase(table, material);
    CHECK(base.eta == glm::vec3(0.2f, 0.4f, 1.3f));
    CHECK(base.k == glm::vec3(3.0f));
    CHECK(base.table == nullptr);
}
