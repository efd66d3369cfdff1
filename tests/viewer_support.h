#pragma once
// What the viewer's tests share: cg-view started under Xvfb, cg-render's offscreen image
// of the same scene, and the bound by which the two may differ. Each helper warns and
// reports false where this machine cannot run it, so the test passes with a warning.
#include "cg/image_compare.h"
#include "cg/runtime_config.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <string>
#include <unistd.h>

namespace cg::test::viewer {

// xvfb-run -a looks for a free display from -n upwards, and two test processes started at
// once both find the same one (the loser's windows then fail with "Failed to open display"
// or, worse, land on the other's server): each process starts its search elsewhere.
// -noreset: by default Xvfb resets itself when its last client leaves, and a window opened
// during the reset fails to connect; cg-view --demo opens one window per slide, in turn.
inline std::string xvfb(const char* screen = "1600x1000x24") {
    return "xvfb-run -a -n " + std::to_string(100 + (::getpid() % 400) * 4) + " -s \"-screen 0 " + screen +
           " -noreset\" ";
}

inline bool haveXvfb() {
    static const bool found = run("command -v xvfb-run").exitCode == 0;
    if (!found) WARN("skipped: xvfb-run is not installed (Debian: xvfb), so cg-view cannot open a window here");
    return found;
}

// cg-render's reference images need headless GL (OSMesa or EGL).
inline bool haveHeadlessGl() {
    std::string why;
    if (headlessGl(&why)) return true;
    WARN("skipped: cg-render needs headless GL for the reference image: " << why);
    return false;
}

// The solutions where this tree has them (their images show something), else the stubs.
inline std::string implementation() {
    const RuntimeConfig config = RuntimeConfig::loadFile(std::string(CG_TEST_BINARY_DIR) + "/cg-config.json");
    return config.hasModule("solution") ? "solution" : "submission";
}

inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

inline CommandResult view(const std::string& arguments) {
    return run(std::string(xvfb()) + quoted(program("cg-view")) + " " + arguments);
}

// cg-render's image of the scene on a path; width/height 0: the scene's own size.
// `extra`: more of cg-render's options (--affine).
inline Image offscreen(const std::string& scene, const std::string& path, int width, int height, const std::string& out,
                       const std::string& extra = "") {
    std::string size;
    if (width > 0) size = " --width " + std::to_string(width) + " --height " + std::to_string(height);
    const CommandResult r = run(quoted(program("cg-render")) + " " + quoted(scene) + " --impl " + implementation() +
                                " --path " + path + size + " " + extra + " -o " + quoted(out));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    return readPng(out);
}

// The same llvmpipe draws both (GLX here, OSMesa or EGL there), through 8-bit sRGB
// either way: they may differ by a rounding step, not by a feature.
inline void requireSame(const Image& window, const Image& reference, const std::string& what) {
    REQUIRE(window.width == reference.width);
    REQUIRE(window.height == reference.height);
    const ImageComparison c = compareImages(window, reference);
    INFO(what << ": FLIP mean " << c.flipMean << ", max abs " << c.maxAbs << ", PSNR " << c.psnr);
    CHECK(c.flipMean < 0.01);
    CHECK(c.maxAbs < 0.05);
}

}  // namespace cg::test::viewer
