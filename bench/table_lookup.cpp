// bench-table-lookup: a tabulated BRDF against the analytic BRDF it was sampled from, by
// table resolution and look-up filter: nearest node (written here) and trilinear (the
// module's tableLookup, A4T1). For each, the RMS and the largest error over random
// directions, the nanoseconds per look-up and the table's memory. It prints Markdown
// tables; it checks nothing.
//
//   bench-table-lookup            a few seconds
//   bench-table-lookup --quick    two resolutions, fewer directions (CI's smoke test)
//   bench-table-lookup --impl submission
#include "bench_module.h"

#include "cg/brdf_table.h"
#include "cg/material_presets.h"
#include "cg/math.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {

// Where a look-up happens: the angles of a pair of directions, and the analytic value there.
struct Query {
    float thetaI, thetaO, deltaPhi;
    glm::vec3 exact;
};

// The nearest node, folded as the contract folds (θ clamped, Δφ into [0, π], i > j read
// through reciprocity): the filter a table without interpolation has.
glm::vec3 nearest(const cg::BrdfTable& t, float thetaI, float thetaO, float deltaPhi) {
    const float thetaScale = static_cast<float>(t.thetaCount - 1) / (0.5f * cg::kPiF);
    const float phiScale = static_cast<float>(t.phiCount - 1) / cg::kPiF;
    float phi = std::fmod(std::fabs(deltaPhi), 2.0f * cg::kPiF);
    if (phi > cg::kPiF) phi = 2.0f * cg::kPiF - phi;
    auto node = [](float x, int count) { return std::clamp(static_cast<int>(std::lround(x)), 0, count - 1); };
    const int i = node(thetaI * thetaScale, t.thetaCount), j = node(thetaO * thetaScale, t.thetaCount);
    const int k = node(phi * phiScale, t.phiCount);
    return i <= j ? t.node(i, j, k) : t.node(j, i, k);
}

struct Errors {
    double rms = 0.0;   // RMS of |f_table − f| (RGB norm), over the RMS of |f|
    double max = 0.0;   // the largest |f_table − f|, over the largest |f|
};

template <typename Lookup>
Errors errorsOf(const std::vector<Query>& queries, Lookup lookup) {
    double squares = 0.0, exactSquares = 0.0, largest = 0.0, largestExact = 0.0;
    for (const Query& q : queries) {
        const double e = glm::length(lookup(q) - q.exact), f = glm::length(q.exact);
        squares += e * e;
        exactSquares += f * f;
        largest = std::max(largest, e);
        largestExact = std::max(largestExact, f);
    }
    return {std::sqrt(squares / exactSquares), largest / largestExact};
}

// Nanoseconds per look-up, the best of three passes; the sum is kept so no call is skipped.
template <typename Lookup>
double nanosecondsPer(const std::vector<Query>& queries, int passes, Lookup lookup) {
    double best = INFINITY;
    for (int run = 0; run < 3; ++run) {
        glm::vec3 sum(0.0f);
        const auto start = std::chrono::steady_clock::now();
        for (int p = 0; p < passes; ++p) {
            for (const Query& q : queries) sum += lookup(q);
        }
        best = std::min(best, cg::bench::secondsSince(start));
        volatile float sink = sum.x + sum.y + sum.z;
        (void)sink;
    }
    return 1e9 * best / (static_cast<double>(passes) * queries.size());
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"A tabulated BRDF's error and look-up time by table resolution and filter."};
    bool quick = false;
    std::string impl;
    app.add_flag("--quick", quick, "two resolutions, fewer directions: a smoke test");
    app.add_option("--impl", impl, "course module to measure (default: solution, or submission without one)");
    CLI11_PARSE(app, argc, argv);

    std::string moduleName;
    const cg::CourseModule module = cg::bench::loadModuleOrExit("bench-table-lookup", impl, moduleName);
    const cg::CourseApi& api = module.api();
    module.resetTodos();

    const std::vector<int> resolutions = quick ? std::vector<int>{7, 19} : std::vector<int>{7, 13, 19, 37, 91};
    const int queryCount = quick ? 2000 : 100000;
    const int passes = quick ? 1 : 5;

    std::printf("# Table resolution × look-up filter\n\n");
    std::printf("Module: %s. The table samples the module's cookTorrance (gold's eta and k, kd = 0.05, ks = 1) at "
                "its nodes: N θ nodes (θi and θo), P = 2N − 1 Δφ nodes, so both steps are 90°/(N − 1). %d random "
                "pairs of directions, uniform over the hemisphere, θ below 85° (fixed seed). Error: the RMS of "
                "|f_table − f| over the RMS of |f| (RGB norms), and the largest |f_table − f| over the largest "
                "|f|. Memory: the N² P nodes the contract's layout holds (RGB float32; the i > j half is NaN).\n\n",
                moduleName.c_str(), queryCount);

    for (float roughness : {0.3f, 0.1f}) {
        cg::Material m;
        m.kd = glm::vec3(0.05f);
        m.ks = glm::vec3(1.0f);
        m.roughness = roughness;
        if (const cg::MaterialPreset* gold = cg::findMaterialPreset("gold")) m.eta = gold->eta, m.k = gold->k;
        const glm::vec3 n(0.0f, 0.0f, 1.0f);
        auto analytic = [&](float ti, float to, float dp) {
            const glm::vec3 l(std::sin(ti), 0.0f, std::cos(ti));
            const glm::vec3 v(std::sin(to) * std::cos(dp), std::sin(to) * std::sin(dp), std::cos(to));
            return api.cookTorrance(m, n, l, v);
        };
        std::mt19937 rng(1234u);
        auto uniform = [&]() { return (static_cast<double>(rng()) + 0.5) / 4294967296.0; };
        std::vector<Query> queries;
        const double cosMax = std::cos(85.0 * cg::kPi / 180.0);
        while (static_cast<int>(queries.size()) < queryCount) {
            // Uniform on the hemisphere: cos θ uniform in [0, 1]; φ uniform; kept below 85°.
            const double ci = uniform(), co = uniform();
            if (ci < cosMax || co < cosMax) continue;
            const float ti = static_cast<float>(std::acos(ci)), to = static_cast<float>(std::acos(co));
            const float dp = static_cast<float>(2.0 * cg::kPi * uniform() - cg::kPi);
            queries.push_back({ti, to, dp, analytic(ti, to, dp)});
        }

        std::printf("## Cook-Torrance, m = %.1f\n\n", static_cast<double>(roughness));
        std::printf("| N × N × P | step | memory | nearest RMS | nearest max | nearest ns | trilinear RMS | "
                    "trilinear max | trilinear ns |\n");
        std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
        for (int thetaCount : resolutions) {
            const int phiCount = 2 * thetaCount - 1;
            const cg::MeasuredBrdf table = cg::MeasuredBrdf::fromFunction(thetaCount, phiCount, analytic);
            const cg::BrdfTable view = table.view();
            auto byNearest = [&](const Query& q) { return nearest(view, q.thetaI, q.thetaO, q.deltaPhi); };
            auto byTrilinear = [&](const Query& q) { return api.tableLookup(view, q.thetaI, q.thetaO, q.deltaPhi); };
            const Errors en = errorsOf(queries, byNearest), et = errorsOf(queries, byTrilinear);
            const double nsNearest = nanosecondsPer(queries, passes, byNearest);
            const double nsTrilinear = nanosecondsPer(queries, passes, byTrilinear);
            const double bytes = static_cast<double>(thetaCount) * thetaCount * phiCount * sizeof(glm::vec3);
            char memory[32];
            if (bytes < 1e6) {
                std::snprintf(memory, sizeof memory, "%.0f KB", bytes / 1e3);
            } else {
                std::snprintf(memory, sizeof memory, "%.1f MB", bytes / 1e6);
            }
            std::printf("| %d × %d × %d | %.2f° | %s | %.4f | %.4f | %.1f | %.4f | %.4f | %.1f |\n", thetaCount,
                        thetaCount, phiCount, 90.0 / (thetaCount - 1), memory, en.rms, en.max, nsNearest, et.rms,
                        et.max, nsTrilinear);
        }
        std::printf("\n");
    }
    for (const cg::TodoHit& todo : module.todos()) {
        std::printf("note: %s: its numbers mean nothing\n", cg::describeTodo(todo).c_str());
    }
    return 0;
}
