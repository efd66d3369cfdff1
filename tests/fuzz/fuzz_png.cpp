// libFuzzer target: cg::readPng on arbitrary bytes, written to a temporary file (readPng
// reads files; there is no in-memory entry point). Every input must give an image of
// the size its header says, with finite pixels, or a cg::Error that names the file;
// anything else is a finding.
#include "cg/error.h"
#include "cg/image.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace {

[[noreturn]] void broken(const char* what) {
    std::fprintf(stderr, "fuzz_png: %s\n", what);
    std::abort();
}

const std::string& tempFile() {
    static const std::string path = [] {
        std::string pattern = (std::filesystem::temp_directory_path() / "cg-fuzz-png-XXXXXX").string();
        if (!mkdtemp(pattern.data())) broken("cannot make a temporary folder");
        return pattern + "/input.png";
    }();
    return path;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    tempFile();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string& path = tempFile();
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) broken("cannot write the temporary file");
    if (size && std::fwrite(data, 1, size, file) != size) broken("cannot write the temporary file");
    std::fclose(file);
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
