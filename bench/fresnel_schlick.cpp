// bench-fresnel: Schlick's approximation against the exact Fresnel reflectance
// (how wrong it is, what it costs): its error over the angle of incidence for dielectrics
// and for the conductor presets, and what each function costs. It prints Markdown tables; it
// checks nothing.
//
//   bench-fresnel            about a second
//   bench-fresnel --quick    a tenth of that (CI's smoke test)
//   bench-fresnel --impl submission
#include "bench_module.h"
#include "probes/rng.h"

#include "cg/error.h"
#include "cg/material_presets.h"
#include "cg/math.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

constexpr int kSteps = 900;  // θ from 0 to 90° in 0.1° steps
const char* const kChannel[] = {"R", "G", "B"};

// One channel: its exact reflectance and Schlick's, both as functions of cos θ.
struct Curve {
    std::string material;
    std::string channel;  // "" for a single index, "R", "G" or "B" for a preset's channel
    float eta, k, f0;
};

struct Errors {
    double largest = 0.0;  // Schlick − exact where |Schlick − exact| is largest
    double angle = 0.0;    // there, in degrees
    double mean = 0.0;     // mean |Schlick − exact| over the angles
};

template <typename Exact, typename Schlick>
Errors compare(Exact exact, Schlick schlick) {
    Errors e;
    for (int step = 0; step <= kSteps; ++step) {
        const double degrees = 90.0 * step / kSteps;
        const float c = static_cast<float>(std::cos(degrees * cg::kPi / 180.0));
        const double error = static_cast<double>(schlick(c)) - exact(c);
        if (std::fabs(error) > std::fabs(e.largest)) {
            e.largest = error;
            e.angle = degrees;
        }
        e.mean += std::fabs(error) / (kSteps + 1);
    }
    return e;
}

void printRow(const Curve& c, const Errors& e, bool conductor) {
    std::printf("| %s | %s | %.4g |", c.material.c_str(), c.channel.empty() ? "" : c.channel.c_str(), c.eta);
    if (conductor) std::printf(" %.4g |", c.k);
    std::printf(" %.4f | %+.4f | %.1f° | %.4f |\n", c.f0, e.largest, e.angle, e.mean);
}

// Seconds for `count` calls of `call(i)`, the best of three runs (the least disturbed by
// whatever else the machine runs). The results are summed and the sum stored, so that no
// call can be left out (they go through the module's function pointers anyway, which
// the compiler cannot see into).
template <typename Call>
double secondsFor(long count, Call call) {
    double best = INFINITY;
    for (int run = 0; run < 3; ++run) {
        float sum = 0.0f;
        const auto start = std::chrono::steady_clock::now();
        for (long i = 0; i < count; ++i) sum += call(static_cast<size_t>(i) & 4095u);
        best = std::min(best, cg::bench::secondsSince(start));
        volatile float sink = sum;
        (void)sink;
    }
    return best;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Schlick's approximation against the exact Fresnel reflectance."};
    bool quick = false;
    std::string impl;
    app.add_flag("--quick", quick, "a tenth of the timed calls: a smoke test");
    app.add_option("--impl", impl, "course module to measure (default: solution, or submission without one)");
    CLI11_PARSE(app, argc, argv);

    std::string moduleName;
    cg::CourseModule module = cg::bench::loadModuleOrExit("bench-fresnel", impl, moduleName);
    const cg::CourseApi& api = module.api();
    const auto startAll = std::chrono::steady_clock::now();

    std::printf("# Schlick's approximation against the exact Fresnel reflectance\n\n");
    std::printf("module: %s\n\n", moduleName.c_str());
    std::printf(
        "Schlick (1994): F ≈ f0 + (1 − f0)(1 − cos θ)^5 (fresnelSchlick) against the mean of the s- and p-polarized "
        "reflectances (fresnelDielectric, fresnelConductor), in float through the module, at θ = 0° to 90° in 0.1° "
        "steps. The largest error is signed, Schlick − exact.\n\n");

    // --- dielectrics ----------------------------------------------------------------
    // f0 = ((eta − 1)/(eta + 1))², the exact reflectance at normal incidence.
    std::vector<Curve> dielectrics;
    auto addDielectric = [&](const std::string& name, const std::string& channel, float eta) {
        const double r = (eta - 1.0) / (eta + 1.0);
        dielectrics.push_back({name, channel, eta, 0.0f, static_cast<float>(r * r)});
    };
    for (float eta : {1.33f, 1.5f, 2.42f}) {
        char name[32];
        std::snprintf(name, sizeof name, "eta %g", eta);
        addDielectric(name, "", eta);
    }
    for (const char* name : {"water", "glass", "diamond"}) {
        const cg::MaterialPreset* p = cg::findMaterialPreset(name);
        for (int ch = 0; ch < 3; ++ch) addDielectric(name, kChannel[ch], p->eta[ch]);
    }
    std::printf("## Dielectrics: fresnelDielectric, f0 = ((eta − 1)/(eta + 1))²\n\n");
    std::printf("| material | channel | eta | f0 | largest error | at θ | mean |error| |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|\n");
    for (const Curve& c : dielectrics) {
        const glm::vec3 f0(c.f0);
        printRow(c,
                 compare([&](float cosine) { return api.fresnelDielectric(cosine, c.eta); },
                         [&](float cosine) { return api.fresnelSchlick(cosine, f0).x; }),
                 false);
    }

    // --- conductors -----------------------------------------------------------------
    // Each channel's own f0, the exact reflectance at normal incidence: Schlick's curve
    // then starts right and only its shape towards grazing incidence is tested.
    std::printf("\n## Conductors: fresnelConductor, f0 = the exact reflectance at normal incidence\n\n");
    std::printf("| material | channel | eta | k | f0 | largest error | at θ | mean |error| |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|\n");
    std::vector<const cg::MaterialPreset*> conductors;
    for (const char* name : {"gold", "silver", "copper", "aluminium"}) conductors.push_back(cg::findMaterialPreset(name));
    for (const cg::MaterialPreset* p : conductors) {
        const glm::vec3 f0 = api.fresnelConductor(1.0f, p->eta, p->k);
        for (int ch = 0; ch < 3; ++ch) {
            printRow({p->name, kChannel[ch], p->eta[ch], p->k[ch], f0[ch]},
                     compare([&](float cosine) { return api.fresnelConductor(cosine, p->eta, p->k)[ch]; },
                             [&](float cosine) { return api.fresnelSchlick(cosine, f0)[ch]; }),
                     true);
        }
    }

    // --- cost -----------------------------------------------------------------------
    // 4096 inputs, cycled: cos θ uniform in [0, 1), the materials above in turn.
    const long calls = quick ? 1000000 : 10000000;
    cg::grader::Rng rng(7);
    std::vector<float> cosines(4096), etas(4096);
    std::vector<glm::vec3> f0s(4096), conductorEta(4096), conductorK(4096);
    for (size_t i = 0; i < cosines.size(); ++i) {
        cosines[i] = rng.uniform();
        const Curve& d = dielectrics[i % dielectrics.size()];
        const cg::MaterialPreset* p = conductors[i % conductors.size()];
        etas[i] = d.eta;
        f0s[i] = glm::vec3(d.f0);
        conductorEta[i] = p->eta;
        conductorK[i] = p->k;
    }
    struct Timed {
        const char* function;
        int channels;
        double seconds;
    };
    const std::vector<Timed> timed = {
        {"fresnelSchlick", 3, secondsFor(calls, [&](size_t i) {
             const glm::vec3 f = api.fresnelSchlick(cosines[i], f0s[i]);
             return f.x + f.y + f.z;
         })},
        {"fresnelDielectric", 1,
         secondsFor(calls, [&](size_t i) { return api.fresnelDielectric(cosines[i], etas[i]); })},
        {"fresnelConductor", 3, secondsFor(calls, [&](size_t i) {
             const glm::vec3 f = api.fresnelConductor(cosines[i], conductorEta[i], conductorK[i]);
             return f.x + f.y + f.z;
         })},
    };
    std::printf(
        "\n## Cost\n\n%ld calls of each through the module's function pointer, inputs varying (cos θ uniform, the "
        "materials above in turn), the best of three runs, one core. Each time includes the indirect call (a few "
        "ns, most of Schlick's).\n\n",
        calls);
    std::printf("| function | channels a call | calls per second | ns a call | ns a channel | time a call / Schlick's |\n");
    std::printf("|---|---:|---:|---:|---:|---:|\n");
    for (const Timed& t : timed) {
        const double ns = 1e9 * t.seconds / static_cast<double>(calls);
        std::printf("| %s | %d | %.3g | %.1f | %.1f | %.2f |\n", t.function, t.channels,
                    static_cast<double>(calls) / t.seconds, ns, ns / t.channels, t.seconds / timed[0].seconds);
    }

    for (const cg::TodoHit& todo : module.todos()) {
        std::printf("\nnote: %s:%d: CG_TODO(%s) was reached: %s is not implemented, its numbers mean nothing\n",
                    todo.file.c_str(), todo.line, todo.tag.c_str(), todo.function.c_str());
    }
    std::printf("\n(%.1f s in all)\n", cg::bench::secondsSince(startAll));
    return 0;
}
