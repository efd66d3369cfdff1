#pragma once
// Hot reload: notices when a shader file under the watched folders is saved, created
// or deleted, by polling modification times (a few stat calls, cheap enough to run
// every quarter second; no inotify, so it works the same on every platform).
#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace cg::view {

class ShaderWatch {
public:
    explicit ShaderWatch(std::vector<std::string> folders);
    // True once per change, at most every `interval`.
    bool changed(std::chrono::milliseconds interval = std::chrono::milliseconds(250));

private:
    using Stamps = std::map<std::string, std::filesystem::file_time_type>;
    Stamps scan() const;
    std::vector<std::string> folders_;
    Stamps stamps_;
    std::chrono::steady_clock::time_point lastPoll_;
};

}  // namespace cg::view
