// Tests of the virtual gonioreflectometer (cg/measure.h): the microsurface it measures
// (its RMS slope is Beckmann's m, its ray cast is exact), what it measures on samples
// whose answer is known (a flat mirror, a white conductor's energy, a Lambertian base),
// that the answer does not depend on the thread count, and that the table it makes is
// reciprocal within its own standard errors.
#include "cg/error.h"
#include "cg/measure.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>
#include <random>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

// ∫ cos θo dω of outgoing node (j, k)'s cell, as the measurement divides by it.
double cellProjectedSolidAngle(int j, int k, int thetaCount, int phiCount) {
    const double step = kPi / 2.0 / (thetaCount - 1), phiStep = kPi / (phiCount - 1);
    const double lo = std::max(0.0, (j - 0.5) * step), hi = std::min(kPi / 2.0, (j + 0.5) * step);
    return 0.5 * (std::sin(hi) * std::sin(hi) - std::sin(lo) * std::sin(lo)) *
           ((k == 0 || k == phiCount - 1) ? phiStep : 2.0 * phiStep);
}

cg::measure::Settings small(long long rays) {
    cg::measure::Settings s;
    s.thetaCount = 7;
    s.phiCount = 7;
    s.raysPerTheta = rays;
    s.batches = 8;
    s.fieldSize = 128;
    s.threads = 2;
    return s;
}

// Every stored node (i <= j) equal, value and standard error (the i > j nodes are NaN,
// which compares unequal to itself).
bool sameTable(const cg::MeasuredBrdf& a, const cg::MeasuredBrdf& b) {
    for (int i = 0; i < a.thetaCount(); ++i) {
        for (int j = i; j < a.thetaCount(); ++j) {
            for (int k = 0; k < a.phiCount(); ++k) {
                if (a.value(i, j, k) != b.value(i, j, k) || a.standardError(i, j, k) != b.standardError(i, j, k)) return false;
            }
        }
    }
    return true;
}

cg::measure::Sample white(double m) {
    cg::measure::Sample s;
    s.roughness = m;
    s.perfectMirror = true;
    s.material = "white";
    return s;
}

}  // namespace

TEST_CASE("measure: the height field's RMS slope is m (each axis m/√2), and its slopes are Gaussian", "[measure]") {
    for (const double m : {0.15, 0.3, 0.5}) {
        const cg::measure::HeightField field(256, m, 4.0, 7);
        std::vector<double> sx, sy;
        field.triangleSlopes(sx, sy);
        REQUIRE(sx.size() == 2u * 256u * 256u);
        double xx = 0.0, yy = 0.0, within = 0.0;
        for (std::size_t t = 0; t < sx.size(); ++t) {
            xx += sx[t] * sx[t];
            yy += sy[t] * sy[t];
        }
        xx /= static_cast<double>(sx.size());
        yy /= static_cast<double>(sy.size());
        const double sigma = m / std::sqrt(2.0);
        for (double s : sx) within += std::abs(s) < sigma;
        INFO("m = " << m << ", slope std x " << std::sqrt(xx) << ", y " << std::sqrt(yy));
        CHECK(std::sqrt(xx + yy) == Approx(m).epsilon(0.02));
        CHECK(std::sqrt(xx) == Approx(sigma).epsilon(0.02));
        CHECK(std::sqrt(yy) == Approx(sigma).epsilon(0.02));
        // A Gaussian has 68.27% of its mass within one standard deviation.
        CHECK(within / static_cast<double>(sx.size()) == Approx(0.6827).margin(0.02));
    }
}

TEST_CASE("measure: vertical rays hit the facets in proportion to their projected area (the mean hit normal)",
          "[measure]") {
    // Seen from straight above, every triangle of a height field is visible and covers
    // exactly half a cell, so the mean normal of the hits of rays at uniform random
    // points must be the plain mean of the triangles' normals; a ray cast that missed or
    // doubled some triangles would not give it.
    const cg::measure::HeightField field(64, 0.5, 2.0, 3);
    std::vector<double> sx, sy;
    field.triangleSlopes(sx, sy);
    glm::dvec3 expected(0.0);
    for (std::size_t t = 0; t < sx.size(); ++t) {
        expected += glm::dvec3(-sx[t], -sy[t], 1.0) / std::sqrt(sx[t] * sx[t] + sy[t] * sy[t] + 1.0);
    }
    expected /= static_cast<double>(sx.size());
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> uniform(0.0, 64.0);
    glm::dvec3 mean(0.0), meanSq(0.0);
    const int rays = 200000;
    for (int r = 0; r < rays; ++r) {
        const glm::dvec3 o(uniform(rng), uniform(rng), field.maxHeight() + 1.0);
        const cg::measure::HeightField::Hit hit = field.intersect(o, glm::dvec3(0.0, 0.0, -1.0), -1);
        REQUIRE(hit.found);
        mean += hit.normal;
        meanSq += hit.normal * hit.normal;
    }
    mean /= static_cast<double>(rays);
    const glm::dvec3 se = glm::dvec3(std::sqrt((meanSq.x / rays - mean.x * mean.x) / rays),
                                     std::sqrt((meanSq.y / rays - mean.y * mean.y) / rays),
                                     std::sqrt((meanSq.z / rays - mean.z * mean.z) / rays));
    for (int c = 0; c < 3; ++c) {
        INFO("component " << c << ": hits " << mean[c] << ", triangles " << expected[c] << ", SE " << se[c]);
        CHECK(std::abs(mean[c] - expected[c]) < 4.0 * se[c] + 1e-12);
    }
    // And at an oblique ray, the hit point is where the ray meets its facet's plane.
    const cg::measure::HeightField::Hit hit =
        field.intersect({10.3, 20.7, field.maxHeight()}, glm::normalize(glm::dvec3(0.6, 0.2, -0.5)), -1);
    REQUIRE(hit.found);
    const int cx = static_cast<int>(std::floor(hit.point.x)), cy = static_cast<int>(std::floor(hit.point.y));
    const double u = hit.point.x - cx, v = hit.point.y - cy;
    const double z = u >= v ? field.height(cx, cy) + (field.height(cx + 1, cy) - field.height(cx, cy)) * u +
                                  (field.height(cx + 1, cy + 1) - field.height(cx + 1, cy)) * v
                            : field.height(cx, cy) + (field.height(cx + 1, cy + 1) - field.height(cx, cy + 1)) * u +
                                  (field.height(cx, cy + 1) - field.height(cx, cy)) * v;
    CHECK(hit.point.z == Approx(z).margin(1e-9));
}

TEST_CASE("measure: at 60° the mean normal of the first hits is that of the cos-weighted visible normals", "[measure]") {
    // The visible normals of a Beckmann surface seen from ωi (Heitz 2014): density
    // G1(ωi) · max(0, ωi·n) · D(n) / cos θi, with Smith's G1 = 1 / (1 + Λ(θi)). In slope
    // space (n ∝ (−p, 1), p Gaussian with per-axis standard deviation m/√2) the mean
    // normal is G1 / cos θi · E_p[(−p, 1) · max(0, ωi·(−p, 1)) / √(1 + p²)], summed here
    // on a grid. Smith's masking is exact only for uncorrelated heights, so the random
    // surface may differ by a little; a ray cast that weighted facets wrongly (by area,
    // not projected area; or missing masked ones) would differ by far more.
    const double m = 0.5, thetaI = 60.0 * kPi / 180.0, sigma = m / std::sqrt(2.0);
    const glm::dvec3 wi(std::sin(thetaI), 0.0, std::cos(thetaI));
    const double a = 1.0 / (m * std::tan(thetaI));
    const double lambda = 0.5 * (std::erf(a) - 1.0) + std::exp(-a * a) / (2.0 * a * std::sqrt(kPi));
    glm::dvec3 expected(0.0);
    const int steps = 400;
    const double h = 12.0 * sigma / steps;
    for (int x = 0; x < steps; ++x) {
        for (int y = 0; y < steps; ++y) {
            const double px = -6.0 * sigma + (x + 0.5) * h, py = -6.0 * sigma + (y + 0.5) * h;
            const double density = std::exp(-(px * px + py * py) / (2.0 * sigma * sigma)) / (2.0 * kPi * sigma * sigma);
            const double proj = std::max(0.0, wi.z - wi.x * px - wi.y * py);
            expected += glm::dvec3(-px, -py, 1.0) * proj / std::sqrt(1.0 + px * px + py * py) * density * h * h;
        }
    }
    expected *= 1.0 / (1.0 + lambda) / wi.z;

    const cg::measure::HeightField field(256, m, 4.0, 5);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> uniform(0.0, 256.0);
    // Lit from the four axis directions in turn, each hit's normal turned back to the
    // frame of ωi: the average is isotropic like the measurement's (which draws the
    // incident azimuth at random), not biased by the cells' one diagonal.
    glm::dvec3 mean(0.0);
    const int rays = 100000;
    for (int r = 0; r < rays; ++r) {
        const double c = (r % 4 == 0) - (r % 4 == 2), s = (r % 4 == 1) - (r % 4 == 3);  // cos, sin of r · 90°
        const glm::dvec3 d(-(c * wi.x), -(s * wi.x), -wi.z);
        const cg::measure::HeightField::Hit hit = field.intersect({uniform(rng), uniform(rng), field.maxHeight()}, d, -1);
        REQUIRE(hit.found);
        const glm::dvec3 n = hit.normal;
        mean += glm::dvec3(c * n.x + s * n.y, -s * n.x + c * n.y, n.z) / static_cast<double>(rays);
    }
    INFO("hits " << mean.x << ", " << mean.y << ", " << mean.z << "; visible normals " << expected.x << ", "
                 << expected.y << ", " << expected.z);
    CHECK(mean.x == Approx(expected.x).epsilon(0.03));
    CHECK(mean.y == Approx(0.0).margin(0.01));
    CHECK(mean.z == Approx(expected.z).epsilon(0.01));
}

TEST_CASE("measure: the framework's Fresnel is exact (normal incidence, grazing, no interface, total internal reflection)",
          "[measure]") {
    for (const auto& nk : {std::pair<double, double>{1.5, 0.0}, {0.166, 3.15}, {1.49, 7.82}, {2.41, 0.0}}) {
        const double n = nk.first, k = nk.second;
        CHECK(cg::measure::fresnel(1.0, n, k) ==
              Approx(((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k)).epsilon(1e-12));
        CHECK(cg::measure::fresnel(0.0, n, k) == Approx(1.0));
    }
    for (double c : {0.0, 0.3, 1.0}) CHECK(cg::measure::fresnel(c, 1.0, 0.0) == 0.0);
    // A dielectric at 45°, from the s and p amplitudes written out for a real index.
    const double n = 1.5, ci = std::cos(kPi / 4.0), si = std::sin(kPi / 4.0), ct = std::sqrt(1.0 - si * si / (n * n));
    const double rs = (ci - n * ct) / (ci + n * ct), rp = (n * ci - ct) / (n * ci + ct);
    CHECK(cg::measure::fresnel(ci, n, 0.0) == Approx(0.5 * (rs * rs + rp * rp)).epsilon(1e-12));
    // Inside glass (eta = 1/1.5) beyond the critical angle of 41.8°: all is reflected.
    CHECK(cg::measure::fresnel(std::cos(50.0 * kPi / 180.0), 1.0 / 1.5, 0.0) == Approx(1.0));
}

TEST_CASE("measure: a flat mirror puts all the energy in the mirror cell", "[measure]") {
    const cg::measure::MeasureResult r = cg::measure::measureTable(white(1e-6), small(4000));
    const int N = 7, P = 7;
    for (int i = 0; i < N; ++i) {
        const double inMirror = r.direct[(i * N + i) * P + P - 1].y * cellProjectedSolidAngle(i, P - 1, N, P);
        INFO("incident node " << i << ": " << inMirror << " of the energy in the mirror cell");
        CHECK(inMirror == Approx(1.0).margin(1e-3));
        CHECK(r.singleAlbedo[i].y == Approx(1.0).margin(1e-3));
    }
}

TEST_CASE("measure: a white conductor reflects all the energy but what the bounce cap stops", "[measure]") {
    for (const int cap : {1, 2, 32}) {
        cg::measure::Settings settings = small(4000);
        settings.maxBounces = cap;
        const cg::measure::MeasureResult r = cg::measure::measureTable(white(0.8), settings);
        const int N = settings.thetaCount, P = settings.phiCount;
        double reflected = 0.0;
        for (int i = 0; i < N; ++i) {
            double row = 0.0;
            for (int j = 0; j < N; ++j) {
                for (int k = 0; k < P; ++k) row += r.direct[(i * N + j) * P + k].y * cellProjectedSolidAngle(j, k, N, P);
            }
            CHECK(row == Approx(r.albedo[i].y).epsilon(1e-9));
            reflected += row / N;  // every incident node has the same number of rays
        }
        INFO("cap " << cap << ": reflected " << reflected << ", cap loss " << r.capLoss << ", stuck " << r.stuckLoss);
        CHECK(reflected + r.capLoss + r.stuckLoss == Approx(1.0).epsilon(1e-9));
        if (cap == 1) CHECK(r.capLoss > 0.05);   // m = 0.8: many rays hit twice
        if (cap == 32) CHECK(r.capLoss < 1e-4);
    }
}

TEST_CASE("measure: a Lambertian base under an interface that reflects nothing measures kd/π", "[measure]") {
    cg::measure::Sample sample;
    sample.roughness = 0.3;
    sample.eta = glm::dvec3(1.0);  // F = 0: every ray reaches the base
    sample.substrate = {0.6, 0.3, 0.1};
    const cg::measure::MeasureResult r = cg::measure::measureTable(sample, small(2000));
    for (int i = 0; i < 7; ++i) {
        for (int j = i; j < 7; ++j) {
            for (int k = 0; k < 7; ++k) {
                const glm::vec3 f = r.table.value(i, j, k);
                CHECK(f.x == Approx(0.6 / kPi).epsilon(1e-6));
                CHECK(f.y == Approx(0.3 / kPi).epsilon(1e-6));
                CHECK(f.z == Approx(0.1 / kPi).epsilon(1e-6));
            }
        }
    }
    // The same on the plane-of-incidence curve.
    const cg::measure::Curve curve = cg::measure::measureCurve(sample, small(2000), 30.0, 5.0);
    REQUIRE(curve.thetaODeg.size() == 37u);
    for (const glm::dvec3& f : curve.value) CHECK(f.x == Approx(0.6 / kPi).epsilon(1e-6));
}

TEST_CASE("measure: the same seed gives the same table and curve on 1, 2 and 3 threads, another seed does not",
          "[measure]") {
    cg::measure::Sample gold;
    gold.roughness = 0.3;
    gold.eta = {0.166, 0.3455, 1.5021};
    gold.k = {3.150, 2.7306, 1.8759};
    cg::measure::Settings settings = small(3000);
    settings.threads = 1;
    const cg::measure::MeasureResult one = cg::measure::measureTable(gold, settings);
    const cg::measure::Curve curveOne = cg::measure::measureCurve(gold, settings, 45.0);
    for (const int threads : {2, 3}) {
        settings.threads = threads;
        const cg::measure::MeasureResult many = cg::measure::measureTable(gold, settings);
        CHECK(sameTable(many.table, one.table));
        CHECK((many.direct == one.direct));
        CHECK((many.directError == one.directError));
        CHECK((cg::measure::measureCurve(gold, settings, 45.0).value == curveOne.value));
    }
    settings.seed = 2;
    CHECK_FALSE(sameTable(cg::measure::measureTable(gold, settings).table, one.table));
}

TEST_CASE("measure: the measured BRDF is reciprocal within its standard errors", "[measure]") {
    // Incident cell i into outgoing cell j and incident cell j into outgoing cell i are
    // two independent measurements of the same cell average: they must agree to within
    // their noise (a wrong cell weight or a θi drawn with the wrong density would not).
    cg::measure::Sample sample;
    sample.roughness = 0.5;
    sample.eta = {0.140, 0.1244, 0.1511};  // silver: multiple bounces count
    sample.k = {4.150, 3.3481, 2.4788};
    const cg::measure::Settings settings = small(20000);
    const cg::measure::MeasureResult r = cg::measure::measureTable(sample, settings);
    const int N = settings.thetaCount, P = settings.phiCount;
    int compared = 0, beyond3 = 0;
    double sumZ = 0.0;
    for (int i = 0; i < N; ++i) {
        for (int j = i + 1; j < N; ++j) {
            for (int k = 0; k < P; ++k) {
                const glm::dvec3 a = r.direct[(i * N + j) * P + k], b = r.direct[(j * N + i) * P + k];
                const glm::dvec3 sa = r.directError[(i * N + j) * P + k], sb = r.directError[(j * N + i) * P + k];
                const double se = std::sqrt(sa.y * sa.y + sb.y * sb.y);
                if (!(se > 0.0)) continue;
                const double z = (a.y - b.y) / se;
                ++compared;
                beyond3 += std::abs(z) > 3.0;
                sumZ += z;
            }
        }
    }
    INFO(compared << " node pairs, " << beyond3 << " beyond 3 standard errors, mean z " << sumZ / compared);
    REQUIRE(compared > 100);
    // With 8 batches the z scores have Student's t tails (7 degrees of freedom): about 2%
    // beyond 3; a systematic difference would push many more out and shift the mean.
    CHECK(beyond3 <= compared / 15);
    CHECK(std::abs(sumZ / compared) < 0.3);
}

TEST_CASE("measure: bad settings say which option is wrong", "[measure]") {
    cg::measure::Settings s = small(1000);
    s.batches = 1;
    CHECK_THROWS_WITH(cg::measure::measureTable(white(0.3), s), Catch::Contains("--batches"));
    s = small(1000);
    s.thetaCount = 1;
    CHECK_THROWS_WITH(cg::measure::measureTable(white(0.3), s), Catch::Contains("--theta"));
    cg::measure::Sample coated = white(0.3);
    coated.substrate = glm::dvec3(0.5);
    CHECK_THROWS_WITH(cg::measure::measureTable(coated, small(1000)), Catch::Contains("--eta without --k"));
    CHECK_THROWS_WITH(cg::measure::measureCurve(white(0.3), small(1000), 90.0), Catch::Contains("cannot be lit"));
}
