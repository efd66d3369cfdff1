// cg-grade-worker: runs ONE test of a course module and sends the raw results (function
// values, or a rendered image) back to cg-grade on fd 3. It is the only program that
// runs student code while grading, always in a child process of cg-grade, which
// alone compares and scores. Not meant to be started by hand.
//
// stdin: the request (JSON). fd 3: the response (grader/src/worker/protocol.h).
#include "cg/course.h"
#include "cg/fit.h"
#include "cg/gl/context.h"
#include "cg/gl/shader.h"
#include "cg/render.h"
#include "cg/scene.h"
#include "kinds/kinds.h"
#include "probes/probes.h"
#include "worker/protocol.h"
#include "worker/glsl.h"

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <time.h>
#include <ucontext.h>
#include <unistd.h>

namespace {

using cg::grader::kResultFd;

// Where the worker is, for the signal handlers (read in a handler: plain atomics).
volatile std::sig_atomic_t gBatch = -1;
volatile std::sig_atomic_t gIndex = -1;
const char* volatile gStage = "starting";

// Async-signal-safe: formats with no allocation, writes with write(2).
void writeNumber(char*& p, long value) {
    char digits[24];
    int n = 0;
    const bool negative = value < 0;
    unsigned long v = negative ? static_cast<unsigned long>(-value) : static_cast<unsigned long>(value);
    do {
        digits[n++] = static_cast<char>('0' + v % 10);
        v /= 10;
    } while (v);
    if (negative) *p++ = '-';
    while (n) *p++ = digits[--n];
}

// Whether a SIGSEGV is a stack overflow: the faulting address lies just below the stack
// pointer of the thread that faulted (the guard page under its stack).
bool isStackOverflow(int signal, const siginfo_t* info, const void* context) {
    if (signal != SIGSEGV || !info || !context) return false;
    const auto* uc = static_cast<const ucontext_t*>(context);
#if defined(__x86_64__)
    const auto sp = static_cast<uintptr_t>(uc->uc_mcontext.gregs[REG_RSP]);
#elif defined(__aarch64__)
    const auto sp = static_cast<uintptr_t>(uc->uc_mcontext.sp);
#else
    (void)uc;
    return false;
#endif
    const auto fault = reinterpret_cast<uintptr_t>(info->si_addr);
    constexpr uintptr_t kReach = 1 << 16;  // a large frame may skip past the guard page's start
    return fault + kReach >= sp && fault <= sp + kReach;
}

void onFatalSignal(int signal, siginfo_t* info, void* context) {
    char line[256];
    char* p = line;
    for (const char* s = cg::grader::kCrashMarker; *s; ++s) *p++ = *s;
    for (const char* s = "signal="; *s; ++s) *p++ = *s;
    writeNumber(p, signal);
    for (const char* s = " batch="; *s; ++s) *p++ = *s;
    writeNumber(p, gBatch);
    for (const char* s = " index="; *s; ++s) *p++ = *s;
    writeNumber(p, gIndex);
    if (isStackOverflow(signal, info, context)) {
        for (const char* s = " overflow=1"; *s; ++s) *p++ = *s;
    }
    for (const char* s = " stage="; *s; ++s) *p++ = *s;
    for (const char* s = gStage; *s && p < line + sizeof line - 2; ++s) *p++ = (*s == ' ' ? '_' : *s);
    *p++ = '\n';
    ssize_t ignored = write(kResultFd, line, static_cast<size_t>(p - line));
    (void)ignored;
    if (signal == SIGTERM) _exit(124);  // stopped by cg-grade at the time limit
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

void installHandlers() {
    // An alternate stack, so that a stack overflow can still be reported.
    static char stack[1 << 16];
    stack_t ss{};
    ss.ss_sp = stack;
    ss.ss_size = sizeof stack;
    sigaltstack(&ss, nullptr);
    struct sigaction action{};
    action.sa_sigaction = onFatalSignal;
    action.sa_flags = SA_ONSTACK | SA_RESETHAND | SA_SIGINFO;
    sigemptyset(&action.sa_mask);
    for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTERM, SIGXCPU, SIGXFSZ, SIGTRAP}) {
        sigaction(s, &action, nullptr);
    }
}

// Where a test's time goes (protocol.h, "timing"): the monotonic clock, which cg-grade
// reads too, and this process's CPU time (all its threads), at each stage's end. For
// the bench alone (bench/test_cost.sh); the grading never reads them.
double clockSeconds(clockid_t clock) {
    timespec t{};
    clock_gettime(clock, &t);
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

nlohmann::json& timeline() {
    static nlohmann::json marks = nlohmann::json::array();
    return marks;
}

void mark(const char* what) {
    timeline().push_back({what, clockSeconds(CLOCK_MONOTONIC), clockSeconds(CLOCK_PROCESS_CPUTIME_ID)});
}

void respond(const nlohmann::json& answer, const std::string& payload = "") {
    mark("responding");
    nlohmann::json header = answer;
    const cg::gl::CompileTime compile = cg::gl::compileTimeSoFar();
    header["timing"] = {{"marks", timeline()},
                        {"shader_compile", {compile.wallSeconds, compile.cpuSeconds, compile.programs}}};
    const std::string bytes = cg::grader::encodeResponse(header, payload);
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = write(kResultFd, bytes.data() + done, bytes.size() - done);
        if (n <= 0) break;
        done += static_cast<size_t>(n);
    }
}

// The CG_TODOs reached, C++ and GLSL in one list (a GLSL hit's function is empty).
nlohmann::json todoJson(const std::vector<cg::TodoHit>& hits) {
    nlohmann::json list = nlohmann::json::array();
    for (const cg::TodoHit& hit : hits) {
        list.push_back({{"tag", hit.tag}, {"file", hit.file}, {"line", hit.line}, {"function", hit.function}});
    }
    return list;
}

// Every batch: a contract function at its inputs, in C++ or in the module's GLSL.
int runNumeric(const nlohmann::json& request, const std::vector<float>& payload, const cg::CourseModule& module) {
    const std::string language = request.value("language", "cpp");
    struct Job {
        const cg::grader::Probe* probe;
        const float* inputs;
        size_t count;
    };
    std::vector<Job> jobs;
    size_t offset = 0;
    for (const nlohmann::json& b : request.at("batches")) {
        Job job{&cg::grader::findProbe(b.at("function").get<std::string>()), nullptr, b.at("count").get<size_t>()};
        const size_t floats = job.count * static_cast<size_t>(job.probe->inputWidth());
        if (offset + floats > payload.size()) throw std::runtime_error("the request is cut short");
        job.inputs = payload.data() + offset;
        offset += floats;
        jobs.push_back(job);
    }

    std::string out;
    nlohmann::json header = {{"status", "ok"}};
    std::vector<cg::TodoHit> glslTodos;
    if (language == "glsl") {
        gStage = "creating the GL context";
        std::unique_ptr<cg::gl::OffscreenContext> context;
        try {
            context = cg::gl::OffscreenContext::create(cg::gl::parseBackend(request.value("backend", "auto")));
        } catch (const cg::gl::NoHeadlessGL& e) {
            respond({{"status", "skipped"}, {"message", std::string("no headless GL on this machine: ") + e.what()}});
            return 0;
        }
        mark("context created");
        const cg::gl::ShaderLibrary library(request.at("shaders").get<cg::gl::ShaderSearch>());
        for (size_t b = 0; b < jobs.size(); ++b) {
            gBatch = static_cast<std::sig_atomic_t>(b);
            gStage = "evaluating the GLSL";
            std::vector<float> values;
            try {
                values = cg::grader::evaluateGlsl(*jobs[b].probe, jobs[b].inputs, jobs[b].count, library, glslTodos);
            } catch (const cg::gl::ShaderError& e) {
                respond({{"status", "failed"}, {"summary", "the shaders do not compile or link"},
                         {"message", e.what()}, {"todos", todoJson(glslTodos)}});
                return 0;
            }
            out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
        }
        header["renderer"] = context->description();
    } else {
        gStage = "evaluating";
        for (size_t b = 0; b < jobs.size(); ++b) {
            const cg::grader::Probe& probe = *jobs[b].probe;
            const size_t width = static_cast<size_t>(probe.inputWidth());
            const size_t count = jobs[b].count;
            std::vector<float> values(count * static_cast<size_t>(probe.outputWidth), 0.0f);
            gBatch = static_cast<std::sig_atomic_t>(b);
            for (size_t i = 0; i < count; ++i) {
                gIndex = static_cast<std::sig_atomic_t>(i);
                probe.evaluate(module.api(), jobs[b].inputs + i * width, values.data() + i * probe.outputWidth);
            }
            out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
        }
    }
    gBatch = -1;
    gIndex = -1;
    gStage = "reporting";
    std::vector<cg::TodoHit> todos = module.todos();
    todos.insert(todos.end(), glslTodos.begin(), glslTodos.end());
    header["todos"] = todoJson(todos);
    respond(header, out);
    return 0;
}

// Each stage's start is the previous one's end: "loading the scene", "creating the GL
// context", "rendering" or "rendering (software)".
void setStage(const char* stage) {
    mark(stage);
    gStage = stage;
}

// A scene rendered on the path the request names, sent back as raw floats with the
// CG_TODOs the run reached.
int runImage(const nlohmann::json& request, const cg::CourseModule& module) {
    cg::RenderSettings settings;
    settings.path = request.value("path", "gl") == "software" ? cg::RenderPath::Software : cg::RenderPath::GL;
    settings.onStage = setStage;
    if (settings.path == cg::RenderPath::GL) {
        settings.backend = cg::gl::parseBackend(request.value("backend", "auto"));
        settings.shaders = request.at("shaders").get<cg::gl::ShaderSearch>();
    }
    setStage("loading the scene");
    const cg::Scene scene = cg::loadScene(request.at("scene").get<std::string>());
    cg::RenderResult result;
    try {
        result = cg::renderScene(scene, module, settings);
    } catch (const cg::gl::NoHeadlessGL& e) {
        respond({{"status", "skipped"}, {"message", std::string("no headless GL on this machine: ") + e.what()}});
        return 0;
    } catch (const cg::gl::ShaderError& e) {
        respond({{"status", "failed"}, {"summary", "the shaders do not compile or link"}, {"message", e.what()},
                 {"todos", todoJson(module.todos())}});
        return 0;
    }
    gStage = "reporting";
    const cg::Image& image = result.image;
    std::string payload(image.pixels.size() * sizeof(glm::vec3), '\0');
    std::memcpy(payload.data(), image.pixels.data(), payload.size());
    respond({{"status", "ok"},
             {"width", image.width},
             {"height", image.height},
             {"renderer", result.device},
             {"todos", todoJson(result.todos)}},
            payload);
    return 0;
}

// The test's model fitted by the framework's Levenberg–Marquardt driver (cg/fit.h) to the
// grader's built-in table, with the module's fitResidual: the fitted parameters, the
// residual, the error per θi and the CG_TODOs reached. No payload.
int runFit(const nlohmann::json& request, const cg::CourseModule& module) {
    gStage = "fitting";
    const cg::FitModel model = cg::parseFitModel(request.at("model").get<std::string>());
    const cg::FitResult fit =
        cg::fitBrdf(cg::grader::fitGradingTable(model), model, module.api(), cg::grader::fitGradingOptions(model));
    gStage = "reporting";
    nlohmann::json perTheta = nlohmann::json::array();
    for (const cg::FitThetaSummary& row : fit.perThetaI) {
        perTheta.push_back({row.thetaIDegrees, row.cells, row.rmsRelativeError, row.maxRelativeError});
    }
    respond({{"status", "ok"},
             {"outcome", cg::fitOutcomeName(fit.outcome)},
             {"solver_status", fit.solverStatus},
             {"message", fit.status},
             {"initial", fit.initial},
             {"params", fit.params},
             {"initial_rms_residual", fit.initialRmsResidual},
             {"rms_residual", fit.rmsResidual},
             {"iterations", fit.iterations},
             {"evaluations", fit.evaluations},
             {"cells", fit.cellCount},
             {"per_theta", perTheta},
             {"todos", todoJson(module.todos())}});
    return 0;
}

}  // namespace

int main() {
    mark("main");
    installHandlers();
    // The request: a JSON line, then binary inputs of the size it announces, read
    // straight into their buffer.
    std::string text;
    {
        char c;
        while (read(0, &c, 1) == 1 && c != '\n') text += c;
    }
    try {
        const nlohmann::json request = nlohmann::json::parse(text);
        const size_t bytes = request.value("payload_bytes", static_cast<size_t>(0));
        std::vector<float> payload(bytes / sizeof(float));
        char* into = reinterpret_cast<char*>(payload.data());
        for (size_t done = 0; done < payload.size() * sizeof(float);) {
            const ssize_t n = read(0, into + done, payload.size() * sizeof(float) - done);
            if (n <= 0) throw std::runtime_error("the request is cut short");
            done += static_cast<size_t>(n);
        }
        // Student code gets no stdin.
        const int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0) dup2(devnull, 0);
        mark("request read");
        gStage = "loading the course module";
        const cg::CourseModule module = cg::CourseModule::load(request.at("module").get<std::string>());
        mark("module loaded");
        const std::string kind = request.at("kind").get<std::string>();
        if (kind == "numeric") return runNumeric(request, payload, module);
        if (kind == "image") return runImage(request, module);
        if (kind == "fit") return runFit(request, module);
        respond({{"status", "error"}, {"message", "unknown request kind " + kind}});
        return 2;
    } catch (const std::exception& e) {
        // The worker's own errors (a scene that does not load, a module that does not
        // open), and exceptions thrown by student code.
        respond({{"status", "error"},
                 {"stage", gStage},
                 {"batch", static_cast<long>(gBatch)},
                 {"index", static_cast<long>(gIndex)},
                 {"message", e.what()}});
        return 2;
    } catch (...) {
        // `throw 42;` and the like: not a std::exception, but no crash either.
        respond({{"status", "error"},
                 {"stage", gStage},
                 {"batch", static_cast<long>(gBatch)},
                 {"index", static_cast<long>(gIndex)},
                 {"message", "an exception that is not a std::exception (throw of a plain value?)"}});
        return 2;
    }
}
