#pragma once
// Work split across threads: the project's one thread pool. The software rasterizer runs
// its passes on it, parallelFor spreads loops over the process's shared pool, and the
// grader runs its tests on a pool made for the grading (runConcurrently).
#include <cstddef>
#include <functional>
#include <memory>
#include <type_traits>

namespace cg {

// A fixed set of threads, the calling thread among them (as worker 0), that run one job
// of many tasks at a time. Between jobs the threads spin a little before they sleep: a
// frame of the rasterizer runs several jobs in a row, and a wake-up costs tens of
// microseconds each time.
class ThreadPool {
public:
    // threads: how many run a job, the caller's included; 0 for one per hardware thread.
    explicit ThreadPool(int threads = 0);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const;

    // Calls task(index, worker) for every index in [0, count), each once, taken in index
    // order by whichever thread is free; worker (0 to size() - 1, 0 the caller) names the
    // thread, so that the caller's per-worker scratch needs no lock: no two tasks of a
    // job run at once with the same worker. Returns when all are done and rethrows the
    // first exception a task threw (the others stop taking tasks). One job at a time: a
    // second caller waits its turn, and a task that calls run() on its own pool has
    // those tasks run in its own thread, one after the other, with its own worker number.
    template <typename Task>
    void run(size_t count, Task&& task) {
        using Stored = std::remove_reference_t<Task>;
        runTasks(count, const_cast<void*>(static_cast<const void*>(&task)),
                 [](void* t, size_t i, int worker) { (*static_cast<Stored*>(t))(i, worker); });
    }

    // Calls body(i) for every i in [0, n), in chunks that balance the threads' load; the
    // same rules as run(). Small loops (under 64) run in the caller's thread.
    void parallelFor(size_t n, const std::function<void(size_t)>& body);

    // The process's pool, one thread per hardware thread, made on first use.
    static ThreadPool& shared();

private:
    using Call = void (*)(void* task, size_t index, int worker);
    void runTasks(size_t count, void* task, Call call);

    struct State;
    std::unique_ptr<State> state_;
};

// ThreadPool::shared().parallelFor(n, body). body must be safe to call concurrently.
void parallelFor(size_t n, const std::function<void(size_t)>& body);

// The number of threads parallelFor uses.
int parallelism();

// Calls task(i) for every i in [0, count), at most `concurrency` at once, taking the
// indices in order; rethrows the first exception. The threads are made for the call: for
// tasks that mostly wait (the grader's tests wait on their worker processes), which should
// not hold the shared pool's threads, and whose number is not the number of cores.
void runConcurrently(size_t count, int concurrency, const std::function<void(size_t)>& task);

}  // namespace cg
