// cg-view's "same physical material" (framework/apps/cg-view/material_match.h): the
// Beckmann slope a Blinn-Phong exponent maps to gives a lobe of the same width, the
// mapping goes back to where it started, and --right's parameters are read or refused.
#include "material_match.h"

#include "cg/error.h"
#include "test_support.h"

#include <cmath>

namespace {

using cg::ReflectionModel;

// The half width at half maximum, in θh, of a lobe that falls from its peak at θh = 0:
// bisection on f(θ) / f(0) = 1/2.
template <class F>
double halfWidth(F f) {
    double lo = 0.0, hi = 1.5707963;
    for (int i = 0; i < 80; ++i) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) / f(0.0) > 0.5 ? lo : hi) = mid;
    }
    return lo;
}

// The two distributions as the contract states them (cg/brdf.h A2T4 and A2T6), up to
// their constant factors, which a half width does not see.
double blinnPhongLobe(double thetaH, double n) { return std::pow(std::cos(thetaH), n); }
double beckmannLobe(double thetaH, double m) {
    const double t = std::tan(thetaH), c = std::cos(thetaH);
    return std::exp(-t * t / (m * m)) / (c * c * c * c);
}

}  // namespace

TEST_CASE("material match: Beckmann m = sqrt(2/(n+2)) gives Blinn-Phong's half width", "[material_match]") {
    // Stated tolerances (measured: 7.8% at n = 5, 3.0% at n = 20, 1.3% at n = 50, 0.07% at
    // n = 1000): the relation matches the lobes' curvature at their peak, so it is exact
    // for the narrow highlights of a lecture and loose only for lobes broader than 30°.
    for (double n : {2.0, 3.0, 5.0, 10.0, 20.0, 32.0, 50.0, 60.0, 100.0, 300.0, 1000.0, 1e4, 1e5}) {
        const double m = cg::view::beckmannFromShininess(static_cast<float>(n));
        const double bp = halfWidth([&](double t) { return blinnPhongLobe(t, n); });
        const double beckmann = halfWidth([&](double t) { return beckmannLobe(t, m); });
        const double relative = std::abs(beckmann / bp - 1.0);
        INFO("n " << n << ", m " << m << ": half widths " << bp << " and " << beckmann << " rad");
        CHECK(relative < (n >= 50.0 ? 0.015 : n >= 20.0 ? 0.035 : 0.08));
    }
}

TEST_CASE("material match: exponent and slope convert there and back", "[material_match]") {
    for (float n : {0.0f, 1.0f, 8.0f, 60.0f, 1000.0f, 1e5f}) {
        CHECK(cg::view::shininessFromBeckmann(cg::view::beckmannFromShininess(n)) == Approx(n).epsilon(1e-4).margin(1e-3));
    }
    for (float m : {0.01f, 0.1f, 0.3f, 1.0f}) {
        CHECK(cg::view::beckmannFromShininess(cg::view::shininessFromBeckmann(m)) == Approx(m).epsilon(1e-5));
    }
    // The scene files' ranges: m in [1e-4, 1], n in [0, 1e6].
    CHECK(cg::view::shininessFromBeckmann(2.0f) == 0.0f);
    CHECK(cg::view::shininessFromBeckmann(1e-5f) <= 1e6f);
}

TEST_CASE("material match: F0 and the dielectric eta convert there and back", "[material_match]") {
    for (float f0 : {0.0f, 0.02f, 0.04f, 0.2f, 0.5f, 0.9f}) {
        const glm::vec3 eta = cg::view::etaFromF0(glm::vec3(f0));
        CHECK(cg::view::fresnelAtNormal(eta, glm::vec3(0.0f)).x == Approx(f0).margin(1e-5));
    }
    // Glass: eta 1.5 reflects 4% at normal incidence.
    CHECK(cg::view::fresnelAtNormal(glm::vec3(1.5f), glm::vec3(0.0f)).x == Approx(0.04f).epsilon(1e-5));
    CHECK(cg::view::etaFromF0(glm::vec3(1.0f)).x == 1000.0f);
}

TEST_CASE("material match: Blinn-Phong to Cook-Torrance and back", "[material_match]") {
    cg::Material bp;
    bp.kd = glm::vec3(0.75f, 0.55f, 0.4f);
    bp.ks = glm::vec3(0.2f);
    bp.shininess = 60.0f;
    const cg::Material ct = cg::view::matchMaterial(ReflectionModel::BlinnPhongNormalized, bp, ReflectionModel::CookTorrance);
    // ks = 1 and a dielectric whose F0 is the normalized model's albedo ks.
    CHECK(ct.roughness == Approx(std::sqrt(2.0 / 62.0)));
    CHECK(ct.ks == glm::vec3(1.0f));
    CHECK(ct.k == glm::vec3(0.0f));
    CHECK(cg::view::fresnelAtNormal(ct.eta, ct.k).x == Approx(0.2f).epsilon(1e-4));
    CHECK(ct.kd == bp.kd);
    const cg::Material back = cg::view::matchMaterial(ReflectionModel::CookTorrance, ct, ReflectionModel::BlinnPhongNormalized);
    CHECK(back.shininess == Approx(60.0f).epsilon(1e-4));
    CHECK(back.ks.x == Approx(0.2f).epsilon(1e-4));

    // The classic model's albedo is ks / C(n): its match reflects that much less.
    const cg::Material classic = cg::view::matchMaterial(ReflectionModel::BlinnPhong, bp, ReflectionModel::CookTorrance);
    CHECK(classic.roughness == ct.roughness);
    CHECK(cg::view::fresnelAtNormal(classic.eta, classic.k).x ==
          Approx(0.2f / cg::view::blinnPhongNormalization(60.0f)).epsilon(1e-4));
    const cg::Material classicBack = cg::view::matchMaterial(ReflectionModel::CookTorrance, classic, ReflectionModel::BlinnPhong);
    CHECK(classicBack.ks.x == Approx(0.2f).epsilon(1e-3));
    // Between the two Blinn-Phongs: the same exponent, ks scaled by C(n).
    const cg::Material normalized = cg::view::matchMaterial(ReflectionModel::BlinnPhong, bp, ReflectionModel::BlinnPhongNormalized);
    CHECK(normalized.shininess == 60.0f);
    CHECK(normalized.ks.x == Approx(0.2f / cg::view::blinnPhongNormalization(60.0f)));
    // A conductor matched into Blinn-Phong: ks times its F0 (gold-like, per channel).
    cg::Material gold = ct;
    gold.eta = glm::vec3(0.18f, 0.42f, 1.37f);
    gold.k = glm::vec3(3.42f, 2.35f, 1.77f);
    const cg::Material goldBp = cg::view::matchMaterial(ReflectionModel::CookTorrance, gold, ReflectionModel::BlinnPhongNormalized);
    CHECK(goldBp.ks.x == Approx(cg::view::fresnelAtNormal(gold.eta, gold.k).x));
    CHECK(goldBp.ks.x > goldBp.ks.z);
}

TEST_CASE("material match: C(s) is the exact normalization of cg/brdf.h A2T5", "[material_match]") {
    // ∫ cos^s θh cos θ dω over the hemisphere with V = N (θ = 2 θh): the albedo of (N·H)^s
    // is 1 / C(s). Midpoint rule over θ in [0, π/2].
    for (float s : {0.0f, 1.0f, 10.0f, 100.0f}) {
        const int steps = 200000;
        double albedo = 0.0;
        for (int i = 0; i < steps; ++i) {
            const double theta = (i + 0.5) / steps * 1.5707963267948966;
            albedo += std::pow(std::cos(theta / 2.0), s) * std::cos(theta) * std::sin(theta) * 2.0 * 3.141592653589793;
        }
        albedo *= 1.5707963267948966 / steps;
        CHECK(albedo * cg::view::blinnPhongNormalization(s) == Approx(1.0).epsilon(1e-4));
    }
}

TEST_CASE("material match: pairs without a mapping are refused, naming the ones it knows", "[material_match]") {
    CHECK(cg::view::canMatch(ReflectionModel::Ward, ReflectionModel::Ward));
    CHECK_FALSE(cg::view::canMatch(ReflectionModel::Phong, ReflectionModel::CookTorrance));
    const std::string message = cg::test::errorOf(
        [] { cg::view::matchMaterial(ReflectionModel::Ward, cg::Material{}, ReflectionModel::BlinnPhong); });
    CHECK(message.find("ward to blinn-phong") != std::string::npos);
    CHECK(message.find("cook-torrance") != std::string::npos);
}

TEST_CASE("material match: --right's parameters, and what it refuses", "[material_match]") {
    cg::Material m;
    cg::view::applyParams("ks=0.8,m=0.3,eta=0.2:0.4:1.4,n=12,kd=0.1,alpha=0.1:0.4", m);
    CHECK(m.ks == glm::vec3(0.8f));
    CHECK(m.roughness == 0.3f);
    CHECK(m.eta == glm::vec3(0.2f, 0.4f, 1.4f));
    CHECK(m.shininess == 12.0f);
    CHECK(m.kd == glm::vec3(0.1f));
    CHECK(m.alpha == glm::vec2(0.1f, 0.4f));
    const cg::Material before = m;
    for (const char* bad : {"ks=2", "m=0", "gloss=1", "ks", "ks=0.1:0.2", "n=abc", "ks=0.5,eta=-1"}) {
        INFO(bad);
        CHECK(cg::test::errorOf([&] { cg::view::applyParams(bad, m); }).find("--right") == 0);
        CHECK(m.ks == before.ks);  // nothing applied from a refused list
        CHECK(m.eta == before.eta);
    }
}

TEST_CASE("material match: a label names only the parameters that differ", "[material_match]") {
    cg::Material bp;
    bp.ks = glm::vec3(0.2f);
    bp.shininess = 60.0f;
    const cg::Material ct = cg::view::matchMaterial(ReflectionModel::BlinnPhongNormalized, bp, ReflectionModel::CookTorrance);
    // kd is the same on both sides; the exponent is the left's alone; m, eta, k the right's.
    CHECK(cg::view::differingParams(ReflectionModel::BlinnPhongNormalized, bp, ReflectionModel::CookTorrance, ct) ==
          "ks 0.2  n 60");
    CHECK(cg::view::differingParams(ReflectionModel::CookTorrance, ct, ReflectionModel::BlinnPhongNormalized, bp) ==
          "ks 1  m 0.18  eta 2.62  k 0");
    CHECK(cg::view::differingParams(ReflectionModel::Phong, bp, ReflectionModel::Phong, bp).empty());
}
