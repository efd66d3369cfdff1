// cg-view as a lecture demo (slide 59 and the slide scenes): the Mach-band profile's
// lateral-inhibition model, the profile window on the Mach-band scene, affine
// interpolation in the window against cg-render's, and every slide of the demo list, as
// the window shows it, against its reference picture in docs/slides/.
#include "../framework/apps/cg-view/demo_list.h"
#include "../framework/apps/cg-view/profile_plot.h"

#include "viewer_support.h"

#include <algorithm>
#include <filesystem>
#include <regex>

namespace {

using namespace cg::test::viewer;
using cg::test::sourcePath;

bool canView() {
    if (!haveXvfb() || !haveHeadlessGl()) return false;
    if (!std::filesystem::exists(cg::test::program("cg-view"))) {
        WARN("skipped: cg-view is not built here (it needs GLFW and Dear ImGui)");
        return false;
    }
    return true;
}

}  // namespace

TEST_CASE("Mach-band profile: an even field and a ramp answer themselves, a step over- and undershoots",
          "[demo][profile]") {
    const std::vector<float> even(64, 0.4f);
    for (const float r : cg::view::lateralInhibition(even)) CHECK(r == Approx(0.4f).margin(1e-5));

    // A ramp is its own surround's mean away from the ends: no bands inside it.
    std::vector<float> ramp(64);
    for (size_t i = 0; i < ramp.size(); ++i) ramp[i] = 0.2f + 0.01f * static_cast<float>(i);
    const std::vector<float> rampResponse = cg::view::lateralInhibition(ramp);
    for (size_t i = 12; i + 12 < ramp.size(); ++i) CHECK(rampResponse[i] == Approx(ramp[i]).margin(1e-4));

    // A step from 0.2 to 0.8 at column 32: a dark band before it, a bright one after, and
    // the plateaux far from it as they are (the classic Mach band).
    std::vector<float> step(64, 0.2f);
    std::fill(step.begin() + 32, step.end(), 0.8f);
    const std::vector<float> r = cg::view::lateralInhibition(step);
    CHECK(r[31] < 0.2f - 0.1f);
    CHECK(r[32] > 0.8f + 0.1f);
    CHECK(r[2] == Approx(0.2f).margin(1e-4));
    CHECK(r[61] == Approx(0.8f).margin(1e-4));

    // Gouraud's case: continuous, with a kink (the slope changes at an edge). The response
    // bulges at the kink, towards the side the slope bends to, and nowhere else.
    std::vector<float> kink(64);
    for (size_t i = 0; i < kink.size(); ++i) kink[i] = i < 32 ? 0.3f : 0.3f + 0.02f * static_cast<float>(i - 32);
    const std::vector<float> k = cg::view::lateralInhibition(kink);
    CHECK(k[32] < kink[32] - 0.005f);  // a convex bend: a dark band at it
    CHECK(k[16] == Approx(kink[16]).margin(1e-4));
    CHECK(k[48] == Approx(kink[48]).margin(1e-4));
}

TEST_CASE("Mach-band profile: the displayed brightness of a row is the mean of its 8-bit channels", "[demo][profile]") {
    const unsigned char rgb[] = {0, 0, 0, 255, 255, 255, 255, 0, 0, 51, 102, 153};
    const std::vector<float> p = cg::view::displayedProfile(rgb, 4);
    REQUIRE(p.size() == 4);
    CHECK(p[0] == 0.0f);
    CHECK(p[1] == Approx(1.0f));
    CHECK(p[2] == Approx(1.0f / 3.0f));
    CHECK(p[3] == Approx(0.4f));
}

// The profile window on the Mach-band scene: the row through the spheres' middle crosses
// flat shading's steps, so lateral inhibition answers beyond the range of the pixels.
TEST_CASE("Mach-band profile window: the row of the Mach-band scene bands beyond its pixels", "[demo][profile][viewer]") {
    if (!canView()) return;
    const std::string dir = cg::test::tempDir("demo_profile");
    const cg::test::CommandResult r = view(quoted(sourcePath("meshes/scenes/a3_mach_bands.json")) + " --impl " +
                                           implementation() + " --panel profile --size 960x480 --frames 3 --screenshot " +
                                           quoted(dir + "/profile.png"));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    std::smatch m;
    const std::regex line(R"(Mach-band profile of row (\d+): the pixels ([0-9.]+) to ([0-9.]+), lateral inhibition (-?[0-9.]+) to (-?[0-9.]+))");
    REQUIRE(std::regex_search(r.output, m, line));
    const float lo = std::stof(m[2]), hi = std::stof(m[3]), plo = std::stof(m[4]), phi = std::stof(m[5]);
    CHECK(hi > lo + 0.3f);      // the spheres are in the row
    CHECK(phi > hi + 0.02f);    // bright bands past the brightest pixel
    CHECK(plo < lo - 0.02f);    // dark ones below the darkest
}

TEST_CASE("cg-view --affine draws what cg-render --affine draws, and differs from perspective-correct",
          "[demo][viewer]") {
    if (!canView()) return;
    const std::string dir = cg::test::tempDir("demo_affine");
    const std::string scene = sourcePath("meshes/scenes/a3_grazing_plane.json");
    const cg::test::CommandResult r = view(quoted(scene) + " --impl " + implementation() +
                                           " --path software --affine --no-ui --size scene --frames 2 --screenshot " +
                                           quoted(dir + "/affine.png"));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    const cg::Image shown = cg::readPng(dir + "/affine.png");
    requireSame(shown, offscreen(scene, "software", 0, 0, dir + "/render_affine.png", "--affine"), "affine");
    const cg::ImageComparison c = cg::compareImages(shown, offscreen(scene, "software", 0, 0, dir + "/render.png"));
    INFO("affine against perspective-correct: max abs " << c.maxAbs);
    CHECK(c.maxAbs > 0.05);
}

// One cg-view runs the whole list (--demo with a folder for --screenshot: each slide once,
// at its scene's size, without the panel), and each picture is its reference's: the slide
// a lecturer pages to is the one the scenes README shows. The references are made by
// scripts/slide-references.sh (cg-render, GL path, the solution).
TEST_CASE("every slide of the demo list, as cg-view shows it, equals its reference picture", "[demo][viewer]") {
    if (!canView()) return;
    if (implementation() != "solution") {
        WARN("skipped: the slide references are the solution's pictures");
        return;
    }
    const std::string dir = cg::test::tempDir("demo_slides");
    const cg::test::CommandResult r =
        view("--demo --impl solution --no-ui --size scene --frames 2 --screenshot " + quoted(dir + "/shots"));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    const std::vector<cg::view::Demo> demos = cg::view::loadDemoList(sourcePath("meshes/scenes/demos.json"));
    for (const cg::view::Demo& demo : demos) {
        const std::string name = std::filesystem::path(demo.scene).stem().string();
        INFO(name);
        const std::string reference = sourcePath("docs/slides/" + name + ".png");
        REQUIRE(std::filesystem::exists(reference));
        REQUIRE(std::filesystem::exists(dir + "/shots/" + name + ".png"));
        // A demo on the software path or with affine interpolation has its reference drawn so.
        requireSame(cg::readPng(dir + "/shots/" + name + ".png"), cg::readPng(reference), name);
    }
}
