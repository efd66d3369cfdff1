#include "cg/runtime_config.h"

#include "cg/error.h"
#include "cg/json_util.h"

#include <cstdlib>
#include <deque>
#include <mutex>
#include <filesystem>
#include <fstream>

namespace cg {

namespace {
// CMake target names carry a prefix; programs and people use the short names.
std::string shortName(const std::string& target) {
    if (target == "cg_course") return "submission";
    const std::string prefix = "cg_course_";
    if (target.rfind(prefix, 0) == 0) return target.substr(prefix.size());
    return target;
}
}  // namespace

std::string executableDir() {
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return ".";
    return exe.parent_path().string();
}

RuntimeConfig RuntimeConfig::load() {
    if (const char* env = std::getenv("CG_CONFIG"); env && *env) return loadFile(env);
    const std::filesystem::path candidate = std::filesystem::path(executableDir()).parent_path() / "cg-config.json";
    if (!std::filesystem::exists(candidate)) {
        throw Error(candidate.string() +
                    ": not found; run the programs from their build folder (<build>/bin), "
                    "or set CG_CONFIG to the build's cg-config.json");
    }
    return loadFile(candidate.string());
}

RuntimeConfig RuntimeConfig::loadFile(const std::string& path) {
    const nlohmann::json document = json::parseFile(path);
    const json::Node root(document, path);
    RuntimeConfig config;
    config.configPath = path;
    config.sourceDir = root.get("source_dir").string();
    config.binaryDir = root.get("binary_dir").string();
    config.submissionDir = root.get("submission_dir").string();
    const json::Node modules = root.get("modules");
    for (auto it = modules.raw().begin(); it != modules.raw().end(); ++it) {
        const json::Node node = modules.get(it.key());
        ModuleInfo info;
        info.name = shortName(it.key());
        info.library = node.get("library").string();
        info.dir = node.get("dir").string();
        const json::Node dirs = node.get("shader_dirs");
        for (size_t i = 0; i < dirs.size(); ++i) info.shaderDirs.push_back(dirs[i].string());
        config.modules.push_back(std::move(info));
    }
    return config;
}

namespace {
// A module built outside CMake (cg-build-submission's folder, with its module.json).
// Kept for the life of the program, so that references to it stay valid.
const ModuleInfo& builtModule(const std::string& folder) {
    static std::mutex mutex;
    static std::deque<ModuleInfo> loaded;
    const std::string path = (std::filesystem::path(folder) / "module.json").string();
    const nlohmann::json document = json::parseFile(path);
    const json::Node node(document, path);
    ModuleInfo info;
    info.name = node.get("name").string();
    info.library = node.get("library").string();
    info.dir = node.get("dir").string();
    const json::Node dirs = node.get("shader_dirs");
    for (size_t i = 0; i < dirs.size(); ++i) info.shaderDirs.push_back(dirs[i].string());
    std::lock_guard<std::mutex> lock(mutex);
    loaded.push_back(std::move(info));
    return loaded.back();
}
bool isBuiltModuleFolder(const std::string& name) {
    return name.find('/') != std::string::npos && std::filesystem::exists(std::filesystem::path(name) / "module.json");
}
}  // namespace

bool RuntimeConfig::hasModule(const std::string& name) const {
    if (isBuiltModuleFolder(name)) return true;
    for (const ModuleInfo& info : modules) {
        if (info.name == name || info.name == shortName(name)) return true;
    }
    return false;
}

const ModuleInfo& RuntimeConfig::module(const std::string& name) const {
    if (isBuiltModuleFolder(name)) return builtModule(name);
    for (const ModuleInfo& info : modules) {
        if (info.name == name || info.name == shortName(name)) return info;
    }
    std::string known;
    for (const ModuleInfo& info : modules) known += (known.empty() ? "" : ", ") + info.name;
    throw Error(configPath + ": no course module \"" + name + "\" in this build; it has: " + known +
                (name == "solution" ? " (solutions/ is not part of a student release)" : ""));
}

std::vector<std::string> RuntimeConfig::studentFiles() const {
    const std::string path = sourceDir + "/assignments/student-files.txt";
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open: the list of student files is missing");
    std::vector<std::string> files;
    std::string line;
    while (std::getline(in, line)) {
        const size_t start = line.find_first_not_of(" \t\r");
        if (start == std::string::npos || line[start] == '#') continue;
        const size_t end = line.find_last_not_of(" \t\r");
        files.push_back(line.substr(start, end - start + 1));
    }
    return files;
}

}  // namespace cg
