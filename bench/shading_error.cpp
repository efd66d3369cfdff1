// bench-shading: shading mode × tessellation against an analytic per-pixel reference
// and the cost of each. A unit sphere lit by one point light whose highlight sits on it, in two
// materials (normalized Blinn-Phong, s = 200; Cook-Torrance gold, m = 0.15). The
// reference is Phong shading of the exact geometry: every pixel's ray meets the true
// sphere (analytic intersection, exact normal) and the module's illuminate() shades it;
// no tessellation, no interpolation. Against it, the software path (cg/raster/pipeline.h)
// draws UV spheres of 8 to 512 segments in flat, Gouraud and Phong shading, timed, and
// optionally llvmpipe draws the same frames with the module's shaders. It prints Markdown
// tables and where Phong at a low tessellation beats Gouraud at a high one; it checks
// nothing.
//
//   bench-shading                   about 10 s on two cores
//   bench-shading --quick           about a second (CI's smoke test)
//   bench-shading --impl submission
#include "bench_module.h"

#include "cg/gl/context.h"
#include "cg/gl/renderer.h"
#include "cg/image_compare.h"
#include "cg/material_presets.h"
#include "cg/mesh.h"
#include "cg/parallel.h"
#include "cg/raster/pipeline.h"
#include "cg/runtime_config.h"
#include "cg/scene.h"

#include <CLI/CLI.hpp>
#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

// Shading never produces a negative colour (the BRDFs are non-negative, so is ka · L_a):
// a software frame drawn over this background tells which pixels the mesh covers.
const glm::vec3 kUncovered(-1.0f);
const glm::vec3 kBackground(0.0f);

struct Setup {
    std::string name;
    cg::SceneMaterial material;
    cg::Light light;
};

std::vector<Setup> makeSetups() {
    std::vector<Setup> setups;
    // The light sits up and to the left of the camera, so the highlight (where the normal
    // is the half vector of L and V) lies off the sphere's centre, inside its outline.
    const glm::vec3 lightPosition(-2.5f, 3.0f, 5.0f);
    {
        Setup s;
        s.name = "Blinn-Phong (normalized), s = 200";
        s.material.name = "plastic";
        s.material.model = cg::ReflectionModel::BlinnPhongNormalized;
        s.material.params.kd = glm::vec3(0.55f, 0.14f, 0.08f);
        s.material.params.ka = s.material.params.kd;
        s.material.params.ks = glm::vec3(0.04f);  // a dielectric's F0
        s.material.params.shininess = 200.0f;
        // E = I / d² ≈ 1.8 at the highlight: the peak (about 0.6 from the lobe plus 0.3
        // diffuse in red) stays near 1, so the comparison's clamp to [0, 1] hides little.
        s.light = {cg::Light::Type::Point, lightPosition, {}, glm::vec3(50.0f)};
        setups.push_back(s);
    }
    {
        const cg::MaterialPreset& gold = *cg::findMaterialPreset("gold");
        Setup s;
        s.name = "Cook-Torrance, gold, m = 0.15";
        s.material.name = "gold";
        s.material.model = cg::ReflectionModel::CookTorrance;
        s.material.params.kd = glm::vec3(0.0f);
        s.material.params.ka = glm::vec3(1.0f, 0.78f, 0.34f);  // the ambient term shows the outline
        s.material.params.ks = glm::vec3(1.0f);
        s.material.params.roughness = 0.15f;
        s.material.params.eta = gold.eta;
        s.material.params.k = gold.k;
        // The Beckmann peak 1/(π m²) ≈ 14 makes the lobe strong: E ≈ 0.25 keeps its core
        // a little above 1.
        s.light = {cg::Light::Type::Point, lightPosition, {}, glm::vec3(7.0f)};
        setups.push_back(s);
    }
    return setups;
}

cg::Scene makeScene(const Setup& setup, int size) {
    cg::Scene scene;
    scene.path = "bench-shading";
    scene.width = scene.height = size;
    scene.camera.eye = glm::vec3(0.0f, 0.0f, 3.5f);  // the sphere fills about 80% of the height
    scene.camera.fovY = 40.0f;
    scene.background = kBackground;
    scene.ambient = glm::vec3(0.04f);
    scene.lights.push_back(setup.light);
    scene.materials.push_back(setup.material);
    return scene;
}


struct Reference {
    cg::Image image;              // Phong shading of the exact sphere
    std::vector<char> covered;    // the pixel's ray meets the sphere
    std::vector<char> highlight;  // the specular term alone is at least 10% of its peak there
    float peak = 0.0f;            // the largest channel of the image (linear)
    size_t highlightPixels = 0;
};

// Ray-casts the exact unit sphere through every pixel centre (in double, the camera
// unprojected from the same matrices the rasterizer uses) and shades the hit point with
// the module's illuminate() and the exact normal. The highlight mask comes from a second
// shading with the diffuse and ambient terms off.
Reference makeReference(const cg::CourseApi& api, const cg::Scene& scene) {
    const int w = scene.width, h = scene.height;
    const glm::dmat4 inverse = glm::inverse(glm::dmat4(
        scene.camera.projection(static_cast<float>(w) / static_cast<float>(h)) * scene.camera.view()));
    const glm::dvec3 eye(scene.camera.eye);
    const cg::Frame frame = cg::makeFrame(scene, w, h);
    cg::SceneObject sphere;  // the exact unit sphere: identity transform, the scene's first material
    sphere.material = 0;
    const cg::ShadingUniforms full = cg::raster::shadingUniforms(frame, cg::frameObject(scene, sphere));
    cg::ShadingUniforms specular = full;
    specular.material.kd = glm::vec3(0.0f);
    specular.material.ka = glm::vec3(0.0f);

    Reference r;
    r.image = cg::Image(w, h, scene.background);
    r.covered.assign(static_cast<size_t>(w) * h, 0);
    r.highlight.assign(r.covered.size(), 0);
    std::vector<float> lobe(r.covered.size(), 0.0f);
    cg::parallelFor(static_cast<size_t>(h), [&](size_t row) {
        const int y = static_cast<int>(row);
        for (int x = 0; x < w; ++x) {
            // Pixel centres; row 0 is the top of the image.
            const glm::dvec4 ndc(2.0 * (x + 0.5) / w - 1.0, 1.0 - 2.0 * (y + 0.5) / h, -1.0, 1.0);
            const glm::dvec4 nearPoint = inverse * ndc;
            const glm::dvec3 d = glm::normalize(glm::dvec3(nearPoint) / nearPoint.w - eye);
            const double b = glm::dot(eye, d), c = glm::dot(eye, eye) - 1.0, disc = b * b - c;
            if (disc < 0.0) continue;
            const glm::dvec3 p = eye + (-b - std::sqrt(disc)) * d;
            const glm::vec3 position(p), normal(glm::normalize(p));
            const size_t i = static_cast<size_t>(y) * w + x;
            r.covered[i] = 1;
            r.image.pixels[i] = api.illuminate(full, position, normal);
            const glm::vec3 s = api.illuminate(specular, position, normal);
            lobe[i] = std::max({s.r, s.g, s.b});
        }
    });
    const float lobePeak = *std::max_element(lobe.begin(), lobe.end());
    for (size_t i = 0; i < lobe.size(); ++i) {
        r.highlight[i] = lobePeak > 0.0f && lobe[i] >= 0.1f * lobePeak;
        r.highlightPixels += static_cast<size_t>(r.highlight[i]);
        const glm::vec3 p = r.image.pixels[i];
        r.peak = std::max({r.peak, p.r, p.g, p.b});
    }
    return r;
}

// NaN for an empty list or one with a NaN (a path that did not run).
double median(std::vector<double> v) {
    if (std::any_of(v.begin(), v.end(), [](double x) { return std::isnan(x); })) return NAN;
    std::sort(v.begin(), v.end());
    return v.empty() ? NAN : v[v.size() / 2];
}

// The RMSE over a mask, on sRGB-encoded values clamped to [0, 1] as compareImages does.
double maskedRmse(const cg::Image& test, const cg::Image& reference, const std::vector<char>& mask) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < mask.size(); ++i) {
        if (!mask[i]) continue;
        for (int c = 0; c < 3; ++c) {
            const double t = cg::srgbEncode(std::clamp(test.pixels[i][c], 0.0f, 1.0f));
            const double r = cg::srgbEncode(std::clamp(reference.pixels[i][c], 0.0f, 1.0f));
            sum += (t - r) * (t - r);
        }
        n += 3;
    }
    return n ? std::sqrt(sum / static_cast<double>(n)) : NAN;
}

double maskedMean(const std::vector<float>& values, const std::vector<char>& mask) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < mask.size(); ++i) {
        if (mask[i]) {
            sum += values[i];
            ++n;
        }
    }
    return n ? sum / static_cast<double>(n) : NAN;
}

struct Row {
    cg::ShadingMode mode;
    int segments = 0;
    size_t triangles = 0;
    double softwareMs = NAN;
    double glMs = NAN;             // draw + glFinish on llvmpipe; NaN without GL
    double flip = 0.0, rmse = 0.0;  // the whole image
    size_t silhouette = 0;         // pixels covered by the mesh or the sphere, not both
    double flipInterior = 0.0;     // pixels covered by both: the shading error alone
    double flipHighlight = 0.0, rmseHighlight = 0.0;
};

// The GL path, when there is headless GL: llvmpipe with the module's shaders.
struct Gl {
    std::unique_ptr<cg::gl::OffscreenContext> context;
    std::unique_ptr<cg::gl::SceneRenderer> renderer;
    std::unique_ptr<cg::gl::Framebuffer> target;
    std::string description, unavailable;
};

// One GL frame, draw + glFinish into one framebuffer, without the read-back: what the GPU
// path costs per frame once the programs are compiled and the meshes uploaded (the first
// frame does that, and is not timed). NaN without GL.
double glFrame(Gl& gl, const cg::Scene& scene) {
    if (!gl.renderer || !gl.unavailable.empty()) return NAN;
    try {
        if (!gl.target || gl.target->width() != scene.width) {
            gl.target = std::make_unique<cg::gl::Framebuffer>(scene.width, scene.height);
        }
        const cg::Frame frame = cg::makeFrame(scene);
        const auto start = std::chrono::steady_clock::now();
        gl.target->bind();
        gl.renderer->draw(frame);
        glFinish();
        return 1e3 * cg::bench::secondsSince(start);
    } catch (const cg::Error& e) {  // a shader that does not compile
        gl.unavailable = e.what();
        return NAN;
    }
}


std::string fixed(double x, int digits) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", digits, x);
    return text;
}

// Three significant digits: errors span four decades down the table.
std::string sig(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", x);
    return text;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Shading mode × tessellation against an analytic per-pixel reference."};
    bool quick = false, noGl = false;
    int size = 512, frames = 9;
    std::string impl;
    app.add_flag("--quick", quick, "256², 8, 32 and 128 segments, one frame: a smoke test");
    app.add_option("--size", size, "image width and height")->check(CLI::Range(16, 4096));
    app.add_option("--frames", frames, "timed frames per row (the median is shown)")->check(CLI::PositiveNumber);
    app.add_flag("--no-gl", noGl, "skip the llvmpipe timings");
    app.add_option("--impl", impl, "course module to measure (default: solution, or submission without one)");
    CLI11_PARSE(app, argc, argv);

    std::string moduleName;
    cg::CourseModule module = cg::bench::loadModuleOrExit("bench-shading", impl, moduleName);
    const auto startAll = std::chrono::steady_clock::now();
    if (quick) {
        size = 256;
        frames = 1;
    }
    const std::vector<int> segmentCounts =
        quick ? std::vector<int>{8, 32, 128} : std::vector<int>{8, 16, 32, 64, 128, 256, 512};
    const cg::ShadingMode modes[] = {cg::ShadingMode::Flat, cg::ShadingMode::Gouraud, cg::ShadingMode::Phong};

    // The meshes live as long as the GL renderer: it caches uploads by the mesh's address.
    std::vector<std::shared_ptr<const cg::Mesh>> meshes;
    for (int s : segmentCounts) meshes.push_back(std::make_shared<const cg::Mesh>(cg::makeUvSphere(s, s / 2)));

    Gl gl;
    if (noGl) {
        gl.unavailable = "--no-gl";
    } else {
        try {
            gl.context = cg::gl::OffscreenContext::create();
            gl.description = gl.context->description();
            const cg::RuntimeConfig config = cg::RuntimeConfig::load();
            const std::string name =
                !impl.empty() ? impl : config.hasModule("solution") ? "solution" : "submission";
            gl.renderer = std::make_unique<cg::gl::SceneRenderer>(
                cg::gl::ShaderLibrary(cg::gl::shaderSearch(config, config.module(name))));
        } catch (const cg::gl::NoHeadlessGL& e) {
            gl.unavailable = e.what();
        } catch (const cg::Error& e) {
            std::fprintf(stderr, "bench-shading: %s\n", e.what());
            return 1;
        }
    }

    cg::raster::SoftwareRenderer software(module);
    std::printf("# Shading mode × tessellation against the exact sphere\n\n");
    std::printf("module: %s\n", moduleName.c_str());
    std::printf("software path: %d threads; GL path: %s\n\n", cg::parallelism(),
                gl.unavailable.empty() ? gl.description.c_str() : ("n/a (" + gl.unavailable + ")").c_str());
    std::printf(
        "A unit sphere at %d² seen from 3.5 radii (40° field of view), one point light, ambient 0.04. The reference "
        "is Phong shading of the exact geometry: each pixel centre's ray meets the true sphere and the module's "
        "illuminate() shades the hit with the exact normal. Rows: UV spheres of `segments` × `segments`/2 "
        "(vertices on the sphere, analytic vertex normals) through the software path.\n\n"
        "- software, llvmpipe: ms per frame, median of %d; software is SoftwareRenderer::render() (vertex stage, "
        "raster, shading, the image); llvmpipe is draw + glFinish with the module's shaders, no read-back, after a "
        "first frame that compiles and uploads\n"
        "- FLIP, RMSE: the whole image against the reference (LDR-FLIP mean; RMSE of sRGB values in [0, 1])\n"
        "- silhouette px: pixels covered by the mesh or the sphere but not both (the geometry's error: an "
        "inscribed polygon's outline, the same in every mode)\n"
        "- interior: the FLIP mean over pixels covered by both, with the reference pasted everywhere else, so the "
        "outline does not bleed into it through FLIP's filters: the shading error alone\n"
        "- highlight: the same over the pixels where the reference's specular term is at least 10%% of its peak\n",
        size, frames);

    struct Result {
        const Setup* setup;
        std::vector<Row> rows;
    };
    const std::vector<Setup> setups = makeSetups();
    std::vector<Result> results;
    for (const Setup& setup : setups) {
        cg::Scene scene = makeScene(setup, size);
        const Reference ref = makeReference(module.api(), scene);
        std::printf("\n## %s\n\n", setup.name.c_str());
        std::printf("Reference: peak %.2f (linear), %zu pixels on the sphere, %zu in the highlight.\n\n", ref.peak,
                    static_cast<size_t>(std::count(ref.covered.begin(), ref.covered.end(), 1)), ref.highlightPixels);
        std::printf("| mode | segments | triangles | software (ms) | llvmpipe (ms) | FLIP | RMSE | silhouette px | "
                    "FLIP interior | FLIP highlight | RMSE highlight |\n");
        std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
        Result result{&setup, {}};
        for (const cg::ShadingMode mode : modes) {
            for (size_t k = 0; k < segmentCounts.size(); ++k) {
                scene.objects.clear();
                scene.objects.push_back({"sphere", meshes[k], glm::mat4(1.0f), 0, mode});
                Row row;
                row.mode = mode;
                row.segments = segmentCounts[k];
                row.triangles = meshes[k]->triangleCount();

                // The two paths take turns frame by frame, so that whatever else runs on the
                // machine weighs on both alike; frame 0 warms the caches and the thread pool up.
                cg::Scene marked = scene;
                marked.background = kUncovered;
                cg::Image image;
                std::vector<double> times, glTimes;
                for (int frame = 0; frame <= frames; ++frame) {
                    const auto start = std::chrono::steady_clock::now();
                    image = software.render(marked);
                    const double softwareMs = 1e3 * cg::bench::secondsSince(start);
                    const double glMs = glFrame(gl, scene);
                    if (frame == 0) continue;
                    times.push_back(softwareMs);
                    glTimes.push_back(glMs);
                }
                row.softwareMs = median(times);
                row.glMs = median(glTimes);  // NaN without GL

                std::vector<char> interior(image.pixels.size());
                cg::Image patched = ref.image;  // the render inside, the reference outside
                for (size_t i = 0; i < image.pixels.size(); ++i) {
                    const bool drawn = image.pixels[i].r >= 0.0f;
                    if (!drawn) image.pixels[i] = kBackground;
                    interior[i] = drawn && ref.covered[i];
                    row.silhouette += static_cast<size_t>(drawn != static_cast<bool>(ref.covered[i]));
                    if (interior[i]) patched.pixels[i] = image.pixels[i];
                }
                const cg::ImageComparison whole = cg::compareImages(image, ref.image);
                row.flip = whole.flipMean;
                row.rmse = whole.rmse;
                const cg::ImageComparison inside = cg::compareImages(patched, ref.image);
                row.flipInterior = maskedMean(inside.flip, interior);
                row.flipHighlight = maskedMean(inside.flip, ref.highlight);
                row.rmseHighlight = maskedRmse(patched, ref.image, ref.highlight);

                std::printf("| %s | %d | %zu | %s | %s | %.3g | %.3g | %zu | %.3g | %.3g | %.3g |\n",
                            cg::toString(mode), row.segments, row.triangles, cg::bench::milliseconds(row.softwareMs).c_str(),
                            cg::bench::milliseconds(row.glMs).c_str(), row.flip, row.rmse, row.silhouette, row.flipInterior,
                            row.flipHighlight, row.rmseHighlight);
                std::fflush(stdout);
                result.rows.push_back(row);
            }
        }
        results.push_back(std::move(result));
    }
    if (!gl.unavailable.empty() && gl.renderer) {
        std::printf("\nnote: the GL path stopped: %s\n", gl.unavailable.c_str());
    }

    // --- Phong at a low tessellation against Gouraud at a high one ------------------------
    std::printf(
        "\n## Phong at a low tessellation against Gouraud at a high one\n\nFor each Gouraud row, the coarsest Phong "
        "mesh whose error is lower, on each of the three measures, with that error and its software frame time "
        "as a multiple of Gouraud's. On the whole image the outline, the same in both modes at one tessellation, "
        "dominates; inside it the shading error shows.\n");
    for (const Result& result : results) {
        auto find = [&](cg::ShadingMode mode, int segments) -> const Row* {
            for (const Row& r : result.rows) {
                if (r.mode == mode && r.segments == segments) return &r;
            }
            return nullptr;
        };
        auto coarsestPhongBelow = [&](double Row::*metric, double bound) -> const Row* {
            for (int s : segmentCounts) {
                const Row* p = find(cg::ShadingMode::Phong, s);
                if (p && p->*metric < bound) return p;
            }
            return nullptr;
        };
        std::printf("\n### %s\n\n", result.setup->name.c_str());
        std::printf("| Gouraud segments | ms | FLIP | FLIP interior | FLIP highlight | Phong below it: FLIP | "
                    "FLIP interior | FLIP highlight |\n|---:|---:|---:|---:|---:|---|---|---|\n");
        // "segments (its value, its time as a multiple of Gouraud's)"
        auto cell = [&](const Row* p, double Row::*metric, const Row* g) {
            if (!p) return std::string("none");
            return std::to_string(p->segments) + " (" + sig(p->*metric) + ", " +
                   fixed(p->softwareMs / g->softwareMs, 2) + "×)";
        };
        for (int s : segmentCounts) {
            const Row* g = find(cg::ShadingMode::Gouraud, s);
            std::printf("| %d | %s | %.3g | %.3g | %.3g | %s | %s | %s |\n", s, cg::bench::milliseconds(g->softwareMs).c_str(), g->flip,
                        g->flipInterior, g->flipHighlight, cell(coarsestPhongBelow(&Row::flip, g->flip), &Row::flip, g).c_str(),
                        cell(coarsestPhongBelow(&Row::flipInterior, g->flipInterior), &Row::flipInterior, g).c_str(),
                        cell(coarsestPhongBelow(&Row::flipHighlight, g->flipHighlight), &Row::flipHighlight, g).c_str());
        }
        const int finest = segmentCounts.back();
        const Row* g = find(cg::ShadingMode::Gouraud, finest);
        const Row* a = coarsestPhongBelow(&Row::flip, g->flip);
        const Row* b = coarsestPhongBelow(&Row::flipHighlight, g->flipHighlight);
        auto times = [&](const Row* p) {
            std::string text = fixed(p->softwareMs / g->softwareMs, 2) + "× its software frame time";
            if (!std::isnan(p->glMs)) text += ", " + fixed(p->glMs / g->glMs, 2) + "× on llvmpipe";
            return text;
        };
        std::printf("\n**%s**: ", result.setup->name.c_str());
        if (b) {
            std::printf("Phong at %d segments (%zu triangles) has a lower highlight error than Gouraud at %d (%zu "
                        "triangles), FLIP %.3g against %.3g, at %s",
                        b->segments, b->triangles, finest, g->triangles, b->flipHighlight, g->flipHighlight,
                        times(b).c_str());
        } else {
            std::printf("no Phong mesh has a lower highlight error than Gouraud at %d segments", finest);
        }
        if (a) {
            std::printf("; on the whole image, where the outline counts as much in both modes, Phong needs %d "
                        "segments (FLIP %.3g against %.3g, %s).\n",
                        a->segments, a->flip, g->flip, times(a).c_str());
        } else {
            std::printf("; on the whole image no Phong mesh beats it.\n");
        }
    }

    for (const cg::TodoHit& todo : module.todos()) {
        std::printf("\nnote: %s:%d: CG_TODO(%s) was reached: %s is not implemented, its numbers mean nothing\n",
                    todo.file.c_str(), todo.line, todo.tag.c_str(), todo.function.c_str());
    }
    std::printf("\n(%.1f s in all)\n", cg::bench::secondsSince(startAll));
    // The GL objects go before the context that owns them.
    gl.target.reset();
    gl.renderer.reset();
    return 0;
}
