// The walls between workers, beside another grading: a fork hog in one student's
// grading costs nothing to the tests of another grading running at the same time, and
// System V shared memory a worker makes does not outlive it (the submissions are
// tests/hostile/isolation.json's, built by tests/cmake/hostile.cmake).
#include "grade_support.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <cerrno>
#include <sys/ipc.h>
#include <sys/shm.h>
#include <thread>

using Catch::Matchers::Contains;

namespace {
void allPassed(const cg::test::Graded& g, const std::string& except = "") {
    REQUIRE(g.exitCode == 0);
    REQUIRE_FALSE(g.byId.empty());
    for (const auto& [id, t] : g.byId) {
        if (id == except) continue;
        INFO(id << ": " << t["output"].get<std::string>());
        const std::string result = t["extra_data"]["result"];
        CHECK((result == "passed" || (result == "skipped" && !cg::test::headlessGl())));
    }
    CHECK_THAT(g.output, !Contains("cannot set up the sandbox"));
}
}  // namespace

TEST_CASE("a fork hog in one grading costs nothing to another grading beside it", "[isolation]") {
    const std::string innocentTests = "A1T1,A1T2,A1T3,A1T4,A2T1.lambert.random,A2T4,A1G1.lit_sphere.gl";
    const std::string hogTests = "A2T1.lambert.random,A2T2.phong.random,A1T1.reflection.random";
    cg::test::Graded hog, innocent;
    // Two gradings at once, two tests at a time each (as scripts/grade-class.sh runs a class).
    std::thread hogThread([&] { hog = cg::test::grade("hostile_fork_hog", "isolation-hog", "-j 2 --only '" + hogTests + "'"); });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    innocent = cg::test::grade("solution", "isolation-innocent", "-j 2 --only '" + innocentTests + "'");
    hogThread.join();
    {
        INFO(innocent.output.substr(0, 8000));
        allPassed(innocent);
    }
    {
        INFO(hog.output.substr(0, 8000));
        allPassed(hog, "A2T1.lambert.random");
    }
}

TEST_CASE("System V shared memory made by a worker dies with it", "[isolation]") {
    constexpr key_t kLeftoverKey = 0x43474752;  // the hostile submission's
    // None before (a leftover of an earlier, unwalled run would make the check moot).
    const int before = shmget(kLeftoverKey, 0, 0);
    if (before >= 0) shmctl(before, IPC_RMID, nullptr);
    const cg::test::Graded g = cg::test::grade(
        "hostile_shm_leftover", "isolation-shm", "-j 1 --only A2T1.lambert.random,A2T2.phong.random,A2T2.phong.extreme");
    INFO(g.output.substr(0, 8000));
    allPassed(g);
    const int after = shmget(kLeftoverKey, 0, 0);
    if (after >= 0) shmctl(after, IPC_RMID, nullptr);
    CHECK(after < 0);
}
