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

int TableLibrary::add(const std::string& path) {
    const std::string normal = std::filesystem::path(path).lexically_normal().string();
    for (size_t i = 0; i < files_.size(); ++i) {
        std::error_code ec;
        if (files_[i] == normal || std::filesystem::equivalent(files_[i], normal, ec)) return static_cast<int>(i);
    }
    files_.push_back(normal);
    return static_cast<int>(files_.size()) - 1;
}

std::string TableLibrary::name(const std::string& path) { return std::filesystem::path(path).stem().string(); }

std::shared_ptr<const MeasuredBrdf> TableLibrary::table(int index) {
    if (index < 0 || index >= static_cast<int>(files_.size())) {
        throw Error("no measured table " + std::to_string(index) + " (the viewer offers " +
                    std::to_string(files_.size()) + ": the .cgbrdf files of data/ and --table)");
    }
    const std::string& path = files_[static_cast<size_t>(index)];
    auto& slot = loaded_[path];
    if (!slot) slot = std::make_shared<const MeasuredBrdf>(MeasuredBrdf::load(path));
    return slot;
}

}  // namespace cg::view
