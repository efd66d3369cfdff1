// bench-environment: the environment light (cg/environment_light.h). What the bake costs;
// how far each baked level's look-up (bilinear in its lat-long map) is from the lobe it
// stands for, integrated over the mirror map at the exact direction; and what the term
// adds to a software frame of meshes/scenes/demo_metals_env.json. It prints Markdown
// tables; it checks nothing (tests/test_environment.cpp does).
//
//   bench-environment           about ten seconds
//   bench-environment --quick   one bake, few directions, one frame (a smoke test)
//   bench-environment --impl submission
#include "bench_module.h"

#include "cg/environment_light.h"
#include "cg/math.h"
#include "cg/raster/pipeline.h"
#include "cg/scene.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// The lobe max(0, d.s)^p integrated over the mirror map at the exact direction d, each
// texel weighted by its band of latitude: what level `level`'s texels hold at their own
// directions, here anywhere.
glm::vec3 convolved(const cg::LatLongMap& map, glm::vec3 d, float p) {
    const float rowStep = cg::kPiF / float(map.height - 1);
    glm::dvec3 sum(0.0);
    double total = 0.0;
    for (int j = 0; j < map.height; ++j) {
        const float theta = float(j) * rowStep;
        const double band = std::cos(std::max(theta - 0.5f * rowStep, 0.0f)) - std::cos(std::min(theta + 0.5f * rowStep, cg::kPiF));
        for (int i = 0; i < map.width; ++i) {
            const float phi = ((float(i) + 0.5f) / float(map.width) - 0.5f) * 2.0f * cg::kPiF;
            const glm::vec3 s(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            const double c = std::max(0.0, double(glm::dot(d, s)));
            const double w = band * std::pow(c, double(p));
            sum += glm::dvec3(map.texels[size_t(j) * size_t(map.width) + size_t(i)]) * w;
            total += w;
        }
    }
    return glm::vec3(sum / total);
}

float luminance(glm::vec3 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

}  // namespace

int main(int argc, char** argv) {
    CLI::App app("The environment light: bake time, look-up error per level, cost in a software frame");
    bool quick = false;
    std::string impl;
    app.add_flag("--quick", quick, "one bake, few directions, one frame");
    app.add_option("--impl", impl, "the course module for the frame times (default: solution, else submission)");
    CLI11_PARSE(app, argc, argv);

    const int bakes = quick ? 1 : 5;
    std::vector<double> bakeTimes;
    for (int i = 0; i < bakes; ++i) {
        const auto start = Clock::now();
        const cg::EnvironmentLight light(1.0f);
        bakeTimes.push_back(millisecondsSince(start));
    }
    std::printf("## Bake (the mirror level and p = 256 at 128 x 64, four wider lobes at 64 x 32), %d run(s)\n\n", bakes);
    std::printf("| median | fastest |\n|---|---|\n| %s ms | %s ms |\n\n", cg::bench::milliseconds(median(bakeTimes)).c_str(),
                cg::bench::milliseconds(*std::min_element(bakeTimes.begin(), bakeTimes.end())).c_str());

    // Directions uniform on the sphere, seeded: the same table every run.
    const cg::EnvironmentLight light(1.0f);
    const int count = quick ? 20 : 400;
    std::mt19937 random(7);
    std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
    std::vector<glm::vec3> directions;
    while (int(directions.size()) < count) {
        const glm::vec3 d(uniform(random), uniform(random), uniform(random));
        const float l = glm::length(d);
        if (l > 0.1f && l <= 1.0f) directions.push_back(d / l);
    }
    std::printf("## Look-up against the lobe integrated at the exact direction, %d directions\n\n", count);
    std::printf("Level 0 against the procedural sky itself (the sun disc is about one texel).\n\n");
    std::printf("| level | lobe exponent p | RMS relative error (luminance) | largest |\n|---|---|---|---|\n");
    for (int level = 0; level < cg::EnvironmentLight::kLevels; ++level) {
        double squares = 0.0, largest = 0.0;
        for (const glm::vec3& d : directions) {
            const glm::vec3 exact = level == 0 ? cg::skyRadiance(d)
                                               : convolved(light.mirror(), d, cg::EnvironmentLight::kLevelExponents[level]);
            const double e = std::abs(double(luminance(light.sample(d, float(level)))) - luminance(exact)) /
                             std::max(1e-6, double(luminance(exact)));
            squares += e * e;
            largest = std::max(largest, e);
        }
        std::printf("| %d | %g | %.4f | %.4f |\n", level, double(cg::EnvironmentLight::kLevelExponents[level]),
                    std::sqrt(squares / count), largest);
    }

    std::string shown;
    const cg::CourseModule module = cg::bench::loadModuleOrExit("bench-environment", impl, shown);
    const cg::Scene withLight = cg::loadScene(std::string(CG_BENCH_SCENE_DIR) + "/demo_metals_env.json");
    cg::Scene without = withLight;
    without.environment = nullptr;
    cg::raster::SoftwareRenderer renderer(module);
    const int frames = quick ? 1 : 9;
    std::printf("\n## A software frame of demo_metals_env.json (%dx%d), %s, median of %d\n\n", withLight.width,
                withLight.height, shown.c_str(), frames);
    std::printf("| environment | frame |\n|---|---|\n");
    for (const cg::Scene* scene : {static_cast<const cg::Scene*>(&without), &withLight}) {
        const cg::Frame frame = cg::makeFrame(*scene);
        std::vector<double> times;
        for (int i = 0; i < frames; ++i) {
            const auto start = Clock::now();
            renderer.render(frame);
            times.push_back(millisecondsSince(start));
        }
        std::printf("| %s | %s ms |\n", scene->environment ? "on" : "off", cg::bench::milliseconds(median(times)).c_str());
    }
    return 0;
}
