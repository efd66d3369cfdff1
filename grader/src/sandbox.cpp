#include "sandbox.h"

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <grp.h>
#include <pwd.h>
#include <sched.h>
#include <sys/prctl.h>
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

bool userNamespacesWork() {
    // Try it once, in a throwaway child (an unshare in this process would be permanent).
    static const bool works = [] {
        const pid_t pid = fork();
        if (pid < 0) return false;
        if (pid == 0) _exit(unshare(CLONE_NEWUSER | CLONE_NEWPID | CLONE_NEWNET) == 0 ? 0 : 1);
        int status = 0;
        waitpid(pid, &status, 0);
        return WIFEXITED(status) && WEXITSTATUS(status) == 0;
    }();
    return works;
}

Sandbox::Sandbox(const SandboxPolicy& policy) {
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
    namespaces_ = userNamespacesWork();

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
    // What any program needs: the system's libraries and configuration, /proc and /sys
    // (llvmpipe reads the CPU's features there), and a few devices.
    for (const char* system : {"/usr", "/lib", "/lib32", "/lib64", "/libx32", "/bin", "/sbin", "/etc", "/proc", "/sys"}) {
        addPath(ruleset_, system, read | kFsExecute, handled);
    }
    for (const char* device : {"/dev/null", "/dev/zero", "/dev/full", "/dev/urandom", "/dev/random"}) {
        addPath(ruleset_, device, read | kFsWriteFile, handled);
    }
    addPath(ruleset_, "/dev/dri", read | kFsWriteFile | kFsIoctlDev, handled);  // a GPU's render node for EGL
    for (const std::string& path : policy.readable) addPath(ruleset_, path, read, handled);
    for (const std::string& path : policy.executable) addPath(ruleset_, path, read | kFsExecute, handled);
}

Sandbox::~Sandbox() {
    if (ruleset_ >= 0) close(ruleset_);
}

std::string Sandbox::describe() const {
    std::string text;
    if (landlockAbi_ > 0) {
        text += "Landlock (ABI " + std::to_string(landlockAbi_) + "): reads only its program, the module graded, the shaders and the scenes";
        text += ", writes nothing";
        if (landlockAbi_ >= 4) text += ", no TCP";
        if (landlockAbi_ >= 6) text += ", signals nothing outside";
    } else {
        text += "no Landlock on this kernel (the worker can read and write what the user can)";
    }
    text += namespaces_ ? "; its own user, PID and network namespaces" : "; no user namespaces (shares PIDs and network)";
    if (dropPrivileges_) text += "; runs as nobody";
    if (!blockedFor_.empty()) {
        text += "; runs as root, not nobody: nobody cannot reach " + blockedFor_ +
                " (give other users read and search permission on the tree, chmod o+rX, to add that wall)";
    }
    return text;
}

const char* Sandbox::enterInChild() const {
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
    const uid_t uid = getuid();
    const gid_t gid = getgid();
    if (unshare(CLONE_NEWUSER | CLONE_NEWPID | CLONE_NEWNET) != 0) return "unshare (user, PID and network namespaces)";
    char map[48];
    writeFile("/proc/self/setgroups", "deny");
    idMap(map, static_cast<unsigned>(uid));
    if (!writeFile("/proc/self/uid_map", map)) return "writing uid_map";
    idMap(map, static_cast<unsigned>(gid));
    if (!writeFile("/proc/self/gid_map", map)) return "writing gid_map";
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
