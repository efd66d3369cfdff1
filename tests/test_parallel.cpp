// Tests of the thread pool (cg/parallel.h) that the rasterizer, parallelFor and the
// grader's test runs share: every index once, worker numbers that no two running tasks
// share, the first exception rethrown, a task that starts a job on its own pool, and
// runConcurrently's bound on how many run at once.
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "cg/parallel.h"

TEST_CASE("parallel: run() calls every index once, with a worker number no two running tasks share",
          "[parallel]") {
    cg::ThreadPool pool(4);
    REQUIRE(pool.size() == 4);
    for (const size_t count : {size_t(0), size_t(1), size_t(3), size_t(10000)}) {
        std::vector<std::atomic<int>> calls(count);
        std::vector<std::atomic<int>> busy(size_t(pool.size()));
        std::atomic<bool> shared{false}, outOfRange{false};
        pool.run(count, [&](size_t i, int worker) {
            if (worker < 0 || worker >= pool.size()) {
                outOfRange = true;
                return;
            }
            if (busy[size_t(worker)].fetch_add(1) != 0) shared = true;
            ++calls[i];
            busy[size_t(worker)].fetch_sub(1);
        });
        INFO(count << " tasks");
        CHECK_FALSE(outOfRange);
        CHECK_FALSE(shared);
        CHECK(std::all_of(calls.begin(), calls.end(), [](const std::atomic<int>& c) { return c == 1; }));
    }
}

TEST_CASE("parallel: the first exception comes back to the caller, and the pool runs on", "[parallel]") {
    cg::ThreadPool pool(3);
    CHECK_THROWS_AS(pool.run(1000,
                             [](size_t i, int) {
                                 if (i % 100 == 7) throw std::runtime_error("task failed");
                             }),
                    std::runtime_error);
    std::atomic<size_t> sum{0};
    pool.run(100, [&](size_t i, int) { sum += i; });
    CHECK(sum == 4950);
    CHECK_THROWS_AS(cg::parallelFor(1000,
                                    [](size_t i) {
                                        if (i == 500) throw std::runtime_error("body failed");
                                    }),
                    std::runtime_error);
}

TEST_CASE("parallel: a task that starts a job on its own pool runs it itself", "[parallel]") {
    cg::ThreadPool pool(3);
    std::vector<std::atomic<int>> calls(20 * 30);
    std::atomic<bool> otherWorker{false};
    pool.run(20, [&](size_t outer, int worker) {
        pool.run(30, [&](size_t inner, int innerWorker) {
            if (innerWorker != worker) otherWorker = true;
            ++calls[outer * 30 + inner];
        });
    });
    CHECK_FALSE(otherWorker);
    CHECK(std::all_of(calls.begin(), calls.end(), [](const std::atomic<int>& c) { return c == 1; }));
}

TEST_CASE("parallel: parallelFor calls body(i) once for each i, on the shared pool", "[parallel]") {
    CHECK(cg::parallelism() == cg::ThreadPool::shared().size());
    CHECK(cg::parallelism() >= 1);
    for (const size_t n : {size_t(0), size_t(5), size_t(63), size_t(64), size_t(100003)}) {
        std::vector<std::atomic<int>> calls(n);
        cg::parallelFor(n, [&](size_t i) { ++calls[i]; });
        INFO(n << " indices");
        CHECK(std::all_of(calls.begin(), calls.end(), [](const std::atomic<int>& c) { return c == 1; }));
    }
}

TEST_CASE("parallel: runConcurrently runs at most the given number at once, each index once", "[parallel]") {
    for (const int concurrency : {1, 3, 50}) {
        std::atomic<int> running{0}, most{0};
        std::vector<std::atomic<int>> calls(12);
        cg::runConcurrently(calls.size(), concurrency, [&](size_t i) {
            const int now = ++running;
            int seen = most;
            while (now > seen && !most.compare_exchange_weak(seen, now)) {
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(5));  // tasks that wait, as a grading's do
            ++calls[i];
            --running;
        });
        INFO("at most " << concurrency);
        CHECK(most <= std::min(concurrency, 12));
        CHECK(std::all_of(calls.begin(), calls.end(), [](const std::atomic<int>& c) { return c == 1; }));
    }
    cg::runConcurrently(0, 4, [](size_t) { FAIL("no task to run"); });
}
