// bench-microfacet-vs-measured: what measurement says about the lecture's microfacet
// model (slide 44: "convincing results, good match to measured data", checked). The
// measured table of a Beckmann surface (cg-measure: mirror facets on a random height
// field with RMS slope m, every bounce counted) against the contract's Cook-Torrance at
// the same m (the course module's cookTorrance: Beckmann D, the V-cavity G, exact
// Fresnel) and against Cook-Torrance with Smith's masking-shadowing for Beckmann
// (height-correlated, G = 1 / (1 + Λ(θi) + Λ(θo)), written here). Both models are
// averaged over each node's cell the way the measurement averages (cos θi cos θo
// weighted), so what differs is the model, not the filter. It prints Markdown tables;
// it checks nothing.
//
//   bench-microfacet-vs-measured                          the bundled data/beckmann_m05 and data/rough_gold
//   bench-microfacet-vs-measured --table other.cgbrdf     any table cg-measure made (without a substrate)
//   bench-microfacet-vs-measured --quick                  a small table measured here (CI's smoke test)
#include "bench_module.h"

#include "cg/brdf_table.h"
#include "cg/error.h"
#include "cg/measure.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = kPi / 2.0;

struct SampleInfo {
    std::string name;
    double m = 0.5;
    glm::dvec3 eta{1.5}, k{0.0};
    bool mirror = false;
};

using Model = std::function<double(int channel, double thetaI, double thetaO, double deltaPhi)>;

// Beckmann's Λ for the masking of a direction at polar angle theta: with a = 1/(m tan θ),
// Λ = (erf(a) − 1)/2 + exp(−a²)/(2a√π) (Walter et al. 2007, eq. 27, exact form).
double beckmannLambda(double theta, double m) {
    const double t = std::tan(theta);
    if (t <= 0.0) return 0.0;
    const double a = 1.0 / (m * t);
    return 0.5 * (std::erf(a) - 1.0) + std::exp(-a * a) / (2.0 * a * std::sqrt(kPi));
}

glm::dvec3 direction(double theta, double phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// Cook-Torrance with Smith's height-correlated masking-shadowing, white ks = 1.
double smithModel(const SampleInfo& s, int c, double thetaI, double thetaO, double deltaPhi) {
    const glm::dvec3 l = direction(thetaI, 0.0), v = direction(thetaO, deltaPhi);
    glm::dvec3 h = l + v;
    const double len = std::sqrt(h.x * h.x + h.y * h.y + h.z * h.z);
    if (len < 1e-12 || l.z <= 0.0 || v.z <= 0.0) return 0.0;
    h /= len;
    const double cosH = h.z, tan2 = (1.0 - cosH * cosH) / (cosH * cosH);
    const double d = std::exp(-tan2 / (s.m * s.m)) / (kPi * s.m * s.m * cosH * cosH * cosH * cosH);
    const double g = 1.0 / (1.0 + beckmannLambda(thetaI, s.m) + beckmannLambda(thetaO, s.m));
    const double vh = v.x * h.x + v.y * h.y + v.z * h.z;
    const double f = s.mirror ? 1.0 : cg::measure::fresnel(vh, s.eta[c], s.k[c]);
    return f * d * g / (4.0 * l.z * v.z);
}

// The model's average over node (i, j, k)'s cell, weighted by cos θi cos θo: Gauss–
// Legendre in sin²θi, sin²θo (uniform in projected solid angle) and in Δφ.
double cellAverage(const Model& f, int c, int i, int j, int k, int thetaCount, int phiCount) {
    static const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
    static const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
    const cg::measure::CellRange in = cg::measure::nodeCell(i, thetaCount, kHalfPi);
    const cg::measure::CellRange out = cg::measure::nodeCell(j, thetaCount, kHalfPi);
    const cg::measure::CellRange dphi = cg::measure::nodeCell(k, phiCount, kPi);
    auto node = [](double lo, double hi, double t) {  // the angle at Gauss point t of the sin² range
        const double a = std::sin(lo) * std::sin(lo), b = std::sin(hi) * std::sin(hi);
        return std::asin(std::sqrt(0.5 * (a + b) + 0.5 * (b - a) * t));
    };
    double sum = 0.0;
    for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
            for (int p = 0; p < 4; ++p) {
                const double phi = 0.5 * (dphi.lo + dphi.hi) + 0.5 * (dphi.hi - dphi.lo) * x[p];
                sum += w[a] * w[b] * w[p] / 8.0 * f(c, node(in.lo, in.hi, x[a]), node(out.lo, out.hi, x[b]), phi);
            }
        }
    }
    return sum;
}

double relative(double model, double measured) { return (model - measured) / measured; }

// "+12% **": the relative error, marked where it exceeds 10%.
std::string percent(double rel) {
    char text[32];
    std::snprintf(text, sizeof text, "%+.0f%%%s", 100.0 * rel, std::fabs(rel) > 0.10 ? " **" : "");
    return text;
}

SampleInfo sampleOf(const cg::MeasuredBrdf& t, const std::string& name) {
    SampleInfo s;
    s.name = name;
    const nlohmann::json& sample = t.header.at("sample");
    s.m = sample.at("roughness_m").get<double>();
    for (int c = 0; c < 3; ++c) {
        s.eta[c] = sample.at("eta").at(c).get<double>();
        s.k[c] = sample.at("k").at(c).get<double>();
        if (sample.at("substrate_kd").at(c).get<double>() != 0.0) {
            throw cg::Error(name + ": has a Lambertian substrate, which neither microfacet model has (pick a "
                                   "table without --substrate)");
        }
    }
    s.mirror = sample.at("fresnel").get<std::string>().rfind("1 ", 0) == 0;
    return s;
}

void compare(const cg::MeasuredBrdf& t, const SampleInfo& s, const cg::CourseApi& api) {
    const int N = t.thetaCount(), P = t.phiCount();
    const int c = 1;  // the green channel: the tables' middle wavelength
    cg::Material mat;
    mat.kd = glm::vec3(0.0f);
    mat.ks = glm::vec3(1.0f);
    mat.roughness = static_cast<float>(s.m);
    // A perfect mirror in the contract's Fresnel: k = 1000 reflects 1 − 4e−6.
    mat.eta = s.mirror ? glm::vec3(1.0f) : glm::vec3(s.eta);
    mat.k = s.mirror ? glm::vec3(1000.0f) : glm::vec3(s.k);
    const Model vCavity = [&](int ch, double ti, double to, double dphi) {
        const glm::vec3 n(0.0f, 0.0f, 1.0f);
        const glm::vec3 l(direction(ti, 0.0)), v(direction(to, dphi));
        return static_cast<double>(api.cookTorrance(mat, n, l, v)[ch]);
    };
    const Model smith = [&](int ch, double ti, double to, double dphi) { return smithModel(s, ch, ti, to, dphi); };

    std::printf("\n## %s: m = %g, %s (green channel, eta %.4g k %.4g)\n\n", s.name.c_str(), s.m,
                s.mirror ? "F = 1" : "exact Fresnel", s.eta[c], s.k[c]);
    std::printf("In the plane of incidence (1/sr); ** marks a model more than 10%% off the measurement, — a "
                "measurement within 3 standard errors of 0.\n\n");
    std::printf("| θi | θo | Δφ | measured ± SE | CT V-cavity | rel. | CT Smith | rel. |\n|---|---|---|---|---|---|---|---|\n");
    const double step = 90.0 / (N - 1);
    for (double thetaIDeg : {0.0, 30.0, 60.0, 80.0}) {
        const int i = static_cast<int>(std::lround(thetaIDeg / step));
        for (int side = 0; side < 2; ++side) {
            const int k = side == 0 ? P - 1 : 0;
            if (i == 0 && side == 1) continue;  // at normal incidence both sides are the same
            for (double thetaODeg = 0.0; thetaODeg <= 90.0; thetaODeg += 10.0) {
                const int j = static_cast<int>(std::lround(thetaODeg / step));
                const glm::vec3 value = t.symmetric(i, j, k), se = i <= j ? t.standardError(i, j, k) : t.standardError(j, i, k);
                const double measured = value[c];
                const double a = cellAverage(vCavity, c, i, j, k, N, P), b = cellAverage(smith, c, i, j, k, N, P);
                // Where the measurement is within 3 standard errors of 0 it says nothing about
                // a relative error.
                const bool resolved = measured > 3.0 * se[c];
                std::printf("| %.0f° | %.0f° | %s | %.4g ± %.2g | %.4g | %s | %.4g | %s |\n", i * step, j * step,
                            side == 0 ? "π" : "0", measured, se[c], a, resolved ? percent(relative(a, measured)).c_str() : "—",
                            b, resolved ? percent(relative(b, measured)).c_str() : "—");
            }
        }
    }

    // Where each departs: over every stored node whose measurement is well above its noise.
    std::printf("\nNodes more than 10%% off, by the larger of θi, θo (over all Δφ; nodes with a value "
                "above 5 standard errors and 1%% of the table's peak):\n\n");
    std::printf("| max(θi, θo) | nodes | CT V-cavity off | CT Smith off | CT V-cavity mean rel. | CT Smith mean rel. |\n"
                "|---|---|---|---|---|---|\n");
    double peak = 0.0;
    for (int i = 0; i < N; ++i) {
        for (int j = i; j < N; ++j) {
            for (int k = 0; k < P; ++k) peak = std::max(peak, static_cast<double>(t.value(i, j, k)[c]));
        }
    }
    const double bands[4] = {0.0, 60.0, 80.0, 90.1};
    for (int band = 0; band < 3; ++band) {
        int nodes = 0, offA = 0, offB = 0;
        double sumA = 0.0, sumB = 0.0;
        for (int i = 0; i < N; ++i) {
            for (int j = i; j < N; ++j) {
                const double top = j * step;
                if (top < bands[band] || top >= bands[band + 1]) continue;
                for (int k = 0; k < P; ++k) {
                    const double measured = t.value(i, j, k)[c], se = t.standardError(i, j, k)[c];
                    if (!(measured > 5.0 * se) || measured < 0.01 * peak) continue;
                    const double ra = relative(cellAverage(vCavity, c, i, j, k, N, P), measured);
                    const double rb = relative(cellAverage(smith, c, i, j, k, N, P), measured);
                    ++nodes;
                    offA += std::fabs(ra) > 0.1;
                    offB += std::fabs(rb) > 0.1;
                    sumA += ra;
                    sumB += rb;
                }
            }
        }
        if (nodes == 0) continue;
        std::printf("| %.0f°–%.0f° | %d | %d (%.0f%%) | %d (%.0f%%) | %+.1f%% | %+.1f%% |\n", bands[band],
                    std::min(90.0, bands[band + 1]), nodes, offA, 100.0 * offA / nodes, offB, 100.0 * offB / nodes,
                    100.0 * sumA / nodes, 100.0 * sumB / nodes);
    }

    // The albedo: what the measurement counts (every bounce, and the single bounces alone)
    // against what the single-scattering models keep.
    std::printf("\nDirectional albedo (green), per incident cell: the measurement's total and its single "
                "reflections; the models' (∫ f cos θo dω over the table's cells).\n\n");
    std::printf("| θi | measured | single reflection | lost by single scattering | CT V-cavity | CT Smith |\n"
                "|---|---|---|---|---|---|\n");
    const nlohmann::json& measurement = t.header.at("measurement");
    for (int i = 0; i < N; i += std::max(1, (N - 1) / 9)) {
        double a = 0.0, b = 0.0;
        for (int j = 0; j < N; ++j) {
            for (int k = 0; k < P; ++k) {
                const double omega = cg::measure::cellProjectedSolidAngle(j, k, N, P);
                a += cellAverage(vCavity, c, i, j, k, N, P) * omega;
                b += cellAverage(smith, c, i, j, k, N, P) * omega;
            }
        }
        const double total = measurement.at("albedo").at(i).at(c).get<double>();
        const double single = measurement.at("single_scattering_albedo").at(i).at(c).get<double>();
        std::printf("| %.0f° | %.4f | %.4f | %.4f (%.1f%%) | %.4f | %.4f |\n", i * step, total, single, total - single,
                    100.0 * (total - single) / total, a, b);
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"The measured table of a Beckmann surface against Cook-Torrance with the V-cavity G and with Smith's G."};
    std::vector<std::string> tables;
    std::string impl;
    bool quick = false;
    app.add_option("--table", tables, "measured tables (.cgbrdf, from cg-measure without --substrate)");
    app.add_option("--impl", impl, "the course module whose cookTorrance is compared (default: solution)");
    app.add_flag("--quick", quick, "measure a small silver m = 0.5 table here instead (seconds)");
    CLI11_PARSE(app, argc, argv);

    std::string shown;
    const cg::CourseModule module = cg::bench::loadModuleOrExit("bench-microfacet-vs-measured", impl, shown);
    std::printf("# Microfacet models against the virtual gonioreflectometer (%s)\n", shown.c_str());
    try {
        if (quick) {
            cg::measure::Sample sample;
            sample.roughness = 0.5;
            sample.eta = {0.140, 0.1244, 0.1511};
            sample.k = {4.150, 3.3481, 2.4788};
            sample.material = "silver";
            cg::measure::Settings settings;
            settings.thetaCount = 10;
            settings.phiCount = 10;
            settings.raysPerTheta = 20000;
            settings.fieldSize = 128;
            const cg::measure::MeasureResult r = cg::measure::measureTable(sample, settings);
            compare(r.table, sampleOf(r.table, "silver m = 0.5 (quick, measured here)"), module.api());
            return 0;
        }
        if (tables.empty()) tables = {CG_BENCH_DATA_DIR "/beckmann_m05.cgbrdf", CG_BENCH_DATA_DIR "/rough_gold.cgbrdf"};
        for (const std::string& path : tables) {
            const cg::MeasuredBrdf t = cg::MeasuredBrdf::load(path);
            compare(t, sampleOf(t, cg::displayPath(path)), module.api());
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench-microfacet-vs-measured: %s\n", e.what());
        return 1;
    }
    return 0;
}
