// bench-albedo: error against run time of estimators of the directional albedo
//     rho(θi) = ∫ f(l, v) cos θv dω_v
// by uniform, cosine-weighted and lobe sampling, stratified multiple importance
// sampling and a deterministic product rule (the grader's, albedo.h), at broad and
// stiff lobes (shininess 1e4, roughness 0.01) up to grazing incidence (89.9°). It
// prints Markdown tables and a conclusion; it checks nothing.
//
//   bench-albedo                   about 15 s on two cores
//   bench-albedo --quick           under a second (CI's smoke test)
//   bench-albedo --impl submission
#include "probes/albedo.h"
#include "bench_module.h"
#include "probes/rng.h"

#include "cg/error.h"
#include "cg/math.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <glm/glm.hpp>
#include <string>
#include <thread>
#include <vector>

namespace {

using cg::grader::Lobe;
using cg::grader::LobeShape;
using cg::grader::Rng;

constexpr double kBound = 0.01;  // the error the conclusion asks every estimate to stay below
// Stratified MIS as the grader first used it: samples per case and the share of them
// that is cosine-weighted.
constexpr size_t kMisSamples = 2048;
constexpr double kMisCosineShare = 0.25;
// The grader's energy test now (grader/src/kinds/property_test.cpp): the product rule of
// albedo.h with this many points a side, and its error estimate from half as many.
constexpr size_t kGraderSide = 16;

using Brdf = glm::vec3 (*)(const cg::Material&, glm::vec3, glm::vec3, glm::vec3);

struct Case {
    const char* model;    // the contract's name: "phongNormalized"
    const char* setting;  // "s = 1e4", "m = 0.01"
    double incidence;     // θi in degrees
    cg::Material material;
    LobeShape shape;
    glm::dvec3 l;
    Brdf brdf;
    bool exact;  // rho = ks = 1 exactly: normalized Phong and Blinn-Phong at normal incidence
};

std::vector<Case> makeCases(const cg::CourseApi& api) {
    struct Setting {
        const char* model;
        Brdf brdf;
        const char* name;
        LobeShape shape;
    };
    const std::vector<Setting> settings = {
        {"phongNormalized", api.phongNormalized, "s = 1", {Lobe::Phong, 1.0, 0.0}},
        {"phongNormalized", api.phongNormalized, "s = 100", {Lobe::Phong, 100.0, 0.0}},
        {"phongNormalized", api.phongNormalized, "s = 1e4", {Lobe::Phong, 1e4, 0.0}},
        {"blinnPhongNormalized", api.blinnPhongNormalized, "s = 1", {Lobe::BlinnPhong, 1.0, 0.0}},
        {"blinnPhongNormalized", api.blinnPhongNormalized, "s = 100", {Lobe::BlinnPhong, 100.0, 0.0}},
        {"blinnPhongNormalized", api.blinnPhongNormalized, "s = 1e4", {Lobe::BlinnPhong, 1e4, 0.0}},
        {"cookTorrance", api.cookTorrance, "m = 1", {Lobe::Beckmann, 0.0, 1.0}},
        {"cookTorrance", api.cookTorrance, "m = 0.1", {Lobe::Beckmann, 0.0, 0.1}},
        {"cookTorrance", api.cookTorrance, "m = 0.01", {Lobe::Beckmann, 0.0, 0.01}},
    };
    std::vector<Case> cases;
    for (const Setting& s : settings) {
        for (double incidence : {0.0, 60.0, 89.9}) {
            // White ks and no diffuse term; eta = 1e-3 with k = 0 makes Cook-Torrance's
            // F = 1, so every lobe's albedo is its own (the grader's energy settings).
            cg::Material m;
            m.ks = glm::vec3(1.0f);
            m.kd = glm::vec3(0.0f);
            m.shininess = static_cast<float>(s.shape.exponent);
            m.roughness = static_cast<float>(s.shape.roughness);
            m.eta = glm::vec3(1e-3f);
            m.k = glm::vec3(0.0f);
            const double ti = incidence * cg::kPi / 180.0;
            cases.push_back({s.model, s.name, incidence, m, s.shape, glm::dvec3(std::sin(ti), 0.0, std::cos(ti)),
                             s.brdf, incidence == 0.0 && s.shape.kind != Lobe::Beckmann});
        }
    }
    return cases;
}

// f(l, v) cos θv with the BRDF in float through the module, 0 below the horizon; the
// largest channel, as the grader judges (white ks makes them equal).
double integrand(const Case& c, glm::dvec3 v) {
    if (v.z <= 0.0) return 0.0;
    const glm::vec3 f = c.brdf(c.material, glm::vec3(0.0f, 0.0f, 1.0f), glm::vec3(c.l), glm::vec3(v));
    return std::max({static_cast<double>(f.x), static_cast<double>(f.y), static_cast<double>(f.z)}) * v.z;
}

enum class Technique { Uniform, Cosine, Lobe };

glm::dvec3 sample(Technique t, const Case& c, Rng& rng) {
    switch (t) {
        case Technique::Uniform: return cg::grader::sampleUniform(rng);
        case Technique::Cosine: return cg::grader::sampleCosine(rng);
        case Technique::Lobe: break;
    }
    return cg::grader::sampleLobe(c.shape, c.l, rng);
}

double density(Technique t, const Case& c, glm::dvec3 v) {
    switch (t) {
        // albedo.h has no density for sampleUniform: 1/(2π) on the upper hemisphere.
        case Technique::Uniform: return v.z > 0.0 ? 1.0 / (2.0 * cg::kPi) : 0.0;
        case Technique::Cosine: return cg::grader::cosinePdf(v);
        case Technique::Lobe: break;
    }
    return cg::grader::lobePdf(c.shape, c.l, v);
}

struct Share {
    Technique technique;
    double fraction;  // of the samples
};

struct Estimate {
    double value = 0.0;
    double standardError = NAN;  // NaN where the estimator has none (the quadrature)
    double seconds = 0.0;
};

// A fixed count from each technique (fraction · N; the last one takes the rest), every
// sample weighted by the mixture density Σ c_i p_i(v). With one technique this is plain
// importance sampling; with several, multiple importance sampling with the balance
// heuristic (Veach 1997, 9.2). The counts are fixed, so each technique is a stratum and
// the variance of the mean is the sum of the strata's, Σ N_i s_i² / N², as the grader
// computes it.
Estimate monteCarlo(const Case& c, const std::vector<Share>& mixture, size_t samples, Rng& rng) {
    const auto start = std::chrono::steady_clock::now();
    const double n = static_cast<double>(samples);
    double sum = 0.0, variance = 0.0;
    size_t taken = 0;
    for (size_t i = 0; i < mixture.size(); ++i) {
        const size_t count =
            i + 1 == mixture.size() ? samples - taken : static_cast<size_t>(mixture[i].fraction * n);
        taken += count;
        // Welford's running mean and sum of squared deviations.
        double mean = 0.0, squares = 0.0;
        for (size_t k = 0; k < count; ++k) {
            const glm::dvec3 v = sample(mixture[i].technique, c, rng);
            double pdf = 0.0;
            for (const Share& s : mixture) pdf += s.fraction * density(s.technique, c, v);
            const double x = v.z > 0.0 && pdf > 0.0 ? integrand(c, v) / pdf : 0.0;
            const double delta = x - mean;
            mean += delta / static_cast<double>(k + 1);
            squares += delta * (x - mean);
        }
        sum += mean * static_cast<double>(count);
        if (count > 1) variance += squares / static_cast<double>(count - 1) * static_cast<double>(count) / (n * n);
    }
    return {sum / n, std::sqrt(variance), cg::bench::secondsSince(start)};
}

// The deterministic rule (albedoQuadrature, grader/src/probes/albedo.h): a product rule on the
// lobe sampler's unit square, n × n points, Gauss–Legendre in u1 and the trapezoid rule
// in the periodic azimuth phi; each point weighs f cos θv / p like a lobe sample. The warp flattens the lobe, so even
// s = 1e4 and m = 0.01 are smooth in (u1, phi); what is left are kinks, not jumps: at
// the horizon (cos θv takes the integrand to 0 continuously) and in the min() of
// Cook-Torrance's G. At grazing incidence G's kinks and the horizon lie in a strip of
// width ~cos θi, which the rule resolves only once n ≳ 1/cos θi: there it converges
// slowly, from an error of ~1e-3.
Estimate quadrature(const Case& c, size_t side) {
    const auto start = std::chrono::steady_clock::now();
    double sum = 0.0;
    for (const cg::grader::AlbedoNode& node : cg::grader::albedoQuadrature(c.shape, c.l, side)) {
        sum += node.weight * integrand(c, node.v) / node.v.z;  // the weight holds cos θv / p already
    }
    return {sum, NAN, cg::bench::secondsSince(start)};
}

struct Reference {
    double value = 0.0;
    double fine = 0.0;    // the rule with the reference's point count
    double change = 0.0;  // |fine − the rule with a quarter of the points|: the reference's error, bounded
};

// Once per case, on all cores (the module's BRDFs are pure functions).
std::vector<Reference> references(const std::vector<Case>& cases, size_t n) {
    std::vector<Reference> out(cases.size());
    std::atomic<size_t> next{0};
    auto work = [&] {
        for (size_t i = next++; i < cases.size(); i = next++) {
            Reference& r = out[i];
            r.fine = quadrature(cases[i], n).value;
            r.change = std::fabs(r.fine - quadrature(cases[i], n / 2).value);
            r.value = cases[i].exact ? 1.0 : r.fine;
        }
    };
    std::vector<std::thread> threads;
    for (unsigned t = 1; t < std::max(1u, std::thread::hardware_concurrency()); ++t) threads.emplace_back(work);
    work();
    for (std::thread& t : threads) t.join();
    return out;
}

struct Estimator {
    const char* name;
    std::vector<Share> mixture;  // empty: the quadrature
};

std::string sci(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1e", x);
    return text;
}

std::string caseName(const Case& c) {
    char text[96];
    std::snprintf(text, sizeof text, "%s %s, θi = %g°", c.model, c.setting, c.incidence);
    return text;
}

// What the conclusion asks of one estimate: |error| below the bound and, for Monte Carlo,
// four standard errors below it too (the bound it can vouch for by itself, without a
// reference; the grader's energy test allows 4 standard errors).
double certified(const Estimate& e, double reference) {
    const double error = std::fabs(e.value - reference);
    return std::isnan(e.standardError) ? error : std::max(error, 4.0 * e.standardError);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Error against run time of estimators of the directional albedo."};
    bool quick = false;
    std::string impl;
    app.add_flag("--quick", quick, "N up to 4096, a coarser reference, 8 runs of stratified MIS: a smoke test");
    app.add_option("--impl", impl, "course module to measure (default: solution, or submission without one)");
    CLI11_PARSE(app, argc, argv);

    std::string moduleName;
    cg::CourseModule module = cg::bench::loadModuleOrExit("bench-albedo", impl, moduleName);
    const auto startAll = std::chrono::steady_clock::now();
    const std::vector<Case> cases = makeCases(module.api());

    std::vector<size_t> counts;  // 2^8 to 2^18 (quick: 2^12), by 4x
    for (size_t n = 256; n <= (quick ? 4096u : 262144u); n *= 4) counts.push_back(n);
    const size_t referenceSide = quick ? 512 : 2048;
    const int repetitions = quick ? 8 : 100;

    const std::vector<Estimator> estimators = {
        {"uniform", {{Technique::Uniform, 1.0}}},
        {"cosine", {{Technique::Cosine, 1.0}}},
        {"lobe", {{Technique::Lobe, 1.0}}},
        {"MIS", {{Technique::Cosine, kMisCosineShare}, {Technique::Lobe, 1.0 - kMisCosineShare}}},
        {"quadrature", {}},
    };
    const size_t mis = 3;  // estimators[mis] is stratified MIS

    std::printf("# Directional albedo: error against run time\n\n");
    std::printf("module: %s\n\n", moduleName.c_str());
    std::printf(
        "rho(θi) = ∫ f(l, v) cos θv dω_v with ks = 1, kd = 0 (Cook-Torrance: eta = 1e-3, k = 0, so F = 1); the BRDF "
        "in float through the module, the sums in double. Estimators, N samples or points each:\n\n"
        "- uniform: uniform on the hemisphere, p = 1/(2π)\n"
        "- cosine: cosine-weighted (Malley), p = cos θv / π\n"
        "- lobe: importance sampling of the model's lobe alone (cos^s about R(L) for Phong, cos^s θh and Beckmann "
        "D cos θh for the half vector)\n"
        "- MIS: 25%% cosine and 75%% lobe samples, each weighted by the mixture density (balance heuristic), "
        "standard error from the two strata\n"
        "- quadrature: deterministic, the grader's rule (albedoQuadrature, grader/src/probes/albedo.h); Gauss-Legendre in "
        "u1 × trapezoid rule in φ (√N × √N points) on the lobe sampler's unit square (u1 → polar angle about R(L) "
        "for Phong, of the half vector about N otherwise), weight f cos θv / p. The warp flattens the lobe; the "
        "horizon and G leave kinks, not jumps.\n\n");

    const std::vector<Reference> refs = references(cases, referenceSide);

    // --- the ladder of sample counts ------------------------------------------------
    // estimates[e][k][i]: estimator e, sample count counts[k], case i.
    std::vector<std::vector<std::vector<Estimate>>> estimates(
        estimators.size(), std::vector<std::vector<Estimate>>(counts.size(), std::vector<Estimate>(cases.size())));
    uint64_t seed = 1;
    for (size_t k = 0; k < counts.size(); ++k) {
        const size_t side = static_cast<size_t>(std::lround(std::sqrt(static_cast<double>(counts[k]))));
        for (size_t e = 0; e < estimators.size(); ++e) {
            for (size_t i = 0; i < cases.size(); ++i) {
                Rng rng(seed++);
                estimates[e][k][i] = estimators[e].mixture.empty()
                                         ? quadrature(cases[i], side)
                                         : monteCarlo(cases[i], estimators[e].mixture, counts[k], rng);
            }
        }
    }

    // --- references ---------------------------------------------------------------
    std::printf("## References\n\n");
    std::printf(
        "Exactly 1 where the normalization makes it so; elsewhere the quadrature with %zu × %zu points. The change "
        "from %zu × %zu points is a rough size of its error, not a bound; the last column checks it independently "
        "against the MIS estimate with %zu samples, in its standard errors. Where the reference is exact, the "
        "quadrature column shows what the float BRDF integrates to: their difference is a floor under every "
        "estimator's error there.\n\n",
        referenceSide, referenceSide, referenceSide / 2, referenceSide / 2, counts.back());
    std::printf("| model | setting | θi | reference | from | quadrature %zu² | change from %zu² | (MIS − reference) / SE |\n",
                referenceSide, referenceSide / 2);
    std::printf("|---|---|---:|---:|---|---:|---:|---:|\n");
    for (size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        const Estimate& check = estimates[mis].back()[i];
        std::printf("| %s | %s | %g° | %.7f | %s | %.7f | %s | %+.1f |\n", c.model, c.setting, c.incidence,
                    refs[i].value, c.exact ? "exact" : "quadrature", refs[i].fine, sci(refs[i].change).c_str(),
                    (check.value - refs[i].value) / check.standardError);
    }

    std::printf(
        "\n## |error| (standard error)\n\nA cell in bold meets the bound: |error| < %g and, for Monte Carlo, 4 "
        "standard errors < %g. A sampler that never hits the lobe reads 0 with standard error 0: bold there says "
        "only that the albedo itself is below %g.\n",
        kBound, kBound, kBound);
    const char* model = "";
    for (size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        if (std::string(model) != c.model) {
            model = c.model;
            std::printf("\n### %s\n\n| setting | θi | N |", model);
            for (const Estimator& e : estimators) std::printf(" %s |", e.name);
            std::printf("\n|---|---:|---:|");
            for (size_t e = 0; e < estimators.size(); ++e) std::printf("---:|");
            std::printf("\n");
        }
        for (size_t k = 0; k < counts.size(); ++k) {
            std::printf("| %s | %g° | %zu |", c.setting, c.incidence, counts[k]);
            for (size_t e = 0; e < estimators.size(); ++e) {
                const Estimate& x = estimates[e][k][i];
                std::string cell = sci(std::fabs(x.value - refs[i].value));
                if (!std::isnan(x.standardError)) cell += " (" + sci(x.standardError) + ")";
                if (certified(x, refs[i].value) < kBound) cell = "**" + cell + "**";
                std::printf(" %s |", cell.c_str());
            }
            std::printf("\n");
        }
    }

    std::printf(
        "\n## Time per estimate\n\nMicroseconds, the median over the %zu cases (one core; the quadrature's time "
        "includes making its nodes).\n\n| N |",
        cases.size());
    for (const Estimator& e : estimators) std::printf(" %s |", e.name);
    std::printf("\n|---:|");
    for (size_t e = 0; e < estimators.size(); ++e) std::printf("---:|");
    std::printf("\n");
    // The median: another process taking the core for a moment moves it less than the mean.
    auto medianSeconds = [&](size_t e, size_t k) {
        std::vector<double> seconds;
        for (const Estimate& x : estimates[e][k]) seconds.push_back(x.seconds);
        std::nth_element(seconds.begin(), seconds.begin() + static_cast<long>(seconds.size() / 2), seconds.end());
        return seconds[seconds.size() / 2];
    };
    for (size_t k = 0; k < counts.size(); ++k) {
        std::printf("| %zu |", counts[k]);
        for (size_t e = 0; e < estimators.size(); ++e) std::printf(" %.1f |", 1e6 * medianSeconds(e, k));
        std::printf("\n");
    }

    // --- which estimator reaches the bound everywhere -----------------------------------
    std::printf(
        "\n## The bound %g at every lobe and angle\n\n| estimator | smallest N | time per estimate (µs) | worst case at "
        "N = %zu | its max(|error|, 4 SE) |\n|---|---:|---:|---|---:|\n",
        kBound, counts.back());
    int cheapest = -1;
    size_t cheapestCount = 0;
    double cheapestSeconds = INFINITY;
    for (size_t e = 0; e < estimators.size(); ++e) {
        int smallest = -1;
        for (size_t k = 0; k < counts.size() && smallest < 0; ++k) {
            bool all = true;
            for (size_t i = 0; i < cases.size(); ++i) all = all && certified(estimates[e][k][i], refs[i].value) < kBound;
            if (all) smallest = static_cast<int>(k);
        }
        size_t worst = 0;
        for (size_t i = 0; i < cases.size(); ++i) {
            if (certified(estimates[e].back()[i], refs[i].value) > certified(estimates[e].back()[worst], refs[worst].value))
                worst = i;
        }
        const double worstValue = certified(estimates[e].back()[worst], refs[worst].value);
        if (smallest < 0) {
            std::printf("| %s | none up to %zu | | %s | %s |\n", estimators[e].name, counts.back(),
                        caseName(cases[worst]).c_str(), sci(worstValue).c_str());
            continue;
        }
        const double seconds = medianSeconds(e, static_cast<size_t>(smallest));
        std::printf("| %s | %zu | %.1f | %s | %s |\n", estimators[e].name, counts[static_cast<size_t>(smallest)],
                    1e6 * seconds, caseName(cases[worst]).c_str(), sci(worstValue).c_str());
        if (seconds < cheapestSeconds) {
            cheapest = static_cast<int>(e);
            cheapestCount = counts[static_cast<size_t>(smallest)];
            cheapestSeconds = seconds;
        }
    }
    if (cheapest < 0) {
        std::printf("\nNo estimator reaches %g at every lobe and angle with up to %zu samples.\n", kBound,
                    counts.back());
    } else {
        std::printf("\nCheapest to reach %g at every lobe and angle: %s with N = %zu (%.1f µs per estimate).\n", kBound,
                    estimators[static_cast<size_t>(cheapest)].name, cheapestCount, 1e6 * cheapestSeconds);
    }

    // --- the grader's estimator ----------------------------------------------------------
    std::printf(
        "\n## The grader's estimator: the product rule with %zu × %zu points\n\nDeterministic; its error estimate "
        "is the change from the rule with %zu × %zu points, and the grader's energy test allows that plus 2e-3.\n\n"
        "| model | setting | θi | estimate | |error| | error estimate | estimate covers the error |\n"
        "|---|---|---:|---:|---:|---:|---|\n",
        kGraderSide, kGraderSide, kGraderSide / 2, kGraderSide / 2);
    size_t within = 0, covered = 0;
    double graderWorst = 0.0;
    size_t graderWorstCase = 0;
    double graderSeconds = 0.0;
    for (size_t i = 0; i < cases.size(); ++i) {
        const Estimate fine = quadrature(cases[i], kGraderSide), coarse = quadrature(cases[i], kGraderSide / 2);
        graderSeconds += fine.seconds + coarse.seconds;
        const double error = std::fabs(fine.value - refs[i].value), estimate = std::fabs(fine.value - coarse.value);
        within += error < kBound;
        covered += error <= estimate + 2e-3;
        if (error > graderWorst) {
            graderWorst = error;
            graderWorstCase = i;
        }
        std::printf("| %s | %s | %g° | %.5f | %s | %s | %s |\n", cases[i].model, cases[i].setting, cases[i].incidence,
                    fine.value, (error < kBound ? "**" + sci(error) + "**" : sci(error)).c_str(), sci(estimate).c_str(),
                    error <= estimate + 2e-3 ? "yes" : "NO");
    }
    std::printf(
        "\nThe grader's rule is within %g of the reference at %zu of %zu cases (worst: %s at %s), and its error "
        "estimate plus 2e-3 covers the true error at %zu of %zu; %.1f µs per case for both rules.\n",
        kBound, within, cases.size(), sci(graderWorst).c_str(), caseName(cases[graderWorstCase]).c_str(), covered,
        cases.size(), 1e6 * graderSeconds / static_cast<double>(cases.size()));

    // --- the grader's estimator at its own sample count ---------------------------------
    std::printf(
        "\n## The alternative it replaced: stratified MIS with %zu samples\n\n%d independent runs a case; SE is the "
        "mean of the runs' own standard errors; a test on it would allow 4 SE.\n\n"
        "| model | setting | θi | SE | 4 SE | rms error | max |error| | runs with |error| > %g |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|\n",
        kMisSamples, repetitions, kBound);
    
    size_t certifiedCases = 0, worst = 0, worstError = 0;
    std::vector<double> meanSe(cases.size()), rms(cases.size());
    std::vector<int> overBound(cases.size());
    for (size_t i = 0; i < cases.size(); ++i) {
        double se = 0.0, squares = 0.0, maxError = 0.0;
        int over = 0;
        for (int r = 0; r < repetitions; ++r) {
            Rng rng(seed++);
            const Estimate x = monteCarlo(cases[i], estimators[mis].mixture, kMisSamples, rng);
            const double error = std::fabs(x.value - refs[i].value);
            se += x.standardError / repetitions;
            squares += error * error / repetitions;
            maxError = std::max(maxError, error);
            over += error > kBound;
        }
        meanSe[i] = se;
        overBound[i] = over;
        rms[i] = std::sqrt(squares);
        if (4.0 * se < kBound) ++certifiedCases;
        if (se > meanSe[worst]) worst = i;
        if (rms[i] > rms[worstError]) worstError = i;
        const std::string fourSe = 4.0 * se < kBound ? "**" + sci(4.0 * se) + "**" : sci(4.0 * se);
        std::printf("| %s | %s | %g° | %s | %s | %s | %s | %d of %d |\n", cases[i].model, cases[i].setting,
                    cases[i].incidence, sci(se).c_str(), fourSe.c_str(), sci(rms[i]).c_str(), sci(maxError).c_str(),
                    over, repetitions);
    }
    const double worst4Se = 4.0 * meanSe[worst];
    std::printf("\nStratified MIS keeps 4 SE below %g at %zu of %zu cases. ", kBound, certifiedCases,
                cases.size());
    if (certifiedCases < cases.size()) {
        std::printf(
            "It is weakest at %s: 4 SE = %.3f, %.1f× the bound, and %d of %d runs miss by more than %g. There a lobe "
            "of albedo 1 + 2 SE = %.3f would pass an energy test 98%% of the time (1 + 4 SE: half the time); "
            "certifying %g there would take about %.0f samples (N grows with (4 SE / %g)²). ",
            caseName(cases[worst]).c_str(), worst4Se, worst4Se / kBound, overBound[worst], repetitions, kBound,
            1.0 + worst4Se / 2.0, kBound,
            static_cast<double>(kMisSamples) * (worst4Se / kBound) * (worst4Se / kBound), kBound);
    }
    std::printf("Its largest rms error is %.4f, at %s.\n", rms[worstError], caseName(cases[worstError]).c_str());

    for (const cg::TodoHit& todo : module.todos()) {
        std::printf("\nnote: %s:%d: CG_TODO(%s) was reached: %s is not implemented, its numbers mean nothing\n",
                    todo.file.c_str(), todo.line, todo.tag.c_str(), todo.function.c_str());
    }
    std::printf("\n(%.1f s in all)\n", cg::bench::secondsSince(startAll));
    return 0;
}
