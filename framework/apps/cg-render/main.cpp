// cg-render: renders a scene file to a PNG, headlessly.
//
//   cg-render meshes/scenes/a1_sphere.json -o sphere.png
//   cg-render scene.json -o out.png --impl solution     (staff builds: the solutions)
//   cg-render scene.json -o out.png --path software     (the software rasterizer)
//   cg-render scene.json -o out.png --shader-dir DIR    (student shader files from DIR first)
#include "cg/course.h"
#include "cg/render.h"
#include "cg/runtime_config.h"
#include "cg/scene.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

int main(int argc, char** argv) {
    CLI::App app{"Renders a scene file to a PNG image, headlessly (OSMesa or EGL)."};
    std::string scenePath, output = "render.png", impl = "submission", backend = "auto", path = "gl", shaderDir;
    int width = 0, height = 0, threads = 0;
    bool affine = false, uber = false;
    app.add_option("scene", scenePath, "scene file (JSON, see meshes/scenes/README.md)")->required();
    app.add_option("-o,--output", output, "PNG file to write");
    app.add_option("--impl", impl,
                   "which implementation of the assignments: submission (the one this build was "
                   "configured with), solution, stubs");
    app.add_option("--path", path, "gl (your shaders, headless GL) or software (your C++ stages, the rasterizer)")
        ->check(CLI::IsMember({"gl", "software"}));
    app.add_option("--backend", backend, "headless GL: auto, osmesa, egl");
    app.add_option("--threads", threads, "software path: threads (0: all cores)");
    app.add_flag("--affine", affine, "software path: affine instead of perspective-correct interpolation (to see the difference)");
    app.add_flag("--uber", uber, "GL path: one shader that carries every model and light count, instead of one per scene");
    app.add_option("--shader-dir", shaderDir,
                   "GL path: read the student shader files (assignments/student-files.txt) from DIR first, "
                   "then from the implementation's folders");
    app.add_option("--width", width, "override the scene's image width");
    app.add_option("--height", height, "override the scene's image height");
    CLI11_PARSE(app, argc, argv);

    try {
        const cg::RuntimeConfig config = cg::RuntimeConfig::load();
        const cg::ModuleInfo& module = config.module(impl);
        cg::Scene scene = cg::loadScene(scenePath);
        if (width > 0) scene.width = width;
        if (height > 0) scene.height = height;

        cg::RenderSettings settings;
        settings.path = path == "software" ? cg::RenderPath::Software : cg::RenderPath::GL;
        settings.backend = cg::gl::parseBackend(backend);
        settings.shaders = cg::gl::shaderSearch(config, module, shaderDir);
        settings.specialize = !uber;
        settings.pipeline.threads = threads;
        settings.pipeline.interpolation =
            affine ? cg::raster::Interpolation::Affine : cg::raster::Interpolation::Perspective;
        const cg::CourseModule course = cg::CourseModule::load(module.library);

        const auto start = std::chrono::steady_clock::now();
        const cg::RenderResult result = cg::renderScene(scene, course, settings);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        cg::writePng(result.image, output);
        std::printf("%s: %dx%d, %zu objects, %.0f ms on %s\n", output.c_str(), scene.width, scene.height,
                    scene.objects.size(), ms, result.device.c_str());
        for (const cg::TodoHit& todo : result.todos) std::printf("note: %s\n", cg::describeTodo(todo).c_str());
    } catch (const cg::gl::ShaderError& e) {
        // Each line starts with file:line, as a compiler's do, for editors to jump to.
        std::fprintf(stderr, "cg-render: the shaders do not compile or link:\n%s\n", e.what());
        return 1;
    } catch (const cg::Error& e) {
        std::fprintf(stderr, "cg-render: %s\n", e.what());
        return 1;
    }
    return 0;
}
