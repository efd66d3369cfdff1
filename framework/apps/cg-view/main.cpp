// cg-view: the live viewer. A scene file in a window; the reflection model, the shading
// mode, the path and the material switched and dragged live; two views side by side;
// the student's shaders recompiled when saved; BRDF plots.
//
//   cg-view meshes/scenes/a3_bunny.json
//   cg-view meshes/scenes/a3_bunny.json --compare impl          (staff: submission | solution)
//   cg-view meshes/scenes/a3_bunny.json --compare models --compare-model cook-torrance --match
//                                   (each side its own parameters: the same material in two models)
//   cg-view scene.json --frames 30 --screenshot view.png         (scripted: 30 frames, a PNG)
//   cg-view scene.json --frames 300 --print-frame-time --no-ui   (frame time)
//   cg-view meshes/scenes/a4_measured_sphere.json --panel poi --panel sh --sh-order 2
//                                   (assignment 4: the plane of incidence, SH at order 2)
//   cg-view --demo                  (the slide scenes of meshes/scenes/demos.json; PageDown, PageUp)
#include "app.h"
#include "demo_list.h"

#include "cg/error.h"

#include <CLI/CLI.hpp>
#include <csignal>
#include <filesystem>
#include <cstdio>

int main(int argc, char** argv) {
    CLI::App cli{"The live viewer: a scene in a window, models, shading modes and parameters switched live."};
    cg::view::Options o;
    std::string size;
    cli.add_option("scene", o.scenePath, "scene file (JSON, see meshes/scenes/README.md); with --demo, a demo list");
    int demoStart = 1;
    cli.add_flag("--demo", o.demo, "step through the slide scenes (meshes/scenes/demos.json, or the list given): PageDown, PageUp");
    cli.add_option("--demo-start", demoStart, "with --demo: the demo shown first, from 1")->check(CLI::PositiveNumber);
    cli.add_option("--impl", o.impl, "implementation: submission (this build's), solution, stubs");
    cli.add_option("--path", o.path, "gl (the shaders) or software (the C++ stages, the rasterizer)")
        ->check(CLI::IsMember({"gl", "software"}));
    cli.add_option("--compare", o.compare,
                   "side by side: none, models (--compare-model on the right), impl (--compare-impl on the "
                   "right), path (GL | software)")
        ->check(CLI::IsMember({"none", "models", "impl", "path"}));
    cli.add_option("--compare-model", o.compareModel, "the right view's reflection model (--compare models)");
    cli.add_option("--right", o.rightParams,
                   "--compare models: the right view's own parameters, after --match, e.g. ks=1,m=0.2,eta=1.5 "
                   "(ka, kd, ks, eta, k: a number or r:g:b; shininess or n, roughness or m; alpha: x or x:y)");
    cli.add_flag("--match", o.match,
                 "--compare models: the right view's material the left's in the right's model (the same highlight "
                 "width and specular albedo: Blinn-Phong n <-> Beckmann m = sqrt(2/(n+2)); the panel's \"match left\")");
    cli.add_option("--compare-impl", o.compareImpl, "the right view's implementation (--compare impl)");
    cli.add_option("--shader-dir", o.shaderDir,
                   "a folder searched first for the student shader files (e.g. a copy of assignments/shaders)");
    cli.add_option("--model", o.model, "every material's reflection model at the start (lambert, phong, ...)");
    cli.add_option("--shading", o.shading, "every object's shading mode at the start (flat, gouraud, phong)");
    cli.add_option("--size", size, "window size, WIDTHxHEIGHT (default 1280x720), or scene: the scene's image size");
    cli.add_option("--threads", o.threads, "software path: threads (0: all cores)");
    cli.add_flag("--no-ui", o.noUi, "no panel, no labels: only the 3D view (H shows the panel)");
    cli.add_option("--frames", o.frames, "quit after this many frames (scripted use)");
    cli.add_option("--screenshot", o.screenshot,
                   "with --frames: save the window after the last frame as this PNG; with --demo, a folder that "
                   "gets one PNG per slide (named after its scene), every slide shown once in order");
    cli.add_flag("--print-frame-time,--benchmark", o.printFrameTime,
                 "print the mean and 95th percentile frame time at the end, and each stage's");
    cli.add_option("--orbit-demo", o.orbitDegrees,
                   "turn the camera this many degrees about its target every frame (a frame-time bench "
                   "where every frame differs)");
    cli.add_option("--panel", o.panels,
                   "open a panel at the start (repeatable): poi (a measured table in the plane of incidence, "
                   "with the fitted and the contract's model: A4T1, A4T2), sh (spherical harmonics, A4T3), lobe3d (f_r cos "
                   "theta over the hemisphere, the selected material's), profile (the brightness along a row of the view "
                   "and a lateral-inhibition model of it: the Mach bands of slide 59)")
        ->check(CLI::IsMember({"poi", "sh", "lobe3d", "profile"}));
    cli.add_flag("--affine", o.affine,
                 "the software path interpolates affinely in screen space, not perspective-correct (slide 59; "
                 "A toggles it)");
    cli.add_option("--table", o.table, "the measured table shown first: a name in data/ (rough_gold) or a .cgbrdf file");
    cli.add_option("--theta-i", o.thetaI, "the plane-of-incidence panel's light angle, 0 to 89 degrees")
        ->check(CLI::Range(0.0f, 89.0f));
    cli.add_option("--fit-model", o.fitModel, "the plane-of-incidence panel's fitted model: blinn-phong, cook-torrance")
        ->check(CLI::IsMember({"blinn-phong", "cook-torrance"}));
    cli.add_option("--sh-order", o.shOrder, "the SH panel's order at the start, 0 to 8")->check(CLI::Range(0, 8));
    cli.add_option("--sh-environment", o.shEnvironment, "the SH panel's environment: sky, or sun (the sky and a small sun)")
        ->check(CLI::IsMember({"sky", "sun"}));
    CLI11_PARSE(cli, argc, argv);
    if (o.scenePath.empty() && !o.demo) {
        std::fprintf(stderr, "cg-view: a scene file is required (or --demo)\n");
        return 2;
    }
    if (size == "scene") {
        o.width = o.height = 0;
    } else if (!size.empty() && std::sscanf(size.c_str(), "%dx%d", &o.width, &o.height) != 2) {
        std::fprintf(stderr, "cg-view: --size %s: expected WIDTHxHEIGHT, e.g. 1280x720, or scene\n", size.c_str());
        return 2;
    } else if (o.width <= 0 || o.height <= 0 || o.width > 16384 || o.height > 16384) {
        std::fprintf(stderr, "cg-view: --size %dx%d: out of range\n", o.width, o.height);
        return 2;
    }
    if (!o.screenshot.empty() && o.frames <= 0) o.frames = 1;
    // SIGTERM or Ctrl-C ends the loop after the frame (frame times printed, exit 0), so
    // scripts and tests can stop a viewer they started without --frames.
    std::signal(SIGTERM, cg::view::requestStop);
    std::signal(SIGINT, cg::view::requestStop);
    try {
        if (!o.demo) {
            cg::view::App app(o);
            return app.run();
        }
        const std::vector<cg::view::Demo> demos =
            cg::view::loadDemoList(o.scenePath.empty() ? cg::view::defaultDemoList() : o.scenePath);
        const int count = static_cast<int>(demos.size());
        // The command line's options hold on every slide; a demo adds its own panels and
        // may ask for the software path or affine interpolation, for its slide only.
        const cg::view::Options common = o;
        const bool exporting = !o.screenshot.empty();
        if (exporting) std::filesystem::create_directories(o.screenshot);
        if (demoStart > count) {
            std::fprintf(stderr, "cg-view: --demo-start %d: the list has %d demos\n", demoStart, count);
            return 2;
        }
        // Each scene gets a fresh App (and window): a scene's state, its tables and its
        // compiled shaders belong to it, and nothing carries over between slides.
        for (int index = demoStart - 1;;) {
            const cg::view::Demo& demo = demos[static_cast<size_t>(index)];
            std::printf("demo %d/%d, slide %s: %s\n  %s\n", index + 1, count, demo.slides.c_str(),
                        demo.caption.c_str(), demo.scene.c_str());
            std::fflush(stdout);
            cg::view::Options slide = common;
            slide.scenePath = demo.scene;
            slide.caption = "slide " + demo.slides + ": " + demo.caption + "   (PageDown: next, PageUp: previous)";
            slide.panels.insert(slide.panels.end(), demo.panels.begin(), demo.panels.end());
            if (demo.affine) slide.affine = true;
            if (!demo.path.empty()) slide.path = demo.path;
            // Exporting the slides: each one's screenshot in the folder, then the next,
            // the list once through from --demo-start.
            if (exporting) {
                slide.screenshot = (std::filesystem::path(o.screenshot) /
                                    (std::filesystem::path(demo.scene).stem().string() + ".png")).string();
            }
            cg::view::App app(slide);
            const int status = app.run();
            if (exporting) {
                if (status != 0 || index + 1 == count) return status;
                ++index;
                continue;
            }
            if (app.demoStep() == 0) return status;
            index = cg::view::stepDemo(index, app.demoStep(), count);
        }
    } catch (const cg::Error& e) {
        std::fprintf(stderr, "cg-view: %s\n", e.what());
        return 1;
    }
}
