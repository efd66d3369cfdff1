#include "demo_list.h"

#include "cg/error.h"
#include "cg/json_util.h"
#include "cg/runtime_config.h"

#include <filesystem>

namespace cg::view {

std::vector<Demo> loadDemoList(const std::string& path) {
    const nlohmann::json doc = json::parseFile(path);
    const json::Node root(doc, path);
    root.allowKeys({"comment", "demos"});
    const json::Node list = root.get("demos");
    if (!list.isArray() || list.size() == 0) list.error("expected a non-empty list of demos");
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    std::vector<Demo> demos;
    for (size_t i = 0; i < list.size(); ++i) {
        const json::Node entry = list[i];
        if (!entry.isObject()) entry.error("expected an object with scene, slides and caption");
        entry.allowKeys({"scene", "slides", "caption", "panels", "path", "affine"});
        Demo demo;
        demo.scene = (folder / entry.get("scene").string()).lexically_normal().string();
        demo.slides = entry.get("slides").string();
        demo.caption = entry.get("caption").string();
        if (entry.has("panels")) {
            const json::Node panels = entry.get("panels");
            if (!panels.isArray()) panels.error("expected a list of panels, e.g. [\"profile\"]");
            for (size_t p = 0; p < panels.size(); ++p) {
                const std::string name = panels[p].string();
                if (name != "poi" && name != "sh" && name != "lobe3d" && name != "profile") {
                    panels[p].error("expected poi, sh, lobe3d or profile");
                }
                demo.panels.push_back(name);
            }
        }
        demo.path = entry.string("path", "");
        if (!demo.path.empty() && demo.path != "gl" && demo.path != "software") {
            entry.get("path").error("expected gl or software");
        }
        demo.affine = entry.boolean("affine", false);
        // Checked here rather than when the lecturer pages to it: a typo found mid-lecture
        // is too late.
        if (!std::filesystem::is_regular_file(demo.scene)) {
            entry.get("scene").error("no such scene file: " + demo.scene);
        }
        demos.push_back(std::move(demo));
    }
    return demos;
}

std::string defaultDemoList() { return RuntimeConfig::load().sourceDir + "/meshes/scenes/demos.json"; }

int stepDemo(int index, int step, int count) {
    if (count <= 0) return 0;
    return ((index + step) % count + count) % count;
}

}  // namespace cg::view
