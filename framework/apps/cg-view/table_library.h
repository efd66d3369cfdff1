#pragma once
// The measured tables (.cgbrdf, cg/brdf_table.h) the viewer offers: every file in the
// source tree's data/ folder, any other one named on the command line, and those the
// scene's tabulated materials name. Each is read once and shared by whoever shows it (a
// material, the plane-of-incidence panel).
#include "cg/brdf_table.h"
#include "cg/scene.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace cg::view {

class TableLibrary {
public:
    // folder: where the bundled tables are (<source>/data); a missing folder offers none.
    explicit TableLibrary(std::string folder);

    // The files, sorted by name, the bundled ones and those added.
    const std::vector<std::string>& files() const { return files_; }
    // Adds a file (--table) unless it is listed already; returns its index in files().
    int add(const std::string& path);
    // Adds a table the scene has read already (a tabulated material's), so that it is
    // offered and shared rather than read again; returns its index.
    int add(const std::shared_ptr<const SceneTable>& table);
    // "rough_gold" for ".../rough_gold.cgbrdf".
    static std::string name(const std::string& path);

    // The table of files()[index], read on first use; throws cg::Error naming the file and
    // what is wrong with it (MeasuredBrdf::load's message).
    std::shared_ptr<const MeasuredBrdf> table(int index) { return sceneTable(index)->brdf; }
    // The same as a scene's table, for a material (SceneMaterial::table, Material::table).
    std::shared_ptr<const SceneTable> sceneTable(int index);
    // The index of a scene's table in files(), or -1.
    int find(const SceneTable& table) const;

private:
    std::vector<std::string> files_;
    std::map<std::string, std::shared_ptr<const SceneTable>> loaded_;
};

}  // namespace cg::view
