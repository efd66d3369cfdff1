// cg-grade-worker: runs the tests of a course module and sends the raw results
// (function values, or a rendered image) back to cg-grade on fd 3. It is the only
// program that runs student code while grading, always in a child process of cg-grade,
// which alone compares and scores. Not meant to be started by hand.
//
// With no arguments it runs ONE test: stdin the request (JSON), fd 3 the response
// (grader/src/worker/protocol.h). With `--serve cpp` or `--serve gl` it is a persistent
// worker (worker/pool.h) that runs one test after another, each request arriving on the
// socket that is its stdin with that test's own output and result pipes:
//   cpp: forks a child per test, which loads the module and runs it; this process never
//        loads student code, and after each test kills whatever the child left behind;
//   gl:  runs the GLSL tests itself on one GL context kept for them all, its programs
//        compiled once (cg::gl::keepPrograms); it loads no course module (the GL path
//        runs none of its C++).
#include "cg/course.h"
#include "cg/fit.h"
#include "cg/gl/context.h"
#include "cg/gl/renderer.h"
#include "cg/gl/shader.h"
#include "cg/render.h"
#include "cg/scene.h"
#include "kinds/kinds.h"
#include "probes/probes.h"
#include "worker/child.h"
#include "worker/protocol.h"
#include "worker/glsl.h"

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <cerrno>
#include <fcntl.h>
#include <sys/ipc.h>
#include <sys/msg.h>
#include <sys/prctl.h>
#include <sys/sem.h>
#include <sys/shm.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <ucontext.h>
#include <unistd.h>

namespace {

using cg::grader::clockSeconds;
using cg::grader::cpuSeconds;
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

// Set by the first fatal signal's handler. The software rasterizer's threads run student
// code side by side, and two of them may crash at once: the second waits here for the
// first to write its marker and end the process (with SA_RESETHAND the second would end
// it at once, and the test would lose the stage it crashed in, now and then).
volatile std::sig_atomic_t gHandling = 0;

void onFatalSignal(int signal, siginfo_t* info, void* context) {
    if (__atomic_exchange_n(&gHandling, 1, __ATOMIC_SEQ_CST)) {
        for (;;) pause();
    }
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
    action.sa_flags = SA_ONSTACK | SA_SIGINFO;
    sigemptyset(&action.sa_mask);
    for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTERM, SIGXCPU, SIGXFSZ, SIGTRAP}) {
        sigaction(s, &action, nullptr);
    }
}

// Where a test's time goes (protocol.h, "timing"): the monotonic clock, which cg-grade
// reads too, and this process's CPU time (all its threads), at each stage's end. For
// the bench alone (bench/test_cost.sh); the grading never reads them.
nlohmann::json& timeline() {
    static nlohmann::json marks = nlohmann::json::array();
    return marks;
}

cg::gl::CompileTime gCompileAtStart;  // compileTimeSoFar() when this test began

void mark(const char* what) {
    timeline().push_back({what, clockSeconds(CLOCK_MONOTONIC), clockSeconds(CLOCK_PROCESS_CPUTIME_ID)});
}

void respond(const nlohmann::json& answer, const std::string& payload = "") {
    mark("responding");
    nlohmann::json header = answer;
    const cg::gl::CompileTime compile = cg::gl::compileTimeSoFar();
    header["timing"] = {{"marks", timeline()},
                        {"shader_compile", {compile.wallSeconds - gCompileAtStart.wallSeconds,
                                            compile.cpuSeconds - gCompileAtStart.cpuSeconds,
                                            compile.programs - gCompileAtStart.programs}}};
    const std::string bytes = cg::grader::encodeResponse(header, payload);
    cg::grader::writeAll(kResultFd, bytes.data(), bytes.size());
}

// The CG_TODOs reached, C++ and GLSL in one list (a GLSL hit's function is empty).
nlohmann::json todoJson(const std::vector<cg::TodoHit>& hits) {
    nlohmann::json list = nlohmann::json::array();
    for (const cg::TodoHit& hit : hits) {
        list.push_back({{"tag", hit.tag}, {"file", hit.file}, {"line", hit.line}, {"function", hit.function}});
    }
    return list;
}

// Each stage's start is the previous one's end: "loading the scene", "creating the GL
// context", "rendering" or "rendering (software)".
void setStage(const char* stage) {
    mark(stage);
    gStage = stage;
}

// --serve gl: the context made at the first GL test, kept for every test after it.
bool gServeGl = false;
std::unique_ptr<cg::gl::OffscreenContext> gKeptContext;

// The GL context of this test: the kept one (made now if it is the first), or one of
// its own in `own`. Throws NoHeadlessGL.
cg::gl::OffscreenContext& glContext(const nlohmann::json& request, std::unique_ptr<cg::gl::OffscreenContext>& own) {
    if (gServeGl && gKeptContext) return *gKeptContext;
    setStage("creating the GL context");
    auto context = cg::gl::OffscreenContext::create(cg::gl::parseBackend(request.value("backend", "auto")));
    mark("context created");
    if (!gServeGl) return *(own = std::move(context));
    return *(gKeptContext = std::move(context));
}

// The C++ CG_TODOs reached: none where no module is loaded (the GL worker).
std::vector<cg::TodoHit> moduleTodos(const cg::CourseModule* module) {
    return module ? module->todos() : std::vector<cg::TodoHit>();
}

// Every batch: a contract function at its inputs, in C++ or in the module's GLSL.
int runNumeric(const nlohmann::json& request, const std::vector<float>& payload, const cg::CourseModule* module) {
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
        std::unique_ptr<cg::gl::OffscreenContext> own;
        cg::gl::OffscreenContext* context = nullptr;
        try {
            context = &glContext(request, own);
        } catch (const cg::gl::NoHeadlessGL& e) {
            respond({{"status", "skipped"}, {"message", std::string("no headless GL on this machine: ") + e.what()}});
            return 0;
        }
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
        if (!module) throw std::runtime_error("a C++ test reached the GL worker");
        gStage = "evaluating";
        for (size_t b = 0; b < jobs.size(); ++b) {
            const cg::grader::Probe& probe = *jobs[b].probe;
            const size_t width = static_cast<size_t>(probe.inputWidth());
            const size_t count = jobs[b].count;
            std::vector<float> values(count * static_cast<size_t>(probe.outputWidth), 0.0f);
            gBatch = static_cast<std::sig_atomic_t>(b);
            for (size_t i = 0; i < count; ++i) {
                gIndex = static_cast<std::sig_atomic_t>(i);
                probe.evaluate(module->api(), jobs[b].inputs + i * width, values.data() + i * probe.outputWidth);
            }
            out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
        }
    }
    gBatch = -1;
    gIndex = -1;
    gStage = "reporting";
    std::vector<cg::TodoHit> todos = moduleTodos(module);
    todos.insert(todos.end(), glslTodos.begin(), glslTodos.end());
    header["todos"] = todoJson(todos);
    respond(header, out);
    return 0;
}

// A scene rendered on the path the request names, sent back as raw floats with the
// CG_TODOs the run reached.
int runImage(const nlohmann::json& request, const cg::CourseModule* module) {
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
        if (settings.path == cg::RenderPath::GL && gServeGl) {
            // What renderScene does, on the kept context and with no module.
            std::unique_ptr<cg::gl::OffscreenContext> own;
            cg::gl::OffscreenContext& context = glContext(request, own);
            const cg::Frame frame = cg::makeFrame(scene);
            cg::gl::RendererOptions options;
            options.specialize = settings.specialize;
            cg::gl::SceneRenderer renderer(cg::gl::ShaderLibrary(settings.shaders), options);
            setStage("rendering");
            result.image = renderer.render(frame);
            result.device = context.description();
            result.todos = renderer.todos();
        } else {
            if (!module) throw std::runtime_error("a software render reached the GL worker");
            result = cg::renderScene(scene, *module, settings);
        }
    } catch (const cg::gl::NoHeadlessGL& e) {
        respond({{"status", "skipped"}, {"message", std::string("no headless GL on this machine: ") + e.what()}});
        return 0;
    } catch (const cg::gl::ShaderError& e) {
        respond({{"status", "failed"}, {"summary", "the shaders do not compile or link"}, {"message", e.what()},
                 {"todos", todoJson(moduleTodos(module))}});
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

// One test: its request line and payload. The module is loaded here, except in the GL
// worker, whose tests run none of its C++. Returns the status a one-test worker exits with.
int runTest(const std::string& text, const std::vector<float>& payload) {
    try {
        const nlohmann::json request = nlohmann::json::parse(text);
        if (request.value("payload_bytes", static_cast<size_t>(0)) != payload.size() * sizeof(float)) {
            throw std::runtime_error("the request is cut short");
        }
        mark("request read");
        std::optional<cg::CourseModule> module;
        if (!gServeGl) {
            gStage = "loading the course module";
            module.emplace(cg::CourseModule::load(request.at("module").get<std::string>()));
            mark("module loaded");
        }
        const cg::CourseModule* loaded = module ? &*module : nullptr;
        const std::string kind = request.at("kind").get<std::string>();
        if (kind == "numeric") return runNumeric(request, payload, loaded);
        if (kind == "image") return runImage(request, loaded);
        if (kind == "fit") {
            if (!loaded) throw std::runtime_error("a fit reached the GL worker");
            return runFit(request, *loaded);
        }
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

// The request's JSON line, then the payload it announces, split.
bool splitRequest(const std::string& input, std::string& text, std::vector<float>& payload) {
    const size_t end = input.find('\n');
    if (end == std::string::npos) return false;
    text = input.substr(0, end);
    const size_t bytes = input.size() - end - 1;
    payload.assign(bytes / sizeof(float), 0.0f);
    if (bytes) std::memcpy(payload.data(), input.data() + end + 1, payload.size() * sizeof(float));
    return true;
}

// A fresh start for each test of a persistent worker: its stage marks and where it is.
void beginTest() {
    timeline() = nlohmann::json::array();
    mark("main");
    gBatch = -1;
    gIndex = -1;
    gStage = "starting";
    gCompileAtStart = cg::gl::compileTimeSoFar();
}

double selfCpuSeconds() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return cpuSeconds(usage);
}

// The kernel's backstop for one test (cg-grade measures the real limit): RLIMIT_CPU's
// soft limit `seconds` past what this process has used so far (0: none).
void limitCpu(double seconds) {
    rlimit limit{};
    getrlimit(RLIMIT_CPU, &limit);
    if (seconds <= 0) {
        limit.rlim_cur = limit.rlim_max;
    } else {
        const rlim_t wanted = static_cast<rlim_t>(selfCpuSeconds() + seconds + 0.999);
        limit.rlim_cur = limit.rlim_max == RLIM_INFINITY ? wanted : std::min(wanted, limit.rlim_max);
    }
    setrlimit(RLIMIT_CPU, &limit);
}

// A persistent worker's request (worker/pool.h): a control line {"bytes": N,
// "cpu_backstop": s} with the test's output and result pipes attached, then N bytes: the
// one-test request (its JSON line and payload). False at the end of the socket.
bool receive(int socket, std::string& input, int fds[2], double& backstop) {
    fds[0] = fds[1] = -1;
    std::string line;
    size_t end = std::string::npos;
    while (end == std::string::npos) {
        char buffer[4096];
        iovec io{buffer, sizeof buffer};
        alignas(cmsghdr) char control[CMSG_SPACE(2 * sizeof(int))];
        msghdr message{};
        message.msg_iov = &io;
        message.msg_iovlen = 1;
        message.msg_control = control;
        message.msg_controllen = sizeof control;
        const ssize_t n = recvmsg(socket, &message, MSG_CMSG_CLOEXEC);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        for (cmsghdr* c = CMSG_FIRSTHDR(&message); c; c = CMSG_NXTHDR(&message, c)) {
            if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_RIGHTS) continue;
            const size_t count = (c->cmsg_len - CMSG_LEN(0)) / sizeof(int);
            for (size_t k = 0; k < count; ++k) {
                int fd;
                std::memcpy(&fd, CMSG_DATA(c) + k * sizeof(int), sizeof fd);
                if (k < 2 && fds[k] < 0) {
                    fds[k] = fd;
                } else {
                    close(fd);
                }
            }
        }
        line.append(buffer, static_cast<size_t>(n));
        end = line.find('\n');
    }
    const nlohmann::json control = nlohmann::json::parse(line.substr(0, end));
    const size_t bytes = control.at("bytes").get<size_t>();
    backstop = control.value("cpu_backstop", 0.0);
    input = line.substr(end + 1);
    if (input.size() > bytes) return false;
    input.resize(bytes);
    for (size_t done = line.size() - end - 1; done < bytes;) {
        const ssize_t n = read(socket, input.data() + done, bytes - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += static_cast<size_t>(n);
    }
    return fds[0] >= 0 && fds[1] >= 0;
}

void reply(int socket, const nlohmann::json& answer) {
    const std::string line = answer.dump() + "\n";
    cg::grader::writeAll(socket, line.data(), line.size());
}

// The test's own pipes as stdout, stderr and fd 3 (a forked test's, or the GL worker's
// for the length of a test).
void useTestPipes(const int fds[2]) {
    dup2(fds[0], 1);
    dup2(fds[0], 2);
    dup2(fds[1], kResultFd);
    for (int k = 0; k < 2; ++k) {
        if (fds[k] > kResultFd) close(fds[k]);
    }
}

// Everything left in this PID namespace but its init and this process: what a forked
// test started (it may have left its process group), killed and reaped, so that nothing
// of one test lives on into the next. Only as the namespace's second process, which the
// sandbox makes the worker (sandbox.h): anywhere else kill(-1) reaches other processes.
// ... and every System V IPC object of the worker's IPC namespace (which the sandbox makes
// with the PID namespace) removed, so that a test's shared memory, semaphores and message
// queues do not reach the next test, as with an IPC namespace per test. The *_STAT_ANY
// commands list objects whatever their permissions (a test may make one with mode 0).
void removeIpcObjects() {
    shm_info shmInfo{};
    const int shmLast = shmctl(0, SHM_INFO, reinterpret_cast<shmid_ds*>(&shmInfo));
    for (int i = 0; i <= shmLast; ++i) {
        shmid_ds ds{};
        int id = shmctl(i, SHM_STAT_ANY, &ds);
        if (id < 0 && errno == EINVAL) id = shmctl(i, SHM_STAT, &ds);  // before Linux 4.17
        if (id >= 0) shmctl(id, IPC_RMID, nullptr);
    }
    seminfo semInfo{};
    const int semLast = semctl(0, 0, SEM_INFO, &semInfo);
    for (int i = 0; i <= semLast; ++i) {
        semid_ds ds{};
        int id = semctl(i, 0, SEM_STAT_ANY, &ds);
        if (id < 0 && errno == EINVAL) id = semctl(i, 0, SEM_STAT, &ds);
        if (id >= 0) semctl(id, 0, IPC_RMID);
    }
    msginfo msgInfo{};
    const int msgLast = msgctl(0, MSG_INFO, reinterpret_cast<msqid_ds*>(&msgInfo));
    for (int i = 0; i <= msgLast; ++i) {
        msqid_ds ds{};
        int id = msgctl(i, MSG_STAT_ANY, &ds);
        if (id < 0 && errno == EINVAL) id = msgctl(i, MSG_STAT, &ds);
        if (id >= 0) msgctl(id, IPC_RMID, nullptr);
    }
}

void sweepNamespace() {
    if (getpid() != 2) return;
    for (;;) {
        kill(-1, SIGKILL);
        const pid_t reaped = waitpid(-1, nullptr, WNOHANG);
        if (reaped < 0 && errno == ECHILD) break;
        if (reaped == 0) usleep(200);
    }
    removeIpcObjects();
}

// --serve: one test after another, until cg-grade closes the socket.
int serve(bool gl) {
    gServeGl = gl;
    if (gl) cg::gl::keepPrograms(true);
    // The socket out of the way; stdin and, between tests, fd 3 on /dev/null (a test's
    // pipes are received as the lowest free numbers, which must not be 0 to 3).
    const int socket = fcntl(0, F_DUPFD_CLOEXEC, 10);
    const int opened = open("/dev/null", O_RDWR | O_CLOEXEC);
    const int devnull = fcntl(opened, F_DUPFD_CLOEXEC, 10);  // not 3, which it overwrites
    close(opened);
    dup2(devnull, 0);
    dup2(devnull, kResultFd);
    const int output = fcntl(1, F_DUPFD_CLOEXEC, 10);  // this worker's own stdout and stderr
    // Not dumpable: a forked test cannot ptrace this process or open its /proc files.
    prctl(PR_SET_DUMPABLE, 0);
    if (!gl) {
        // What a test forks and leaves becomes this process's to reap and sweep.
        prctl(PR_SET_CHILD_SUBREAPER, 1);
        // cg-grade's SIGTERM at a time limit is for the test, which says where it was.
        signal(SIGTERM, SIG_IGN);
    }
    for (;;) {
        std::string input;
        int fds[2];
        double backstop = 0.0;
        if (!receive(socket, input, fds, backstop)) return 0;
        std::string text;
        std::vector<float> payload;
        splitRequest(input, text, payload);
        std::string().swap(input);
        if (gl) {
            beginTest();
            useTestPipes(fds);
            const double cpuBefore = selfCpuSeconds();
            limitCpu(backstop);
            const int status = runTest(text, payload);
            std::fflush(stdout);
            std::fflush(stderr);
            // The test's pipes closed before the answer, so that cg-grade reads them to
            // their end at once.
            dup2(devnull, kResultFd);
            dup2(output, 1);
            dup2(output, 2);
            limitCpu(0);
            reply(socket, {{"exit", status}, {"cpu", selfCpuSeconds() - cpuBefore}});
            continue;
        }
        const pid_t test = fork();
        if (test == 0) {
            close(socket);
            close(output);
            useTestPipes(fds);
            prctl(PR_SET_CHILD_SUBREAPER, 0);
            prctl(PR_SET_DUMPABLE, 1);
            installHandlers();
            limitCpu(backstop);
            beginTest();
            // exit, not _exit: as a one-test worker, the module's static destructors run
            // (a crash there is the test's) and its buffered output is flushed.
            std::exit(runTest(text, payload));
        }
        for (int fd : fds) close(fd);
        if (test < 0) {
            reply(socket, {{"error", std::string("fork: ") + std::strerror(errno)}});
            continue;
        }
        int status = 0;
        rusage usage{};
        while (wait4(test, &status, 0, &usage) < 0 && errno == EINTR) {
        }
        sweepNamespace();
        nlohmann::json answer = {{"cpu", cpuSeconds(usage)}};
        if (WIFSIGNALED(status)) {
            answer["signal"] = WTERMSIG(status);
        } else {
            answer["exit"] = WEXITSTATUS(status);
        }
        reply(socket, answer);
    }
}

}  // namespace

int main(int argc, char** argv) {
    installHandlers();
    if (argc == 3 && std::strcmp(argv[1], "--serve") == 0) return serve(std::strcmp(argv[2], "gl") == 0);
    mark("main");
    // The request: a JSON line, then binary inputs of the size it announces, read
    // straight into their buffer.
    std::string text;
    {
        char c;
        while (read(0, &c, 1) == 1 && c != '\n') text += c;
    }
    std::vector<float> payload;
    try {
        const size_t bytes = nlohmann::json::parse(text).value("payload_bytes", static_cast<size_t>(0));
        payload.resize(bytes / sizeof(float));
    } catch (const std::exception&) {
        // runTest reports the malformed request.
    }
    char* into = reinterpret_cast<char*>(payload.data());
    size_t done = 0;
    while (done < payload.size() * sizeof(float)) {
        const ssize_t n = read(0, into + done, payload.size() * sizeof(float) - done);
        if (n <= 0) break;
        done += static_cast<size_t>(n);
    }
    if (done < payload.size() * sizeof(float)) payload.resize(done / sizeof(float));  // cut short: runTest says so
    // Student code gets no stdin.
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    return runTest(text, payload);
}
