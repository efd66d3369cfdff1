#pragma once
// The lecture demo's list of slide scenes (meshes/scenes/demos.json): data, so that a
// lecturer reorders or adds slides without a rebuild. cg-view --demo steps through it.
#include <string>
#include <vector>

namespace cg::view {

struct Demo {
    std::string scene;    // the scene file, resolved against the list's folder
    std::string slides;   // the slide(s) it illustrates, as the lecture numbers them: "59"
    std::string caption;  // one line: what to look at
    std::vector<std::string> panels;  // panels it opens (cg-view --panel's names): "profile"
    std::string path;                 // "gl" or "software"; empty: the command line's
    bool affine = false;              // the software path interpolates affinely (slide 59)
};

// Reads a demo list; throws cg::Error naming the file and the key for a bad entry, an
// empty list or a scene file that does not exist.
std::vector<Demo> loadDemoList(const std::string& path);

// The default list: meshes/scenes/demos.json in the source tree.
std::string defaultDemoList();

// index + step, wrapping around at both ends (PageDown past the last comes back to the first).
int stepDemo(int index, int step, int count);

}  // namespace cg::view
