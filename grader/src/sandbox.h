#pragma once
// The walls around a test's child process (on top of its resource limits, child.h):
//
//   - Landlock (Linux 5.13+): the worker may read only what it needs (its program, the
//     one module it grades, the shaders, the scenes; never grader/, where the references
//     are, nor the build's other modules, such as the solution's), write nothing
//     but /dev/null, make no TCP connections, and (Landlock ABI 6+) signal no process
//     outside its own sandbox, such as cg-grade;
//   - a user, PID and network namespace (where unprivileged user namespaces are
//     allowed): the worker is process 1 of its own PID namespace, so everything it forks
//     dies with it, and it sees no network;
//   - when cg-grade runs as root (as Gradescope runs it), the child drops to nobody
//     before anything else.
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

    // In the forked child, before it starts the worker: async-signal-safe calls only.
    // Drops privileges and enters the namespaces; when namespaces are used the calling
    // process stays behind as a waiter and returns only in the new PID namespace's
    // first process (it mirrors that one's exit status and never returns itself).
    // Returns null, or the step that failed (the child must then not run the worker).
    const char* enterInChild() const;
    // Last, right before execve: Landlock (it needs no_new_privs), from the ruleset the
    // child kept open as `rulesetFd`.
    bool restrictInChild(int rulesetFd) const;

    // The ruleset's file descriptor in the parent (-1 without Landlock).
    int rulesetFd() const { return ruleset_; }

private:
    int landlockAbi_ = 0;
    int ruleset_ = -1;
    bool namespaces_ = false;
    bool dropPrivileges_ = false;
    std::string blockedFor_;  // as root: the path nobody cannot reach, so no drop to nobody
    uid_t uid_ = 0;
    gid_t gid_ = 0;
};

// What this machine offers, probed once: the Landlock ABI (0: none) and whether an
// unprivileged process may make a user namespace.
int landlockAbiVersion();
bool userNamespacesWork();

}  // namespace cg::grader
