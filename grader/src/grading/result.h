#pragma once
// The outcome of one test, as every report shows it.
#include "grading/status.h"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cg::grader {

struct TestResult {
    std::string id;
    std::string name;
    std::string assignment;
    std::string visibility = "visible";
    std::string function;  // the contract function it tests, if any
    std::string property;  // property tests: "energy", ...
    bool expectHolds = true;
    Status status = Status::Error;
    // Error only: the grading machine failed (its worker could not be started), not the
    // submission; cg-grade then exits 3, so that the grading is run again.
    bool graderFault = false;
    double score = 0.0;
    double maxScore = 0.0;
    double seconds = 0.0;
    double cpuSeconds = 0.0;      // CPU time of its worker (all threads and children)
    bool wallTimeout = false;     // stopped by the wall-clock backstop, not the CPU limit
    std::string summary;  // one line: why
    std::string details;  // more lines: the worst input, expected and actual, the likely cause
    std::string output;   // what the submission printed (trimmed)
    // Files in the report folder, relative to it.
    std::string renderImage, referenceImage, errorImage;
    std::string plotImage;  // a lobe plot (SVG), for failing BRDF tests
    nlohmann::json metrics = nlohmann::json::object();
};

}  // namespace cg::grader
