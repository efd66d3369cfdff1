#pragma once
// The parent's side of a test run: it sends a request to cg-grade-worker (a child
// process), gets raw values back, and explains every way the run can go wrong
// (a crash, a time limit, an early exit, a malformed answer) in the test's result.
#include "worker/child.h"
#include "grading/options.h"
#include "grading/result.h"
#include "rubric/rubric.h"
#include "probes/probes.h"
#include "worker/protocol.h"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cg::grader {

// One function evaluated at many inputs.
struct Batch {
    const Probe* probe = nullptr;
    std::vector<float> inputs;  // probe->inputWidth() floats per input
    std::vector<std::string> labels;  // optional, for messages
    size_t count() const { return inputs.size() / static_cast<size_t>(probe->inputWidth()); }
    void add(const ProbeInput& input) {
        inputs.insert(inputs.end(), input.values.begin(), input.values.end());
        labels.push_back(input.label);
    }
    // Without a label, for the many inputs of an estimate (labels may be fewer than inputs).
    void add(const float* values) { inputs.insert(inputs.end(), values, values + probe->inputWidth()); }
};

struct WorkerRun {
    ChildResult child;
    Response response;
    std::vector<std::vector<float>> outputs;  // per batch, outputWidth floats per input
};

// A test's time limit: CPU seconds of its worker, all its threads and children; the
// rubric's, times --timeout-scale, times 3 in a sanitizer build.
double timeLimit(const RubricTest& test, const GradeOptions& options);
// The wall-clock backstop for a worker that waits instead of computing (a sleep, a
// blocking read): kWallPerCpu times the CPU limit, plus kWallExtraSeconds.
constexpr double kWallPerCpu = 4.0, kWallExtraSeconds = 5.0;
double wallLimit(const RubricTest& test, const GradeOptions& options);

// Runs the worker with a JSON request line followed by a binary payload; the request
// gets the payload's size, and `payload` is consumed.
WorkerRun runWorker(nlohmann::json request, std::string&& payload, const RubricTest& test,
                    const GradeOptions& options);

// Evaluates the batches with the module under test, in C++ ("cpp") or in its GLSL
// ("glsl", through a headless GL context). Returns false, with the result's status and
// summary filled in, when the run did not give every value; `run` holds what came back.
bool evaluate(const std::vector<Batch>& batches, const std::string& language, const RubricTest& test,
              const GradeOptions& options, WorkerRun& run, TestResult& result);

// What the worker's "fit" request sends back (worker/protocol.h): the fit of the test's
// model to the built-in table with the module's fitResidual.
struct FitAnswer {
    std::string outcome;       // cg::fitOutcomeName: "converged", "not_implemented", ...
    std::string message;       // the driver's sentence (Eigen's status, or where a NaN came)
    std::vector<double> initial, params;  // 7 each, physical values (empty if the fit stopped early)
    double rmsResidual = 0.0, initialRmsResidual = 0.0;
    int iterations = 0, evaluations = 0, cells = 0;
    nlohmann::json perThetaI = nlohmann::json::array();  // [θi°, cells, RMS rel. error, max rel. error]
};

// Fits the test's model (RubricTest::model) in the worker. Returns false, with the
// result's status and summary filled in, when the run gave no usable answer.
bool runFit(const RubricTest& test, const GradeOptions& options, WorkerRun& run, FitAnswer& answer,
            TestResult& result);

// Why a run gave no usable answer; false when it is fine.
bool explainBrokenRun(const WorkerRun& run, const RubricTest& test, const GradeOptions& options,
                      const std::vector<Batch>* batches, TestResult& result);

// A failed test whose CG_TODO is still there becomes "not implemented"; a passing one
// gets a note to delete the line, unless `evenIfPassed` (property tests, which a
// placeholder returning 0 passes trivially).
void markNotImplemented(const Response& response, const RubricTest& test, TestResult& result,
                        bool evenIfPassed = false);

// Where the worker finds the shaders of the module under test: the one search list
// (cg::gl::ShaderSearch) as the request carries it.
nlohmann::json shaderConfig(const GradeOptions& options);
// Where each test's time goes, for bench/test_cost.sh: with CG_GRADE_TIMINGS=FILE in its
// environment, cg-grade appends to FILE one JSON line per test graded (grading.cpp): its
// wall and CPU time, and per worker run the parent's spawn, the sandbox's set-up, the
// worker's stage marks and its exit (ChildTiming, the "timing" of worker/protocol.h).
// Nothing is graded on them. Per thread: a test is graded on one thread of the pool.
bool testTimingEnabled();
void beginTestTiming();
nlohmann::json takeTestTiming();  // the runs since beginTestTiming, as a JSON array

// What the submission printed, as valid UTF-8, cut to kMaxOutputBytes (text.h) with a
// note of how much more it printed.
std::string trimmedOutput(const ChildResult& child);

}  // namespace cg::grader
