#pragma once
// The worker (the child that runs student code) reads its request on stdin: one JSON
// line, then the inputs as binary floats. It sends back on fd 3 one JSON header line,
// then a binary payload (floats: function values or an RGB image).
// Request kinds: "numeric" (batches of a contract function's inputs, the values back),
// "image" (a scene rendered, the RGB floats back) and "fit" (the rubric test's "model"
// fitted to the built-in table of kinds/fit_test.cpp with the module's fitResidual; the
// header carries outcome, message, initial and params (7 each), rms_residual,
// initial_rms_residual, iterations, evaluations, cells, per_theta; no payload).
// Every header also carries "timing" (for bench/test_cost.sh alone, never graded):
// "marks", [stage, monotonic s, process CPU s] at main, the request read, the module
// loaded, each render stage or the GL context created, and "responding"; and
// "shader_compile", [wall s, CPU s, programs] spent in cg::gl::compileProgram.
// The parent reads it as untrusted data: a response cut short, malformed or of the
// wrong size is the submission's failure, never the grader's.
#include <nlohmann/json.hpp>
#include <string>

namespace cg::grader {

inline constexpr int kResultFd = 3;

// Written by the worker's signal handlers (async-signal-safe, fixed format).
inline constexpr const char* kCrashMarker = "\nCG-WORKER-STOPPED ";

struct Response {
    bool complete = false;        // a header and a payload of the announced size
    nlohmann::json header;        // status, todos, sizes, ...
    std::string payload;
    // From the crash marker: the signal and where the worker was.
    bool stopped = false;
    int stopSignal = 0;
    long stopBatch = -1;          // the batch being evaluated, or -1
    long stopIndex = -1;          // the input of that batch, or -1
    std::string stopStage;        // "evaluating", "compiling shaders", "rendering", ...
    bool stackOverflow = false;   // a SIGSEGV in the guard page under a thread's stack
    bool tampered = false;        // more or other bytes on fd 3 than the worker writes
    std::string problem;          // why the response is unusable, if it is
};

std::string encodeResponse(const nlohmann::json& header, const std::string& payload = "");
Response decodeResponse(const std::string& bytes);

}  // namespace cg::grader
