#pragma once
// Running one test in a child process: the parent alone scores and writes results;
// whatever the child does (crash, abort, loop, flood its output, exit early) it can
// only cost its own test.
#include <string>
#include <sys/types.h>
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

// The whole of a small file of /proc or /sys, read with plain system calls ("" when it
// is gone or unreadable).
std::string readProcFile(const char* path);

// CPU seconds used so far by `root`, its threads and every descendant still alive (and
// those they have waited for), read from /proc; 0 when it is gone.
double treeCpuSeconds(pid_t root);

// "SIGSEGV (segmentation fault)".
std::string signalName(int signal);

}  // namespace cg::grader
