#pragma once
// Persistent workers: a grading's tests run in a few long-lived cg-grade-worker
// processes (`--serve cpp`, `--serve gl`; worker/main.cpp) instead of one started per
// test, behind the same walls (the sandbox, the address-space and process limits), so
// that a test pays for its own work and not for a sandbox, a program start, a module
// load, a GL context and its shaders each time.
//
// What a test may do stays its own, as with a worker per test:
//   - Each test gets pipes of its own for stdout and stderr and for its result (fd 3),
//     handed to the worker with its request: a flood, a forged result or an early exit
//     lands on that test alone.
//   - cpp: the worker never loads student code; it forks a child per test, which loads
//     the module and runs it. After the child ends, whatever it left in the worker's PID
//     namespace is killed, and every System V IPC object in its IPC namespace removed,
//     before the next test. The child's exit status comes back on
//     the socket from the worker, which the child cannot reach (it is not dumpable).
//   - gl: the worker runs the GLSL tests itself, on one context, with each program
//     compiled once; it loads no module, so no student C++ runs there, only shaders,
//     which cannot write to a file descriptor.
//   - The time limit is the CPU time the worker's whole tree used since the test began,
//     measured here as for a worker per test; at the limit the test is asked to stop
//     (SIGTERM: it says where it was), then the whole worker is killed.
//   - A worker that crashed, was killed or reached a limit is never used again: the
//     next test starts a fresh one.
// Only where the sandbox gives the worker a PID namespace of its own does the cpp kind
// run persistently (the sweep needs one); elsewhere each C++ test still has a worker
// of its own. --worker-per-test (cg-grade) turns both off.
#include "worker/child.h"

#include <memory>
#include <set>
#include <mutex>
#include <string>
#include <vector>

namespace cg::grader {

class WorkerPool {
public:
    // `forkingWorker`: whether C++ tests may run in a persistent forking worker (the
    // sandbox puts each worker in a PID namespace of its own).
    explicit WorkerPool(bool forkingWorker);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    // The persistent kind a worker request goes to: "gl" (GLSL numeric tests, GL
    // images), "cpp" (the rest), or "" for a worker of its own.
    std::string kindFor(const std::string& requestKind, const std::string& language, const std::string& path) const;

    // Runs one test, spec.input its request (JSON line and payload), in an idle worker
    // of `kind`, or a new one made with spec's walls, limits and environment. The result
    // reads as runChild's would for a worker of its own. `affinity` names what the test
    // compiles (its GLSL function, or "images"): an idle worker that ran a test of the
    // same name has its programs already, and is taken first.
    ChildResult run(const std::string& kind, const ChildSpec& spec, const std::string& affinity = "");

    // Workers started so far, for the tests and the bench.
    int started() const;

private:
    struct Worker;
    bool forkingWorker_;
    mutable std::mutex mutex_;
    std::vector<std::unique_ptr<Worker>> idle_;
    int started_ = 0;
};

}  // namespace cg::grader
