#include "grading/grading.h"

#include "cg/error.h"
#include "cg/parallel.h"
#include "kinds/image_explain.h"
#include "kinds/kinds.h"
#include "worker/client.h"
#include "worker/pool.h"
#include "worker/sandbox.h"

#include "probes/probes.h"

#include <map>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <time.h>

namespace cg::grader {

namespace fs = std::filesystem;

SandboxPolicy sandboxPolicy(const GradeOptions& options, const std::vector<const RubricTest*>& tests) {
    SandboxPolicy policy;
    const RuntimeConfig& c = options.config;
    // The worker and the one module it grades: not the build folder, where the other
    // modules are (the solution's among them, in a staff build), which a submission
    // could otherwise dlopen() and forward its calls to.
    policy.executable.push_back(options.workerPath);
    policy.readable.push_back(options.module.library);
    // data/: the measured tables (.cgbrdf) that scenes of assignment 4 name.
    for (const char* dir : {"/framework/shaders", "/assignments", "/meshes", "/data"}) {
        policy.readable.push_back(c.sourceDir + dir);
    }
    for (const std::string& dir : options.module.shaderDirs) policy.readable.push_back(dir);
    policy.readable.push_back(c.configPath);
    for (const RubricTest* t : tests) {
        if (!t->scene.empty()) policy.readable.push_back(fs::path(t->scene).parent_path().string());
    }
    return policy;
}

namespace {

// bench/test_cost.sh's labels for what a test runs.
const char* timingKind(const RubricTest& test) {
    switch (test.kind) {
        case TestKind::Numeric: return test.language == "glsl" ? "glsl numeric" : "numeric";
        case TestKind::Property: return test.language == "glsl" ? "glsl property" : "property";
        case TestKind::Image: return test.path == "software" ? "image software" : "image gl";
        case TestKind::Fit: return "fit";
    }
    return "?";
}

double threadCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

// One line per test in CG_GRADE_TIMINGS's file (worker/client.h).
void writeTestTiming(const RubricTest& test, double started, double ended, double cpu) {
    static std::mutex mutex;
    const nlohmann::json line = {{"id", test.id},          {"kind", timingKind(test)}, {"started", started},
                                 {"ended", ended},         {"parent_cpu", cpu},        {"runs", takeTestTiming()}};
    std::lock_guard<std::mutex> lock(mutex);
    std::ofstream(std::getenv("CG_GRADE_TIMINGS"), std::ios::app) << line.dump() << "\n";
}

TestResult gradeOne(const RubricTest& test, const GradeOptions& options) {
    const bool timed = testTimingEnabled();
    timespec monotonic{};
    clock_gettime(CLOCK_MONOTONIC, &monotonic);
    const double timedStart = static_cast<double>(monotonic.tv_sec) + static_cast<double>(monotonic.tv_nsec) * 1e-9;
    const double cpuStart = timed ? threadCpuSeconds() : 0.0;
    if (timed) beginTestTiming();
    TestResult result;
    result.id = test.id;
    result.name = test.name;
    result.assignment = test.assignment;
    result.visibility = test.visibility;
    result.function = test.function;
    result.property = test.property;
    result.expectHolds = test.expectHolds;
    result.maxScore = test.points;
    const auto start = std::chrono::steady_clock::now();
    if (!test.problem.empty()) {
        result.status = Status::Error;
        result.summary = "the rubric entry is malformed: " + test.problem;
    } else {
        try {
            switch (test.kind) {
                case TestKind::Numeric: gradeNumeric(test, options, result); break;
                case TestKind::Image: gradeImage(test, options, result); break;
                case TestKind::Property: gradeProperty(test, options, result); break;
                case TestKind::Fit: gradeFit(test, options, result); break;
            }
        } catch (const std::exception& e) {
            result.status = Status::Error;
            result.summary = std::string("the grader could not run this test: ") + e.what();
        }
    }
    result.score = result.status == Status::Passed ? test.points : 0.0;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (timed) {
        clock_gettime(CLOCK_MONOTONIC, &monotonic);
        writeTestTiming(test, timedStart,
                        static_cast<double>(monotonic.tv_sec) + static_cast<double>(monotonic.tv_nsec) * 1e-9,
                        threadCpuSeconds() - cpuStart);
    }
    return result;
}

// Runs work on every test, `jobs` at once, the results in the tests' order; progress
// is called as each finishes, from one thread at a time.
template <typename Result, typename Work>
std::vector<Result> runPool(const std::vector<const RubricTest*>& tests, int jobs, Work work,
                            const std::function<void(const Result&, size_t, size_t)>& progress) {
    std::vector<Result> results(tests.size());
    std::mutex mutex;
    size_t done = 0;
    // The second and later tests of a function in a language (a GLSL function's extreme
    // cases after its random inputs) run after all the others, so that with -j 2 they
    // are not compiled by two persistent GL workers at once, but find their programs in
    // the worker that made them (worker/pool.h). The results keep the rubric's order.
    std::vector<size_t> order, later;
    std::set<std::pair<std::string, std::string>> seen;
    for (size_t i = 0; i < tests.size(); ++i) {
        const bool repeat = !tests[i]->function.empty() && !seen.insert({tests[i]->function, tests[i]->language}).second;
        (repeat ? later : order).push_back(i);
    }
    order.insert(order.end(), later.begin(), later.end());
    runConcurrently(tests.size(), jobs, [&](size_t k) {
        const size_t i = order[k];
        results[i] = work(*tests[i]);
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (progress) progress(results[i], done, tests.size());
    });
    return results;
}

}  // namespace

// Appends a line of notes to a test's details, on a line of its own.
static void addNote(TestResult& result, const std::string& note) {
    if (!result.details.empty() && result.details.back() != '\n') result.details += '\n';
    result.details += "note: " + note + "\n";
}

// A function that calls another of the contract fails when that one does: say so, so
// that the student fixes the cause first ("phong calls reflection, whose own tests fail").
// Only tests in the same language count (a GLSL twin calls GLSL), and the note takes the
// place of the generic NaN advice, which the dependency's failure explains better.
void noteFailedDependencies(const std::vector<const RubricTest*>& tests, std::vector<TestResult>& results) {
    std::map<std::pair<std::string, std::string>, std::vector<std::string>> failedByFunction;
    for (size_t i = 0; i < tests.size(); ++i) {
        if (results[i].status != Status::Passed && results[i].status != Status::Skipped && !tests[i]->function.empty()) {
            failedByFunction[{tests[i]->function, tests[i]->language}].push_back(tests[i]->id);
        }
    }
    static const std::string kGenericNan = "NaN or Inf: guard the degenerate case";
    for (size_t i = 0; i < tests.size(); ++i) {
        if (results[i].status == Status::Passed || tests[i]->function.empty()) continue;
        const Probe* probe = nullptr;
        try {
            probe = &findProbe(tests[i]->function);
        } catch (const Error&) {
            continue;
        }
        for (const std::string& dependency : probe->dependsOn) {
            auto it = failedByFunction.find({dependency, tests[i]->language});
            if (it == failedByFunction.end()) continue;
            std::string ids;
            for (const std::string& id : it->second) ids += (ids.empty() ? "" : ", ") + id;
            std::string& details = results[i].details;
            const size_t generic = details.find(kGenericNan);
            if (generic != std::string::npos) {
                const size_t end = details.find('\n', generic);
                details.erase(generic, end == std::string::npos ? std::string::npos : end - generic + 1);
            }
            addNote(results[i], tests[i]->function + " calls your " + dependency + ", whose own tests fail (" + ids +
                                    "): fix that first");
        }
    }
}

int effectiveJobs(const GradeOptions& options) {
    // Without a process count per worker, one test's fork bomb would starve the tests
    // beside it: then they run one at a time (the sandbox line says so).
    if (options.sandbox && !options.sandbox->separatesProcesses()) return 1;
    return std::max(1, options.jobs);
}

// The options with this grading's persistent workers (worker/pool.h), unless they are
// off or already given. C++ tests run in a persistent forking worker only where the
// sandbox gives each worker a PID namespace of its own.
GradeOptions withWorkerPool(const GradeOptions& options) {
    GradeOptions withPool = options;
    if (withPool.persistentWorkers && !withPool.pool) {
        withPool.pool = std::make_shared<WorkerPool>(options.sandbox && options.sandbox->namespaces());
    }
    return withPool;
}

std::vector<TestResult> gradeTests(const std::vector<const RubricTest*>& tests, const GradeOptions& givenOptions,
                                   const std::function<void(const TestResult&, size_t, size_t)>& progress) {
    const GradeOptions options = withWorkerPool(givenOptions);
    const int jobs = effectiveJobs(options);
    std::vector<TestResult> results = runPool<TestResult>(
        tests, jobs, [&](const RubricTest& t) { return gradeOne(t, options); }, progress);
    // The time limits are CPU time, which tests beside it cannot steal; the wall-clock
    // backstop can be reached by an honest test on a machine loaded many times over.
    // Each test stopped by the wall clock runs once more with nothing beside it, and only
    // that run counts. The reruns are bounded (kRetryBudgetSeconds of wall limits in
    // all), so that a submission whose every test sleeps costs one pass, not two.
    if (jobs > 1) {
        constexpr double kRetryBudgetSeconds = 60.0;
        double budget = kRetryBudgetSeconds;
        for (size_t i = 0; i < tests.size(); ++i) {
            if (results[i].status != Status::TimedOut || !results[i].wallTimeout) continue;
            const double limit = wallLimit(*tests[i], options);
            if (limit > budget) {
                addNote(results[i], "not run again alone: the reruns' time is spent");
                continue;
            }
            budget -= limit;
            TestResult again = gradeOne(*tests[i], options);
            if (again.status == Status::TimedOut) {
                again.summary += " (also when run alone)";
            } else {
                addNote(again, "it ran out of wall-clock time while other tests ran beside it, and this is its run alone");
            }
            results[i] = again;
            if (progress) progress(results[i], 0, tests.size());
        }
    }
    noteFailedDependencies(tests, results);
    noteImageDependencies(tests, results);
    return results;
}

std::vector<BlessOutcome> blessTests(const std::vector<const RubricTest*>& tests, const GradeOptions& givenOptions) {
    const GradeOptions options = withWorkerPool(givenOptions);
    return runPool<BlessOutcome>(
        tests, effectiveJobs(options),
        [&](const RubricTest& test) {
            BlessOutcome outcome;
            try {
                if (!test.problem.empty()) throw Error("the rubric entry is malformed: " + test.problem);
                if (test.kind == TestKind::Property) {
                    outcome.what = BlessOutcome::What::Unchanged;
                    outcome.detail = "a property test needs no reference";
                } else {
                    outcome = test.kind == TestKind::Numeric ? blessNumeric(test, options)
                              : test.kind == TestKind::Fit   ? blessFit(test, options)
                                                             : blessImage(test, options);
                }
            } catch (const std::exception& e) {
                outcome.what = BlessOutcome::What::Failed;
                outcome.detail = e.what();
            }
            outcome.id = test.id;
            outcome.reference = test.reference;
            return outcome;
        },
        {});
}

}  // namespace cg::grader
