// cg-cage-pch: precompiles, once per grader build, the headers that the stubs' and the
// solutions' student files begin with, and compiles the stubs themselves, for
// cg-build-submission's caged compiles (submission/pch.h says when a submission's file
// may use one, and why its code is then the same). Run by the build (the target cg_cage_pch, which cg-build-submission
// depends on); by hand:
//
//   cg-cage-pch [--out DIR]        default: <build>/cage-pch
//
// Its input is the grader's own tree only (assignments/, solutions/ where present, the
// contract headers), never a submission.
#include "cg/error.h"
#include "cg/runtime_config.h"
#include "submission/pch.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

int main(int argc, char** argv) {
    CLI::App app{"Precompiles the stubs' and solutions' leading headers for cg-build-submission's cage."};
    std::string out;
    app.add_option("--out", out, "the folder of the precompiled headers (default: <build>/cage-pch)");
    CLI11_PARSE(app, argc, argv);
    try {
        const cg::RuntimeConfig config = cg::RuntimeConfig::load();
        if (out.empty()) out = config.binaryDir + "/cage-pch";
        std::vector<std::string> sources;
        std::vector<std::pair<std::string, std::string>> stubs;
        for (const std::string& file : config.studentFiles()) {
            if (std::filesystem::path(file).extension() != ".cpp") continue;
            for (const char* tree : {"/assignments/", "/solutions/"}) {
                const std::string path = config.sourceDir + tree + file;
                if (std::filesystem::exists(path)) sources.push_back(path);
            }
            stubs.emplace_back(file, config.sourceDir + "/assignments/" + file);
        }
        try {
            cg::grader::preparePchs(out, cg::grader::toolchainOf(config), sources, stubs,
                                    config.sourceDir + "/assignments/include");
        } catch (const std::exception& e) {
            // A speed-up only: without it every submission compiles as before. The
            // manifest says why, and cg-build-submission's log repeats it.
            std::fprintf(stderr, "cg-cage-pch: warning: no precompiled headers: %s\n", e.what());
            std::filesystem::remove_all(out);
            std::filesystem::create_directories(out);
            std::ofstream(out + "/manifest.json") << nlohmann::json{{"problem", e.what()}}.dump(2) << "\n";
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cg-cage-pch: %s\n", e.what());
        return 1;
    }
}
