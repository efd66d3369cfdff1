// bench-raster-vs-gl: the software path (cg/raster/pipeline.h: the module's C++ stages on
// the framework's rasterizer) against llvmpipe through OSMesa (cg/gl/renderer.h: the
// module's GLSL), on the same scenes in one run: UV spheres of about 16 thousand and 1
// million triangles filling most of a 512² and a 1024² image, Phong shading with
// normalized Blinn-Phong and one point light. It prints the frame times, their ratio,
// where the software frame's time goes, and how far apart the two images are; it checks
// nothing.
//
//   bench-raster-vs-gl            about 10 s on two cores
//   bench-raster-vs-gl --quick    the small sphere at 512², one frame (CI's smoke test)
//
// llvmpipe's thread count is LP_NUM_THREADS (default: one per core); the software path
// uses every hardware thread.
#include "bench_module.h"

#include "cg/gl/context.h"
#include "cg/gl/renderer.h"
#include "cg/image_compare.h"
#include "cg/mesh.h"
#include "cg/parallel.h"
#include "cg/raster/pipeline.h"
#include "cg/raster/rasterizer.h"
#include "cg/runtime_config.h"
#include "cg/scene.h"

#include <CLI/CLI.hpp>
#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? NAN : v[v.size() / 2];
}

cg::Scene makeScene(std::shared_ptr<const cg::Mesh> mesh) {
    cg::Scene scene;
    scene.path = "bench-raster-vs-gl";
    scene.camera.eye = glm::vec3(0.0f, 0.0f, 3.0f);  // the sphere fills about 85% of the height
    scene.camera.fovY = 45.0f;
    scene.background = glm::vec3(0.1f);
    scene.ambient = glm::vec3(0.04f);
    cg::Light light;
    light.type = cg::Light::Type::Point;
    light.position = glm::vec3(-2.5f, 3.0f, 5.0f);
    light.intensity = glm::vec3(50.0f);
    scene.lights.push_back(light);
    cg::SceneMaterial material;
    material.name = "plastic";
    material.model = cg::ReflectionModel::BlinnPhongNormalized;
    material.params.kd = glm::vec3(0.55f, 0.14f, 0.08f);
    material.params.ka = material.params.kd;
    material.params.ks = glm::vec3(0.04f);
    material.params.shininess = 200.0f;
    scene.materials.push_back(material);
    scene.objects.push_back({"sphere", std::move(mesh), glm::mat4(1.0f), 0, cg::ShadingMode::Phong});
    return scene;
}

// --- the software frame, phase by phase ------------------------------------------------
// The same work SoftwareRenderer::render() does for one Phong-shaded object, with a clock
// between the phases. The fragment stage is the pipeline's: the module's phongFragment.
struct PhongDraw {
    const cg::CourseApi* api = nullptr;
    cg::ShadingUniforms uniforms;
};

glm::vec3 phongFragment(const float* a, uint32_t, const void* user) {
    const PhongDraw& d = *static_cast<const PhongDraw*>(user);
    cg::Varyings v;
    v.worldPosition = glm::vec3(a[0], a[1], a[2]);
    v.worldNormal = glm::vec3(a[3], a[4], a[5]);
    return d.api->phongFragment(d.uniforms, v);
}

// Rasterization without shading: the same 6 attributes interpolated, a constant out.
glm::vec3 constantFragment(const float*, uint32_t, const void*) { return glm::vec3(0.5f); }

// One frame's phases, each timed on its own.
struct Split {
    double vertex = NAN;   // phongVertex per vertex (parallelFor), into the rasterizer's vertices
    double setup = NAN;    // Rasterizer::draw(): clip, viewport, cull, triangle setup, binning
    double raster = NAN;   // finish() with a constant fragment: edge functions, depth, interpolation
    double shading = NAN;  // finish() with phongFragment, less the above: the module's fragment stage
};

class Phases {
public:
    Phases(const cg::CourseApi& api, cg::raster::Rasterizer& rasterizer, const cg::Scene& scene)
        : api_(api), rasterizer_(rasterizer), scene_(scene), mesh_(*scene.objects[0].mesh),
          frame_(cg::makeFrame(scene)) {
        // The uniforms as the pipeline makes them (its light arrays point into frame_).
        draw_.api = &api;
        draw_.uniforms = cg::raster::shadingUniforms(frame_, frame_.objects[0]);
        options_.attributeCount = 6;
    }

    // One frame; with `keep`, its times go to the lists. The vertices are copied before the
    // clock starts (draw() takes them by value), so the copy is in no phase.
    void frame(bool keep, std::vector<double>& vertex, std::vector<double>& setup, std::vector<double>& raster,
               std::vector<double>& shaded) {
        auto record = [keep](std::vector<double>& list, Clock::time_point start) {
            if (keep) list.push_back(1e3 * cg::bench::secondsSince(start));
        };
        auto start = Clock::now();
        vertices_.assign(mesh_.vertexCount(), cg::raster::Vertex{});
        const cg::ShadingUniforms& u = draw_.uniforms;
        cg::parallelFor(vertices_.size(), [&](size_t i) {
            const cg::Varyings out = api_.phongVertex(u, {mesh_.positions[i], mesh_.normals[i]});
            vertices_[i].clip = out.clipPosition;
            for (int c = 0; c < 3; ++c) {
                vertices_[i].attributes[c] = out.worldPosition[c];
                vertices_[i].attributes[3 + c] = out.worldNormal[c];
            }
        });
        record(vertex, start);
        for (const bool shade : {false, true}) {
            std::vector<cg::raster::Vertex> copy = vertices_;
            start = Clock::now();
            rasterizer_.begin(scene_.width, scene_.height, scene_.background);
            rasterizer_.draw(std::move(copy), mesh_.triangles, options_, shade ? phongFragment : constantFragment,
                             &draw_);
            record(setup, start);
            start = Clock::now();
            const cg::Image image = rasterizer_.finish();
            record(shade ? shaded : raster, start);
        }
    }

private:
    const cg::CourseApi& api_;
    cg::raster::Rasterizer& rasterizer_;
    const cg::Scene& scene_;
    const cg::Mesh& mesh_;
    cg::Frame frame_;
    PhongDraw draw_;
    cg::raster::DrawOptions options_;
    std::vector<cg::raster::Vertex> vertices_;
};

// --- the GL path ------------------------------------------------------------------------
struct Gl {
    std::unique_ptr<cg::gl::OffscreenContext> context;
    std::unique_ptr<cg::gl::SceneRenderer> renderer;
    std::string description, unavailable;
};

struct GlTiming {
    double render = NAN;  // SceneRenderer::render(): a new framebuffer, draw, glFinish, glReadPixels, flip
    double draw = NAN;    // SceneRenderer::draw() + glFinish into a framebuffer made once: no read-back
    cg::Image image;
};


std::string ratio(double a, double b) {
    if (std::isnan(a) || std::isnan(b)) return "n/a";
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", a / b);
    return text;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"The software rasterizer against llvmpipe (OSMesa) on the same scenes."};
    bool quick = false;
    int frames = 7;
    std::string impl, backend = "auto";
    app.add_flag("--quick", quick, "the 16k sphere at 512² only, one frame: a smoke test");
    app.add_option("--frames", frames, "timed frames per measurement (the median is shown)")
        ->check(CLI::PositiveNumber);
    app.add_option("--backend", backend, "headless GL: auto, osmesa, egl");
    app.add_option("--impl", impl, "course module to measure (default: solution, or submission without one)");
    CLI11_PARSE(app, argc, argv);
    if (quick) frames = 1;

    std::string moduleName;
    cg::CourseModule module = cg::bench::loadModuleOrExit("bench-raster-vs-gl", impl, moduleName);
    const auto startAll = Clock::now();

    Gl gl;
    try {
        gl.context = cg::gl::OffscreenContext::create(cg::gl::parseBackend(backend));
        gl.description = gl.context->description();
        const cg::RuntimeConfig config = cg::RuntimeConfig::load();
        const std::string name = !impl.empty() ? impl : config.hasModule("solution") ? "solution" : "submission";
        gl.renderer =
            std::make_unique<cg::gl::SceneRenderer>(cg::gl::ShaderLibrary(cg::gl::shaderSearch(config, config.module(name))));
    } catch (const cg::gl::NoHeadlessGL& e) {
        gl.unavailable = e.what();
    } catch (const cg::Error& e) {
        std::fprintf(stderr, "bench-raster-vs-gl: %s\n", e.what());
        return 1;
    }

    struct Mesh {
        const char* name;
        std::shared_ptr<const cg::Mesh> mesh;
    };
    // The meshes outlive the GL renderer's cache, which is keyed by their address.
    std::vector<Mesh> meshes;
    meshes.push_back({"16k", std::make_shared<const cg::Mesh>(cg::makeUvSphere(128, 64))});
    if (!quick) meshes.push_back({"1M", std::make_shared<const cg::Mesh>(cg::makeUvSphere(1024, 512))});
    const std::vector<int> sizes = quick ? std::vector<int>{512} : std::vector<int>{512, 1024};

    cg::raster::SoftwareRenderer software(module);
    cg::raster::Rasterizer rasterizer;  // for the split, with as many threads as the renderer's
    const char* lpThreads = std::getenv("LP_NUM_THREADS");
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());

    std::printf("# The software rasterizer against llvmpipe\n\n");
    std::printf("module: %s\n", moduleName.c_str());
    std::printf("software path: %d threads (rasterizer), %d (vertex stage)\n", rasterizer.threads(),
                cg::parallelism());
    std::printf("GL path: %s\n",
                gl.unavailable.empty() ? gl.description.c_str() : ("n/a (" + gl.unavailable + ")").c_str());
    std::printf("LP_NUM_THREADS: %s\n\n",
                lpThreads ? lpThreads : ("unset (llvmpipe then uses one thread per core: " + std::to_string(cores) + ")").c_str());
    std::printf(
        "A UV sphere filling about 85%% of the image's height, Phong shading, normalized Blinn-Phong (s = 200), one "
        "point light; milliseconds per frame, the median of %d after one untimed frame.\n\n"
        "- software: SoftwareRenderer::render(): the module's phongVertex per vertex, the rasterizer, the module's "
        "phongFragment per covered pixel, the image returned\n"
        "- llvmpipe render(): SceneRenderer::render(): a new float framebuffer, the draw, glFinish, glReadPixels of "
        "RGB float and the flip upright (the programs are compiled and the mesh uploaded in the untimed frame)\n"
        "- llvmpipe draw: SceneRenderer::draw() + glFinish into a framebuffer made once: no read-back\n"
        "- software / render(): like for like, both hand back an image (target ≤ 1); software / draw: against "
        "llvmpipe without its read-back while the software path keeps its own, the stricter test\n"
        "- FLIP: LDR-FLIP mean of the software image against llvmpipe's\n\n",
        frames);
    std::printf("| scene | image | triangles | software (ms) | llvmpipe render() (ms) | llvmpipe draw (ms) | "
                "software / render() | software / draw | FLIP |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");

    struct Row {
        std::string scene;
        int size = 0;
        size_t triangles = 0;
        double software = NAN;
        GlTiming gl;
        Split split;
        uint64_t fragments = 0;
        uint64_t culled = 0;
    };
    std::vector<Row> rows;
    for (const Mesh& m : meshes) {
        cg::Scene scene = makeScene(m.mesh);
        for (const int size : sizes) {
            scene.width = scene.height = size;
            Row row;
            row.scene = m.name;
            row.size = size;
            row.triangles = m.mesh->triangleCount();
            // The measurements take turns frame by frame, so that whatever else runs on the
            // machine meanwhile weighs on all of them alike; frame 0 of each is not timed (it
            // warms the caches and the thread pools up and, on the GL path, compiles the
            // programs, uploads the mesh and makes the framebuffer).
            cg::Image image;
            std::unique_ptr<cg::gl::Framebuffer> target;
            Phases phases(module.api(), rasterizer, scene);
            std::vector<double> sw, glRender, glDraw, vertex, setup, raster, shaded;
            for (int frame = 0; frame <= frames; ++frame) {
                auto record = [frame](std::vector<double>& list, Clock::time_point start) {
                    if (frame > 0) list.push_back(1e3 * cg::bench::secondsSince(start));
                };
                auto start = Clock::now();
                image = software.render(scene);
                record(sw, start);
                if (gl.renderer && gl.unavailable.empty()) {
                    try {
                        start = Clock::now();
                        row.gl.image = gl.renderer->render(scene);
                        record(glRender, start);
                        if (!target) target = std::make_unique<cg::gl::Framebuffer>(size, size);
                        const cg::Frame square = cg::makeFrame(scene, size, size);
                        start = Clock::now();
                        target->bind();
                        gl.renderer->draw(square);
                        glFinish();
                        record(glDraw, start);
                    } catch (const cg::Error& e) {  // a shader that does not compile, a framebuffer too large
                        gl.unavailable = e.what();
                        row.gl = GlTiming{};
                    }
                }
                phases.frame(frame > 0, vertex, setup, raster, shaded);
            }
            target.reset();
            row.software = median(sw);
            row.fragments = software.statistics().fragmentsShaded;
            row.culled = software.statistics().trianglesCulled;
            if (gl.unavailable.empty()) {
                row.gl.render = median(glRender);
                row.gl.draw = median(glDraw);
            }
            row.split.vertex = median(vertex);
            row.split.setup = median(setup);  // draw() of both frames, the same work
            row.split.raster = median(raster);
            row.split.shading = std::max(0.0, median(shaded) - row.split.raster);
            const std::string flip =
                row.gl.image.empty() ? "n/a" : std::to_string(cg::compareImages(image, row.gl.image).flipMean);
            std::printf("| %s | %d² | %zu | %s | %s | %s | %s | %s | %s |\n", row.scene.c_str(), size, row.triangles,
                        cg::bench::milliseconds(row.software).c_str(), cg::bench::milliseconds(row.gl.render).c_str(), cg::bench::milliseconds(row.gl.draw).c_str(),
                        ratio(row.software, row.gl.render).c_str(), ratio(row.software, row.gl.draw).c_str(),
                        flip.c_str());
            std::fflush(stdout);
            row.gl.image = {};
            rows.push_back(std::move(row));
        }
    }
    if (!gl.unavailable.empty() && gl.renderer) std::printf("\nnote: the GL path stopped: %s\n", gl.unavailable.c_str());

    std::printf(
        "\n## Where the software frame's time goes\n\nThe same frame again, phase by phase (medians of %d; the sum "
        "differs from render() by the noise and by render()'s own bookkeeping): the vertex stage (the module's "
        "phongVertex per vertex, on all threads), Rasterizer::draw() (near-plane clipping, the viewport, culling, "
        "triangle setup and binning into tiles), finish() with a constant fragment stage (edge functions, depth, "
        "perspective-correct interpolation of 6 attributes), and the shading: finish() with the module's "
        "phongFragment less finish() with the constant. Culled: back faces, zero-area and off-screen triangles (the "
        "rasterizer's statistics); from 3 radii away only a third of the sphere faces the camera.\n\n",
        frames);
    std::printf("| scene | image | vertex (ms) | setup + binning (ms) | raster + interpolation (ms) | shading (ms) | "
                "pixels shaded | shading ns per pixel (wall, all threads) | triangles culled |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const Row& r : rows) {
        std::printf("| %s | %d² | %s | %s | %s | %s | %llu | %.1f | %llu |\n", r.scene.c_str(), r.size,
                    cg::bench::milliseconds(r.split.vertex).c_str(), cg::bench::milliseconds(r.split.setup).c_str(), cg::bench::milliseconds(r.split.raster).c_str(),
                    cg::bench::milliseconds(r.split.shading).c_str(), static_cast<unsigned long long>(r.fragments),
                    1e6 * r.split.shading / static_cast<double>(std::max<uint64_t>(r.fragments, 1)),
                    static_cast<unsigned long long>(r.culled));
    }

    // One sentence a row: how it compares, and what takes most of the software frame (where
    // the software path is slower, that is what limits it).
    std::printf("\n## Reading\n\n");
    for (const Row& r : rows) {
        const Split& s = r.split;
        const double total = s.vertex + s.setup + s.raster + s.shading;
        const double front = static_cast<double>(r.triangles - std::min<uint64_t>(r.culled, r.triangles));
        const double perPixel = front / static_cast<double>(std::max<uint64_t>(r.fragments, 1));
        char setupWhy[256], shadingWhy[320];
        std::snprintf(setupWhy, sizeof setupWhy,
                      "triangle setup and binning, one triangle at a time (clipping, culling, fixed-point setup, "
                      "binning into tiles), for %.2f front-facing triangles per shaded pixel%s",
                      perPixel, perPixel > 0.5 ? ", most of which cover one pixel or none" : "");
        std::snprintf(shadingWhy, sizeof shadingWhy,
                      "the fragment stage, %.0f ns per shaded pixel on all threads: the module's phongFragment, scalar C++ called "
                      "through a function pointer per pixel (illuminate, evaluateBrdf, pow), where llvmpipe runs "
                      "JIT-compiled SIMD code over blocks of pixels",
                      1e6 * s.shading / static_cast<double>(std::max<uint64_t>(r.fragments, 1)));
        struct Part {
            double ms;
            std::string why;
        };
        const Part parts[] = {
            {s.vertex, "the vertex stage: the module's phongVertex called through a function pointer once per vertex, "
                       "scalar, where llvmpipe runs its JIT-compiled vertex shader in SIMD over several vertices at once"},
            {s.setup, setupWhy},
            {s.raster, "rasterization: edge functions, the depth test and 6 attributes interpolated per pixel"},
            {s.shading, shadingWhy},
        };
        const Part* top = &parts[0];
        for (const Part& p : parts) {
            if (p.ms > top->ms) top = &p;
        }
        const double toRender = r.software / r.gl.render, toDraw = r.software / r.gl.draw;
        std::printf("- %s at %d²: ", r.scene.c_str(), r.size);
        if (std::isnan(toRender)) {
            std::printf("no GL to compare with; the largest part of the software frame (%.0f%%) is %s.\n",
                        100.0 * top->ms / total, top->why.c_str());
        } else if (toRender > 1.0 || toDraw > 1.0) {
            std::printf("%.2f× llvmpipe's render() and %.2f× its draw alone; what holds the software path back is "
                        "%s (%.0f%% of its frame).\n",
                        toRender, toDraw, top->why.c_str(), 100.0 * top->ms / total);
        } else {
            std::printf("%.2f× llvmpipe's render() and %.2f× its draw alone, faster on both counts; the largest part "
                        "of the software frame (%.0f%%) is %s.\n",
                        toRender, toDraw, 100.0 * top->ms / total, top->why.c_str());
        }
    }

    for (const cg::TodoHit& todo : module.todos()) {
        std::printf("\nnote: %s:%d: CG_TODO(%s) was reached: %s is not implemented, its numbers mean nothing\n",
                    todo.file.c_str(), todo.line, todo.tag.c_str(), todo.function.c_str());
    }
    std::printf("\n(%.1f s in all)\n", cg::bench::secondsSince(startAll));
    gl.renderer.reset();  // the GL objects go before the context that owns them
    return 0;
}
