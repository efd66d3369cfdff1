#include "child.h"

#include "sandbox.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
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
[[noreturn]] void execChild(const ChildSpec& spec, char* const* argv, char* const* envp, int in, int out,
                            int result) {
    setpgid(0, 0);  // its own process group, so a timeout kills what it started too
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    // The sandbox's ruleset out of the way first: its number may be one of 0 to 4.
    const int kept = spec.sandbox && spec.sandbox->rulesetFd() >= 0 ? fcntl(spec.sandbox->rulesetFd(), F_DUPFD, 16) : -1;
    dup2(in, 0);
    dup2(out, 1);
    dup2(out, 2);
    dup2(result, 3);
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
    if (spec.limits.processes > 0) setLimit(RLIMIT_NPROC, static_cast<rlim_t>(spec.limits.processes));
    // Default dispositions: the grader's own ignored signals must not leak into the test.
    signal(SIGPIPE, SIG_DFL);
    if (spec.sandbox) {
        if (const char* failed = spec.sandbox->enterInChild()) {
            say("cg-grade: cannot set up the sandbox: ");
            say(failed);
            say(" failed\n");
            _exit(126);
        }
        if (!spec.sandbox->restrictInChild(ruleset)) {
            say("cg-grade: cannot restrict the worker with Landlock\n");
            _exit(126);
        }
    }
    execve(argv[0], argv, envp);
    say("cg-grade: cannot start the test worker\n");
    _exit(127);
}

void setNonBlocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

}  // namespace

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

std::string ChildResult::describe(double timeoutSeconds) const {
    char buffer[64];
    switch (outcome) {
        case Outcome::TimedOut:
            std::snprintf(buffer, sizeof buffer, "%g", timeoutSeconds);
            return std::string("timed out after ") + buffer + " s (an endless loop?)";
        case Outcome::Signaled: return "crashed: " + signalName(signal);
        case Outcome::Exited: return "exited with status " + std::to_string(exitCode);
        case Outcome::SpawnFailed: return "could not start: " + spawnError;
    }
    return "?";
}

ChildResult runChild(const ChildSpec& spec) {
    ChildResult r;
    int inPipe[2], outPipe[2], resultPipe[2];
    if (pipe2(inPipe, O_CLOEXEC) != 0) {
        r.spawnError = std::strerror(errno);
        return r;
    }
    if (pipe2(outPipe, O_CLOEXEC) != 0 || pipe2(resultPipe, O_CLOEXEC) != 0) {
        r.spawnError = std::strerror(errno);
        close(inPipe[0]);
        close(inPipe[1]);
        return r;
    }

    // Everything the child needs is built before fork: after it, only exec-safe calls.
    std::vector<char*> argv;
    for (const std::string& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // This process's environment, where spec.environment overrides a variable of the
    // same name (getenv takes the first of two).
    std::vector<std::string> environment;
    auto nameOf = [](const std::string& e) { return e.substr(0, e.find('=')); };
    for (char** e = environ; *e; ++e) {
        const std::string name = nameOf(*e);
        const bool overridden = std::any_of(spec.environment.begin(), spec.environment.end(),
                                            [&](const std::string& o) { return nameOf(o) == name; });
        if (!overridden) environment.emplace_back(*e);
    }
    environment.insert(environment.end(), spec.environment.begin(), spec.environment.end());
    std::vector<char*> envp;
    for (const std::string& e : environment) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);

    const auto start = Clock::now();
    const pid_t pid = fork();
    if (pid < 0) {
        r.spawnError = std::string("fork: ") + std::strerror(errno);
        for (int fd : {inPipe[0], inPipe[1], outPipe[0], outPipe[1], resultPipe[0], resultPipe[1]}) close(fd);
        return r;
    }
    if (pid == 0) execChild(spec, argv.data(), envp.data(), inPipe[0], outPipe[1], resultPipe[1]);
    setpgid(pid, pid);  // also here, so that kill(-pid) works whoever runs first
    close(inPipe[0]);
    close(outPipe[1]);
    close(resultPipe[1]);

    int inFd = inPipe[1], outFd = outPipe[0], resultFd = resultPipe[0];
    setNonBlocking(inFd);
    setNonBlocking(outFd);
    setNonBlocking(resultFd);
    size_t written = 0;
    if (spec.input.empty()) {
        close(inFd);
        inFd = -1;
    }

    const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(spec.timeoutSeconds));
    bool timedOut = false, exited = false, askedToStop = false;
    // The last part of the time limit: the worker has been asked to stop and say where
    // it was; after it, the whole group is killed.
    const auto kStopGrace = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(std::min(0.3, spec.timeoutSeconds / 10.0)));
    int status = 0;
    char buffer[65536];
    auto drain = [&](int& fd, bool isResult) {
        while (fd >= 0) {
            const ssize_t n = read(fd, buffer, sizeof buffer);
            if (n > 0) {
                if (isResult) {
                    if (r.result.size() + static_cast<size_t>(n) > spec.maxResultBytes) {
                        r.resultTruncated = true;
                    } else {
                        r.result.append(buffer, static_cast<size_t>(n));
                    }
                } else {
                    r.outputBytes += static_cast<size_t>(n);
                    if (r.output.size() < spec.maxOutputBytes) {
                        r.output.append(buffer,
                                        std::min(static_cast<size_t>(n), spec.maxOutputBytes - r.output.size()));
                    }
                }
                continue;
            }
            if (n < 0 && (errno == EAGAIN || errno == EINTR)) return;
            close(fd);  // end of file, or an error
            fd = -1;
        }
    };
    // Until the child exits: feed its stdin, collect its output and its result. A
    // grandchild that keeps the pipes open does not keep the parent waiting: once the
    // child has exited, its whole process group is killed.
    while (!exited) {
        const auto now = Clock::now();
        if (now >= deadline) {
            timedOut = true;
            break;
        }
        if (!askedToStop && now >= deadline - kStopGrace) {
            // Ask first: the worker's SIGTERM handler says on fd 3 what it was doing. To
            // the group: in a sandbox the worker is a grandchild (sandbox.h).
            kill(-pid, SIGTERM);
            askedToStop = true;
        }
        pollfd fds[3];
        int count = 0;
        if (inFd >= 0) fds[count++] = {inFd, POLLOUT, 0};
        if (outFd >= 0) fds[count++] = {outFd, POLLIN, 0};
        if (resultFd >= 0) fds[count++] = {resultFd, POLLIN, 0};
        const long long left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count() + 1;
        // Wake at least every 20 ms to notice the child's exit.
        poll(fds, static_cast<nfds_t>(count), static_cast<int>(std::min(left, 20LL)));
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
                drain(outFd, false);
            } else if (fds[i].fd == resultFd) {
                drain(resultFd, true);
            }
        }
        if (waitpid(pid, &status, WNOHANG) == pid) exited = true;
    }
    // Stopped by our SIGTERM: that is the time limit, whatever the exit status says.
    if (exited && askedToStop) timedOut = true;
    kill(-pid, SIGKILL);  // the child's group: whatever it forked goes with it
    if (!exited) waitpid(pid, &status, 0);
    // What is still in the pipes (their writers are dead now, or soon).
    const auto drainDeadline = Clock::now() + std::chrono::milliseconds(500);
    while ((outFd >= 0 || resultFd >= 0) && Clock::now() < drainDeadline) {
        pollfd fds[2];
        int count = 0;
        if (outFd >= 0) fds[count++] = {outFd, POLLIN, 0};
        if (resultFd >= 0) fds[count++] = {resultFd, POLLIN, 0};
        poll(fds, static_cast<nfds_t>(count), 20);
        drain(outFd, false);
        drain(resultFd, true);
    }
    for (int fd : {inFd, outFd, resultFd}) {
        if (fd >= 0) close(fd);
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (timedOut) {
        r.outcome = ChildResult::Outcome::TimedOut;
    } else if (WIFSIGNALED(status)) {
        r.outcome = ChildResult::Outcome::Signaled;
        r.signal = WTERMSIG(status);
    } else {
        r.outcome = ChildResult::Outcome::Exited;
        r.exitCode = WEXITSTATUS(status);
    }
    return r;
}

}  // namespace cg::grader
