#include "worker/child.h"

#include "worker/sandbox.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <dirent.h>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <thread>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char** environ;

namespace cg::grader {

namespace {

using Clock = std::chrono::steady_clock;

void setLimit(int resource, rlim_t value) {
    struct rlimit limit{value, value};
    setrlimit(resource, &limit);
}

rlim_t mib(double value) { return static_cast<rlim_t>(value * 1024.0 * 1024.0); }

void say(const char* message) {
    ssize_t ignored = write(2, message, std::strlen(message));
    (void)ignored;
}

// In the child between fork and exec: only async-signal-safe calls.
// `execAt`: a page shared with the parent, where the time right before execve goes (the
// sandbox's set-up ends there), or null.
[[noreturn]] void execChild(const ChildSpec& spec, char* const* argv, char* const* envp, int in, int out,
                            int result, const char* processGroup, volatile double* execAt) {
    // A stop request that comes before the exec must end this copy of the parent, not
    // run the parent's own handler for it.
    signal(SIGTERM, SIG_DFL);
    setpgid(0, 0);  // its own process group, so a timeout kills what it started too
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    // Orphans of the worker stay in this tree (without a PID namespace they would go to
    // init), so that their CPU time counts and they die with it.
    prctl(PR_SET_CHILD_SUBREAPER, 1);
    // The sandbox's ruleset out of the way first: its number may be one of 0 to 4.
    const int kept = spec.sandbox && spec.sandbox->rulesetFd() >= 0 ? fcntl(spec.sandbox->rulesetFd(), F_DUPFD, 16) : -1;
    dup2(in, 0);
    dup2(out, 1);
    dup2(out, 2);
    if (result >= 0) {
        dup2(result, 3);
    } else {
        close(3);
    }
    // Nothing else of the parent's stays open in the child, but the sandbox's ruleset.
    int ruleset = -1;
    if (kept >= 0) {
        ruleset = 4;
        dup2(kept, ruleset);
    }
    if (syscall(SYS_close_range, static_cast<unsigned>(ruleset < 0 ? 4 : 5), ~0u, 0u) != 0) {
        for (int fd = ruleset < 0 ? 4 : 5; fd < 1024; ++fd) close(fd);
    }
    setLimit(RLIMIT_CORE, 0);
    if (spec.limits.cpuSeconds > 0) setLimit(RLIMIT_CPU, static_cast<rlim_t>(spec.limits.cpuSeconds + 0.999));
    if (spec.limits.addressSpaceMiB > 0) setLimit(RLIMIT_AS, mib(spec.limits.addressSpaceMiB));
    if (spec.limits.fileSizeMiB > 0) setLimit(RLIMIT_FSIZE, mib(spec.limits.fileSizeMiB));
    // Without a sandbox, RLIMIT_NPROC is all there is (it counts every process of the
    // user); in one, the sandbox counts this child's processes alone (sandbox.h).
    if (!spec.sandbox && spec.limits.processes > 0) setLimit(RLIMIT_NPROC, static_cast<rlim_t>(spec.limits.processes));
    // Default dispositions: the grader's own ignored signals must not leak into the test.
    signal(SIGPIPE, SIG_DFL);
    if (spec.sandbox) {
        if (const char* failed = spec.sandbox->enterInChild(spec.limits.processes, processGroup)) {
            // The errno goes too: EAGAIN here is the machine's, not the submission's
            // (cg-grade tries again; worker/client.cpp).
            const int error = errno;
            char number[16];
            int n = 0;
            for (int e = error; n == 0 || e > 0; e /= 10) number[n++] = static_cast<char>('0' + e % 10);
            char text[16];
            for (int i = 0; i < n; ++i) text[i] = number[n - 1 - i];
            text[n] = '\0';
            say("cg-grade: cannot set up the sandbox: ");
            say(failed);
            say(" failed (errno ");
            say(text);
            say(")\n");
            _exit(126);
        }
        if (!spec.sandbox->restrictInChild(ruleset)) {
            say("cg-grade: cannot restrict the worker with Landlock\n");
            _exit(126);
        }
    }
    if (execAt) *execAt = clockSeconds(CLOCK_MONOTONIC);
    execve(argv[0], argv, envp);
    say("cg-grade: cannot start the test worker\n");
    _exit(127);
}

}  // namespace

double clockSeconds(clockid_t clock) {
    timespec t{};
    clock_gettime(clock, &t);
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

void setNonBlocking(int fd) {
    if (fd >= 0) fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
}

namespace {
Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

LimitWatch::LimitWatch(const ChildSpec& spec, pid_t group, double cpuBefore)
    : group_(group),
      cpuBefore_(cpuBefore),
      cpuLimit_(spec.cpuLimitSeconds),
      deadline_(Clock::now() + seconds(spec.timeoutSeconds)),
      nextSample_(Clock::now()),
      grace_(seconds(spec.cpuLimitSeconds > 0 ? std::min(1.0, spec.timeoutSeconds / 4.0)
                                               : std::min(0.3, spec.timeoutSeconds / 10.0))) {}

void LimitWatch::askToStop(Stop why, Clock::time_point now) {
    // To the group: in a sandbox the worker is a grandchild (sandbox.h).
    kill(-group_, SIGTERM);
    stop_ = why;
    stopAt_ = now + grace_;
}

bool LimitWatch::check(double& cpuSeconds) {
    const auto now = Clock::now();
    if (now >= stopAt_ || now >= deadline_) {
        if (stop_ == Stop::None) stop_ = Stop::Wall;
        return false;
    }
    if (stop_ == Stop::None && now >= deadline_ - grace_) askToStop(Stop::Wall, now);
    if (cpuLimit_ > 0 && now >= nextSample_) {
        cpuSeconds = std::max(cpuSeconds, treeCpuSeconds(group_) - cpuBefore_);
        nextSample_ = now + std::chrono::milliseconds(40);
        if (stop_ == Stop::None && cpuSeconds >= cpuLimit_) askToStop(Stop::Cpu, now);
    }
    return true;
}

int LimitWatch::pollMilliseconds() const {
    const long long left =
        std::chrono::duration_cast<std::chrono::milliseconds>(std::min(deadline_, stopAt_) - Clock::now()).count() + 1;
    return static_cast<int>(std::max(0LL, std::min(left, 20LL)));
}

void drainPipe(int& fd, std::string& into, size_t cap, bool whole, bool& truncated, size_t* counted) {
    char buffer[65536];
    while (fd >= 0) {
        const ssize_t n = read(fd, buffer, sizeof buffer);
        if (n > 0) {
            const size_t got = static_cast<size_t>(n);
            if (counted) *counted += got;
            if (into.size() + got > cap) {
                truncated = true;
                if (!whole) into.append(buffer, cap - std::min(cap, into.size()));
            } else {
                into.append(buffer, got);
            }
            continue;
        }
        if (n < 0 && (errno == EAGAIN || errno == EINTR)) return;
        close(fd);  // end of file, or an error
        fd = -1;
    }
}

std::string signalName(int signal) {
    switch (signal) {
        case SIGSEGV: return "SIGSEGV (segmentation fault: a bad pointer, an index out of range, or a stack overflow)";
        case SIGABRT: return "SIGABRT (aborted: an assert, std::terminate or an uncaught exception)";
        case SIGFPE: return "SIGFPE (arithmetic exception: an integer division by zero?)";
        case SIGBUS: return "SIGBUS (bus error)";
        case SIGILL: return "SIGILL (illegal instruction)";
        case SIGKILL: return "SIGKILL (killed)";
        case SIGXCPU: return "SIGXCPU (CPU time limit exceeded)";
        case SIGXFSZ: return "SIGXFSZ (file size limit exceeded)";
        case SIGTERM: return "SIGTERM (terminated)";
        case SIGTRAP: return "SIGTRAP (trap)";
        case SIGPIPE: return "SIGPIPE (broken pipe)";
        default: {
            const char* name = strsignal(signal);
            return "signal " + std::to_string(signal) + (name ? std::string(" (") + name + ")" : "");
        }
    }
}

std::string ChildResult::describe(double limitSeconds) const {
    char buffer[160];
    switch (outcome) {
        case Outcome::CpuLimit:
            std::snprintf(buffer, sizeof buffer, "timed out: used more than its %g s of CPU time", limitSeconds);
            return std::string(buffer) + " (an endless loop?)";
        case Outcome::TimedOut:
            if (!cpuLimited) {
                std::snprintf(buffer, sizeof buffer, "timed out after %g s (an endless loop?)", limitSeconds);
                return buffer;
            }
            std::snprintf(buffer, sizeof buffer, "timed out: did not finish within %g s of wall-clock time, having used %.1f s of CPU",
                          limitSeconds, cpuSeconds);
            return std::string(buffer) + " (it waits or sleeps: a blocking call, a sleep, a lock?)";
        case Outcome::Signaled: return "crashed: " + signalName(signal);
        case Outcome::Exited: return "exited with status " + std::to_string(exitCode);
        case Outcome::SpawnFailed: return "could not start: " + spawnError;
    }
    return "?";
}

std::string readProcFile(const char* path) {
    const int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return "";
    std::string text;
    char buffer[4096];
    for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<size_t>(n));
    close(fd);
    return text;
}

namespace {

// utime + stime + cutime + cstime of /proc/<pid>/stat, in clock ticks.
unsigned long long processTicks(pid_t pid) {
    char path[64];
    std::snprintf(path, sizeof path, "/proc/%d/stat", static_cast<int>(pid));
    const std::string stat = readProcFile(path);
    // "pid (comm) state ppid ...": comm may hold spaces and ')', so count from the last ')'.
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) return 0;
    const char* p = stat.c_str() + close + 1;
    unsigned long long ticks = 0;
    // Fields 3 (state) to 17 (cstime); 14 to 17 are the times.
    for (int field = 3; field <= 17 && *p; ++field) {
        while (*p == ' ') ++p;
        char* end = nullptr;
        const unsigned long long value = std::strtoull(p, &end, 10);
        if (field >= 14) ticks += value;
        p = end && end != p ? end : p + 1;
        while (*p && *p != ' ') ++p;
    }
    return ticks;
}

}  // namespace

double treeCpuSeconds(pid_t root) {
    static const double secondsPerTick = 1.0 / static_cast<double>(sysconf(_SC_CLK_TCK));
    unsigned long long ticks = 0;
    std::vector<pid_t> todo{root};
    // Each process's children, per thread (/proc/<pid>/task/<tid>/children). Orphans are
    // reparented to the PID namespace's first process or to the child itself (a
    // subreaper), so nothing the child started falls out of the tree.
    for (size_t visited = 0; !todo.empty() && visited < 65536; ++visited) {
        const pid_t pid = todo.back();
        todo.pop_back();
        ticks += processTicks(pid);
        char path[64];
        std::snprintf(path, sizeof path, "/proc/%d/task", static_cast<int>(pid));
        DIR* tasks = opendir(path);
        if (!tasks) continue;
        while (const dirent* task = readdir(tasks)) {
            if (task->d_name[0] < '0' || task->d_name[0] > '9') continue;
            char childrenPath[320];
            std::snprintf(childrenPath, sizeof childrenPath, "/proc/%d/task/%s/children", static_cast<int>(pid),
                          task->d_name);
            const std::string children = readProcFile(childrenPath);
            const char* p = children.c_str();
            while (*p) {
                char* end = nullptr;
                const long child = std::strtol(p, &end, 10);
                if (end == p) break;
                if (child > 0) todo.push_back(static_cast<pid_t>(child));
                p = end;
            }
        }
        closedir(tasks);
    }
    return static_cast<double>(ticks) * secondsPerTick;
}

StartedChild startChild(const ChildSpec& spec, bool socketInput) {
    StartedChild c;
    int inPipe[2], outPipe[2], resultPipe[2];
    // A persistent worker's stdin is a socket, so that each test's pipes can be handed
    // over with its request (SCM_RIGHTS; worker/pool.h); its fd 3 is then not used.
    const int inMade = socketInput ? socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, inPipe) : pipe2(inPipe, O_CLOEXEC);
    if (inMade != 0) {
        c.error = std::strerror(errno);
        return c;
    }
    if (pipe2(outPipe, O_CLOEXEC) != 0 || pipe2(resultPipe, O_CLOEXEC) != 0) {
        c.error = std::strerror(errno);
        close(inPipe[0]);
        close(inPipe[1]);
        return c;
    }
    if (socketInput) {
        close(resultPipe[0]);
        close(resultPipe[1]);
        resultPipe[0] = resultPipe[1] = -1;
    }
    auto closeAll = [&] {
        for (int fd : {inPipe[0], inPipe[1], outPipe[0], outPipe[1], resultPipe[0], resultPipe[1]}) {
            if (fd >= 0) close(fd);
        }
    };

    // Everything the child needs is built before fork: after it, only exec-safe calls.
    std::vector<char*> argv;
    for (const std::string& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // This process's environment, where spec.environment overrides a variable of the
    // same name (getenv takes the first of two).
    std::vector<std::string> environment;
    auto nameOf = [](const std::string& e) { return e.substr(0, e.find('=')); };
    for (char** e = environ; *e && !spec.onlyThisEnvironment; ++e) {
        const std::string name = nameOf(*e);
        const bool overridden = std::any_of(spec.environment.begin(), spec.environment.end(),
                                            [&](const std::string& o) { return nameOf(o) == name; });
        if (!overridden) environment.emplace_back(*e);
    }
    environment.insert(environment.end(), spec.environment.begin(), spec.environment.end());
    std::vector<char*> envp;
    for (const std::string& e : environment) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);

    const int outputFd =
        spec.outputFile.empty() ? -1 : open(spec.outputFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (!spec.outputFile.empty() && outputFd < 0) {
        c.error = spec.outputFile + ": " + std::strerror(errno);
        closeAll();
        return c;
    }
    // The child's own process wall, where the sandbox makes one per child (a cgroup).
    c.processGroup = spec.sandbox ? spec.sandbox->makeProcessGroup(spec.limits.processes) : std::string();
    // The child writes when its exec starts here (a shared page outlives the exec in the
    // parent; with namespaces the worker is a grandchild, which inherits it too).
    void* page = mmap(nullptr, sizeof(double), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    c.execAt = page == MAP_FAILED ? nullptr : static_cast<volatile double*>(page);
    if (c.execAt) *c.execAt = 0.0;
    // A fork that fails for want of a process slot (EAGAIN: the machine is full, perhaps
    // of another grading's fork bomb) is tried again for a while: it is not the test's.
    c.forked = clockSeconds(CLOCK_MONOTONIC);
    pid_t pid = -1;
    for (int attempt = 0; attempt < 12; ++attempt) {
        pid = fork();
        if (pid >= 0 || errno != EAGAIN) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(50 << std::min(attempt, 4)));
    }
    if (pid < 0) {
        c.error = std::string("fork: ") + std::strerror(errno);
        closeAll();
        if (outputFd >= 0) close(outputFd);
        if (spec.sandbox) spec.sandbox->removeProcessGroup(c.processGroup);
        c.releaseExecPage();
        return c;
    }
    if (pid == 0) {
        execChild(spec, argv.data(), envp.data(), inPipe[0], outputFd >= 0 ? outputFd : outPipe[1],
                  outputFd >= 0 ? -1 : resultPipe[1], c.processGroup.empty() ? nullptr : c.processGroup.c_str(),
                  c.execAt);
    }
    setpgid(pid, pid);  // also here, so that kill(-pid) works whoever runs first
    c.pid = pid;
    close(inPipe[0]);
    close(outPipe[1]);
    if (resultPipe[1] >= 0) close(resultPipe[1]);
    c.input = inPipe[1];
    c.output = outPipe[0];
    c.result = resultPipe[0];
    if (outputFd >= 0) {
        // Nothing comes through the pipes: the file has it all.
        close(outputFd);
        close(c.output);
        if (c.result >= 0) close(c.result);
        c.output = c.result = -1;
    }
    return c;
}

double StartedChild::execTime() const { return execAt ? *execAt : 0.0; }

void StartedChild::releaseExecPage() {
    if (execAt) munmap(const_cast<double*>(execAt), sizeof(double));
    execAt = nullptr;
}

void readOutputPipe(int& fd, const ChildSpec& spec, ChildResult& r) {
    bool cut = false;  // output keeps its start; outputBytes says how much more there was
    drainPipe(fd, r.output, spec.maxOutputBytes, false, cut, &r.outputBytes);
}

void readResultPipe(int& fd, const ChildSpec& spec, ChildResult& r) {
    drainPipe(fd, r.result, spec.maxResultBytes, true, r.resultTruncated, nullptr);
}

void drainToEnd(int& outFd, int& resultFd, const ChildSpec& spec, ChildResult& r) {
    const auto deadline = Clock::now() + std::chrono::milliseconds(500);
    while ((outFd >= 0 || resultFd >= 0) && Clock::now() < deadline) {
        pollfd fds[2];
        int count = 0;
        if (outFd >= 0) fds[count++] = {outFd, POLLIN, 0};
        if (resultFd >= 0) fds[count++] = {resultFd, POLLIN, 0};
        poll(fds, static_cast<nfds_t>(count), 20);
        readOutputPipe(outFd, spec, r);
        readResultPipe(resultFd, spec, r);
    }
}

void setOutcome(ChildResult& r, LimitWatch::Stop stop, int status) {
    if (stop == LimitWatch::Stop::Cpu) {
        r.outcome = ChildResult::Outcome::CpuLimit;
    } else if (stop == LimitWatch::Stop::Wall) {
        r.outcome = ChildResult::Outcome::TimedOut;
    } else if (WIFSIGNALED(status)) {
        r.outcome = ChildResult::Outcome::Signaled;
        r.signal = WTERMSIG(status);
    } else {
        r.outcome = ChildResult::Outcome::Exited;
        r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
}

double cpuSeconds(const struct rusage& usage) {
    return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
           static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
}

bool writeAll(int fd, const char* data, size_t size) {
    for (size_t done = 0; done < size;) {
        const ssize_t n = write(fd, data + done, size - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += static_cast<size_t>(n);
    }
    return true;
}

ChildResult runChild(const ChildSpec& spec) {
    ChildResult r;
    r.timing.started = clockSeconds(CLOCK_MONOTONIC);
    const double cpuAtStart = clockSeconds(CLOCK_THREAD_CPUTIME_ID);
    StartedChild child = startChild(spec, false);
    r.timing.forked = child.forked;
    auto recordTiming = [&] {
        r.timing.ended = clockSeconds(CLOCK_MONOTONIC);
        r.timing.parentCpu = clockSeconds(CLOCK_THREAD_CPUTIME_ID) - cpuAtStart;
        r.timing.exec = child.execTime();
        child.releaseExecPage();
    };
    r.timing.spawnCpu = clockSeconds(CLOCK_THREAD_CPUTIME_ID) - cpuAtStart;
    if (child.pid < 0) {
        r.spawnError = child.error;
        recordTiming();
        return r;
    }
    const auto start = Clock::now();
    const pid_t pid = child.pid;
    const std::string& processGroup = child.processGroup;
    int inFd = child.input, outFd = child.output, resultFd = child.result;
    setNonBlocking(inFd);
    setNonBlocking(outFd);
    setNonBlocking(resultFd);
    size_t written = 0;
    if (spec.input.empty()) {
        close(inFd);
        inFd = -1;
    }

    LimitWatch watch(spec, pid);
    r.cpuLimited = watch.cpuLimited();
    bool exited = false;
    struct rusage usage {};
    int status = 0;
    // Until the child exits: feed its stdin, collect its output and its result. A
    // grandchild that keeps the pipes open does not keep the parent waiting: once the
    // child has exited, its whole process group is killed.
    while (!exited && watch.check(r.cpuSeconds)) {
        pollfd fds[3];
        int count = 0;
        if (inFd >= 0) fds[count++] = {inFd, POLLOUT, 0};
        if (outFd >= 0) fds[count++] = {outFd, POLLIN, 0};
        if (resultFd >= 0) fds[count++] = {resultFd, POLLIN, 0};
        // Wake at least every 20 ms to notice the child's exit.
        poll(fds, static_cast<nfds_t>(count), watch.pollMilliseconds());
        for (int i = 0; i < count; ++i) {
            if (!fds[i].revents) continue;
            if (fds[i].fd == inFd) {
                const ssize_t n = write(inFd, spec.input.data() + written, spec.input.size() - written);
                if (n > 0) written += static_cast<size_t>(n);
                if ((n < 0 && errno != EAGAIN && errno != EINTR) || written == spec.input.size() ||
                    (fds[i].revents & (POLLERR | POLLHUP))) {
                    close(inFd);
                    inFd = -1;
                }
            } else if (fds[i].fd == outFd) {
                readOutputPipe(outFd, spec, r);
            } else if (fds[i].fd == resultFd) {
                readResultPipe(resultFd, spec, r);
            }
        }
        if (wait4(pid, &status, WNOHANG, &usage) == pid) exited = true;
    }
    r.timing.reaped = clockSeconds(CLOCK_MONOTONIC);
    // Stopped by our SIGTERM, or killed after it: that is the limit, whatever the exit
    // status says.
    kill(-pid, SIGKILL);  // the child's group: whatever it forked goes with it
    if (!exited) wait4(pid, &status, 0, &usage);
    if (spec.sandbox) spec.sandbox->removeProcessGroup(processGroup);
    // What the child and the descendants it waited for used, in all.
    r.cpuSeconds = std::max(r.cpuSeconds, cpuSeconds(usage));
    // What is still in the pipes (their writers are dead now, or soon).
    drainToEnd(outFd, resultFd, spec, r);
    for (int fd : {inFd, outFd, resultFd}) {
        if (fd >= 0) close(fd);
    }
    if (!spec.outputFile.empty()) {
        const int fd = open(spec.outputFile.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd >= 0) {
            struct stat st {};
            fstat(fd, &st);
            r.outputBytes = static_cast<size_t>(st.st_size);
            r.output.resize(std::min(r.outputBytes, spec.maxOutputBytes));
            const ssize_t n = pread(fd, r.output.data(), r.output.size(), 0);
            r.output.resize(n > 0 ? static_cast<size_t>(n) : 0);
            close(fd);
        }
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    recordTiming();
    setOutcome(r, watch.stop(), status);
    return r;
}

}  // namespace cg::grader
