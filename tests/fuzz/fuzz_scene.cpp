// libFuzzer target: cg::parseScene on arbitrary bytes. Every input must give a scene
// or a cg::Error that names the scene (or, for a mesh path that names a folder, that
// path); anything else is a finding. Mesh files are looked up in an empty temporary
// folder, so that an OBJ reference fails cleanly instead of reading whatever file a
// mutated path happens to name; inputs that could climb out of it ("..", absolute
// paths, escaped characters) are skipped.
#include "cg/error.h"
#include "cg/scene.h"
#include "fuzz_file.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace {

[[noreturn]] void broken(const char* what) { cg::fuzz::broken("fuzz_scene", what); }

const std::string& emptyDir() {
    static const std::string dir = cg::fuzz::temporaryFolder("scene");
    return dir;
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    emptyDir();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    for (const char* escape : {"..", "\"/", "\\/", "\\u", "\"~"}) {
        if (text.find(escape) != std::string::npos) return -1;  // not added to the corpus
    }
    const std::string name = "fuzz.json";
    cg::Scene scene;
    try {
        scene = cg::parseScene(text, name, emptyDir());
    } catch (const cg::Error& e) {
        const std::string what = e.what();
        if (what.rfind(name + ":", 0) != 0 && what.rfind(emptyDir(), 0) != 0) {
            std::fprintf(stderr, "message: %s\n", what.c_str());
            broken("a cg::Error that names neither the scene nor a mesh file");
        }
        return 0;
    }
    if (scene.objects.empty()) broken("a scene without objects");
    if (scene.width < 1 || scene.height < 1) broken("an image size below 1");
    for (const cg::SceneObject& o : scene.objects) {
        if (!o.mesh || o.mesh->triangles.empty()) broken("an object without a mesh");
        if (o.material < 0 || static_cast<size_t>(o.material) >= scene.materials.size()) broken("a material out of range");
    }
    for (const cg::Light& l : scene.lights) {
        if (!finite(l.position) || !finite(l.direction) || !finite(l.intensity)) broken("a light that is not finite");
    }
    return 0;
}
