// bench-sh-irradiance: the irradiance of an environment by spherical harmonics (A4T3:
// shProject, then shIrradiance, Ramamoorthi and Hanrahan 2001) against brute-force
// quadrature of the same map over the hemisphere of each normal, by SH order 0 … 8: the
// RMS and largest relative error, the time to project and per evaluation, next to the
// quadrature's own time per normal. Two maps: a smooth sky gradient and the same sky with
// a small bright sun. It prints Markdown tables; it checks nothing.
//
//   bench-sh-irradiance            about half a minute (the quadrature of a 512 × 256 map per normal)
//   bench-sh-irradiance --quick    a small map, few normals (CI's smoke test)
//   bench-sh-irradiance --impl submission
#include "bench_module.h"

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

// A latitude-longitude map as the contract lays it out (cg/measured.h, EnvironmentMap),
// with each texel's centre direction and exact solid angle for the quadrature.
struct Map {
    std::string name;
    int width = 0, height = 0;
    std::vector<glm::vec3> texels, directions;
    std::vector<float> solidAngles;
    cg::EnvironmentMap view() const { return {width, height, texels.data()}; }
};

template <typename Radiance>
Map makeMap(const std::string& name, int width, int height, Radiance radiance) {
    Map map;
    map.name = name;
    map.width = width;
    map.height = height;
    for (int r = 0; r < height; ++r) {
        const double top = r * cg::kPi / height, bottom = (r + 1) * cg::kPi / height, theta = 0.5 * (top + bottom);
        const double solidAngle = (2.0 * cg::kPi / width) * (std::cos(top) - std::cos(bottom));
        for (int c = 0; c < width; ++c) {
            const double phi = (c + 0.5) * 2.0 * cg::kPi / width;
            const glm::vec3 d(static_cast<float>(std::sin(theta) * std::cos(phi)),
                              static_cast<float>(std::sin(theta) * std::sin(phi)), static_cast<float>(std::cos(theta)));
            map.directions.push_back(d);
            map.solidAngles.push_back(static_cast<float>(solidAngle));
            map.texels.push_back(radiance(d));
        }
    }
    return map;
}

// A sky: blue at the zenith, paler at the horizon, a dim brown ground below.
glm::vec3 sky(glm::vec3 d) {
    if (d.z < 0.0f) return glm::vec3(0.20f, 0.15f, 0.10f);
    const float t = std::sqrt(d.z);
    return (1.0f - t) * glm::vec3(0.9f, 0.9f, 1.0f) + t * glm::vec3(0.25f, 0.45f, 1.0f);
}

// The same sky with a sun of 2° radius at 40° elevation, 10,000 times the sky's radiance:
// about 60% of the irradiance of a surface facing it.
glm::vec3 sunAndSky(glm::vec3 d) {
    const glm::vec3 sun = glm::normalize(glm::vec3(0.766f, 0.0f, 0.643f));
    const float cosRadius = std::cos(2.0f * cg::kRadiansPerDegree);
    return sky(d) + (glm::dot(d, sun) > cosRadius ? glm::vec3(10000.0f, 9000.0f, 8000.0f) : glm::vec3(0.0f));
}

// E(n) = Σ_t L_t max(n·ω_t, 0) ΔΩ_t over the map's texels: the same quadrature shProject uses,
// so the difference is the truncation of the SH series alone.
glm::vec3 bruteForce(const Map& map, glm::vec3 n) {
    glm::dvec3 sum(0.0);
    for (size_t t = 0; t < map.texels.size(); ++t) {
        const float c = glm::dot(n, map.directions[t]);
        if (c > 0.0f) sum += glm::dvec3(map.texels[t]) * static_cast<double>(c * map.solidAngles[t]);
    }
    return glm::vec3(sum);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"SH irradiance: error and time by order, against brute-force quadrature."};
    bool quick = false;
    std::string impl;
    app.add_flag("--quick", quick, "a small map and few normals: a smoke test");
    app.add_option("--impl", impl, "course module to measure (default: solution, or submission without one)");
    CLI11_PARSE(app, argc, argv);

    std::string moduleName;
    const cg::CourseModule module = cg::bench::loadModuleOrExit("bench-sh-irradiance", impl, moduleName);
    const cg::CourseApi& api = module.api();
    module.resetTodos();

    const int width = quick ? 64 : 512, height = width / 2;
    const int normalCount = quick ? 64 : 2000;
    std::mt19937 rng(99u);
    auto uniform = [&]() { return (static_cast<double>(rng()) + 0.5) / 4294967296.0; };
    std::vector<glm::vec3> normals;
    for (int i = 0; i < normalCount; ++i) {
        // Uniform on the sphere.
        const double z = 2.0 * uniform() - 1.0, phi = 2.0 * cg::kPi * uniform(), s = std::sqrt(1.0 - z * z);
        normals.emplace_back(static_cast<float>(s * std::cos(phi)), static_cast<float>(s * std::sin(phi)),
                             static_cast<float>(z));
    }

    std::printf("# SH order → irradiance error and time\n\n");
    std::printf("Module: %s. Maps of %d × %d texels; %d normals uniform over the sphere (fixed seed). Reference: "
                "brute-force quadrature of the same texels over each normal's hemisphere, so the error is the SH "
                "truncation alone. Relative error |E_SH − E| / |E| (RGB norms). Times: the best of three runs, "
                "one thread.\n\n",
                moduleName.c_str(), width, height, normalCount);

    for (const Map& map : {makeMap("a smooth sky gradient", width, height, sky),
                           makeMap("the sky with a sun of 2° radius, 10⁴ × brighter", width, height, sunAndSky)}) {
        std::vector<glm::vec3> reference(normals.size());
        double bruteSeconds = INFINITY;
        for (int run = 0; run < 3; ++run) {
            const auto start = std::chrono::steady_clock::now();
            for (size_t i = 0; i < normals.size(); ++i) reference[i] = bruteForce(map, normals[i]);
            bruteSeconds = std::min(bruteSeconds, cg::bench::secondsSince(start));
        }
        std::printf("## %s\n\n", map.name.c_str());
        std::printf("Brute-force quadrature: %.1f µs per normal (%zu texels).\n\n",
                    1e6 * bruteSeconds / static_cast<double>(normals.size()), map.texels.size());
        std::printf("| order | coefficients | RMS relative error | max relative error | projection ms | "
                    "ns per evaluation |\n");
        std::printf("|---:|---:|---:|---:|---:|---:|\n");
        for (int order = 0; order <= cg::kShMaxOrder; ++order) {
            std::vector<glm::vec3> coeffs(static_cast<size_t>(cg::shCoefficientCount(order)));
            double projectSeconds = INFINITY;
            for (int run = 0; run < 3; ++run) {
                const auto start = std::chrono::steady_clock::now();
                api.shProject(map.view(), order, coeffs.data());
                projectSeconds = std::min(projectSeconds, cg::bench::secondsSince(start));
            }
            double squares = 0.0, largest = 0.0, evalSeconds = INFINITY;
            for (size_t i = 0; i < normals.size(); ++i) {
                const glm::vec3 e = api.shIrradiance(coeffs.data(), order, normals[i]);
                const double rel = glm::length(e - reference[i]) / std::max(glm::length(reference[i]), 1e-12f);
                squares += rel * rel;
                largest = std::max(largest, rel);
            }
            for (int run = 0; run < 3; ++run) {
                glm::vec3 sum(0.0f);
                const auto start = std::chrono::steady_clock::now();
                for (const glm::vec3& n : normals) sum += api.shIrradiance(coeffs.data(), order, n);
                evalSeconds = std::min(evalSeconds, cg::bench::secondsSince(start));
                volatile float sink = sum.x;
                (void)sink;
            }
            std::printf("| %d | %d | %.4f | %.4f | %s | %.0f |\n", order, cg::shCoefficientCount(order),
                        std::sqrt(squares / static_cast<double>(normals.size())), largest,
                        cg::bench::milliseconds(1e3 * projectSeconds).c_str(),
                        1e9 * evalSeconds / static_cast<double>(normals.size()));
        }
        std::printf("\n");
    }
    for (const cg::TodoHit& todo : module.todos()) {
        std::printf("note: %s: its numbers mean nothing\n", cg::describeTodo(todo).c_str());
    }
    return 0;
}
