#pragma once
// Where things are at run time: <build>/cg-config.json, written by CMake, names the
// source tree and every course module of the build (cmake/CgCourse.cmake).
#include <string>
#include <vector>

namespace cg {

struct ModuleInfo {
    std::string name;     // "submission", "solution", "stubs", or a test module's name
    std::string library;  // the .so
    std::string dir;      // the implementation folder it was built from
    std::vector<std::string> shaderDirs;  // where its student shaders are, first match wins
};

struct RuntimeConfig {
    std::string configPath;
    std::string sourceDir;
    std::string binaryDir;
    std::string submissionDir;
    std::vector<ModuleInfo> modules;

    // Finds cg-config.json: $CG_CONFIG, else next to the running program's bin/ folder.
    static RuntimeConfig load();
    static RuntimeConfig loadFile(const std::string& path);

    // By short name ("submission", "solution", "stubs", ...) or by CMake target name,
    // or the folder of a module built by cg-build-submission (a path with a '/': its
    // module.json); throws cg::Error listing the known names.
    const ModuleInfo& module(const std::string& name) const;
    bool hasModule(const std::string& name) const;

    std::string frameworkShaderDir() const { return sourceDir + "/framework/shaders"; }
    std::string stubShaderDir() const { return sourceDir + "/assignments/shaders"; }
    // The files a student edits (assignments/student-files.txt), relative paths.
    std::vector<std::string> studentFiles() const;
};

// The folder of the running executable.
std::string executableDir();

}  // namespace cg
