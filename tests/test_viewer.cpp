// cg-view under Xvfb: what its window shows against cg-render's offscreen images of the
// same scene, side by side with one camera, and surviving a broken shader file (at the
// start and saved while it runs). Each test warns and passes where xvfb-run is missing.
#include "cg/image_compare.h"
#include "cg/runtime_config.h"
#include "test_support.h"

#include <chrono>
#include <thread>

namespace {

using cg::test::program;
using cg::test::run;
using cg::test::sourcePath;

const char* kXvfb = "xvfb-run -a -s \"-screen 0 1600x1000x24\" ";

bool haveXvfb() {
    static const bool found = run("command -v xvfb-run").exitCode == 0;
    if (!found) WARN("skipped: xvfb-run is not installed (Debian: xvfb), so cg-view cannot open a window here");
    return found;
}

// cg-render's reference images need headless GL (OSMesa or EGL).
bool haveHeadlessGl() {
    std::string why;
    if (cg::test::headlessGl(&why)) return true;
    WARN("skipped: cg-render needs headless GL for the reference image: " << why);
    return false;
}

// The solutions where this tree has them (their images show something), else the stubs.
std::string implementation() {
    const cg::RuntimeConfig config = cg::RuntimeConfig::loadFile(std::string(CG_TEST_BINARY_DIR) + "/cg-config.json");
    return config.hasModule("solution") ? "solution" : "submission";
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

cg::test::CommandResult view(const std::string& arguments) {
    return run(std::string(kXvfb) + quoted(program("cg-view")) + " " + arguments);
}

// cg-render's image of the scene at width x height on a path.
cg::Image offscreen(const std::string& scene, const std::string& path, int width, int height, const std::string& out) {
    const cg::test::CommandResult r = run(quoted(program("cg-render")) + " " + quoted(scene) + " --impl " + implementation() +
                                    " --path " + path + " --width " + std::to_string(width) + " --height " +
                                    std::to_string(height) + " -o " + quoted(out));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    return cg::readPng(out);
}

cg::Image crop(const cg::Image& image, int x0, int width) {
    cg::Image part(width, image.height);
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < width; ++x) part.at(x, y) = image.at(x0 + x, y);
    }
    return part;
}

// The same llvmpipe draws both (GLX here, OSMesa or EGL there), through 8-bit sRGB
// either way: they may differ by a rounding step, not by a feature.
void requireSame(const cg::Image& window, const cg::Image& reference, const std::string& what) {
    REQUIRE(window.width == reference.width);
    REQUIRE(window.height == reference.height);
    const cg::ImageComparison c = cg::compareImages(window, reference);
    INFO(what << ": FLIP mean " << c.flipMean << ", max abs " << c.maxAbs << ", PSNR " << c.psnr);
    CHECK(c.flipMean < 0.01);
    CHECK(c.maxAbs < 0.05);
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
    // Each half has the scene's own size (384x160), so each shows the scene's framing.
    REQUIRE(window.width == 768);
    requireSame(crop(window, 0, 384), offscreen(scene, "gl", 384, 160, dir + "/gl.png"), "left, GL");
    requireSame(crop(window, 384, 384), offscreen(scene, "software", 384, 160, dir + "/sw.png"), "right, software");
}

TEST_CASE("cg-view survives a shader that does not compile, naming file and line", "[viewer]") {
    if (!haveXvfb()) return;
    const std::string dir = cg::test::tempDir("viewer_broken_shader");
    const std::string shaders = copyShaders(dir);
    const int line = breakPhong(shaders);
    const std::string shot = dir + "/view.png";
    const cg::test::CommandResult r =
        view(quoted(sourcePath("meshes/scenes/a3_bunny.json")) + " --impl " + implementation() + " --shader-dir " +
             quoted(shaders) + " --size 640x360 --frames 5 --screenshot " + quoted(shot));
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
    cg::test::writeText(script, "#!/bin/sh\n" + std::string(kXvfb) + "sh -c 'echo $$ > " + pid + "; exec " +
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

TEST_CASE("cg-view names a missing scene file and exits non-zero, without a window", "[viewer]") {
    // The scene is read before the window opens: no display needed for this message.
    const cg::test::CommandResult r = run(quoted(program("cg-view")) + " /no/such/scene.json");
    INFO(r.output);
    CHECK(r.exitCode == 1);
    CHECK(contains(r.output, "/no/such/scene.json"));
}
