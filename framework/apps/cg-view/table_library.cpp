#include "table_library.h"

#include "cg/error.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace cg::view {

TableLibrary::TableLibrary(std::string folder) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        if (entry.is_regular_file(ec) && entry.path().extension() == ".cgbrdf") files_.push_back(entry.path().string());
    }
    std::sort(files_.begin(), files_.end(), [](const std::string& a, const std::string& b) { return name(a) < name(b); });
}

namespace {

int indexOf(const std::vector<std::string>& files, const std::string& path) {
    for (size_t i = 0; i < files.size(); ++i) {
        std::error_code ec;
        if (files[i] == path || std::filesystem::equivalent(files[i], path, ec)) return static_cast<int>(i);
    }
    return -1;
}

}  // namespace

int TableLibrary::add(const std::string& path) {
    const std::string normal = std::filesystem::path(path).lexically_normal().string();
    const int found = indexOf(files_, normal);
    if (found >= 0) return found;
    files_.push_back(normal);
    return static_cast<int>(files_.size()) - 1;
}

int TableLibrary::add(const std::shared_ptr<const SceneTable>& table) {
    const int index = add(table->path);
    auto& slot = loaded_[files_[static_cast<size_t>(index)]];
    if (!slot) slot = table;
    return index;
}

int TableLibrary::find(const SceneTable& table) const { return indexOf(files_, table.path); }

std::string TableLibrary::name(const std::string& path) { return std::filesystem::path(path).stem().string(); }

std::shared_ptr<const SceneTable> TableLibrary::sceneTable(int index) {
    if (index < 0 || index >= static_cast<int>(files_.size())) {
        throw Error("no measured table " + std::to_string(index) + " (the viewer offers " +
                    std::to_string(files_.size()) + ": the .cgbrdf files of data/ and --table)");
    }
    const std::string& path = files_[static_cast<size_t>(index)];
    auto& slot = loaded_[path];
    if (!slot) {
        auto table = std::make_shared<SceneTable>();
        table->path = path;
        table->brdf = std::make_shared<const MeasuredBrdf>(MeasuredBrdf::load(path));
        table->view = table->brdf->view();
        slot = table;
    }
    return slot;
}

}  // namespace cg::view
