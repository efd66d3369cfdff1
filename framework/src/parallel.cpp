#include "cg/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace cg {

namespace {

// A fixed pool: one job at a time (parallelFor is called from one thread in this
// project's programs; a second caller waits its turn).
class Pool {
public:
    Pool() : count_(static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))) {
        for (int i = 1; i < count_; ++i) workers_.emplace_back([this] { loop(); });
    }
    ~Pool() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        for (std::thread& t : workers_) t.join();
    }

    int count() const { return count_; }

    void run(size_t n, const std::function<void(size_t)>& body) {
        std::lock_guard<std::mutex> serial(callers_);
        // Chunks small enough to balance, large enough to amortize the atomic.
        const size_t chunk = std::max<size_t>(1, n / (static_cast<size_t>(count_) * 8));
        {
            std::lock_guard<std::mutex> lock(mutex_);
            body_ = &body;
            n_ = n;
            chunk_ = chunk;
            next_ = 0;
            active_ = static_cast<int>(workers_.size());
            error_ = nullptr;
            ++generation_;
        }
        wake_.notify_all();
        work();
        std::unique_lock<std::mutex> lock(mutex_);
        done_.wait(lock, [this] { return active_ == 0; });
        body_ = nullptr;
        if (error_) std::rethrow_exception(error_);
    }

private:
    void work() {
        for (size_t start; (start = next_.fetch_add(chunk_)) < n_;) {
            const size_t end = std::min(n_, start + chunk_);
            try {
                for (size_t i = start; i < end; ++i) (*body_)(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(mutex_);
                if (!error_) error_ = std::current_exception();
                next_ = n_;  // the others stop at their next chunk
            }
        }
    }

    void loop() {
        unsigned seen = 0;
        while (true) {
            {
                std::unique_lock<std::mutex> lock(mutex_);
                wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
                if (stop_) return;
                seen = generation_;
            }
            work();
            std::lock_guard<std::mutex> lock(mutex_);
            if (--active_ == 0) done_.notify_one();
        }
    }

    const int count_;
    std::vector<std::thread> workers_;
    std::mutex callers_, mutex_;
    std::condition_variable wake_, done_;
    const std::function<void(size_t)>* body_ = nullptr;
    size_t n_ = 0, chunk_ = 1;
    std::atomic<size_t> next_{0};
    int active_ = 0;
    unsigned generation_ = 0;
    bool stop_ = false;
    std::exception_ptr error_;
};

Pool& pool() {
    static Pool instance;
    return instance;
}

}  // namespace

void parallelFor(size_t n, const std::function<void(size_t)>& body) {
    if (n == 0) return;
    if (n < 64 || pool().count() == 1) {
        for (size_t i = 0; i < n; ++i) body(i);
        return;
    }
    pool().run(n, body);
}

int parallelism() { return pool().count(); }

}  // namespace cg
