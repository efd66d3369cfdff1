#include "cg/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif

namespace cg {

namespace {

// Waiting threads spin this many pauses (some tens of microseconds) for the next job
// before they sleep.
constexpr int kSpins = 2000;

void pause() {
#if defined(__SSE2__) || defined(_M_X64)
    _mm_pause();
#else
    std::this_thread::yield();
#endif
}

int threadCount(int threads) {
    return threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace

struct ThreadPool::State {
    std::vector<std::thread> workers;
    std::mutex callers;  // held by the thread whose job runs
    std::mutex mutex;
    std::condition_variable wake, done;
    bool stop = false;
    std::atomic<uint64_t> generation{0};
    std::atomic<size_t> busy{0};
    void* task = nullptr;
    Call call = nullptr;
    size_t count = 0;
    std::atomic<size_t> next{0};
    std::exception_ptr error;

    void execute(int worker);
    void work(int worker);

    // The pool whose job the current thread runs a task of (its workers always), and as
    // which worker: a task that starts a job on that pool again runs it itself.
    static thread_local const State* current;
    static thread_local int currentWorker;
};

thread_local const ThreadPool::State* ThreadPool::State::current = nullptr;
thread_local int ThreadPool::State::currentWorker = 0;

void ThreadPool::State::execute(int worker) {
    try {
        for (size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < count;) call(task, i, worker);
    } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next.store(count, std::memory_order_relaxed);  // the others stop taking tasks
    }
}

void ThreadPool::State::work(int worker) {
    current = this;
    currentWorker = worker;
    uint64_t seen = 0;
    for (;;) {
        for (int spin = 0; spin < kSpins && generation.load(std::memory_order_acquire) == seen; ++spin)
            pause();
        {
            std::unique_lock<std::mutex> lock(mutex);
            wake.wait(lock, [&] { return stop || generation.load(std::memory_order_relaxed) != seen; });
            if (stop) return;
            seen = generation.load(std::memory_order_relaxed);
        }
        execute(worker);
        if (busy.fetch_sub(1, std::memory_order_acq_rel) == 1) {
            std::lock_guard<std::mutex> lock(mutex);
            done.notify_one();
        }
    }
}

ThreadPool::ThreadPool(int threads) : state_(std::make_unique<State>()) {
    State* s = state_.get();
    const int count = threadCount(threads);
    for (int i = 1; i < count; ++i) s->workers.emplace_back([s, i] { s->work(i); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(state_->mutex);
        state_->stop = true;
    }
    state_->wake.notify_all();
    for (std::thread& t : state_->workers) t.join();
}

int ThreadPool::size() const {
    return static_cast<int>(state_->workers.size()) + 1;
}

void ThreadPool::runTasks(size_t count, void* task, Call call) {
    if (count == 0) return;
    State& s = *state_;
    if (State::current == &s) {  // a task of this pool's job: its threads are taken
        for (size_t i = 0; i < count; ++i) call(task, i, State::currentWorker);
        return;
    }
    if (s.workers.empty() || count == 1) {
        for (size_t i = 0; i < count; ++i) call(task, i, 0);
        return;
    }
    std::lock_guard<std::mutex> serial(s.callers);
    {
        std::lock_guard<std::mutex> lock(s.mutex);
        s.task = task;
        s.call = call;
        s.count = count;
        s.next.store(0, std::memory_order_relaxed);
        s.busy.store(s.workers.size(), std::memory_order_relaxed);
        s.error = nullptr;
        s.generation.fetch_add(1, std::memory_order_release);
    }
    s.wake.notify_all();
    struct Current {  // the caller is worker 0 while its job runs
        const State* pool = State::current;
        int worker = State::currentWorker;
        explicit Current(const State* s) { State::current = s, State::currentWorker = 0; }
        ~Current() { State::current = pool, State::currentWorker = worker; }
    } current(&s);
    s.execute(0);
    for (int spin = 0; spin < kSpins && s.busy.load(std::memory_order_acquire) != 0; ++spin) pause();
    std::unique_lock<std::mutex> lock(s.mutex);
    s.done.wait(lock, [&] { return s.busy.load(std::memory_order_acquire) == 0; });
    if (s.error) std::rethrow_exception(std::exchange(s.error, nullptr));
}

void ThreadPool::parallelFor(size_t n, const std::function<void(size_t)>& body) {
    if (n == 0) return;
    if (n < 64 || size() == 1) {
        for (size_t i = 0; i < n; ++i) body(i);
        return;
    }
    // Chunks small enough to balance, large enough to amortize taking one.
    const size_t chunk = std::max<size_t>(1, n / (static_cast<size_t>(size()) * 8));
    run((n + chunk - 1) / chunk, [&](size_t c, int) {
        const size_t end = std::min(n, (c + 1) * chunk);
        for (size_t i = c * chunk; i < end; ++i) body(i);
    });
}

ThreadPool& ThreadPool::shared() {
    static ThreadPool pool;
    return pool;
}

void parallelFor(size_t n, const std::function<void(size_t)>& body) {
    ThreadPool::shared().parallelFor(n, body);
}

int parallelism() {
    return ThreadPool::shared().size();
}

void runConcurrently(size_t count, int concurrency, const std::function<void(size_t)>& task) {
    if (count == 0) return;
    ThreadPool pool(static_cast<int>(std::min(count, static_cast<size_t>(std::max(1, concurrency)))));
    pool.run(count, [&](size_t i, int) { task(i); });
}

}  // namespace cg
