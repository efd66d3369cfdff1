#pragma once
// The walls around a test's child process (on top of its resource limits, child.h):
//
//   - Landlock (Linux 5.13+): the worker may read only what it needs (its program, the
//     one module it grades, the shaders, the scenes; never grader/, where the references
//     are, nor the build's other modules, such as the solution's), write nothing
//     but /dev/null, make no TCP connections, and (Landlock ABI 6+) signal no process
//     outside its own sandbox, such as cg-grade;
//   - a user, PID, network and IPC namespace (where unprivileged user namespaces are
//     allowed; as root without them, the PID, network and IPC namespaces alone): the
//     worker runs in its own PID namespace, so everything it forks dies with it; it sees
//     no network, and no System V IPC object (shared memory, semaphores) outlives it or
//     reaches another worker;
//   - when cg-grade runs as root (as Gradescope runs it), the child drops to nobody
//     before anything else;
//   - a process count of its own (the process wall): RLIMIT_NPROC counts all processes
//     of a user, so a fork bomb in one worker would starve the workers beside it. Set
//     inside the worker's own user namespace, the limit counts that namespace's
//     processes alone (Linux 5.14+); where the worker stays root (whom RLIMIT_NPROC does
//     not bind) or there are no user namespaces, a pids cgroup per worker does it; where
//     neither is possible, cg-grade runs the tests one at a time.
//
// Each wall is used where the machine offers it; describe() says which are up.
#include <memory>
#include <string>
#include <sys/types.h>
#include <vector>

namespace cg::grader {

struct SandboxPolicy {
    std::vector<std::string> readable;    // folders and files the worker may read
    std::vector<std::string> executable;  // folders whose programs it may start (read too)
    std::vector<std::string> writable;    // folders it may create and write files in (read too)
    // The worker's view of the system: /usr, /lib, /etc, /proc, /sys and a few devices
    // (llvmpipe needs them). Off for the compiler's cage (build_main.cpp), which names
    // the toolchain's folders itself and may read no device, /proc or /etc.
    bool systemDefaults = true;
    // For describe(): what it may read and write, in words.
    std::string readsText = "its program, the module graded, the shaders, the scenes and their measured tables";
    std::string writesText = "nothing";
};

// Made once in the parent, before any child is forked; applied in each child.
class Sandbox {
public:
    // Builds what the machine allows (never throws: a wall that cannot go up is left
    // out and described as such).
    explicit Sandbox(const SandboxPolicy& policy);
    ~Sandbox();
    Sandbox(const Sandbox&) = delete;
    Sandbox& operator=(const Sandbox&) = delete;

    // "landlock (ABI 7): read-only ..., no writes, no TCP, no signals out; user, PID and
    // network namespaces; running as nobody".
    std::string describe() const;

    int landlockAbi() const { return landlockAbi_; }
    bool namespaces() const { return namespaces_; }
    bool dropsPrivileges() const { return dropPrivileges_; }
    uid_t workerUid() const { return uid_; }  // when it drops privileges
    gid_t workerGid() const { return gid_; }

    enum class ProcessWall { UserNamespace, Cgroup, None };
    ProcessWall processWall() const { return processWall_; }
    // Whether workers may run side by side: each has a process count of its own.
    bool separatesProcesses() const { return processWall_ != ProcessWall::None; }

    // In the parent, before each fork: the child's own pids cgroup (ProcessWall::Cgroup),
    // as the path of its cgroup.procs file for enterInChild; "" otherwise or on failure.
    std::string makeProcessGroup(int processes) const;
    // After the child and everything in it are dead.
    void removeProcessGroup(const std::string& procsFile) const;

    // In the forked child, before it starts the worker: async-signal-safe calls only.
    // Joins its process group (the cgroup.procs file, or null), drops privileges, enters
    // the namespaces and sets the process limit (`processes`, 0: none); when namespaces
    // are used the calling process stays behind as a waiter and returns only in the new
    // PID namespace's second process (it mirrors that one's exit status and never
    // returns itself). Returns null, or the step that failed (errno tells why; the child
    // must then not run the worker).
    const char* enterInChild(int processes, const char* processGroup) const;
    // Last, right before execve: Landlock (it needs no_new_privs), from the ruleset the
    // child kept open as `rulesetFd`.
    bool restrictInChild(int rulesetFd) const;

    // The ruleset's file descriptor in the parent (-1 without Landlock).
    int rulesetFd() const { return ruleset_; }

private:
    int landlockAbi_ = 0;
    int ruleset_ = -1;
    bool namespaces_ = false;      // PID, network and IPC
    bool userNamespace_ = false;   // ... inside a user namespace of its own
    ProcessWall processWall_ = ProcessWall::None;
    std::string cgroupBase_;       // where the per-worker pids cgroups go
    bool dropPrivileges_ = false;
    std::string blockedFor_;  // as root: the path nobody cannot reach, so no drop to nobody
    std::string readsText_, writesText_;
    uid_t uid_ = 0;
    gid_t gid_ = 0;
};

// What this machine offers, probed once: the Landlock ABI (0: none) and whether an
// unprivileged process may make a user namespace.
int landlockAbiVersion();
bool userNamespacesWork();
// As root: whether PID, network and IPC namespaces can be made without a user namespace.
bool rootNamespacesWork();
// A folder in which this process may make pids cgroups (v1, or v2 with pids delegated),
// or "".
std::string pidsCgroupBase();

}  // namespace cg::grader
