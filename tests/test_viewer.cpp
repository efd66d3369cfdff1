// cg-view under Xvfb: what its window shows against cg-render's offscreen images of the
// same scene, side by side with one camera, and surviving a broken shader file (at the
// start and saved while it runs). Each test warns and passes where xvfb-run is missing.
#include "cg/image_compare.h"
#include "cg/runtime_config.h"
#include "cg/scene.h"
#include "material_match.h"
#include "test_support.h"
#include "viewer_support.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <thread>

namespace {

using cg::test::program;
using cg::test::run;
using cg::test::sourcePath;
using namespace cg::test::viewer;

cg::Image crop(const cg::Image& image, int x0, int width) {
    cg::Image part(width, image.height);
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < width; ++x) part.at(x, y) = image.at(x0 + x, y);
    }
    return part;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Waits until `file` contains `part` (or `seconds` pass); returns the file's text.
std::string waitFor(const std::string& file, const std::string& part, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    std::string text;
    while (std::chrono::steady_clock::now() < end) {
        text = cg::test::readText(file);
        if (contains(text, part)) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return text;
}

// A copy of the implementation's student shaders, for --shader-dir, and the line that
// phong.frag's error will be reported at once `breakPhong` has appended it.
std::string copyShaders(const std::string& dir) {
    const std::string from = sourcePath(implementation() == "solution" ? "solutions/shaders" : "assignments/shaders");
    const std::string to = dir + "/shaders";
    std::filesystem::copy(from, to, std::filesystem::copy_options::recursive);
    return to;
}

int breakPhong(const std::string& shaders) {
    const std::string file = shaders + "/phong.frag";
    std::string text = cg::test::readText(file);
    if (!text.empty() && text.back() != '\n') text += '\n';
    const int line = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
    cg::test::writeText(file, text + "vec3 broken = ;\n");
    return line;
}

// cg-view on the bunny with phong.frag broken (in a copy beside `shot`), a screenshot
// after five frames; `line` is the line its error names.
cg::test::CommandResult viewBrokenPhong(const std::string& shot, const std::string& size, int& line) {
    const std::string shaders = copyShaders(std::filesystem::path(shot).parent_path().string());
    line = breakPhong(shaders);
    return view(quoted(sourcePath("meshes/scenes/a3_bunny.json")) + " --impl " + implementation() + " --shader-dir " +
                quoted(shaders) + " --size " + size + " --frames 5 --screenshot " + quoted(shot));
}

}  // namespace

TEST_CASE("cg-view shows what cg-render renders, on both paths", "[viewer]") {
    if (!haveXvfb() || !haveHeadlessGl()) return;
    const std::string dir = cg::test::tempDir("viewer_matches_render");
    const std::string scene = sourcePath("meshes/scenes/a3_bunny.json");
    for (const std::string path : {"gl", "software"}) {
        const std::string shot = dir + "/view_" + path + ".png";
        const cg::test::CommandResult r = view(quoted(scene) + " --impl " + implementation() + " --path " + path +
                                         " --no-ui --size 256x256 --frames 3 --screenshot " + quoted(shot));
        INFO(r.output);
        REQUIRE(r.exitCode == 0);
        CHECK(contains(r.output, "wrote " + shot));
        requireSame(cg::readPng(shot), offscreen(scene, path, 256, 256, dir + "/render_" + path + ".png"), path);
    }
}

TEST_CASE("cg-view side by side: GL and software with one camera", "[viewer]") {
    if (!haveXvfb() || !haveHeadlessGl()) return;
    const std::string dir = cg::test::tempDir("viewer_side_by_side");
    const std::string scene = sourcePath("meshes/scenes/a3_shading_modes.json");
    const std::string shot = dir + "/view.png";
    const cg::test::CommandResult r = view(quoted(scene) + " --impl " + implementation() +
                                     " --compare path --no-ui --size 768x160 --frames 3 --screenshot " + quoted(shot));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    const cg::Image window = cg::readPng(shot);
    // Each half is 384x160, the scene's aspect (2.4:1), so each shows the scene's framing.
    REQUIRE(window.width == 768);
    requireSame(crop(window, 0, 384), offscreen(scene, "gl", 384, 160, dir + "/gl.png"), "left, GL");
    requireSame(crop(window, 384, 384), offscreen(scene, "software", 384, 160, dir + "/sw.png"), "right, software");
}

TEST_CASE("cg-view survives a shader that does not compile, naming file and line", "[viewer]") {
    if (!haveXvfb()) return;
    const std::string shot = cg::test::tempDir("viewer_broken_shader") + "/view.png";
    int line = 0;
    const cg::test::CommandResult r = viewBrokenPhong(shot, "640x360", line);
    INFO(r.output);
    CHECK(r.exitCode == 0);
    CHECK(contains(r.output, "phong.frag:" + std::to_string(line)));
    CHECK(std::filesystem::exists(shot));
}

TEST_CASE("cg-view hot reload: a broken save keeps the last good shader, a fixed one draws again", "[viewer]") {
    if (!haveXvfb()) return;
    const std::string dir = cg::test::tempDir("viewer_hot_reload");
    const std::string shaders = copyShaders(dir);
    const std::string good = cg::test::readText(shaders + "/phong.frag");
    const std::string log = dir + "/log.txt", rc = dir + "/rc.txt", pid = dir + "/pid.txt";
    // In the background, its pid in a file: the test edits the shader while it runs and
    // stops it with SIGTERM, which cg-view answers by finishing the frame and exiting 0.
    const std::string script = dir + "/run.sh";
    cg::test::writeText(script, "#!/bin/sh\n" + xvfb() + "sh -c 'echo $$ > " + pid + "; exec " +
                                    program("cg-view") + " " + sourcePath("meshes/scenes/a3_bunny.json") +
                                    " --impl " + implementation() + " --shader-dir " + shaders +
                                    " --size 320x240 --frames 100000' > " + log + " 2>&1\necho $? > " + rc + "\n");
    REQUIRE(run("sh " + quoted(script) + " > /dev/null 2>&1 &").exitCode == 0);

    std::string text = waitFor(log, "first frame drawn", 120);
    INFO(text);
    REQUIRE(contains(text, "first frame drawn"));
    // Past a full second, so the new modification time differs on every file system.
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    const int line = breakPhong(shaders);
    text = waitFor(log, "phong.frag:" + std::to_string(line), 60);
    CHECK(contains(text, "phong.frag:" + std::to_string(line)));
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    cg::test::writeText(shaders + "/phong.frag", good);
    text = waitFor(log, "draws again without errors", 60);
    CHECK(contains(text, "draws again without errors"));

    run("kill -TERM $(cat " + quoted(pid) + ")");
    const std::string status = waitFor(rc, "\n", 60);
    CHECK(status == "0\n");
}

// ---------------------------------------------------------------------------------------
// Assignment 4's panels: the plane of incidence (a measured table, the fit, the contract's
// model) and spherical harmonics, opened from the command line. The windows sit at fixed
// places over the views (the SH panel at the left, the plane of incidence after it), so
// each test counts pixels inside the panel it opened.

bool haveSolution() {
    if (implementation() == "solution") return true;
    WARN("skipped: this tree has no solutions/, so the panels' curves cannot be checked against them");
    return false;
}

// A pixel of the screenshot in 8-bit sRGB, as the window showed it.
glm::ivec3 shown(const cg::Image& image, int x, int y) {
    const glm::vec3 c = cg::srgbEncode(glm::clamp(image.at(x, y), 0.0f, 1.0f)) * 255.0f + 0.5f;
    return glm::ivec3(c);
}

// How many pixels of the rectangle [x0, x1) x [y0, y1) are within `tolerance` of `colour`
// in every channel (8-bit sRGB).
int countNear(const cg::Image& image, int x0, int y0, int x1, int y1, glm::ivec3 colour, int tolerance) {
    int count = 0;
    for (int y = y0; y < std::min(y1, image.height); ++y) {
        for (int x = x0; x < std::min(x1, image.width); ++x) {
            const glm::ivec3 d = glm::abs(shown(image, x, y) - colour);
            if (d.x <= tolerance && d.y <= tolerance && d.z <= tolerance) ++count;
        }
    }
    return count;
}

// The sky's blues: blue clearly above red, bright enough not to be the panel's background.
int countSky(const cg::Image& image, int x0, int y0, int x1, int y1) {
    int count = 0;
    for (int y = y0; y < std::min(y1, image.height); ++y) {
        for (int x = x0; x < std::min(x1, image.width); ++x) {
            const glm::ivec3 c = shown(image, x, y);
            if (c.z > 120 && c.z > c.x + 25) ++count;
        }
    }
    return count;
}

// The number after `label` on the line of `text` that starts with `lineStart`.
double numberAfter(const std::string& text, const std::string& lineStart, const std::string& label) {
    const size_t line = text.find(lineStart);
    REQUIRE(line != std::string::npos);
    const size_t at = text.find(label, line);
    REQUIRE(at != std::string::npos);
    REQUIRE(at < text.find('\n', line));
    return std::stod(text.substr(at + label.size()));
}

// The panels' rectangles in a 1280x720 window (the SH panel is about 350 wide, the plane
// of incidence about 450, each below the title line).
constexpr int kShLeft = 8, kShRight = 360, kPoiLeft = 376, kPoiRight = 830, kPanelTop = 28, kPanelBottom = 640;

const glm::ivec3 kMeasuredColour(235, 90, 80), kFittedColour(60, 205, 255), kContractColour(120, 220, 120);

TEST_CASE("cg-view's plane-of-incidence panel draws the table, the fitted model and the contract's", "[viewer]") {
    if (!haveXvfb() || !haveSolution()) return;
    const std::string dir = cg::test::tempDir("viewer_incidence");
    const std::string shot = dir + "/view.png";
    const std::string table = sourcePath("data/rough_gold.cgbrdf");
    const cg::test::CommandResult r =
        view(quoted(sourcePath("meshes/scenes/a3_bunny.json")) + " --impl solution --panel sh --panel poi --table " +
             quoted(table) + " --theta-i 30 --size 1280x720 --frames 3 --screenshot " + quoted(shot));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    // The fit ran on the solution's fitResidual and found the sample's roughness again:
    // cg-measure made rough_gold at m = 0.3 (its header says so).
    CHECK(contains(r.output, "fit cook-torrance to rough_gold (solution)"));
    CHECK(contains(r.output, "converged"));
    CHECK(numberAfter(r.output, "cg-view: fit cook-torrance", ", m ") == Approx(0.3).margin(0.03));
    const cg::Image image = cg::readPng(shot);
    REQUIRE(image.width == 1280);
    // Each of the three curves (and its legend line) is on screen.
    CHECK(countNear(image, kPoiLeft, kPanelTop, kPoiRight, kPanelBottom, kMeasuredColour, 30) > 150);
    CHECK(countNear(image, kPoiLeft, kPanelTop, kPoiRight, kPanelBottom, kFittedColour, 25) > 150);
    CHECK(countNear(image, kPoiLeft, kPanelTop, kPoiRight, kPanelBottom, kContractColour, 30) > 150);
}

TEST_CASE("cg-view's SH panel: the reconstruction and the irradiance at an order, against brute force", "[viewer]") {
    if (!haveXvfb() || !haveSolution()) return;
    const std::string dir = cg::test::tempDir("viewer_sh");
    struct Case {
        const char* environment;
        int order;
        double maxIrradianceRms;  // percent of the brute force's; what R&H's order-2 claim allows
    };
    for (const Case& c : {Case{"sky", 2, 1.0}, Case{"sun", 0, 100.0}, Case{"sun", 8, 1.0}}) {
        const std::string shot = dir + "/" + c.environment + std::to_string(c.order) + ".png";
        const cg::test::CommandResult r = view(quoted(sourcePath("meshes/scenes/a3_bunny.json")) +
                                               " --impl solution --panel sh --sh-environment " + c.environment +
                                               " --sh-order " + std::to_string(c.order) +
                                               " --size 1280x720 --frames 3 --screenshot " + quoted(shot));
        INFO(c.environment << " order " << c.order << ": " << r.output);
        REQUIRE(r.exitCode == 0);
        const std::string line = "cg-view: SH " + std::string(c.environment) + ", order " + std::to_string(c.order);
        const double rms = numberAfter(r.output, line, "irradiance RMS ");
        CHECK(rms < c.maxIrradianceRms);
        CHECK(rms > 0.0);  // brute force and SH are two computations: exactly equal would mean one is the other
        const cg::Image image = cg::readPng(shot);
        // The environment and its reconstruction: two 160x80 lat-long images, mostly sky
        // (the sun's order-8 ringing still leaves the sky's blue in the upper half).
        CHECK(countSky(image, kShLeft, kPanelTop, kShRight, kPanelBottom) > 3000);
    }
}

TEST_CASE("cg-view's A4 panels with the stubs: black images, the TODO lines, no crash", "[viewer]") {
    if (!haveXvfb()) return;
    const std::string dir = cg::test::tempDir("viewer_a4_stubs");
    const std::string shot = dir + "/view.png";
    const cg::test::CommandResult r =
        view(quoted(sourcePath("meshes/scenes/a3_bunny.json")) + " --impl stubs --panel sh --panel poi --table " +
             quoted(sourcePath("data/rough_gold.cgbrdf")) + " --sh-order 4 --size 1280x720 --frames 3 --screenshot " +
             quoted(shot));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    CHECK(contains(r.output, "wrote " + shot));
    // The stubs' zeros: nothing reconstructed, all the irradiance missing, and a fit that
    // stops at once without parameters to draw.
    CHECK(contains(r.output, "order 4 (stubs)"));
    CHECK(numberAfter(r.output, "cg-view: SH sky, order 4", "reconstruction RMS ") == Approx(100.0));
    CHECK(numberAfter(r.output, "cg-view: SH sky, order 4", "irradiance RMS ") == Approx(100.0));
    CHECK(contains(r.output, "fit cook-torrance to rough_gold (stubs)"));
    const cg::Image image = cg::readPng(shot);
    // The reconstruction (160x80) and the SH sphere (96x96) are exactly black; the
    // environment and the brute-force sphere, the framework's, are not.
    CHECK(countNear(image, kShLeft, kPanelTop, kShRight, kPanelBottom, glm::ivec3(0), 0) > 160 * 80 + 96 * 96 - 200);
    CHECK(countSky(image, kShLeft, kPanelTop, kShRight, kPanelBottom) > 1000);
    // The TODO lines, in their orange, in both panels (A4T3 in one, A4T1 and A4T2 in the other).
    CHECK(countNear(image, kShLeft, kPanelTop, kShRight, kPanelBottom, glm::ivec3(255, 150, 90), 20) > 100);
    CHECK(countNear(image, kPoiLeft, kPanelTop, kPoiRight, kPanelBottom, glm::ivec3(255, 150, 90), 20) > 100);
    // No fitted curve: the fit has nothing to draw.
    CHECK(countNear(image, kPoiLeft, kPanelTop, kPoiRight, kPanelBottom, kFittedColour, 25) < 20);
}

TEST_CASE("cg-view draws a measured material as cg-render does, on both paths", "[viewer]") {
    if (!haveXvfb() || !haveHeadlessGl() || !haveSolution()) return;
    const std::string dir = cg::test::tempDir("viewer_tabulated");
    const std::string scene = sourcePath("meshes/scenes/a4_measured_sphere.json");
    for (const std::string path : {"gl", "software"}) {
        const std::string shot = dir + "/view_" + path + ".png";
        const cg::test::CommandResult r = view(quoted(scene) + " --impl solution --path " + path +
                                               " --no-ui --size 256x256 --frames 3 --screenshot " + quoted(shot));
        INFO(r.output);
        REQUIRE(r.exitCode == 0);
        requireSame(cg::readPng(shot), offscreen(scene, path, 256, 256, dir + "/render_" + path + ".png"), path);
    }
}

// A material switched to "tabulated" without a table of its own gets the one --table
// names: the bunny is lit (not the black of a material without a table), on both paths.
TEST_CASE("cg-view switches a material to a measured table of data/", "[viewer]") {
    if (!haveXvfb() || !haveSolution()) return;
    const std::string dir = cg::test::tempDir("viewer_switch_tabulated");
    const std::string shot = dir + "/view.png";
    const cg::test::CommandResult r =
        view(quoted(sourcePath("meshes/scenes/a3_bunny.json")) +
             " --impl solution --model tabulated --table glossy_plastic --compare path --no-ui --size 512x256 "
             "--frames 3 --screenshot " + quoted(shot));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    const cg::Image image = cg::readPng(shot);
    // glossy_plastic is red (kd 0.6, 0.1, 0.1 under its clear coat): count red pixels per half.
    for (int half = 0; half < 2; ++half) {
        int red = 0;
        for (int y = 0; y < image.height; ++y) {
            for (int x = half * 256; x < half * 256 + 256; ++x) {
                const glm::ivec3 c = shown(image, x, y);
                if (c.x > 90 && c.x > c.y + 40 && c.x > c.z + 40) ++red;
            }
        }
        INFO((half == 0 ? "GL" : "software") << " half: " << red << " red pixels");
        CHECK(red > 2000);
    }
}

TEST_CASE("cg-view names a bad measured table and exits non-zero", "[viewer]") {
    if (!haveXvfb()) return;
    const std::string dir = cg::test::tempDir("viewer_bad_table");
    const std::string table = dir + "/broken.cgbrdf";
    cg::test::writeText(table, "CGBRDF 1\nnot json\n");
    const cg::test::CommandResult r =
        view(quoted(sourcePath("meshes/scenes/a3_bunny.json")) + " --panel poi --table " + quoted(table) + " --frames 1");
    INFO(r.output);
    CHECK(r.exitCode == 1);
    CHECK(contains(r.output, "broken.cgbrdf:2: "));
    const cg::test::CommandResult missing =
        view(quoted(sourcePath("meshes/scenes/a3_bunny.json")) + " --panel poi --table no_such_table --frames 1");
    INFO(missing.output);
    CHECK(missing.exitCode == 1);
    CHECK(contains(missing.output, "--table no_such_table: no such file, nor a table of data/"));
}

TEST_CASE("cg-view names a missing scene file and exits non-zero, without a window", "[viewer]") {
    // The scene is read before the window opens: no display needed for this message.
    const cg::test::CommandResult r = run(quoted(program("cg-view")) + " /no/such/scene.json");
    INFO(r.output);
    CHECK(r.exitCode == 1);
    CHECK(contains(r.output, "/no/such/scene.json"));
}

// The bars over the views (display.h): their opaque backgrounds, kTodoBarRgb and
// kErrorBarRgb there, are what these look for. At 1280x720 the views are x < 890 (the
// panel is 390 pixels wide).
namespace {
constexpr int kViewRight = 1280 - 390;
const glm::ivec3 kTodoBar(92, 52, 8), kErrorBar(96, 18, 18);
}  // namespace

TEST_CASE("panel shows an unimplemented stage's TODOs in the window, not with the solution", "[viewer]") {
    if (!haveXvfb() || !haveSolution()) return;
    const std::string dir = cg::test::tempDir("viewer_panel_todos");
    const std::string scene = quoted(sourcePath("meshes/scenes/a3_bunny.json"));
    const std::string stubs = dir + "/stubs.png", solution = dir + "/solution.png";
    cg::test::CommandResult r = view(scene + " --impl stubs --size 1280x720 --frames 3 --screenshot " + quoted(stubs));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    // The stubs meet A3's TODOs on the GL path (stdout names them too).
    CHECK(contains(r.output, "CG_TODO(A3G4)"));
    const cg::Image withTodos = cg::readPng(stubs);
    // A strip across the view under its label: at least the view's width times a few lines.
    CHECK(countNear(withTodos, 0, 20, kViewRight, 200, kTodoBar, 2) > kViewRight * 40);
    CHECK(countNear(withTodos, 0, 200, kViewRight, 720, kTodoBar, 2) == 0);
    r = view(scene + " --impl solution --size 1280x720 --frames 3 --screenshot " + quoted(solution));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    CHECK(countNear(cg::readPng(solution), 0, 0, kViewRight, 720, kTodoBar, 2) == 0);
}

TEST_CASE("panel puts a shader's compile error in a strip at the bottom, the view above it clear", "[viewer]") {
    if (!haveXvfb()) return;
    int line = 0;
    const std::string shot = cg::test::tempDir("viewer_panel_error_bar") + "/view.png";
    const cg::test::CommandResult r = viewBrokenPhong(shot, "1280x720", line);
    CHECK(contains(r.output, "phong.frag:" + std::to_string(line)));
    REQUIRE(std::filesystem::exists(shot));
    const cg::Image image = cg::readPng(shot);
    // One line high at the bottom, across the view; none of it above the last 40 rows.
    CHECK(countNear(image, 0, 680, kViewRight, 720, kErrorBar, 2) > kViewRight * 15);
    CHECK(countNear(image, 0, 0, kViewRight, 680, kErrorBar, 2) == 0);
}

TEST_CASE("panel offers only the parameters the model uses, and says mixed for mixed modes and models", "[viewer]") {
    if (!haveXvfb()) return;
    // The panel prints what it offers on stdout each time that changes.
    auto panelLine = [](const std::string& arguments) {
        const cg::test::CommandResult r = view(arguments + " --impl " + implementation() + " --size 1280x720 --frames 2");
        INFO(r.output);
        REQUIRE(r.exitCode == 0);
        const size_t at = r.output.find("cg-view: panel: ");
        REQUIRE(at != std::string::npos);
        return r.output.substr(at, r.output.find('\n', at) - at);
    };
    const std::string bunny = quoted(sourcePath("meshes/scenes/a3_bunny.json"));
    CHECK(panelLine(bunny + " --model phong") ==
          "cg-view: panel: object all objects (phong shading, phong); model phong; parameters kd, ks, shininess");
    CHECK(panelLine(bunny + " --model blinn-phong-normalized") ==
          "cg-view: panel: object all objects (phong shading, blinn-phong-normalized); model blinn-phong-normalized; "
          "parameters kd, ks, shininess");
    CHECK(panelLine(bunny + " --model cook-torrance") ==
          "cg-view: panel: object all objects (phong shading, cook-torrance); model cook-torrance; "
          "parameters kd, ks, roughness, eta, k");
    CHECK(panelLine(bunny + " --model ward") ==
          "cg-view: panel: object all objects (phong shading, ward); model ward; parameters kd, ks, alpha");
    CHECK(panelLine(bunny + " --model lambert") ==
          "cg-view: panel: object all objects (phong shading, lambert); model lambert; parameters kd");
    CHECK(panelLine(bunny + " --model tabulated") ==
          "cg-view: panel: object all objects (phong shading, tabulated); model tabulated; parameters table");
    // Three shading modes of one model; then five spheres of different models.
    CHECK(panelLine(quoted(sourcePath("meshes/scenes/a3_shading_modes.json"))) ==
          "cg-view: panel: object all objects (mixed); model blinn-phong; parameters kd, ks, shininess");
    CHECK(panelLine(quoted(sourcePath("meshes/scenes/a3_materials.json"))) ==
          "cg-view: panel: object all objects (mixed); model mixed; parameters none (mixed models)");
}

// Side by side of two models, each side with its own parameters (--right, --match): each
// half of the window is cg-render's image of the bunny with that side's material.
namespace {

// The bunny scene with its one material replaced, written into `dir` (the mesh's path
// made absolute: the copy lives elsewhere).
std::string bunnyWith(const std::string& dir, const std::string& name, cg::ReflectionModel model, const cg::Material& m) {
    nlohmann::json scene = nlohmann::json::parse(cg::test::readText(sourcePath("meshes/scenes/a3_bunny.json")));
    scene["objects"][0]["mesh"] = sourcePath("meshes/obj/bunny.obj");
    const auto rgb = [](glm::vec3 c) { return nlohmann::json::array({c.x, c.y, c.z}); };
    scene["materials"]["plastic"] = {{"model", cg::toString(model)}, {"ka", rgb(m.ka)},       {"kd", rgb(m.kd)},
                                     {"ks", rgb(m.ks)},              {"shininess", m.shininess}, {"roughness", m.roughness},
                                     {"eta", rgb(m.eta)},            {"k", rgb(m.k)}};
    const std::string path = dir + "/" + name + ".json";
    cg::test::writeText(path, scene.dump(2));
    return path;
}

// cg-view's two halves (256x256 each, the bunny's own size) for these arguments.
std::pair<cg::Image, cg::Image> halves(const std::string& dir, const std::string& name, const std::string& arguments) {
    const std::string shot = dir + "/" + name + ".png";
    const cg::test::CommandResult r =
        view(quoted(sourcePath("meshes/scenes/a3_bunny.json")) + " --impl " + implementation() + " --compare models " +
             arguments + " --no-ui --size 512x256 --frames 3 --screenshot " + quoted(shot));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    const cg::Image window = cg::readPng(shot);
    REQUIRE(window.width == 512);
    return {crop(window, 0, 256), crop(window, 256, 256)};
}

double flipMean(const cg::Image& a, const cg::Image& b) { return cg::compareImages(a, b).flipMean; }

}  // namespace

TEST_CASE("compare models: each side its own parameters, each half what cg-render renders of it", "[viewer]") {
    if (!haveXvfb() || !haveHeadlessGl()) return;
    const std::string dir = cg::test::tempDir("viewer_compare_params");
    const cg::SceneMaterial left = cg::loadScene(sourcePath("meshes/scenes/a3_bunny.json")).materials.front();
    const auto [leftHalf, rightHalf] = halves(dir, "view", "--compare-model cook-torrance --right ks=1,m=0.12,eta=2.2");
    requireSame(leftHalf, offscreen(sourcePath("meshes/scenes/a3_bunny.json"), "gl", 256, 256, dir + "/left.png"),
                "left, the scene's blinn-phong-normalized");
    // The right: the left's parameters (kd, ka) with --right's over them, in Cook-Torrance.
    cg::Material right = left.params;
    right.ks = glm::vec3(1.0f);
    right.roughness = 0.12f;
    right.eta = glm::vec3(2.2f);
    const std::string rightScene = bunnyWith(dir, "right", cg::ReflectionModel::CookTorrance, right);
    requireSame(rightHalf, offscreen(rightScene, "gl", 256, 256, dir + "/right.png"), "right, cook-torrance");
    // Two materials: the halves differ where the highlights are, by more than requireSame
    // lets two renders of one material differ.
    const cg::ImageComparison between = cg::compareImages(leftHalf, rightHalf);
    INFO("left against right: FLIP mean " << between.flipMean << ", max abs " << between.maxAbs);
    CHECK(between.flipMean > 0.01);
    CHECK(between.maxAbs > 0.1);
}

TEST_CASE("compare models --match: the left's material in Cook-Torrance, closer to it than a copy", "[viewer]") {
    if (!haveXvfb() || !haveHeadlessGl()) return;
    const std::string dir = cg::test::tempDir("viewer_compare_match");
    const cg::SceneMaterial left = cg::loadScene(sourcePath("meshes/scenes/a3_bunny.json")).materials.front();
    const auto [leftHalf, matched] = halves(dir, "match", "--compare-model cook-torrance --match");
    const cg::Material params = cg::view::matchMaterial(left.model, left.params, cg::ReflectionModel::CookTorrance);
    const std::string scene = bunnyWith(dir, "matched", cg::ReflectionModel::CookTorrance, params);
    requireSame(matched, offscreen(scene, "gl", 256, 256, dir + "/matched.png"), "right, matched cook-torrance");
    // The copy of the left's parameters (ks 0.2 as Cook-Torrance's scale of F ~ 0.04) shows
    // almost no highlight; the match shows the left's: it is the nearer picture of the two.
    const auto [leftAgain, copied] = halves(dir, "copy", "--compare-model cook-torrance");
    const double matchedFlip = flipMean(leftHalf, matched), copiedFlip = flipMean(leftAgain, copied);
    INFO("FLIP mean against the left: matched " << matchedFlip << ", copied " << copiedFlip);
    CHECK(matchedFlip > 0.0);
    CHECK(matchedFlip < 0.5 * copiedFlip);
}

TEST_CASE("compare models: --match and --right refused where they mean nothing, naming why", "[viewer]") {
    if (!haveXvfb()) return;
    const std::string bunny = quoted(sourcePath("meshes/scenes/a3_bunny.json")) + " --impl " + implementation();
    cg::test::CommandResult r = view(bunny + " --compare models --compare-model ward --match --frames 1");
    CHECK(r.exitCode == 1);
    CHECK(contains(r.output, "from blinn-phong-normalized to ward"));
    r = view(bunny + " --compare models --right gloss=1 --frames 1");
    CHECK(r.exitCode == 1);
    CHECK(contains(r.output, "--right gloss=1: no such parameter"));
    r = view(bunny + " --match --frames 1");
    CHECK(r.exitCode == 1);
    CHECK(contains(r.output, "need --compare models"));
}

// Item 8 of issue 14 (frame time): the GL path draws into the window's sRGB back buffer,
// not a float target and a present pass; the picture is the same to a rounding step of
// the 8-bit encoding. --orbit-demo turns the camera every frame, and --print-frame-time
// names each stage (bench/view_frame_time.sh reads that line; its figures are not tested).
TEST_CASE("cg-view draws the GL path into the window as through a float target, and prints its frame stages", "[viewer]") {
    if (!haveXvfb()) return;
    const std::string dir = cg::test::tempDir("viewer_direct");
    const std::string bunny = quoted(sourcePath("meshes/scenes/a3_bunny.json")) + " --impl " + implementation() +
                              " --shading phong --no-ui --size 480x270 --frames 8 --print-frame-time";
    const cg::test::CommandResult direct = view(bunny + " --orbit-demo 5 --screenshot " + quoted(dir + "/direct.png"));
    INFO(direct.output);
    REQUIRE(direct.exitCode == 0);
    const cg::test::CommandResult floatTarget =
        run("CG_VIEW_FLOAT_TARGET=1 " + xvfb() + quoted(program("cg-view")) + " " + bunny +
            " --orbit-demo 5 --screenshot " + quoted(dir + "/float.png"));
    INFO(floatTarget.output);
    REQUIRE(floatTarget.exitCode == 0);
    const cg::test::CommandResult still = view(bunny + " --screenshot " + quoted(dir + "/still.png"));
    REQUIRE(still.exitCode == 0);
    for (const char* stage : {"input", "prepare", "scene", "present", "panel", "ui", "readback", "swap", "other"}) {
        CHECK(contains(direct.output, std::string(stage) + " "));
    }
    CHECK(contains(direct.output, "frame stages (ms, mean/p95): input "));
    CHECK(contains(floatTarget.output, "GL views drawn through a float target"));
    // Xvfb's GLX visuals offer sRGB; a server without one keeps the float target.
    if (!contains(direct.output, "GL views drawn into the window")) {
        WARN("this X server offers no sRGB-capable visual: both runs drew through the float target");
    }

    const cg::Image a = cg::readPng(dir + "/direct.png"), b = cg::readPng(dir + "/float.png");
    const cg::Image c = cg::readPng(dir + "/still.png");
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    int worst = 0;
    size_t differing = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        const glm::vec3 x = cg::srgbEncode(a.pixels[i]) * 255.0f, y = cg::srgbEncode(b.pixels[i]) * 255.0f;
        int d = 0;
        for (int k = 0; k < 3; ++k) d = std::max(d, static_cast<int>(std::lround(std::abs(x[k] - y[k]))));
        worst = std::max(worst, d);
        differing += d > 0 ? 1 : 0;
    }
    INFO("pixels that differ: " << differing << " of " << a.pixels.size());
    CHECK(worst <= 1);
    // Turned by 40 degrees (5 a frame, 8 frames), the bunny is elsewhere in the picture.
    CHECK(cg::compareImages(a, c).maxAbs > 0.1);
}

// The panel under XTest (Python's ctypes, as the --demo paging test): "edit: right", then
// "match left", then M, each awaited by the line cg-view prints for it (no fixed waits: a
// loaded machine only makes it slower), with a screenshot (P) after each step.
TEST_CASE("compare models: the panel edits the side picked, and the other side stays as it was", "[viewer]") {
    if (!haveXvfb() || cg::test::run("python3 -c \"import ctypes; ctypes.CDLL('libXtst.so.6')\"").exitCode != 0) {
        WARN("skipped: needs python3 and libXtst to click in cg-view");
        return;
    }
    const std::string dir = cg::test::tempDir("viewer_compare_edit");
    // The panel's rows at 1280x720 (panel.cpp): "edit:  o left  o right  [match left]".
    cg::test::writeText(dir + "/clicks.py", R"(import ctypes, time
x11 = ctypes.CDLL("libX11.so.6"); xt = ctypes.CDLL("libXtst.so.6")
x11.XOpenDisplay.restype = ctypes.c_void_p
x11.XKeysymToKeycode.argtypes = [ctypes.c_void_p, ctypes.c_ulong]
x11.XFlush.argtypes = [ctypes.c_void_p]
xt.XTestFakeKeyEvent.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_ulong]
xt.XTestFakeButtonEvent.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_ulong]
xt.XTestFakeMotionEvent.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_ulong]
d = x11.XOpenDisplay(None)
def wait(text):
    end = time.time() + 120
    while time.time() < end and open("out.txt").read().count(text) == 0: time.sleep(0.05)
def click(x, y, then):
    xt.XTestFakeMotionEvent(d, -1, x, y, 0); x11.XFlush(d); time.sleep(0.1)
    xt.XTestFakeButtonEvent(d, 1, 1, 0); x11.XFlush(d); time.sleep(0.1)
    xt.XTestFakeButtonEvent(d, 1, 0, 0); x11.XFlush(d); wait(then)
def key(sym, then=None):
    xt.XTestFakeMotionEvent(d, -1, 300, 400, 0); x11.XFlush(d); time.sleep(0.1)
    code = x11.XKeysymToKeycode(d, sym)
    xt.XTestFakeKeyEvent(d, code, 1, 0); x11.XFlush(d); time.sleep(0.1)
    xt.XTestFakeKeyEvent(d, code, 0, 0); x11.XFlush(d)
    if then: wait(then)
wait("first frame drawn")
key(ord("p"), "wrote cg-view-1.png")
click(1010, 139, "edit right;")
click(1105, 139, "right matched to the left")
key(ord("p"), "wrote cg-view-2.png")
key(ord("m"), "model ward;")
key(ord("p"), "wrote cg-view-3.png")
key(0xff1b)  # Escape: the window closes
)");
    cg::test::writeText(dir + "/run.sh", "cd " + quoted(dir) + "\n" + quoted(program("cg-view")) + " " +
                                             quoted(sourcePath("meshes/scenes/a3_bunny.json")) + " --impl " +
                                             implementation() +
                                             " --compare models --compare-model cook-torrance > out.txt 2>&1 &\n"
                                             "viewer=$!\npython3 clicks.py\nsleep 1\n"
                                             "kill $viewer 2>/dev/null && echo 'cg-view still running'\nwait $viewer\n");
    const cg::test::CommandResult r =
        run("timeout 300 " + xvfb("1280x720x24") + "bash " + quoted(dir + "/run.sh"));
    const std::string out = cg::test::readText(dir + "/out.txt");
    INFO(r.output << out);
    CHECK(r.output.find("still running") == std::string::npos);
    // The panel edits the left, then the right; M turned the right's model, not the left's.
    CHECK(contains(out, "cg-view: panel: edit left; object all objects (phong shading, blinn-phong-normalized)"));
    CHECK(contains(out, "cg-view: panel: edit right; object all objects (phong shading, cook-torrance)"));
    CHECK(contains(out, "cg-view: right matched to the left: cook-torrance ks 1  m 0.18  eta 2.62  k 0"));
    CHECK(contains(out, "cg-view: panel: edit right; object all objects (phong shading, ward); model ward"));
    REQUIRE(std::filesystem::exists(dir + "/cg-view-3.png"));
    const cg::Image copied = cg::readPng(dir + "/cg-view-1.png"), matched = cg::readPng(dir + "/cg-view-2.png"),
                    ward = cg::readPng(dir + "/cg-view-3.png");
    // The views are 445 pixels wide each (the panel: 390); below the labels (40 rows).
    const auto view = [](const cg::Image& shot, int side) {
        cg::Image part(445, 680);
        for (int y = 0; y < 680; ++y) {
            for (int x = 0; x < 445; ++x) part.at(x, y) = shot.at(side * 445 + x, 40 + y);
        }
        return part;
    };
    CHECK(cg::compareImages(view(copied, 0), view(ward, 0)).maxAbs == 0.0);   // the left, never edited
    CHECK(cg::compareImages(view(copied, 1), view(matched, 1)).maxAbs > 0.1);  // the match's highlight
    CHECK(cg::compareImages(view(matched, 1), view(ward, 1)).maxAbs > 0.1);    // Ward's
}
