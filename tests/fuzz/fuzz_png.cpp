// libFuzzer target: cg::readPng on arbitrary bytes, written to a temporary file (readPng
// reads files; there is no in-memory entry point). Every input must give an image of
// the size its header says, with finite pixels, or a cg::Error that names the file;
// anything else is a finding.
#include "cg/error.h"
#include "cg/image.h"
#include "fuzz_file.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace {

constexpr const char* kName = "fuzz_png";

[[noreturn]] void broken(const char* what) { cg::fuzz::broken(kName, what); }

const std::string& tempFile() { return cg::fuzz::inputFile("png", "png"); }

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    tempFile();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string& path = tempFile();
    cg::fuzz::writeInput(kName, path, data, size);
    cg::Image image;
    try {
        image = cg::readPng(path);
    } catch (const cg::Error& e) {
        if (std::string(e.what()).rfind(path + ":", 0) != 0) broken("a cg::Error that does not start with the path");
        return 0;
    }
    if (image.width <= 0 || image.height <= 0) broken("an image of no size");
    if (image.pixels.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height)) {
        broken("an image whose pixel count is not width x height");
    }
    for (const auto& p : image.pixels) {
        if (!(p.x >= 0.0f && p.x <= 1.0f && p.y >= 0.0f && p.y <= 1.0f && p.z >= 0.0f && p.z <= 1.0f)) {
            broken("a pixel outside [0, 1]");
        }
    }
    return 0;
}
