#pragma once
// Running cg-grade as CI runs it, through its command line, and reading its results.json.
#include "test_support.h"

#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace cg::test {

// One cg-grade run of implementation `impl` (a module's short name), its report in
// <build>/test-tmp/grade-<name>; `extra`: more options.
struct Graded {
    int exitCode;
    std::string output;
    nlohmann::json results;
    std::map<std::string, nlohmann::json> byId;
    std::string reportDir;
};

inline Graded grade(const std::string& impl, const std::string& name, const std::string& extra = "") {
    const std::string dir = cg::test::tempDir("grade-" + name);
    Graded g;
    g.reportDir = dir;
    const cg::test::CommandResult r = cg::test::run(cg::test::program("cg-grade") + " --no-colour --impl " + impl +
                                                    " --report-dir " + dir + " --results " + dir + "/copy.json " + extra);
    g.exitCode = r.exitCode;
    g.output = r.output;
    const std::string text = cg::test::readText(dir + "/results.json");
    if (!text.empty()) {
        g.results = nlohmann::json::parse(text);
        for (const auto& t : g.results["tests"]) g.byId[t["extra_data"]["id"].get<std::string>()] = t;
    }
    return g;
}

inline double maxScore(const nlohmann::json& results) {
    double sum = 0;
    for (const auto& t : results["tests"]) sum += t["max_score"].get<double>();
    return sum;
}

}  // namespace cg::test
