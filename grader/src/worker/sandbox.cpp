#include "worker/sandbox.h"

#include "worker/child.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <grp.h>
#include <pwd.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

namespace cg::grader {

namespace {

// Landlock's user-space interface (linux/landlock.h), spelled out: Debian 12's headers
// predate ABI 4 (networks) and ABI 6 (scopes), which this kernel may well have.
constexpr uint64_t kFsExecute = 1ull << 0, kFsWriteFile = 1ull << 1, kFsReadFile = 1ull << 2,
                   kFsReadDir = 1ull << 3, kFsRemoveDir = 1ull << 4, kFsRemoveFile = 1ull << 5,
                   kFsMakeChar = 1ull << 6, kFsMakeDir = 1ull << 7, kFsMakeReg = 1ull << 8,
                   kFsMakeSock = 1ull << 9, kFsMakeFifo = 1ull << 10, kFsMakeBlock = 1ull << 11,
                   kFsMakeSym = 1ull << 12, kFsRefer = 1ull << 13, kFsTruncate = 1ull << 14,
                   kFsIoctlDev = 1ull << 15;
constexpr uint64_t kNetBindTcp = 1ull << 0, kNetConnectTcp = 1ull << 1;
constexpr uint64_t kScopeAbstractUnixSocket = 1ull << 0, kScopeSignal = 1ull << 1;
constexpr int kRulePathBeneath = 1;
constexpr unsigned kCreateRulesetVersion = 1u << 0;

struct RulesetAttr {
    uint64_t handledAccessFs;
    uint64_t handledAccessNet;  // ABI 4
    uint64_t scoped;            // ABI 6
};

struct __attribute__((packed)) PathBeneathAttr {
    uint64_t allowedAccess;
    int32_t parentFd;
};

long landlockCreate(const RulesetAttr* attr, size_t size, unsigned flags) {
    return syscall(SYS_landlock_create_ruleset, attr, size, flags);
}

// The rights this ABI knows: handling all of them denies all that no rule allows.
uint64_t fsRights(int abi) {
    uint64_t rights = kFsExecute | kFsWriteFile | kFsReadFile | kFsReadDir | kFsRemoveDir | kFsRemoveFile |
                      kFsMakeChar | kFsMakeDir | kFsMakeReg | kFsMakeSock | kFsMakeFifo | kFsMakeBlock | kFsMakeSym;
    if (abi >= 2) rights |= kFsRefer;
    if (abi >= 3) rights |= kFsTruncate;
    if (abi >= 5) rights |= kFsIoctlDev;
    return rights;
}

bool addPath(int ruleset, const std::string& path, uint64_t access, uint64_t handled) {
    const int fd = open(path.c_str(), O_PATH | O_CLOEXEC);
    if (fd < 0) return false;
    struct stat st {};
    fstat(fd, &st);
    // Rights that apply to directories only are refused on a file.
    if (!S_ISDIR(st.st_mode)) access &= kFsExecute | kFsWriteFile | kFsReadFile | kFsTruncate | kFsIoctlDev;
    PathBeneathAttr rule{access & handled, fd};
    const long ok = syscall(SYS_landlock_add_rule, ruleset, kRulePathBeneath, &rule, 0);
    close(fd);
    return ok == 0;
}

// Async-signal-safe writes for the child's /proc files.
bool writeFile(const char* path, const char* text) {
    const int fd = open(path, O_WRONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const size_t n = std::strlen(text);
    const bool ok = write(fd, text, n) == static_cast<ssize_t>(n);
    close(fd);
    return ok;
}

// "U U 1\n" without snprintf (not async-signal-safe).
void idMap(char* out, unsigned id) {
    char digits[16];
    int n = 0;
    do {
        digits[n++] = static_cast<char>('0' + id % 10);
        id /= 10;
    } while (id);
    char* p = out;
    for (int pass = 0; pass < 2; ++pass) {
        for (int i = n - 1; i >= 0; --i) *p++ = digits[i];
        *p++ = ' ';
    }
    *p++ = '1';
    *p++ = '\n';
    *p = '\0';
}

// The first folder on the way to `path` that another user cannot pass, or the path
// itself when it cannot read it ("" when nobody can reach and read it). A clone in a
// mktemp folder (mode 0700) is the usual case.
std::string unreachableByOthers(const std::string& path) {
    std::string prefix;
    size_t at = 0;
    while (at != std::string::npos) {
        const size_t next = path.find('/', at + 1);
        prefix = path.substr(0, next);
        at = next;
        if (prefix.empty()) continue;
        struct stat st {};
        if (stat(prefix.c_str(), &st) != 0) return "";  // missing: the worker will say so
        const bool last = next == std::string::npos;
        const mode_t need = S_ISDIR(st.st_mode) ? (last ? S_IROTH | S_IXOTH : S_IXOTH) : S_IROTH;
        if ((st.st_mode & need) != need) return prefix;
    }
    return "";
}

}  // namespace

int landlockAbiVersion() {
    static const int abi = [] {
        const long v = landlockCreate(nullptr, 0, kCreateRulesetVersion);
        return v < 0 ? 0 : static_cast<int>(v);
    }();
    return abi;
}

namespace {

// Whether unshare(flags) works, tried once in a throwaway child (an unshare in this
// process would be permanent).
bool unshareWorks(int flags) {
    const pid_t pid = fork();
    if (pid < 0) return false;
    if (pid == 0) _exit(unshare(flags) == 0 ? 0 : 1);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

constexpr int kWorkerNamespaces = CLONE_NEWPID | CLONE_NEWNET | CLONE_NEWIPC;

}  // namespace

bool userNamespacesWork() {
    static const bool works = unshareWorks(CLONE_NEWUSER | kWorkerNamespaces);
    return works;
}

bool rootNamespacesWork() {
    static const bool works = geteuid() == 0 && unshareWorks(kWorkerNamespaces);
    return works;
}

std::string pidsCgroupBase() {
    static const std::string base = [] {
        // This process's cgroups ("N:pids:/path" for v1, "0::/path" for v2) and where
        // each hierarchy is mounted (/proc/self/mountinfo: field 5 the mount point, the
        // file system type and options after " - ").
        const std::string cgroups = readProcFile("/proc/self/cgroup");
        const std::string mounts = readProcFile("/proc/self/mountinfo");
        std::vector<std::string> candidates;
        size_t at = 0;
        while (at < mounts.size()) {
            const size_t end = std::min(mounts.find('\n', at), mounts.size());
            const std::string line = mounts.substr(at, end - at);
            at = end + 1;
            const size_t dash = line.find(" - ");
            if (dash == std::string::npos) continue;
            std::vector<std::string> fields;
            for (size_t p = 0, q; p < dash; p = q + 1) {
                q = line.find(' ', p);
                if (q == std::string::npos || q > dash) q = dash;
                fields.push_back(line.substr(p, q - p));
            }
            if (fields.size() < 5) continue;
            const std::string rest = line.substr(dash + 3);
            const std::string mountPoint = fields[4];
            auto ownPath = [&](const std::string& prefix) {
                const size_t found = cgroups.find(prefix);
                if (found == std::string::npos || (found > 0 && cgroups[found - 1] != '\n')) return std::string();
                const size_t start = found + prefix.size();
                return cgroups.substr(start, cgroups.find('\n', start) - start);
            };
            if (rest.rfind("cgroup ", 0) == 0 && (rest.find(",pids") != std::string::npos || rest.find(" pids") != std::string::npos)) {
                for (size_t p = 0; p < cgroups.size();) {  // "N:pids:/path"
                    const size_t e = std::min(cgroups.find('\n', p), cgroups.size());
                    const std::string entry = cgroups.substr(p, e - p);
                    p = e + 1;
                    const size_t c1 = entry.find(':'), c2 = entry.find(':', c1 + 1);
                    if (c1 == std::string::npos || c2 == std::string::npos) continue;
                    if (entry.substr(c1 + 1, c2 - c1 - 1) == "pids") candidates.push_back(mountPoint + entry.substr(c2 + 1));
                }
            } else if (rest.rfind("cgroup2 ", 0) == 0) {
                const std::string own = ownPath("0::");
                const std::string base2 = mountPoint + (own == "/" ? "" : own);
                if (readProcFile((base2 + "/cgroup.subtree_control").c_str()).find("pids") != std::string::npos) {
                    candidates.push_back(base2);
                }
            }
        }
        // The first in which a group can be made and limited.
        for (std::string candidate : candidates) {
            while (candidate.size() > 1 && candidate.back() == '/') candidate.pop_back();
            const std::string probe = candidate + "/cg-grade-probe-" + std::to_string(getpid());
            if (mkdir(probe.c_str(), 0755) != 0) continue;
            struct stat st {};
            const bool limited = stat((probe + "/pids.max").c_str(), &st) == 0;
            rmdir(probe.c_str());
            if (limited) return candidate;
        }
        return std::string();
    }();
    return base;
}

Sandbox::Sandbox(const SandboxPolicy& policy) : readsText_(policy.readsText), writesText_(policy.writesText) {
    if (geteuid() == 0) {
        // Gradescope runs the autograder as root: the student's code must not be.
        const passwd* nobody = getpwnam("nobody");
        const group* nogroup = getgrnam("nogroup");
        uid_ = nobody ? nobody->pw_uid : 65534;
        gid_ = nogroup ? nogroup->gr_gid : (nobody ? nobody->pw_gid : 65534);
        dropPrivileges_ = true;
        // nobody must reach the worker, the module, the shaders and the scenes; where it
        // cannot, the worker runs as root inside the other walls, and says why.
        std::vector<std::string> paths = policy.readable;
        paths.insert(paths.end(), policy.executable.begin(), policy.executable.end());
        for (const std::string& path : paths) {
            blockedFor_ = unreachableByOthers(path);
            if (!blockedFor_.empty()) {
                dropPrivileges_ = false;
                break;
            }
        }
    }
    userNamespace_ = userNamespacesWork();
    namespaces_ = userNamespace_ || rootNamespacesWork();
    // The process wall: a user namespace of its own counts the worker's processes apart,
    // except for root (whom RLIMIT_NPROC does not bind); else a pids cgroup per worker.
    const bool workerIsRoot = geteuid() == 0 && !dropPrivileges_;
    if (userNamespace_ && !workerIsRoot) {
        processWall_ = ProcessWall::UserNamespace;
    } else if (!(cgroupBase_ = pidsCgroupBase()).empty()) {
        processWall_ = ProcessWall::Cgroup;
    }

    const int abi = landlockAbiVersion();
    if (abi <= 0) return;
    RulesetAttr attr{fsRights(abi), abi >= 4 ? (kNetBindTcp | kNetConnectTcp) : 0,
                     abi >= 6 ? (kScopeAbstractUnixSocket | kScopeSignal) : 0};
    const size_t size = abi >= 6 ? sizeof(RulesetAttr) : abi >= 4 ? 2 * sizeof(uint64_t) : sizeof(uint64_t);
    const long fd = landlockCreate(&attr, size, 0);
    if (fd < 0) return;
    ruleset_ = static_cast<int>(fd);
    landlockAbi_ = abi;
    const uint64_t handled = attr.handledAccessFs;
    const uint64_t read = kFsReadFile | kFsReadDir;
    if (policy.systemDefaults) {
        // What any program needs: the system's libraries and configuration, /proc and
        // /sys (llvmpipe reads the CPU's features there), and a few devices.
        for (const char* system : {"/usr", "/lib", "/lib32", "/lib64", "/libx32", "/bin", "/sbin", "/etc", "/proc", "/sys"}) {
            addPath(ruleset_, system, read | kFsExecute, handled);
        }
        for (const char* device : {"/dev/null", "/dev/zero", "/dev/full", "/dev/urandom", "/dev/random"}) {
            addPath(ruleset_, device, read | kFsWriteFile, handled);
        }
        addPath(ruleset_, "/dev/dri", read | kFsWriteFile | kFsIoctlDev, handled);  // a GPU's render node for EGL
    }
    for (const std::string& path : policy.readable) addPath(ruleset_, path, read, handled);
    for (const std::string& path : policy.executable) addPath(ruleset_, path, read | kFsExecute, handled);
    const uint64_t write = kFsWriteFile | kFsMakeReg | kFsMakeDir | kFsRemoveFile | kFsRemoveDir | kFsTruncate;
    for (const std::string& path : policy.writable) addPath(ruleset_, path, read | write, handled);
}

Sandbox::~Sandbox() {
    if (ruleset_ >= 0) close(ruleset_);
}

std::string Sandbox::describe() const {
    std::string text;
    if (landlockAbi_ > 0) {
        text += "Landlock (ABI " + std::to_string(landlockAbi_) + "): reads only " + readsText_;
        text += ", writes " + writesText_;
        if (landlockAbi_ >= 4) text += ", no TCP";
        if (landlockAbi_ >= 6) text += ", signals nothing outside";
    } else {
        text += "no Landlock on this kernel (the worker can read and write what the user can)";
    }
    text += userNamespace_ ? "; its own user, PID, network and IPC namespaces"
            : namespaces_  ? "; its own PID, network and IPC namespaces (no user namespaces here)"
                           : "; no namespaces (shares PIDs, network and System V IPC)";
    switch (processWall_) {
        case ProcessWall::UserNamespace: text += "; a process count of its own"; break;
        case ProcessWall::Cgroup: text += "; a process count of its own (a pids cgroup)"; break;
        case ProcessWall::None:
            text += "; no process count of its own here (no user namespace, no pids cgroup): tests run one at a time";
            break;
    }
    if (dropPrivileges_) text += "; runs as nobody";
    if (!blockedFor_.empty()) {
        text += "; runs as root, not nobody: nobody cannot reach " + blockedFor_ +
                " (give other users read and search permission on the tree, chmod o+rX, to add that wall)";
    }
    return text;
}

std::string Sandbox::makeProcessGroup(int processes) const {
    if (processWall_ != ProcessWall::Cgroup || processes <= 0) return "";
    static std::atomic<unsigned> counter{0};
    const std::string dir =
        cgroupBase_ + "/cg-grade-" + std::to_string(getpid()) + "-" + std::to_string(counter.fetch_add(1));
    if (mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) return "";
    if (!writeFile((dir + "/pids.max").c_str(), std::to_string(processes).c_str())) {
        rmdir(dir.c_str());
        return "";
    }
    return dir + "/cgroup.procs";
}

void Sandbox::removeProcessGroup(const std::string& procsFile) const {
    if (procsFile.empty()) return;
    const std::string dir = procsFile.substr(0, procsFile.rfind('/'));
    // Its processes were killed; the kernel may take a moment to let them go.
    for (int attempt = 0; attempt < 50 && rmdir(dir.c_str()) != 0 && errno == EBUSY; ++attempt) {
        usleep(10000);
    }
}

const char* Sandbox::enterInChild(int processes, const char* processGroup) const {
    // First, while still root: the cgroup (root's to write) and, without user
    // namespaces, the namespaces (they need CAP_SYS_ADMIN).
    if (processGroup && !writeFile(processGroup, "0")) return "joining its pids cgroup";
    if (namespaces_ && !userNamespace_ && unshare(kWorkerNamespaces) != 0) {
        return "unshare (PID, network and IPC namespaces)";
    }
    if (processWall_ == ProcessWall::None && processes > 0) {
        // All there is: a limit on all of the user's processes.
        struct rlimit limit{static_cast<rlim_t>(processes), static_cast<rlim_t>(processes)};
        setrlimit(RLIMIT_NPROC, &limit);
    }
    if (dropPrivileges_) {
        if (setgroups(0, nullptr) != 0) return "setgroups";
        if (setgid(gid_) != 0) return "setgid(nogroup)";
        if (setuid(uid_) != 0) return "setuid(nobody)";
        // A change of credentials clears both: /proc/self must stay this process's own
        // (to write its uid_map), and it must still die with cg-grade.
        prctl(PR_SET_DUMPABLE, 1);
        prctl(PR_SET_PDEATHSIG, SIGKILL);
    }
    if (!namespaces_) return nullptr;
    if (userNamespace_) {
        const uid_t uid = getuid();
        const gid_t gid = getgid();
        if (unshare(CLONE_NEWUSER | kWorkerNamespaces) != 0) return "unshare (user, PID, network and IPC namespaces)";
        char map[48];
        writeFile("/proc/self/setgroups", "deny");
        idMap(map, static_cast<unsigned>(uid));
        if (!writeFile("/proc/self/uid_map", map)) return "writing uid_map";
        idMap(map, static_cast<unsigned>(gid));
        if (!writeFile("/proc/self/gid_map", map)) return "writing gid_map";
        if (processWall_ == ProcessWall::UserNamespace && processes > 0) {
            // Set now, inside the new user namespace: the kernel counts this namespace's
            // processes against it, and the outer count against the limit this process
            // had when it made the namespace (cg-grade's, untouched).
            struct rlimit limit{static_cast<rlim_t>(processes), static_cast<rlim_t>(processes)};
            if (setrlimit(RLIMIT_NPROC, &limit) != 0) return "setrlimit(RLIMIT_NPROC)";
        }
    }
    // This process (A) stays outside the new PID namespace; its next child (B) is the
    // namespace's process 1, and B's child (C) runs the worker. The worker must not be
    // process 1 itself: an init process ignores the signals it has no handler for, so
    // abort() or a re-raised SIGSEGV would not end it as they should. When B ends,
    // everything left in the namespace (whatever the worker forked) is killed.
    // The parent's SIGTERM at the time limit is for C (which reports where it was); A
    // ignores it, and B, an init, does not get it from outside.
    signal(SIGTERM, SIG_IGN);
    int report[2];  // B tells A the signal that ended C, which B (an init) cannot re-raise
    if (pipe2(report, O_CLOEXEC) != 0) return "pipe";
    const pid_t init = fork();
    if (init < 0) return "fork into the PID namespace";
    if (init == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        close(report[0]);
        const pid_t worker = fork();
        if (worker < 0) _exit(125);
        if (worker == 0) {
            prctl(PR_SET_PDEATHSIG, SIGKILL);
            close(report[1]);
            signal(SIGTERM, SIG_DFL);
            return nullptr;  // C: on to the worker
        }
        int status = 0;
        while (waitpid(worker, &status, 0) < 0 && errno == EINTR) {
        }
        if (WIFSIGNALED(status)) {
            const unsigned char s = static_cast<unsigned char>(WTERMSIG(status));
            ssize_t ignored = write(report[1], &s, 1);
            (void)ignored;
            _exit(0);
        }
        _exit(WIFEXITED(status) ? WEXITSTATUS(status) : 125);
    }
    close(report[1]);
    int status = 0;
    while (waitpid(init, &status, 0) < 0 && errno == EINTR) {
    }
    unsigned char s = 0;
    if (read(report[0], &s, 1) == 1 && s != 0) {
        // Ended by a signal: end the same way, so that cg-grade sees which.
        signal(s, SIG_DFL);
        kill(getpid(), s);
    }
    if (WIFSIGNALED(status)) {
        signal(WTERMSIG(status), SIG_DFL);
        kill(getpid(), WTERMSIG(status));
    }
    _exit(WIFEXITED(status) ? WEXITSTATUS(status) : 125);
}

bool Sandbox::restrictInChild(int rulesetFd) const {
    if (landlockAbi_ <= 0 || rulesetFd < 0) return true;
    if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) return false;
    if (syscall(SYS_landlock_restrict_self, rulesetFd, 0) != 0) return false;
    close(rulesetFd);
    return true;
}

}  // namespace cg::grader
