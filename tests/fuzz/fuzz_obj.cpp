// libFuzzer target: cg::parseObj on arbitrary bytes. Every input must give either a
// mesh that keeps Mesh's promises (indices in range, one finite unit normal per
// position, texcoords empty or one per position) or a cg::Error that names the file.
// Anything else (a crash, a sanitizer report, another exception, a hang, a memory
// bomb) is a finding. Built and run by tests/cmake/bad_inputs.cmake.
#include "cg/error.h"
#include "cg/mesh.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

[[noreturn]] void broken(const char* what) {
    std::fprintf(stderr, "fuzz_obj: %s\n", what);
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const std::string name = "fuzz.obj";
    cg::Mesh mesh;
    try {
        mesh = cg::parseObj(text, name);
    } catch (const cg::Error& e) {
        if (std::string(e.what()).rfind(name + ":", 0) != 0) broken("a cg::Error that does not start with the file's name");
        return 0;
    }
    const size_t n = mesh.positions.size();
    if (mesh.triangles.empty()) broken("a mesh without triangles");
    if (mesh.normals.size() != n) broken("not one normal per position");
    if (!mesh.texcoords.empty() && mesh.texcoords.size() != n) broken("texcoords neither empty nor one per position");
    for (const auto& t : mesh.triangles) {
        if (t.x >= n || t.y >= n || t.z >= n) broken("a triangle index out of range");
    }
    for (const auto& p : mesh.positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) broken("a position that is not finite");
    }
    for (const auto& v : mesh.normals) {
        const double length = std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z);
        if (!std::isfinite(length) || std::fabs(length - 1.0) > 1e-3) broken("a normal that is not a finite unit vector");
    }
    return 0;
}
