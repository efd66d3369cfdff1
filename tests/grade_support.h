#pragma once
// Running cg-grade as CI runs it, through its command line, and reading its results.json.
#include "test_support.h"

#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace cg::test {

// One cg-grade run of implementation `impl` (a module's short name, or a caged build's
// folder), its report in <build>/test-tmp/grade-<name> and the staff's full report
// (hidden tests in full) in <build>/test-tmp/grade-<name>-staff; `extra`: more options;
// `environment`: NAME=value words put before the command.
struct Graded {
    int exitCode;
    std::string output;
    nlohmann::json results;                     // what a student gets
    std::map<std::string, nlohmann::json> byId;
    nlohmann::json staffResults;                // --staff-report: every test in full
    std::map<std::string, nlohmann::json> staffById;
    std::string reportDir;
};

inline Graded grade(const std::string& impl, const std::string& name, const std::string& extra = "",
                    const std::string& environment = "") {
    const std::string dir = cg::test::tempDir("grade-" + name);
    const std::string staff = cg::test::tempDir("grade-" + name + "-staff");
    Graded g;
    g.reportDir = dir;
    const cg::test::CommandResult r =
        cg::test::run(environment + " " + cg::test::program("cg-grade") + " --no-colour --impl '" + impl +
                      "' --report-dir " + dir + " --staff-report " + staff + " --results " + dir + "/copy.json " + extra);
    g.exitCode = r.exitCode;
    g.output = r.output;
    auto parse = [](const std::string& file, nlohmann::json& results, std::map<std::string, nlohmann::json>& byId) {
        const std::string text = cg::test::readText(file);
        if (text.empty()) return;
        results = nlohmann::json::parse(text);
        for (const auto& t : results["tests"]) byId[t["extra_data"]["id"].get<std::string>()] = t;
    };
    parse(dir + "/results.json", g.results, g.byId);
    parse(staff + "/results.json", g.staffResults, g.staffById);
    return g;
}

inline double maxScore(const nlohmann::json& results) {
    double sum = 0;
    for (const auto& t : results["tests"]) sum += t["max_score"].get<double>();
    return sum;
}

}  // namespace cg::test
