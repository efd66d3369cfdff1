#include "shader_watch.h"

#include <system_error>

namespace fs = std::filesystem;

namespace cg::view {

namespace {

bool isShader(const fs::path& path) {
    const std::string ext = path.extension().string();
    return ext == ".glsl" || ext == ".vert" || ext == ".frag";
}

}  // namespace

ShaderWatch::ShaderWatch(std::vector<std::string> folders)
    : folders_(std::move(folders)), stamps_(scan()), lastPoll_(std::chrono::steady_clock::now()) {}

// Errors (a folder deleted while we look, a file half written) are skipped: the next
// poll sees the settled state.
ShaderWatch::Stamps ShaderWatch::scan() const {
    Stamps stamps;
    for (const std::string& folder : folders_) {
        std::error_code error;
        for (fs::recursive_directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
            if (!it->is_regular_file(error) || !isShader(it->path())) continue;
            const auto time = fs::last_write_time(it->path(), error);
            if (!error) stamps[it->path().string()] = time;
        }
    }
    return stamps;
}

bool ShaderWatch::changed(std::chrono::milliseconds interval) {
    const auto now = std::chrono::steady_clock::now();
    if (now - lastPoll_ < interval) return false;
    lastPoll_ = now;
    Stamps now_stamps = scan();
    if (now_stamps == stamps_) return false;
    stamps_ = std::move(now_stamps);
    return true;
}

}  // namespace cg::view
