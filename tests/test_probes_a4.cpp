// Assignment 4's probes (grader/src/probes/probes_a4*.cpp): the built-in tables, maps and
// coefficient sets are what probes_a4.h says; the staff's reference formulas in double
// agree with the solution's blessed references; every suspect's formula differs from the
// solution where it is judged; and the figures the rubric's tolerances rest on.
#include "cg/math.h"
#include "kinds/numeric.h"
#include "probes/probes_a4.h"
#include "test_support.h"

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

using namespace cg;
using namespace cg::grader;

namespace {

// The blessed reference of rubric test `id` ("A4T1.tableLookup.random"), of `function`.
NumericReference blessed(const std::string& id, const std::string& function) {
    return readNumericReference(cg::test::sourcePath("grader/references/" + id + ".json"), findProbe(function));
}

// Whether two answers agree to `rel` and `abs`, NaN agreeing only with NaN.
bool agree(const float* a, const float* b, int width, double rel, double abs) {
    for (int k = 0; k < width; ++k) {
        if (std::isnan(a[k]) || std::isnan(b[k])) {
            if (std::isnan(a[k]) != std::isnan(b[k])) return false;
            continue;
        }
        if (std::fabs(static_cast<double>(a[k]) - b[k]) > abs + rel * std::fabs(static_cast<double>(b[k]))) return false;
    }
    return true;
}

}  // namespace

TEST_CASE("the built-in tables are the ones probes_a4.h describes", "[probes_a4]") {
    const int theta[] = {7, 2, 9, 19}, phi[] = {9, 2, 9, 19};
    for (int t = 0; t < a4::kTableCount; ++t) {
        const MeasuredBrdf& table = a4::builtInTable(t);
        INFO("table " << t);
        CHECK(table.thetaCount() == theta[t]);
        CHECK(table.phiCount() == phi[t]);
        for (int i = 0; i < table.thetaCount(); ++i) {
            for (int j = 0; j < table.thetaCount(); ++j) {
                for (int k = 0; k < table.phiCount(); ++k) {
                    const glm::vec3 v = table.view().node(i, j, k);
                    // Reciprocity is the storage: the i > j half is NaN, the rest finite.
                    CHECK(std::isnan(v.x) == (i > j));
                }
            }
        }
    }
    // The smooth table's stored nodes differ from one another, so a look-up reading the
    // wrong node shows.
    const MeasuredBrdf& smooth = a4::builtInTable(0);
    std::vector<float> seen;
    for (int i = 0; i < 7; ++i) {
        for (int j = i; j < 7; ++j) {
            for (int k = 0; k < 9; ++k) seen.push_back(smooth.value(i, j, k).x);
        }
    }
    std::sort(seen.begin(), seen.end());
    CHECK(std::adjacent_find(seen.begin(), seen.end()) == seen.end());
    // The delta-like table has exactly one bright node, at (3, 5, 6).
    const MeasuredBrdf& delta = a4::builtInTable(2);
    int bright = 0;
    for (int i = 0; i < 9; ++i) {
        for (int j = i; j < 9; ++j) {
            for (int k = 0; k < 9; ++k) bright += delta.value(i, j, k).x > 1.0f;
        }
    }
    CHECK(bright == 1);
    CHECK(delta.value(3, 5, 6).x == 5.0f);
}

TEST_CASE("the built-in maps and coefficient sets are what their numbers say", "[probes_a4]") {
    const a4::OwnedMap pole = a4::builtInMap(a4::kPoleTexel, 1);
    CHECK(pole.width == 16);
    CHECK(pole.height == 8);
    CHECK(pole.texels[0].x == 50.0f);
    CHECK(pole.texels[1].x == 0.0f);
    const a4::OwnedMap sky = a4::builtInMap(a4::kSmoothSky, 3);
    CHECK(sky.width == 32);
    for (const glm::vec3& t : sky.texels) CHECK(t.x >= 0.2f);  // non-negative, with an ambient floor
    // The same seed makes the same map (the worker and the parent build it apart).
    CHECK(a4::builtInMap(a4::kRandomSmall, 9).texels == a4::builtInMap(a4::kRandomSmall, 9).texels);
    CHECK(a4::builtInMap(a4::kRandomSmall, 9).texels != a4::builtInMap(a4::kRandomSmall, 10).texels);
    // A unit set is one basis function.
    const a4::Coefficients& unit = a4::coefficientSet(a4::kUnitSets + shIndex(2, -1));
    for (int i = 0; i < shCoefficientCount(kShMaxOrder); ++i) CHECK(unit[i].x == (i == shIndex(2, -1) ? 1.0f : 0.0f));
    // A constant map: L_00 = √(4π) L exactly (the solid angles add up to 4π); the texels'
    // symmetry makes every m != 0 and every odd l vanish; the even zonal ones do not quite,
    // since a texel's centre stands for its whole row (Y_20's is 0.053 on 8 rows).
    const a4::Coefficients& constant = a4::coefficientSet(a4::kMapSets + 1000 * a4::kConstant + 1);
    CHECK(constant[0].x == Approx(std::sqrt(4.0 * kPi)).epsilon(1e-6));
    for (int l = 1; l <= kShMaxOrder; ++l) {
        for (int m = -l; m <= l; ++m) {
            if (m != 0 || l % 2 == 1) CHECK(std::fabs(constant[static_cast<size_t>(shIndex(l, m))].x) < 1e-6f);
        }
    }
}

TEST_CASE("the staff's references in double agree with the solution's blessed values", "[probes_a4]") {
    // These formulas are what the suspects and the property tests are made of.
    struct Case {
        const char* id;
        const char* function;
        std::function<void(const float*, float*)> formula;
        double rel, abs;
    };
    const std::vector<Case> cases = {
        {"A4T1.tableLookup.random", "tableLookup",
         [](const float* in, float* out) {
             put(out, glm::vec3(a4::referenceLookup(a4::builtInTable(static_cast<int>(in[0])).view(), in[1], in[2], in[3])));
         },
         1e-4, 1e-5},
        {"A4T3.shBasis.random", "shBasis",
         [](const float* in, float* out) {
             out[0] = static_cast<float>(a4::referenceBasis(static_cast<int>(in[0]), static_cast<int>(in[1]), glm::dvec3(vec(in + 2))));
         },
         1e-5, 1e-6},
        {"A4T3.shProject.random", "shProject",
         [](const float* in, float* out) {
             const a4::Coefficients c = a4::referenceProject(a4::builtInMap(static_cast<int>(in[0]), static_cast<int>(in[1])).view(),
                                                             static_cast<int>(in[2]));
             for (size_t i = 0; i < c.size(); ++i) put(out + 3 * i, c[i]);
         },
         1e-5, 1e-6},
        {"A4T3.shIrradiance.random", "shIrradiance",
         [](const float* in, float* out) {
             std::array<double, kShMaxOrder + 1> lobe{};
             for (int l = 0; l <= kShMaxOrder; ++l) lobe[static_cast<size_t>(l)] = a4::cosineLobe(l);
             put(out, glm::vec3(a4::referenceConvolve(a4::coefficientSet(static_cast<int>(in[0])), static_cast<int>(in[1]),
                                                      glm::dvec3(vec(in + 2)), lobe)));
         },
         1e-4, 1e-5},
    };
    for (const Case& c : cases) {
        const NumericReference r = blessed(c.id, c.function);
        const Probe& probe = findProbe(c.function);
        std::vector<float> mine(static_cast<size_t>(probe.outputWidth));
        size_t off = 0;
        for (size_t i = 0; i < r.size(); ++i) {
            c.formula(r.inputs.data() + i * probe.inputWidth(), mine.data());
            off += !agree(mine.data(), r.expected.data() + i * probe.outputWidth, probe.outputWidth, c.rel, c.abs);
        }
        INFO(c.id);
        CHECK(off == 0);
    }
    // Â_l of the contract: π, 2π/3, π/4, 0, −π/24, 0, π/64.
    CHECK(a4::cosineLobe(0) == Approx(kPi));
    CHECK(a4::cosineLobe(1) == Approx(2.0 * kPi / 3.0));
    CHECK(a4::cosineLobe(2) == Approx(kPi / 4.0));
    CHECK(a4::cosineLobe(3) == 0.0);
    CHECK(a4::cosineLobe(4) == Approx(-kPi / 24.0));
    CHECK(a4::cosineLobe(6) == Approx(kPi / 64.0));
}

TEST_CASE("every suspect of assignment 4 differs from the solution where it is judged", "[probes_a4]") {
    // A suspect the solution's own answers match everywhere could never name a mistake;
    // each must tell itself apart at some of the blessed inputs (random or extreme).
    const std::vector<std::pair<const char*, const char*>> functions = {
        {"A4T1", "tableLookup"}, {"A4T1", "tabulatedBrdf"}, {"A4T2", "fitResidual"}, {"A4T3", "shBasis"},
        {"A4T3", "shProject"},   {"A4T3", "shEvaluate"},    {"A4T3", "shIrradiance"}};
    for (const auto& [task, function] : functions) {
        const Probe& probe = findProbe(function);
        CHECK(probe.task == task);
        CHECK(!probe.suspects.empty());
        const std::string base = std::string(task) + "." + function + ".";
        for (const Suspect& s : probe.suspects) {
            size_t telling = 0, total = 0;
            for (const char* which : {"random", "extreme"}) {
                const NumericReference r = blessed(base + which, function);
                std::vector<float> candidate(static_cast<size_t>(probe.outputWidth));
                for (size_t i = 0; i < r.size(); ++i) {
                    s.candidate(r.inputs.data() + i * probe.inputWidth(), candidate.data());
                    telling += !agree(candidate.data(), r.expected.data() + i * probe.outputWidth, probe.outputWidth, 1e-3, 1e-4);
                    ++total;
                }
            }
            INFO(function << ": " << s.hint << " differs at " << telling << " of " << total);
            CHECK(telling >= 3);
        }
    }
}

TEST_CASE("the figures behind assignment 4's tolerances", "[probes_a4]") {
    // shProject: sin θ Δθ Δφ is the exact solid angle divided by sinc(Δθ/2), about
    // 1 + Δθ²/24, on every row: 0.65% too large on a map 8 texels high, 0.16% on one 16
    // high, both far beyond the rubric's rel 1e-4.
    for (int height : {8, 16}) {
        const double dTheta = kPi / height;
        for (int r = 0; r < height; ++r) {
            const double exact = std::cos(r * dTheta) - std::cos((r + 1) * dTheta);
            const double approx = std::sin((r + 0.5) * dTheta) * dTheta;
            CHECK(approx / exact == Approx(1.0 + dTheta * dTheta / 24.0).epsilon(1e-4));
            CHECK(approx / exact - 1.0 > 10 * 1e-4);
        }
    }
    // Order-2 irradiance of a point light rings below zero (the truncated clamped cosine:
    // Σ_l<=2 Â_l (2l + 1)/(4π) P_l(t) = 0.09375 + 0.5 t + 0.46875 t² has its minimum −0.0396
    // at t = −0.533, −3.7% of its peak 1.0625 at t = 1; the one bright texel of the property
    // test measures −3.74%): why shIrradiance.nonnegative judges smooth skies only.
    double low = 1e9, peak = -1e9;
    for (int k = 0; k <= 2000; ++k) {
        const double t = -1.0 + k / 1000.0;
        double e = 0.0;
        for (int l = 0; l <= 2; ++l) {
            const double p = l == 0 ? 1.0 : l == 1 ? t : 0.5 * (3 * t * t - 1);
            e += a4::cosineLobe(l) * (2 * l + 1) / (4 * kPi) * p;
        }
        low = std::min(low, e);
        peak = std::max(peak, e);
    }
    CHECK(low == Approx(-0.0396).margin(2e-4));
    CHECK(low / peak == Approx(-0.03725).margin(2e-4));
}
