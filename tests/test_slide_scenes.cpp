// The lecture demo's slide scenes (meshes/scenes/demos.json, cg-view --demo): every demo
// names a scene that loads, is listed in meshes/scenes/README.md, and renders alike on
// both paths with the solution; the artefact each slide scene is there to show is in its
// image (read at pixels computed from the scene's camera, noted at each check).
#include "../framework/apps/cg-view/demo_list.h"

#include "cg/course.h"
#include "cg/error.h"
#include "cg/gl/renderer.h"
#include "cg/image_compare.h"
#include "cg/render.h"
#include "cg/runtime_config.h"
#include "cg/scene.h"
#include "test_support.h"
#include "viewer_support.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>

namespace {

cg::RuntimeConfig config() {
    return cg::RuntimeConfig::loadFile(std::string(CG_TEST_BINARY_DIR) + "/cg-config.json");
}

std::vector<cg::view::Demo> demos() {
    return cg::view::loadDemoList(cg::test::sourcePath("meshes/scenes/demos.json"));
}

// The solution module, or none (and a warning) where this tree has no solutions/ (a
// student release): the scenes show the artefacts of correct shading.
std::unique_ptr<cg::CourseModule> loadSolution(const cg::RuntimeConfig& c) {
    if (!c.hasModule("solution")) {
        WARN("skipped: no solutions/ in this tree");
        return nullptr;
    }
    return std::make_unique<cg::CourseModule>(cg::CourseModule::load(c.module("solution").library));
}

cg::RenderSettings softwarePath() {
    cg::RenderSettings software;
    software.path = cg::RenderPath::Software;
    return software;
}

// The solution's software render of a slide scene; false where there is no solution.
bool softwareRender(const std::string& name, cg::Image& image) {
    const std::unique_ptr<cg::CourseModule> solution = loadSolution(config());
    if (!solution) return false;
    image = cg::renderScene(cg::loadScene(cg::test::sourcePath("meshes/scenes/" + name)), *solution, softwarePath()).image;
    return true;
}

float grey(const cg::Image& image, int x, int y) {
    const glm::vec3 c = image.at(x, y);
    return (c.r + c.g + c.b) / 3.0f;
}

}  // namespace

TEST_CASE("every demo names a scene that loads and that the scenes README lists", "[slides]") {
    const std::vector<cg::view::Demo> list = demos();
    REQUIRE(list.size() >= 7);
    const std::string readme = cg::test::readText(cg::test::sourcePath("meshes/scenes/README.md"));
    std::set<std::string> named;
    for (const cg::view::Demo& demo : list) {
        INFO(demo.scene);
        const std::string file = std::filesystem::path(demo.scene).filename().string();
        named.insert(file);
        CHECK_NOTHROW(cg::loadScene(demo.scene));
        CHECK_FALSE(demo.slides.empty());
        CHECK_FALSE(demo.caption.empty());
        CHECK(readme.find("`" + file + "`") != std::string::npos);
    }
    // A slide scene left out of the list would never be shown in the lecture.
    for (const auto& entry : std::filesystem::directory_iterator(cg::test::sourcePath("meshes/scenes"))) {
        const std::string file = entry.path().filename().string();
        if (file.rfind("slide_", 0) == 0 && entry.path().extension() == ".json") {
            INFO(file);
            CHECK(named.count(file) == 1);
        }
    }
}

TEST_CASE("a bad demo list names the file and the key", "[slides]") {
    const std::string dir = cg::test::tempDir("slide_demo_list");
    cg::test::writeText(dir + "/demos.json", R"({"demos": [{"scene": "missing.json", "slides": "59", "caption": "x"}]})");
    CHECK_THROWS_WITH(cg::view::loadDemoList(dir + "/demos.json"),
                      Catch::Contains("demos.json") && Catch::Contains("demos[0].scene") && Catch::Contains("missing.json"));
    cg::test::writeText(dir + "/typo.json", R"({"demos": [{"scene": "a.json", "slide": "59", "caption": "x"}]})");
    CHECK_THROWS_WITH(cg::view::loadDemoList(dir + "/typo.json"), Catch::Contains("slide"));
    cg::test::writeText(dir + "/empty.json", R"({"demos": []})");
    CHECK_THROWS_WITH(cg::view::loadDemoList(dir + "/empty.json"), Catch::Contains("non-empty"));
}

TEST_CASE("paging through the demos wraps around at both ends", "[slides]") {
    CHECK(cg::view::stepDemo(0, 1, 7) == 1);
    CHECK(cg::view::stepDemo(6, 1, 7) == 0);
    CHECK(cg::view::stepDemo(0, -1, 7) == 6);
    CHECK(cg::view::stepDemo(3, -1, 7) == 2);
}

// The bound of tests/test_pipeline.cpp: both paths rasterize by the same rules and differ
// by float rounding in the shading.
TEST_CASE("the software and GL renders of every demo scene agree", "[slides][gl]") {
    std::string why;
    if (!cg::test::headlessGl(&why)) {
        WARN("skipped: " << why);
        return;
    }
    const cg::RuntimeConfig c = config();
    const std::unique_ptr<cg::CourseModule> solution = loadSolution(c);
    if (!solution) return;
    cg::RenderSettings gl;
    gl.shaders = cg::gl::shaderSearch(c, c.module("solution"));
    for (const cg::view::Demo& demo : demos()) {
        INFO(demo.scene);
        const cg::Scene scene = cg::loadScene(demo.scene);
        const cg::ImageComparison cmp =
            cg::compareImages(cg::quantizeLikePng(cg::renderScene(scene, *solution, softwarePath()).image),
                              cg::quantizeLikePng(cg::renderScene(scene, *solution, gl).image));
        CHECK(cmp.flipMean < 0.002);
        CHECK(cmp.rmse < 0.002);
    }
}

// slide_tjunction.json: camera at z = 7.5, fov 40, 320 x 320, so 58.6 px per unit about
// the centre (160, 160). The edge x = 0 is column 160; the T-vertices are at y = +1.25
// (Gouraud, row 87) and y = -1.25 (Phong, row 233).
TEST_CASE("the T-junction scene's Gouraud copy jumps across the edge and its Phong copy does not", "[slides]") {
    cg::Image image;
    if (!softwareRender("slide_tjunction.json", image)) return;
    const float gouraudLeft = grey(image, 156, 87), gouraudRight = grey(image, 164, 87);
    const float phongLeft = grey(image, 156, 233), phongRight = grey(image, 164, 233);
    INFO("Gouraud " << gouraudLeft << " | " << gouraudRight << ", Phong " << phongLeft << " | " << phongRight);
    CHECK(gouraudRight > 3.0f * gouraudLeft);
    CHECK(std::abs(phongRight - phongLeft) < 0.1f * phongRight);
}

// slide_orientation.json: camera at z = 6.5, fov 28, 400 x 200: 61.7 px per unit; the
// quads' centres (x = -1.3, +1.3) are at columns 120 and 280, row 100. The left quad's
// centre lies on the diagonal through its bright corner, the right one's on the other.
TEST_CASE("the orientation scene's two copies of one quad shade differently", "[slides]") {
    cg::Image image;
    if (!softwareRender("slide_orientation.json", image)) return;
    const float left = grey(image, 120, 100), right = grey(image, 280, 100);
    INFO("centres " << left << ", " << right);
    CHECK(left > 1.5f * right);
}

// slide_moon.json: camera at z = 6, fov 28, 320 x 160: 53.5 px per unit; the spheres
// (radius 1) are centred at columns 93 and 227, row 80, their outlines about 57 px out
// (perspective); 48 px out the Lambertian one, lit from the camera, sees cos theta < 0.6.
TEST_CASE("the moon scene's Lambertian sphere darkens to its rim and the self-luminous one is flat", "[slides]") {
    cg::Image image;
    if (!softwareRender("slide_moon.json", image)) return;
    const float lambertCentre = grey(image, 93, 80), lambertRim = grey(image, 93 - 48, 80);
    const float glowCentre = grey(image, 227, 80), glowRim = grey(image, 227 + 48, 80);
    INFO("Lambertian " << lambertCentre << " to " << lambertRim << ", self-luminous " << glowCentre << " to " << glowRim);
    CHECK(lambertRim < 0.6f * lambertCentre);
    CHECK(std::abs(glowRim - glowCentre) < 1e-4f);
    CHECK(glowCentre > 0.3f);
}

// slide_fresnel.json: the two floors are mirror images about the image's centre column
// (160), the background alike on both sides, so a row's left half against its right half
// compares the floors. Row 100 is the far part of the floors, seen near grazing.
TEST_CASE("the Fresnel scene's Cook-Torrance floor shines at grazing and the Blinn-Phong one does not", "[slides]") {
    cg::Image image;
    if (!softwareRender("slide_fresnel.json", image)) return;
    float left = 0.0f, right = 0.0f;
    for (int x = 0; x < 160; ++x) {
        left += grey(image, x, 100);
        right += grey(image, 319 - x, 100);
    }
    INFO("row 100: left half " << left / 160 << ", right half " << right / 160);
    CHECK(left > 2.0f * right);
}

// cg-view --demo under Xvfb, keys sent through XTest (Python's ctypes: no xdotool needed):
// PageDown twice, PageUp three times (past the first: it wraps to the last), Escape. Each
// step prints its demo line, so the order of the lines is the order of the slides shown.
// Labelled slow: it waits for seven windows (about 33 s), and the stepping logic it drives
// is covered in the quick suite by "paging through the demos wraps around at both ends".
TEST_CASE("cg-view --demo pages forward and back with PageDown and PageUp", "[slides][viewer][slow]") {
    if (cg::test::run("command -v xvfb-run && command -v python3").exitCode != 0 ||
        cg::test::run("python3 -c \"import ctypes; ctypes.CDLL('libXtst.so.6')\"").exitCode != 0) {
        WARN("skipped: needs xvfb-run, python3 and libXtst to press keys in cg-view");
        return;
    }
    if (!std::filesystem::exists(cg::test::program("cg-view"))) {
        WARN("skipped: cg-view is not built here (it needs GLFW and Dear ImGui)");
        return;
    }
    const std::string dir = cg::test::tempDir("slide_demo_keys");
    cg::test::writeText(dir + "/keys.py", R"(import ctypes, sys, time
x11 = ctypes.CDLL("libX11.so.6"); xt = ctypes.CDLL("libXtst.so.6")
x11.XOpenDisplay.restype = ctypes.c_void_p
x11.XKeysymToKeycode.argtypes = [ctypes.c_void_p, ctypes.c_ulong]
x11.XFlush.argtypes = [ctypes.c_void_p]
xt.XTestFakeKeyEvent.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_ulong]
xt.XTestFakeMotionEvent.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_ulong]
d = x11.XOpenDisplay(None)
xt.XTestFakeMotionEvent(d, -1, 200, 200, 0); x11.XFlush(d)  # over the window: it gets the keys
for sym in [0xff56, 0xff56, 0xff55, 0xff55, 0xff55, 0xff1b]:  # PageDown, PageUp, Escape
    time.sleep(4)  # a fresh window per slide: wait until it polls its keys
    code = x11.XKeysymToKeycode(d, sym)
    xt.XTestFakeKeyEvent(d, code, 1, 0); x11.XFlush(d); time.sleep(0.3)
    xt.XTestFakeKeyEvent(d, code, 0, 0); x11.XFlush(d)
)");
    cg::test::writeText(dir + "/run.sh", cg::test::program("cg-view") + " --demo --impl " +
                                             (config().hasModule("solution") ? "solution" : "submission") +
                                             " --size 640x400 > " + dir + "/out.txt 2>&1 &\n"
                                             "viewer=$!\nsleep 2\npython3 " + dir + "/keys.py\nsleep 3\n"
                                             "kill $viewer 2>/dev/null && echo 'cg-view still running'\nwait $viewer\n");
    const cg::test::CommandResult r =
        cg::test::run("timeout 90 " + cg::test::viewer::xvfb("1280x800x24") + "bash " + dir + "/run.sh 2>&1");
    INFO(r.output);
    const std::string out = cg::test::readText(dir + "/out.txt");
    INFO(out);
    CHECK(r.exitCode == 0);
    CHECK(r.output.find("still running") == std::string::npos);
    std::vector<std::string> shown;
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("demo ", 0) == 0) shown.push_back(line.substr(5, line.find(',') - 5));
    }
    const std::string last = std::to_string(demos().size());
    CHECK(shown == std::vector<std::string>{"1/" + last, "2/" + last, "3/" + last, "2/" + last, "1/" + last,
                                            last + "/" + last});
}
