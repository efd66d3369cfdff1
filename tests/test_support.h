#pragma once
// Helpers the tests share: temporary folders, running the build's programs, and
// knowing whether this machine has headless GL.
#include "cg/error.h"
#include "cg/gl/context.h"
#include "cg/image.h"

#include <array>
#include <catch2/catch.hpp>
#include <functional>
#include <random>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace cg::test {

// A fresh, empty folder under <build>/test-tmp/<name>.
inline std::string tempDir(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::path(CG_TEST_BINARY_DIR) / "test-tmp" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

inline void writeText(const std::string& path, const std::string& text) {
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    std::ofstream out(path, std::ios::binary);
    out << text;
}

inline std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

struct CommandResult {
    int exitCode = -1;
    std::string output;  // stdout and stderr
};

// Runs a shell command line, stderr folded into stdout.
inline CommandResult run(const std::string& command) {
    CommandResult r;
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((command + " 2>&1").c_str(), "r"), pclose);
    if (!pipe) return r;
    std::array<char, 4096> buffer;
    size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe.get())) > 0) r.output.append(buffer.data(), n);
    const int status = pclose(pipe.release());
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

inline std::string program(const std::string& name) { return std::string(CG_TEST_BINARY_DIR) + "/bin/" + name; }
inline std::string sourcePath(const std::string& relative) { return std::string(CG_TEST_SOURCE_DIR) + "/" + relative; }

// A word for the shell: 'it''s' quoted so that nothing in it is expanded.
inline std::string shellQuote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// The files a student edits (assignments/student-files.txt), relative paths.
inline std::vector<std::string> studentFiles() {
    std::vector<std::string> files;
    std::istringstream in(readText(sourcePath("assignments/student-files.txt")));
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line[0] != '#') files.push_back(line);
    }
    return files;
}

// The message of the cg::Error that f throws; fails the check when it throws none.
inline std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const cg::Error& e) {
        return e.what();
    }
    FAIL_CHECK("expected a cg::Error");
    return {};
}

// Uniform noise in [0, 1), reproducible from the seed.
inline cg::Image noiseImage(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    cg::Image image(w, h);
    for (auto& p : image.pixels) p = glm::vec3(u(rng), u(rng), u(rng));
    return image;
}

// Whether a headless context can be made here; the reason goes to `why`.
inline bool headlessGl(std::string* why = nullptr) {
    static const std::pair<bool, std::string> answer = [] {
        try {
            auto context = cg::gl::OffscreenContext::create();
            return std::make_pair(true, std::string());
        } catch (const cg::gl::NoHeadlessGL& e) {
            return std::make_pair(false, std::string(e.what()));
        }
    }();
    if (why) *why = answer.second;
    return answer.first;
}

}  // namespace cg::test
