// The grader's child processes: crashes, time limits, floods of output and stray
// grandchildren cost the child, never the parent; and the result channel's framing.
#include "child.h"
#include "protocol.h"
#include "sandbox.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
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
