// The grader's child processes: crashes, time limits, floods of output and stray
// grandchildren cost the child, never the parent; and the result channel's framing.
#include "worker/child.h"
#include "worker/protocol.h"
#include "worker/sandbox.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>
#include <unistd.h>

using Catch::Matchers::Contains;
using cg::grader::ChildResult;

namespace {
ChildResult sh(const std::string& script, double timeout = 5.0, const std::string& input = "") {
    cg::grader::ChildSpec spec;
    spec.argv = {"/bin/sh", "-c", script};
    spec.timeoutSeconds = timeout;
    spec.input = input;
    return cg::grader::runChild(spec);
}
}  // namespace

TEST_CASE("a child that crashes is reported with its signal", "[child]") {
    const ChildResult r = sh("kill -SEGV $$");
    CHECK(r.outcome == ChildResult::Outcome::Signaled);
    CHECK(r.signal == SIGSEGV);
    CHECK_THAT(r.describe(5), Contains("crashed: SIGSEGV (segmentation fault"));
    const ChildResult a = sh("kill -ABRT $$");
    CHECK_THAT(a.describe(5), Contains("SIGABRT"));
}

TEST_CASE("a child that loops is stopped at its time limit", "[child]") {
    const auto start = std::chrono::steady_clock::now();
    const ChildResult r = sh("while :; do :; done", 0.5);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(r.outcome == ChildResult::Outcome::TimedOut);
    CHECK(seconds < 2.0);
    CHECK_THAT(r.describe(0.5), Contains("timed out after 0.5 s"));
}

namespace {
ChildResult cpuLimited(const std::string& script, double cpuSeconds, double wallSeconds) {
    cg::grader::ChildSpec spec;
    spec.argv = {"/bin/sh", "-c", script};
    spec.cpuLimitSeconds = cpuSeconds;
    spec.timeoutSeconds = wallSeconds;
    return cg::grader::runChild(spec);
}
double since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

TEST_CASE("a CPU-time limit stops a loop and counts what the child started", "[child]") {
    const auto start = std::chrono::steady_clock::now();
    // Three busy processes: the child and two of its own children; their CPU time adds up.
    const ChildResult r = cpuLimited("(while :; do :; done) & (while :; do :; done) & while :; do :; done", 0.6, 30.0);
    const double seconds = since(start);
    CHECK(r.outcome == ChildResult::Outcome::CpuLimit);
    CHECK(r.cpuSeconds >= 0.6);
    CHECK(r.cpuSeconds < 3.0);
    // Far below the wall-clock backstop, loaded machine or not (its cores are shared by
    // the three loops and whatever else runs).
    CHECK(seconds < 15.0);
    CHECK_THAT(r.describe(0.6), Contains("used more than its 0.6 s of CPU time"));
}

TEST_CASE("a child that sleeps is stopped by the wall clock and not charged CPU time", "[child]") {
    const ChildResult r = cpuLimited("sleep 30", 5.0, 0.5);
    CHECK(r.outcome == ChildResult::Outcome::TimedOut);
    CHECK(r.cpuSeconds < 0.5);
    CHECK_THAT(r.describe(0.5), Contains("did not finish within 0.5 s of wall-clock time"));
}

TEST_CASE("orphans of a CPU-limited child still count and die with it", "[child]") {
    // The child starts a loop in a subshell and exits at once: the loop's parent is gone,
    // and it is reparented to the child's tree (a subreaper), not lost to init.
    const ChildResult r = cpuLimited("(sh -c 'while :; do :; done' &) ; sleep 30", 0.5, 20.0);
    CHECK(r.outcome == ChildResult::Outcome::CpuLimit);
}

TEST_CASE("the CPU time of a process tree is read from /proc", "[child]") {
    // Some CPU time of its own first: the kernel counts in ticks of 10 ms.
    volatile double sink = 0;
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(100)) sink = sink + 1.0;
    CHECK(cg::grader::treeCpuSeconds(getpid()) > 0.0);
    CHECK(cg::grader::treeCpuSeconds(999999999) == 0.0);
}

TEST_CASE("exit statuses come through", "[child]") {
    const ChildResult r = sh("exit 3");
    CHECK(r.outcome == ChildResult::Outcome::Exited);
    CHECK(r.exitCode == 3);
    CHECK(sh("true").exitCode == 0);
}

TEST_CASE("megabytes of output are counted, and only the start is kept", "[child]") {
    const ChildResult r = sh("head -c 5000000 /dev/zero | tr '\\0' x");
    CHECK(r.outcome == ChildResult::Outcome::Exited);
    CHECK(r.outputBytes == 5000000);
    CHECK(r.output.size() == 16u << 10);
}

TEST_CASE("a grandchild that keeps the pipes open does not keep the parent waiting", "[child]") {
    const auto start = std::chrono::steady_clock::now();
    const ChildResult r = sh("sleep 30 & exit 0", 10.0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(r.outcome == ChildResult::Outcome::Exited);
    CHECK(seconds < 3.0);
}

TEST_CASE("large inputs go in on stdin and results come back on fd 3", "[child]") {
    std::string input(3u << 20, 'a');
    for (size_t i = 0; i < input.size(); i += 7) input[i] = static_cast<char>('a' + i % 26);
    const ChildResult r = sh("cat >&3", 10.0, input);
    CHECK(r.outcome == ChildResult::Outcome::Exited);
    CHECK(r.result == input);
}

TEST_CASE("a program that does not exist fails to start, clearly", "[child]") {
    cg::grader::ChildSpec spec;
    spec.argv = {"/nonexistent/worker"};
    const ChildResult r = cg::grader::runChild(spec);
    CHECK(r.outcome == ChildResult::Outcome::Exited);
    CHECK(r.exitCode == 127);
    CHECK_THAT(r.output, Contains("cannot start the test worker"));
}

TEST_CASE("responses decode only when whole", "[protocol]") {
    const std::string good = cg::grader::encodeResponse({{"status", "ok"}}, "abcd");
    const cg::grader::Response r = cg::grader::decodeResponse(good);
    CHECK(r.complete);
    CHECK(r.payload == "abcd");
    CHECK(r.header["status"] == "ok");
    CHECK_FALSE(cg::grader::decodeResponse(good.substr(0, good.size() - 1)).complete);
    CHECK_THAT(cg::grader::decodeResponse(good.substr(0, good.size() - 1)).problem, Contains("cut short"));
    CHECK_THAT(cg::grader::decodeResponse("").problem, Contains("ended without a result"));
    CHECK_THAT(cg::grader::decodeResponse("{not json\n").problem, Contains("malformed"));
    CHECK_THAT(cg::grader::decodeResponse("{\"payload_bytes\": -1}\n").problem, Contains("malformed"));
    const cg::grader::Response crash =
        cg::grader::decodeResponse(std::string(cg::grader::kCrashMarker) + "signal=11 index=17 stage=evaluating\n");
    CHECK(crash.stopped);
    CHECK(crash.stopSignal == 11);
    CHECK(crash.stopIndex == 17);
    CHECK(crash.stopStage == "evaluating");
    CHECK_FALSE(crash.complete);
}

TEST_CASE("as root, a tree that nobody cannot reach keeps the worker root, and the sandbox says why", "[sandbox]") {
    if (geteuid() != 0) {
        WARN("skipped: only root drops workers to nobody");
        return;
    }
    namespace fs = std::filesystem;
    const std::string base = cg::test::tempDir("sandbox-reach");
    fs::create_directories(base + "/closed/inner");
    fs::create_directories(base + "/open/inner");
    fs::permissions(base + "/closed", fs::perms::owner_all, fs::perm_options::replace);
    fs::permissions(base + "/open", fs::perms::owner_all | fs::perms::others_read | fs::perms::others_exec,
                    fs::perm_options::replace);
    // The test folder's own ancestors must be open for the "open" case to mean anything.
    const cg::grader::Sandbox open(cg::grader::SandboxPolicy{{base + "/open/inner"}, {}});
    const cg::grader::Sandbox closed(cg::grader::SandboxPolicy{{base + "/closed/inner"}, {}});
    INFO(open.describe() << "\n" << closed.describe());
    CHECK_FALSE(closed.dropsPrivileges());
    // The first folder on the way that nobody cannot pass: base/closed, or an ancestor
    // of it where the checkout itself is closed (a mktemp folder).
    const std::string text = closed.describe();
    const std::string key = "nobody cannot reach ";
    REQUIRE(text.find(key) != std::string::npos);
    const size_t from = text.find(key) + key.size();
    const std::string blocked = text.substr(from, text.find(" (", from) - from);
    CHECK_THAT(base + "/closed", Catch::Matchers::StartsWith(blocked));
    if (open.dropsPrivileges()) CHECK_THAT(open.describe(), Catch::Matchers::Contains("runs as nobody"));
    fs::permissions(base + "/closed", fs::perms::owner_all | fs::perms::others_read | fs::perms::others_exec,
                    fs::perm_options::replace);
}

namespace {
// A hog (forks sleepers until fork fails, then holds them) and an innocent child (forks
// 20 short sleepers) started side by side under one sandbox, each limited to 64
// processes: the innocent child must not notice the hog.
void hogBesideInnocent(const cg::grader::Sandbox& sandbox) {
    auto spec = [&](const std::string& script) {
        cg::grader::ChildSpec s;
        s.argv = {"/bin/sh", "-c", script};
        s.timeoutSeconds = 30.0;
        s.limits.processes = 64;
        s.sandbox = &sandbox;
        return s;
    };
    // The subshell dies at the first fork that fails ("Cannot fork"); its sleepers stay,
    // holding the slots, while the hog waits.
    const cg::grader::ChildSpec hog =
        spec("( i=0; while [ $i -lt 1000 ]; do sleep 30 & i=$((i+1)); done; echo hog never limited ); "
             "echo hog met its limit; sleep 4");
    ChildResult hogResult;
    std::thread hogThread([&] { hogResult = cg::grader::runChild(hog); });
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // it has filled its slots by now
    const ChildResult innocent =
        cg::grader::runChild(spec("for i in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do sleep 1 & done; wait; echo innocent ok"));
    hogThread.join();
    INFO("hog: " << hogResult.output << "\ninnocent: " << innocent.output << "\n" << sandbox.describe());
    CHECK_THAT(innocent.output, Contains("innocent ok"));
    CHECK_THAT(innocent.output, !Contains("fork"));
    // The hog did meet its own limit (well under its 1000 tries).
    CHECK_THAT(hogResult.output, Contains("hog met its limit"));
    CHECK_THAT(hogResult.output, !Contains("hog never limited"));
}
}  // namespace

TEST_CASE("a fork hog meets its own process limit and not its neighbour's (user namespace)", "[sandbox]") {
    const cg::grader::Sandbox sandbox(cg::grader::SandboxPolicy{{"/bin", "/usr"}, {"/bin", "/usr"}});
    if (sandbox.processWall() != cg::grader::Sandbox::ProcessWall::UserNamespace) {
        WARN("skipped: this machine's sandbox has no per-namespace process count: " << sandbox.describe());
        return;
    }
    hogBesideInnocent(sandbox);
}

TEST_CASE("a fork hog that stays root meets its own process limit in a pids cgroup", "[sandbox]") {
    namespace fs = std::filesystem;
    if (geteuid() != 0 || cg::grader::pidsCgroupBase().empty()) {
        WARN("skipped: needs root and a pids cgroup it may make (as on this project's CI machines)");
        return;
    }
    // A folder nobody cannot reach keeps the worker root, whom RLIMIT_NPROC does not bind.
    const std::string closed = cg::test::tempDir("sandbox-cgroup") + "/closed";
    fs::create_directories(closed);
    fs::permissions(closed, fs::perms::owner_all, fs::perm_options::replace);
    const cg::grader::Sandbox sandbox(cg::grader::SandboxPolicy{{closed, "/bin", "/usr"}, {"/bin", "/usr"}});
    REQUIRE_FALSE(sandbox.dropsPrivileges());
    REQUIRE(sandbox.processWall() == cg::grader::Sandbox::ProcessWall::Cgroup);
    hogBesideInnocent(sandbox);
    // Each child's cgroup is gone with it.
    size_t left = 0;
    for (const auto& entry : fs::directory_iterator(cg::grader::pidsCgroupBase())) {
        left += entry.path().filename().string().rfind("cg-grade-" + std::to_string(getpid()) + "-", 0) == 0;
    }
    CHECK(left == 0);
}
