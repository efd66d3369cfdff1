#include "worker/client.h"

#include "cg/error.h"
#include "cg/fit.h"
#include "cg/gl/shader.h"
#include "common/text.h"
#include "worker/pool.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <csignal>
#include <cstring>
#include <set>
#include <unistd.h>

namespace cg::grader {

namespace {
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

thread_local nlohmann::json tRuns = nlohmann::json::array();

// One worker run's times (client.h): the parent's, then the worker's own, as sent.
void recordRun(const WorkerRun& run) {
    const ChildTiming& t = run.child.timing;
    nlohmann::json entry = {{"started", t.started},   {"forked", t.forked},         {"exec", t.exec},
                            {"reaped", t.reaped},     {"ended", t.ended},           {"spawn_cpu", t.spawnCpu}, {"parent_cpu", t.parentCpu},
                            {"child_cpu", run.child.cpuSeconds}};
    const nlohmann::json& header = run.response.header;
    if (header.is_object() && header.contains("timing") && header["timing"].is_object()) {
        entry["worker"] = header["timing"];
    }
    tRuns.push_back(std::move(entry));
}
}  // namespace

bool testTimingEnabled() {
    static const bool enabled = std::getenv("CG_GRADE_TIMINGS") != nullptr;
    return enabled;
}

void beginTestTiming() { tRuns = nlohmann::json::array(); }

nlohmann::json takeTestTiming() {
    nlohmann::json runs = nlohmann::json::array();
    runs.swap(tRuns);
    return runs;
}

double timeLimit(const RubricTest& test, const GradeOptions& options) {
    // AddressSanitizer makes the worker about 2 to 3 times slower: its limits grow to match.
    return test.timeoutSeconds * options.timeoutScale * (kAddressSanitizer ? 3.0 : 1.0);
}

double wallLimit(const RubricTest& test, const GradeOptions& options) {
    return timeLimit(test, options) * kWallPerCpu + kWallExtraSeconds;
}

WorkerRun runWorker(nlohmann::json request, std::string&& payload, const RubricTest& test,
                    const GradeOptions& options) {
    ChildSpec spec;
    spec.argv = {options.workerPath};
    request["payload_bytes"] = payload.size();
    // Megabytes for the estimates: one buffer, no copies (fresh memory is slow to fault in).
    spec.input = request.dump();
    spec.input.reserve(spec.input.size() + 1 + payload.size());
    spec.input += '\n';
    spec.input += payload;
    std::string().swap(payload);
    // The limit is CPU time, which a loaded machine does not shorten; the wall clock only
    // stops a worker that waits.
    spec.cpuLimitSeconds = timeLimit(test, options);
    spec.timeoutSeconds = wallLimit(test, options);
    // The kernel's own backstop, per process (it does not see children): past the limit
    // measured here and its grace.
    spec.limits.cpuSeconds = spec.cpuLimitSeconds * 1.5 + 2.0;
    spec.limits.processes = 256;  // a fork bomb stops there (the worker's threads count too)
    spec.limits.addressSpaceMiB = kAddressSanitizer ? 0 : options.memoryMiB;
    // One malloc arena per thread reserves 64 MiB of address space each: with llvmpipe's
    // and the rasterizer's threads on a many-core machine that alone would exceed the
    // limit. Two arenas cost nothing measurable here.
    spec.environment.push_back("MALLOC_ARENA_MAX=2");
    if (kAddressSanitizer) {
        // Under the sanitizer preset (no RLIMIT_AS: the shadow memory needs terabytes of
        // address space): an allocation over the memory limit is refused by ASan's own
        // allocator, and a stack overflow reaches the worker's own handler, so that the
        // grader reports both as in a normal build; leaks are the worker's business, not
        // the submission's (and LeakSanitizer cannot stop the world inside the sandbox).
        const char* inherited = std::getenv("ASAN_OPTIONS");
        spec.environment.push_back(std::string("ASAN_OPTIONS=") + (inherited ? inherited : "") +
                                   ":detect_leaks=0:allocator_may_return_null=1:handle_segv=0:handle_sigbus=0" +
                                   (options.memoryMiB > 0
                                        ? ":max_allocation_size_mb=" + std::to_string(static_cast<long>(options.memoryMiB))
                                        : std::string()));
    }
    spec.sandbox = options.sandbox.get();
    // No shader cache: the worker may write nothing, and grading must not depend on one.
    spec.environment.push_back("MESA_SHADER_CACHE_DISABLE=true");
    // llvmpipe without LLVM's optimization passes: a grading's draws are small, and the
    // passes cost more than they save (the GL tests of the solutions: 6.2 s against 4.6 s
    // with them off, -j 1), with the same values and images bit for bit
    // (bench/same_results.py on the solutions, the stubs and the seeded bugs).
    spec.environment.push_back("GALLIVM_PERF=nopt");
    WorkerRun run;
    // A worker whose sandbox could not be set up for want of a process slot (EAGAIN,
    // errno 11: the machine is full, perhaps of another grading's fork bomb) never ran
    // student code: it is tried again, and only then reported as the grader's failure.
    const std::string persistent =
        options.pool ? options.pool->kindFor(request.value("kind", ""), request.value("language", "cpp"),
                                             request.value("path", "gl"))
                     : std::string();
    // What the test compiles, for the GL worker that has its programs already.
    std::set<std::string> functions;
    if (request.contains("batches") && request["batches"].is_array()) {
        for (const nlohmann::json& b : request["batches"]) functions.insert(b.value("function", ""));
    }
    std::string affinity = request.value("kind", "") == "image" ? "images" : "";
    for (const std::string& f : functions) affinity += (affinity.empty() ? "" : " ") + f;
    for (int attempt = 0;; ++attempt) {
        run.child = persistent.empty() ? runChild(spec) : options.pool->run(persistent, spec, affinity);
        const bool eagain = run.child.outcome == ChildResult::Outcome::Exited && run.child.exitCode == 126 &&
                            run.child.output.rfind("cg-grade: cannot set up the sandbox: ", 0) == 0 &&
                            run.child.output.find("(errno 11)") != std::string::npos;
        const bool forkFailed = run.child.outcome == ChildResult::Outcome::SpawnFailed;
        if (!(eagain || forkFailed) || attempt == 5) break;
        ::usleep(static_cast<useconds_t>(200000) << attempt);  // 0.2 s, 0.4 s, ... 6.2 s in all
    }
    run.response = decodeResponse(run.child.result);
    if (testTimingEnabled()) recordRun(run);
    return run;
}

nlohmann::json shaderConfig(const GradeOptions& options) {
    return cg::gl::shaderSearch(options.config, options.module);
}

// The submission's output, trimmed, for the report (it may be megabytes, and any bytes).
std::string trimmedOutput(const ChildResult& child) {
    const size_t unread = child.outputBytes > child.output.size() ? child.outputBytes - child.output.size() : 0;
    return capText(child.output, kMaxOutputBytes, unread);
}

namespace {

// The CG_TODOs a response reports that belong to this test's tasks.
std::vector<std::string> openTodos(const Response& response, const RubricTest& test) {
    std::vector<std::string> found;
    const std::set<std::string> tasks(test.tasks.begin(), test.tasks.end());
    // One list, C++ and GLSL hits alike (a GLSL hit names no function).
    if (response.header.contains("todos") && response.header["todos"].is_array()) {
        for (const nlohmann::json& todo : response.header["todos"]) {
            const std::string tag = todo.value("tag", "");
            if (!tasks.count(tag)) continue;
            std::string where = displayPath(todo.value("file", "?")) + ":" + std::to_string(todo.value("line", 0));
            const std::string function = todo.value("function", "");
            found.push_back("CG_TODO(" + tag + ") at " + where + (function.empty() ? "" : " (" + function + ")"));
        }
    }
    return found;
}

// " while evaluating reflection at input #3: l=(...), n=(...)", or "" when unknown.
std::string whereInBatches(const std::vector<Batch>* batches, long batch, long index) {
    if (!batches || batch < 0 || static_cast<size_t>(batch) >= batches->size()) return "";
    const Batch& b = (*batches)[static_cast<size_t>(batch)];
    if (index < 0) return " while evaluating " + b.probe->function + " in GLSL";
    if (static_cast<size_t>(index) >= b.count()) return "";
    const size_t width = static_cast<size_t>(b.probe->inputWidth());
    std::string label;
    if (static_cast<size_t>(index) < b.labels.size() && !b.labels[static_cast<size_t>(index)].empty()) {
        label = " [" + b.labels[static_cast<size_t>(index)] + "]";
    }
    return " while evaluating " + b.probe->function + " at input #" + std::to_string(index) + label + ": " +
           b.probe->describe(b.inputs.data() + static_cast<size_t>(index) * width);
}

}  // namespace

bool explainBrokenRun(const WorkerRun& run, const RubricTest& test, const GradeOptions& options,
                      const std::vector<Batch>* batches, TestResult& result) {
    const ChildResult& child = run.child;
    const Response& response = run.response;
    result.cpuSeconds += child.cpuSeconds;
    std::string where;
    if (response.stopped) {
        where = whereInBatches(batches, response.stopBatch, response.stopIndex);
        if (where.empty() && !response.stopStage.empty()) {
            std::string stage = response.stopStage;
            for (char& c : stage) c = c == '_' ? ' ' : c;
            where = " while " + stage;
        }
    }
    if (child.outcome == ChildResult::Outcome::SpawnFailed) {
        result.status = Status::Error;
        result.graderFault = true;
        result.summary = "the grader could not start its worker: " + child.spawnError +
                         " (the grading machine's fault, not the submission's: grade again)";
        return true;
    }
    if (child.outcome == ChildResult::Outcome::Exited && (child.exitCode == 126 || child.exitCode == 127) &&
        child.output.rfind("cg-grade: ", 0) == 0) {
        // The sandbox or the exec failed before any student code ran.
        result.status = Status::Error;
        result.graderFault = true;
        std::string why = child.output.substr(10, child.output.find('\n') - 10);
        const size_t errnoAt = why.find("(errno ");
        if (errnoAt != std::string::npos) {
            const int error = std::atoi(why.c_str() + errnoAt + 7);
            why += ": " + std::string(std::strerror(error));
        }
        result.summary = "the grader could not start its worker: " + why +
                         " (the grading machine's fault, not the submission's: grade again)";
        result.output.clear();
        return true;
    }
    if (child.outcome == ChildResult::Outcome::CpuLimit) {
        result.status = Status::TimedOut;
        result.summary = child.describe(timeLimit(test, options)) + where;
        return true;
    }
    if (child.outcome == ChildResult::Outcome::TimedOut) {
        result.status = Status::TimedOut;
        result.wallTimeout = true;
        result.summary = child.describe(wallLimit(test, options)) + where;
        return true;
    }
    if (child.outcome == ChildResult::Outcome::Signaled) {
        result.status = Status::Crashed;
        result.summary = child.describe(0) + where;
        if (response.stackOverflow) {
            result.summary = "crashed: stack overflow (SIGSEGV)" + where + " (a recursion that never ends?)";
        }
        if (child.signal == SIGXCPU) {
            result.status = Status::TimedOut;
            result.summary = "used more than its CPU time limit" + where + " (an endless loop?)";
        }
        if (response.complete) result.summary += " (after it had finished: in a destructor or at exit?)";
        return true;
    }
    if (response.complete && response.header.value("status", "") == "error") {
        // The worker caught an exception: from student code, or its own trouble.
        const std::string stage = response.header.value("stage", "");
        const std::string message = response.header.value("message", "?");
        const std::string at = whereInBatches(batches, response.header.value("batch", -1L),
                                              response.header.value("index", -1L));
        if (message == "std::bad_alloc") {
            result.status = Status::Crashed;
            result.summary = "ran out of memory" + at;
            if (at.empty() && !stage.empty()) result.summary += " while " + stage;
            if (options.memoryMiB > 0 && !kAddressSanitizer) {
                result.summary += " (each test may use " + std::to_string(static_cast<long>(options.memoryMiB)) +
                                  " MiB: an allocation whose size is computed from the inputs?)";
            }
        } else if (stage == "evaluating" && !at.empty()) {
            result.status = Status::Crashed;
            result.summary = "threw an exception" + at + ": " + message;
        } else if (stage == "loading the course module") {
            result.status = Status::Error;
            result.summary = message;
        } else {
            result.status = Status::Crashed;
            result.summary = "stopped with an error while " + stage + ": " + message;
        }
        return true;
    }
    if (child.outcome == ChildResult::Outcome::Exited && child.exitCode != 0) {
        result.status = Status::Crashed;
        // Under the sanitizer preset, AddressSanitizer's allocator refuses a huge
        // allocation itself (max_allocation_size_mb) and exits 1.
        if (kAddressSanitizer && (child.output.find("allocation-size-too-big") != std::string::npos ||
                                  child.output.find("AddressSanitizer: out of memory") != std::string::npos ||
                                  child.output.find("SUMMARY: AddressSanitizer: out-of-memory") != std::string::npos)) {
            result.summary = "ran out of memory" + where + " (AddressSanitizer refused the allocation)";
            return true;
        }
        result.summary = child.describe(0) + " before finishing" + where + " (an exit() or abort in the submission?)";
        return true;
    }
    if (child.resultTruncated) {
        result.status = Status::Failed;
        result.summary = "sent back more data than any test needs (the submission wrote to file descriptor 3?)";
        return true;
    }
    if (response.tampered) {
        result.status = Status::Failed;
        result.summary = response.problem;
        return true;
    }
    if (!response.complete) {
        result.status = Status::Crashed;
        result.summary = child.exitCode == 0
                             ? "ended before finishing, with exit status 0" + where +
                                   ": is there an exit() call in the submission?"
                             : response.problem;
        return true;
    }
    return false;
}

void markNotImplemented(const Response& response, const RubricTest& test, TestResult& result, bool evenIfPassed) {
    const std::vector<std::string> todos = openTodos(response, test);
    if (todos.empty()) return;
    if (result.status == Status::Passed && !evenIfPassed) {
        result.details += (result.details.empty() ? "" : "\n") + std::string("note: delete the ") + todos.front() +
                          " line: the function works";
        return;
    }
    const bool passed = result.status == Status::Passed;
    result.status = Status::NotImplemented;
    result.summary = "not implemented: " + todos.front() + " is still there";
    if (passed) {
        result.summary += " (a placeholder has this property trivially; delete the line once the function is written)";
    }
    // Each "also" on a line of its own: the details before it (an image test's) may not
    // end in a newline, and the reports fold these lines by task.
    if (todos.size() > 1 && !result.details.empty() && result.details.back() != '\n') result.details += "\n";
    for (size_t i = 1; i < todos.size(); ++i) result.details += "also " + todos[i] + "\n";
}

bool evaluate(const std::vector<Batch>& batches, const std::string& language, const RubricTest& test,
              const GradeOptions& options, WorkerRun& run, TestResult& result) {
    nlohmann::json request = {{"kind", "numeric"}, {"module", options.module.library}, {"language", language}};
    nlohmann::json list = nlohmann::json::array();
    std::string payload;
    size_t bytes = 0;
    for (const Batch& b : batches) bytes += b.inputs.size() * sizeof(float);
    payload.reserve(bytes);
    for (const Batch& b : batches) {
        list.push_back({{"function", b.probe->function}, {"count", b.count()}});
        payload.append(reinterpret_cast<const char*>(b.inputs.data()), b.inputs.size() * sizeof(float));
    }
    request["batches"] = list;
    if (language == "glsl") {
        request["shaders"] = shaderConfig(options);
        request["backend"] = options.backend;
    }
    run = runWorker(std::move(request), std::move(payload), test, options);
    result.output = trimmedOutput(run.child);
    if (explainBrokenRun(run, test, options, &batches, result)) return false;
    const std::string status = run.response.header.value("status", "");
    if (status == "skipped") {
        result.status = Status::Skipped;
        result.summary = "skipped: " + run.response.header.value("message", "no headless GL on this machine");
        return false;
    }
    if (status == "failed") {
        result.status = Status::Failed;
        result.summary = run.response.header.value("summary", "the shaders do not compile or link");
        result.details = run.response.header.value("message", "");
        return false;
    }
    size_t expected = 0;
    for (const Batch& b : batches) expected += b.count() * static_cast<size_t>(b.probe->outputWidth);
    if (run.response.payload.size() != expected * sizeof(float)) {
        result.status = Status::Failed;
        result.summary = "sent back " + std::to_string(run.response.payload.size()) + " bytes of results, not " +
                         std::to_string(expected * sizeof(float));
        return false;
    }
    const char* p = run.response.payload.data();
    run.outputs.clear();
    for (const Batch& b : batches) {
        std::vector<float> out(b.count() * static_cast<size_t>(b.probe->outputWidth));
        std::memcpy(out.data(), p, out.size() * sizeof(float));
        p += out.size() * sizeof(float);
        run.outputs.push_back(std::move(out));
    }
    return true;
}

namespace {

// A number the worker sent, checked: it is untrusted, and NaN travels as null.
bool finiteNumber(const nlohmann::json& header, const char* key, double& out) {
    if (!header.contains(key) || !header[key].is_number()) return false;
    out = header[key].get<double>();
    return std::isfinite(out);
}

std::string textField(const nlohmann::json& header, const char* key) {
    return header.contains(key) && header[key].is_string() ? header[key].get<std::string>() : std::string();
}

bool parameterList(const nlohmann::json& header, const char* key, std::vector<double>& out) {
    out.clear();
    if (!header.contains(key) || !header[key].is_array() || header[key].size() != 7) return false;
    for (const nlohmann::json& x : header[key]) {
        if (!x.is_number() || !std::isfinite(x.get<double>())) return false;
        out.push_back(x.get<double>());
    }
    return true;
}

}  // namespace

bool runFit(const RubricTest& test, const GradeOptions& options, WorkerRun& run, FitAnswer& answer,
            TestResult& result) {
    const nlohmann::json request = {{"kind", "fit"}, {"module", options.module.library}, {"model", test.model}};
    run = runWorker(request, std::string(), test, options);
    result.output = trimmedOutput(run.child);
    if (explainBrokenRun(run, test, options, nullptr, result)) return false;
    const nlohmann::json& h = run.response.header;
    answer.outcome = textField(h, "outcome");
    answer.message = textField(h, "message");
    FitOutcome outcome;
    const bool ran = answer.outcome != "not_implemented" && answer.outcome != "non_finite" &&
                     answer.outcome != "bad_input";
    double iterations = 0, evaluations = 0, cells = 0;
    const bool wellFormed =
        textField(h, "status") == "ok" && parseFitOutcome(answer.outcome, outcome) &&
        (!ran || (parameterList(h, "params", answer.params) && parameterList(h, "initial", answer.initial) &&
                  finiteNumber(h, "rms_residual", answer.rmsResidual) &&
                  finiteNumber(h, "initial_rms_residual", answer.initialRmsResidual) &&
                  finiteNumber(h, "iterations", iterations) && finiteNumber(h, "evaluations", evaluations) &&
                  finiteNumber(h, "cells", cells)));
    if (!wellFormed) {
        result.status = Status::Failed;
        // The reports escape what came from the worker (common/text.h).
        result.summary = "the worker's answer to the fit is malformed (status \"" +
                         textField(h, "status") + "\", outcome \"" + answer.outcome + "\")";
        return false;
    }
    // Counts from an untrusted answer, kept within an int's range before the cast.
    answer.iterations = static_cast<int>(std::clamp(iterations, 0.0, 1e9));
    answer.evaluations = static_cast<int>(std::clamp(evaluations, 0.0, 1e9));
    answer.cells = static_cast<int>(std::clamp(cells, 0.0, 1e9));
    if (h.contains("per_theta") && h["per_theta"].is_array()) answer.perThetaI = h["per_theta"];
    return true;
}

}  // namespace cg::grader
