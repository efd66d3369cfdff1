#pragma once
// Running one test in a child process: the parent alone scores and writes results;
// whatever the child does (crash, abort, loop, flood its output, exit early) it can
// only cost its own test.
#include <chrono>
#include <string>
#include <sys/resource.h>
#include <sys/types.h>
#include <time.h>
#include <vector>

namespace cg::grader {

class Sandbox;

struct ResourceLimits {
    double cpuSeconds = 30.0;         // RLIMIT_CPU of each process: the kernel's backstop
    double addressSpaceMiB = 4096.0;  // RLIMIT_AS (llvmpipe reserves much more than it uses)
    double fileSizeMiB = 64.0;        // RLIMIT_FSIZE
    // Processes and threads the child's whole tree may have at once, counted for this
    // child alone (the sandbox's process wall, sandbox.h); 0 = no limit.
    int processes = 0;
};

struct ChildSpec {
    std::vector<std::string> argv;  // argv[0] is the program's path
    std::string input;              // written to the child's stdin, which is then closed
    // The time limit: CPU seconds of the child, all its threads and all its descendants,
    // measured by this process while it runs (so a loaded machine does not shorten it).
    // 0: none, and timeoutSeconds is the limit.
    double cpuLimitSeconds = 0.0;
    double timeoutSeconds = 10.0;   // wall clock: with a CPU limit, the backstop for a child that waits
    size_t maxResultBytes = 256u << 20;  // the result channel (fd 3)
    size_t maxOutputBytes = 16u << 10;   // stdout and stderr kept (the rest is counted)
    ResourceLimits limits;
    std::vector<std::string> environment;  // extra NAME=value entries
    bool onlyThisEnvironment = false;      // `environment` alone, nothing of this process's
    // Where stdout and stderr go instead of a pipe, with no result channel (fd 3): for a
    // child that must not find a pipe to itself it could reopen through /proc/self/fd
    // and block on (the compiler's cage). Read back into `output` when it ends.
    std::string outputFile;
    const Sandbox* sandbox = nullptr;      // the walls around it (sandbox.h), or none
};

// Where a child's wall time went, on the monotonic clock (CLOCK_MONOTONIC, seconds; the
// worker's own stage marks use it too, worker/protocol.h). For the bench that measures a
// test's fixed cost (bench/test_cost.sh); nothing is graded on it.
struct ChildTiming {
    double started = 0.0;    // runChild called
    double forked = 0.0;     // right before fork(): pipes, environment, process group made
    double exec = 0.0;       // in the child, right before execve: the sandbox is up (0: unknown)
    double reaped = 0.0;     // the child's exit seen
    double ended = 0.0;      // its pipes drained, runChild returning
    double spawnCpu = 0.0;   // CPU seconds of the calling thread up to the fork
    double parentCpu = 0.0;  // ... and in all of runChild (spawn, polls, reads)
};

struct ChildResult {
    // TimedOut: the wall-clock limit; CpuLimit: the CPU-time limit.
    enum class Outcome { Exited, Signaled, TimedOut, CpuLimit, SpawnFailed };
    Outcome outcome = Outcome::SpawnFailed;
    int exitCode = -1;
    int signal = 0;
    std::string result;        // what the child wrote on fd 3
    bool resultTruncated = false;
    std::string output;        // stdout and stderr interleaved, the first maxOutputBytes
    size_t outputBytes = 0;    // how much it printed in all
    double seconds = 0.0;     // wall clock
    double cpuSeconds = 0.0;  // CPU time of the whole tree, as last measured
    bool cpuLimited = false;  // whether a CPU-time limit applied (then the wall clock is a backstop)
    std::string spawnError;
    ChildTiming timing;

    // "crashed: SIGSEGV (segmentation fault)", "used more than its 10 s of CPU time",
    // "exited with status 3". `limitSeconds`: the limit that applied to the outcome.
    std::string describe(double limitSeconds) const;
};

ChildResult runChild(const ChildSpec& spec);

// A child started, behind spec's walls and limits, and not yet waited for: what
// runChild does first, and what a persistent worker is made with (worker/pool.h).
struct StartedChild {
    pid_t pid = -1;       // -1: it did not start (error says why)
    int input = -1;       // the parent's end of its stdin: a pipe, or a socket (socketInput)
    int output = -1;      // its stdout and stderr (-1 with spec.outputFile)
    int result = -1;      // its fd 3 (-1 with socketInput or spec.outputFile)
    std::string processGroup;  // its pids cgroup, for Sandbox::removeProcessGroup
    std::string error;
    double forked = 0.0;  // CLOCK_MONOTONIC right before the fork
    volatile double* execAt = nullptr;  // where the child stamps its execve (ChildTiming::exec)
    double execTime() const;
    void releaseExecPage();
};
// socketInput: stdin is a Unix stream socket (both ways; file descriptors can travel
// on it) and fd 3 is closed.
StartedChild startChild(const ChildSpec& spec, bool socketInput);

// The whole of a small file of /proc or /sys, read with plain system calls ("" when it
// is gone or unreadable).
std::string readProcFile(const char* path);

// CPU seconds used so far by `root`, its threads and every descendant still alive (and
// those they have waited for), read from /proc; 0 when it is gone.
double treeCpuSeconds(pid_t root);

// The time limits of a running child, as runChild and the persistent workers
// (worker/pool.h) keep them: the CPU time of the tree under `group` (less `cpuBefore`)
// against spec.cpuLimitSeconds, sampled every 40 ms, and the wall clock against
// spec.timeoutSeconds. At a limit the group is asked to stop (SIGTERM: the worker's
// handler says on fd 3 where it was) and given a grace, wall-clock time generous enough
// for a loaded machine to schedule the handler.
class LimitWatch {
public:
    enum class Stop { None, Wall, Cpu };
    LimitWatch(const ChildSpec& spec, pid_t group, double cpuBefore = 0.0);
    // Samples and acts; false once the wait is over (the grace or the deadline passed).
    // `cpuSeconds` keeps the largest CPU time seen.
    bool check(double& cpuSeconds);
    int pollMilliseconds() const;  // how long the next poll may wait: at most 20 ms
    Stop stop() const { return stop_; }
    bool cpuLimited() const { return cpuLimit_ > 0; }

private:
    using Clock = std::chrono::steady_clock;
    void askToStop(Stop why, Clock::time_point now);
    pid_t group_;
    double cpuBefore_, cpuLimit_;
    Clock::time_point deadline_, stopAt_ = Clock::time_point::max(), nextSample_;
    Clock::duration grace_;
    Stop stop_ = Stop::None;
};

// The clock's time in seconds (CLOCK_MONOTONIC, CLOCK_THREAD_CPUTIME_ID, ...);
// async-signal-safe, so a child may read it between fork and exec.
double clockSeconds(clockid_t clock);
void setNonBlocking(int fd);  // -1: nothing
// What a child's output pipe (stdout and stderr) and result pipe (fd 3) hold now, read
// into r within spec's caps (drainPipe's rules).
void readOutputPipe(int& fd, const ChildSpec& spec, ChildResult& r);
void readResultPipe(int& fd, const ChildSpec& spec, ChildResult& r);
// ... and then until both are closed, once their writers are gone (at most 500 ms).
void drainToEnd(int& outFd, int& resultFd, const ChildSpec& spec, ChildResult& r);
// r.outcome (and its signal or exit code): the limit that stopped the child, else how
// its wait status says it ended.
void setOutcome(ChildResult& r, LimitWatch::Stop stop, int status);
// User plus system seconds of a rusage.
double cpuSeconds(const struct rusage& usage);
// All of `size` bytes written to fd (a blocking one), again after EINTR; false if it
// could not.
bool writeAll(int fd, const char* data, size_t size);

// Reads what a non-blocking pipe holds now into `into`, at most `cap` bytes kept
// (`whole`: a read that would pass the cap is dropped whole, as for a result, which is
// then unusable; else the start is kept, as for output); `truncated` when anything was
// left out, `counted` (if any) adds every byte read. Closes fd (and sets it to -1) at
// its end.
void drainPipe(int& fd, std::string& into, size_t cap, bool whole, bool& truncated, size_t* counted);

// "SIGSEGV (segmentation fault)".
std::string signalName(int signal);

}  // namespace cg::grader
