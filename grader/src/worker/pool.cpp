#include "worker/pool.h"

#include "worker/sandbox.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

namespace cg::grader {

namespace {

using Clock = std::chrono::steady_clock;

void closeFd(int& fd) {
    if (fd >= 0) close(fd);
    fd = -1;
}

// The control line and the test's two pipes (worker/main.cpp, receive()).
bool sendRequest(int socket, const std::string& line, int output, int result) {
    iovec io{const_cast<char*>(line.data()), line.size()};
    alignas(cmsghdr) char control[CMSG_SPACE(2 * sizeof(int))] = {};
    msghdr message{};
    message.msg_iov = &io;
    message.msg_iovlen = 1;
    message.msg_control = control;
    message.msg_controllen = sizeof control;
    cmsghdr* c = CMSG_FIRSTHDR(&message);
    c->cmsg_level = SOL_SOCKET;
    c->cmsg_type = SCM_RIGHTS;
    c->cmsg_len = CMSG_LEN(2 * sizeof(int));
    const int fds[2] = {output, result};
    std::memcpy(CMSG_DATA(c), fds, sizeof fds);
    size_t sent = 0;
    // The fds go with the first byte; the rest of a short line follows plainly.
    for (;;) {
        const ssize_t n = sendmsg(socket, &message, MSG_NOSIGNAL);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        sent = static_cast<size_t>(n);
        break;
    }
    while (sent < line.size()) {
        const ssize_t n = send(socket, line.data() + sent, line.size() - sent, MSG_NOSIGNAL);
        if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
        if (n <= 0) return false;
        sent += static_cast<size_t>(n);
    }
    return true;
}

}  // namespace

struct WorkerPool::Worker {
    std::string kind;
    StartedChild child;
    const Sandbox* sandbox = nullptr;
    bool fresh = true;  // no test run in it yet (its exec time is this test's)
    std::set<std::string> affinities;  // what the tests it ran compiled

    ~Worker() {
        // An idle worker at the grading's end: the socket closed, it ends by itself (and
        // each process of the sandbox reaps the next, so that the CPU time of all of them
        // reaches cg-grade's own rusage, as the benches and the class script measure it);
        // killed if it has not within a second.
        closeFd(child.input);
        int status = 0;
        end(status, 1.0);
    }
    // Reaped, with everything in it (its PID namespace goes with it): after `grace`
    // seconds for it to end by itself (a worker that is dying reports how), killed.
    void end(int& status, double grace) {
        reap(status, grace);
        closeFd(child.input);
        closeFd(child.output);
        if (sandbox) sandbox->removeProcessGroup(child.processGroup);
        child.processGroup.clear();
        child.releaseExecPage();
    }
    void reap(int& status, double grace) {
        if (child.pid > 0) {
            const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(grace));
            pid_t reaped = 0;
            while ((reaped = waitpid(child.pid, &status, WNOHANG)) == 0 && Clock::now() < until) usleep(1000);
            if (reaped == 0) {
                kill(-child.pid, SIGKILL);
                kill(child.pid, SIGKILL);
                while (waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
                }
            }
            child.pid = -1;
        }
    }
};

WorkerPool::WorkerPool(bool forkingWorker) : forkingWorker_(forkingWorker) {}

WorkerPool::~WorkerPool() = default;

int WorkerPool::started() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return started_;
}

std::string WorkerPool::kindFor(const std::string& requestKind, const std::string& language,
                                const std::string& path) const {
    const bool gl = (requestKind == "numeric" && language == "glsl") || (requestKind == "image" && path != "software");
    if (gl) return "gl";
    return forkingWorker_ ? "cpp" : "";
}

ChildResult WorkerPool::run(const std::string& kind, const ChildSpec& spec, const std::string& affinity) {
    ChildResult r;
    r.timing.started = clockSeconds(CLOCK_MONOTONIC);
    const double cpuAtStart = clockSeconds(CLOCK_THREAD_CPUTIME_ID);
    std::unique_ptr<Worker> worker;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto chosen = idle_.end();
        for (auto it = idle_.begin(); it != idle_.end(); ++it) {
            if ((*it)->kind != kind) continue;
            if (chosen == idle_.end()) chosen = it;
            if (!affinity.empty() && (*it)->affinities.count(affinity)) {
                chosen = it;
                break;
            }
        }
        if (chosen != idle_.end()) {
            worker = std::move(*chosen);
            idle_.erase(chosen);
        }
    }
    if (!worker) {
        ChildSpec serverSpec = spec;
        serverSpec.argv = {spec.argv.at(0), "--serve", kind};
        serverSpec.input.clear();
        // RLIMIT_CPU is set per test by the worker (its child's, or its own soft limit).
        serverSpec.limits.cpuSeconds = 0;
        worker = std::make_unique<Worker>();
        worker->kind = kind;
        worker->sandbox = spec.sandbox;
        worker->child = startChild(serverSpec, true);
        if (worker->child.pid < 0) {
            r.spawnError = worker->child.error;
            r.timing.ended = clockSeconds(CLOCK_MONOTONIC);
            return r;
        }
        setNonBlocking(worker->child.input);
        setNonBlocking(worker->child.output);
        std::lock_guard<std::mutex> lock(mutex_);
        ++started_;
    }
    const pid_t pid = worker->child.pid;
    const int socket = worker->child.input;

    // The test's own pipes: what it prints, and its result.
    int outPipe[2], resultPipe[2];
    if (pipe2(outPipe, O_CLOEXEC) != 0) {
        r.spawnError = std::strerror(errno);
        return r;
    }
    if (pipe2(resultPipe, O_CLOEXEC) != 0) {
        r.spawnError = std::strerror(errno);
        close(outPipe[0]);
        close(outPipe[1]);
        return r;
    }
    // Where its time limit counts from: the worker tree's CPU time before this test.
    const double cpuBefore = treeCpuSeconds(pid);
    const std::string line =
        nlohmann::json{{"bytes", spec.input.size()}, {"cpu_backstop", spec.limits.cpuSeconds}}.dump() + "\n";
    r.timing.forked = clockSeconds(CLOCK_MONOTONIC);
    r.timing.spawnCpu = clockSeconds(CLOCK_THREAD_CPUTIME_ID) - cpuAtStart;
    const bool usable = sendRequest(socket, line, outPipe[1], resultPipe[1]);
    close(outPipe[1]);
    close(resultPipe[1]);
    if (!usable && !worker->fresh) {
        // An idle worker that is gone (killed from outside between tests): the test has
        // not started; a fresh worker runs it.
        close(outPipe[0]);
        close(resultPipe[0]);
        int status = 0;
        worker->end(status, 0.0);
        return run(kind, spec, affinity);
    }
    int outFd = outPipe[0], resultFd = resultPipe[0];
    int& serverOut = worker->child.output;  // the worker's own stdout and stderr
    setNonBlocking(outFd);
    setNonBlocking(resultFd);

    const auto start = Clock::now();
    // As runChild: after a limit the test is asked to stop (SIGTERM to the worker's
    // group, which the cpp worker ignores and its test does not), then killed.
    LimitWatch watch(spec, pid, cpuBefore);
    r.cpuLimited = watch.cpuLimited();
    size_t written = 0;
    std::string answerText;
    bool answered = false, died = false;
    int status = 0;
    char buffer[4096];
    while (usable && !answered && !died && watch.check(r.cpuSeconds)) {
        pollfd fds[4];
        int count = 0;
        fds[count++] = {socket, static_cast<short>(POLLIN | (written < spec.input.size() ? POLLOUT : 0)), 0};
        if (outFd >= 0) fds[count++] = {outFd, POLLIN, 0};
        if (resultFd >= 0) fds[count++] = {resultFd, POLLIN, 0};
        if (serverOut >= 0) fds[count++] = {serverOut, POLLIN, 0};
        poll(fds, static_cast<nfds_t>(count), watch.pollMilliseconds());
        for (int i = 0; i < count; ++i) {
            if (!fds[i].revents) continue;
            if (fds[i].fd == socket) {
                if ((fds[i].revents & POLLOUT) && written < spec.input.size()) {
                    const ssize_t n = send(socket, spec.input.data() + written, spec.input.size() - written,
                                           MSG_NOSIGNAL | MSG_DONTWAIT);
                    if (n > 0) written += static_cast<size_t>(n);
                }
                if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) {
                    const ssize_t n = recv(socket, buffer, sizeof buffer, MSG_DONTWAIT);
                    if (n > 0) {
                        answerText.append(buffer, static_cast<size_t>(n));
                        answered = answerText.find('\n') != std::string::npos;
                    } else if (n == 0) {
                        died = true;  // the worker is gone: its exit status says how
                    }
                }
            } else if (fds[i].fd == outFd) {
                readOutputPipe(outFd, spec, r);
            } else if (fds[i].fd == resultFd) {
                readResultPipe(resultFd, spec, r);
            } else if (fds[i].fd == serverOut) {
                readOutputPipe(serverOut, spec, r);
            }
        }
        if (waitpid(pid, &status, WNOHANG) == pid) {
            died = true;
            worker->child.pid = -1;  // reaped: its status is in `status`
        }
    }
    r.timing.reaped = clockSeconds(CLOCK_MONOTONIC);
    nlohmann::json answer;
    if (answered) {
        try {
            answer = nlohmann::json::parse(answerText.substr(0, answerText.find('\n')));
        } catch (const nlohmann::json::exception&) {
            answered = false;
        }
    }
    if (answered && answer.contains("error")) {
        r.spawnError = answer.value("error", "the worker could not run the test");
    }
    // A limit reached, or the worker gone or in doubt: it is not used again.
    const bool keep = usable && answered && watch.stop() == LimitWatch::Stop::None && !died && r.spawnError.empty();
    if (!keep) {
        // Stopped at a limit: killed now. Gone by itself: a moment to end as it ends
        // (the sandbox's waiter mirrors how the worker ended), then killed.
        worker->reap(status, watch.stop() == LimitWatch::Stop::None && (died || !usable) ? 2.0 : 0.0);
        readOutputPipe(serverOut, spec, r);  // e.g. the sandbox's own message, at a failed start
        worker->end(status, 0.0);
    }
    // What is still in the pipes: their writers are gone (the test, and in the GL
    // worker the test's copies, closed before the answer).
    drainToEnd(outFd, resultFd, spec, r);
    closeFd(outFd);
    closeFd(resultFd);
    r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (answered) r.cpuSeconds = std::max(r.cpuSeconds, answer.value("cpu", 0.0));
    if (watch.stop() == LimitWatch::Stop::None && !r.spawnError.empty()) {
        r.outcome = ChildResult::Outcome::SpawnFailed;
    } else if (watch.stop() == LimitWatch::Stop::None && answered) {
        // The test's own end, as the worker saw it.
        if (answer.contains("signal")) {
            r.outcome = ChildResult::Outcome::Signaled;
            r.signal = answer.value("signal", 0);
        } else {
            r.outcome = ChildResult::Outcome::Exited;
            r.exitCode = answer.value("exit", 0);
        }
    } else {
        // A limit; or the worker itself ended (a crash of the GL worker, a test that
        // killed the cpp worker, a sandbox that could not be set up): as a worker of its
        // own would.
        setOutcome(r, watch.stop(), status);
    }
    r.timing.exec = worker->fresh ? worker->child.execTime() : 0.0;
    worker->fresh = false;
    r.timing.ended = clockSeconds(CLOCK_MONOTONIC);
    r.timing.parentCpu = clockSeconds(CLOCK_THREAD_CPUTIME_ID) - cpuAtStart;
    if (keep) {
        if (!affinity.empty()) worker->affinities.insert(affinity);
        std::lock_guard<std::mutex> lock(mutex_);
        idle_.push_back(std::move(worker));
    }
    return r;
}

}  // namespace cg::grader
