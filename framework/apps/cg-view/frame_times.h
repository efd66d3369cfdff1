#pragma once
// Frame times for --print-frame-time: the interval between successive frame starts
// (render, UI, swap: what a person sees), without the first frames, which compile
// shaders and upload meshes.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

namespace cg::view {

class FrameTimes {
public:
    static constexpr int kWarmUpFrames = 5;

    void frameStarted() {
        const auto now = std::chrono::steady_clock::now();
        if (started_ && ++seen_ > kWarmUpFrames) {
            milliseconds_.push_back(std::chrono::duration<double, std::milli>(now - last_).count());
        }
        started_ = true;
        last_ = now;
    }
    size_t count() const { return milliseconds_.size(); }
    double mean() const {
        double sum = 0.0;
        for (double ms : milliseconds_) sum += ms;
        return milliseconds_.empty() ? 0.0 : sum / static_cast<double>(milliseconds_.size());
    }
    // The nearest-rank 95th percentile.
    double p95() const {
        if (milliseconds_.empty()) return 0.0;
        std::vector<double> sorted = milliseconds_;
        std::sort(sorted.begin(), sorted.end());
        const size_t rank = (sorted.size() * 95 + 99) / 100;
        return sorted[std::max<size_t>(rank, 1) - 1];
    }
    // The mean of the last few frames, for the panel.
    double recent(size_t frames = 30) const {
        if (milliseconds_.empty()) return 0.0;
        const size_t n = std::min(frames, milliseconds_.size());
        double sum = 0.0;
        for (size_t i = milliseconds_.size() - n; i < milliseconds_.size(); ++i) sum += milliseconds_[i];
        return sum / static_cast<double>(n);
    }

private:
    bool started_ = false;
    int seen_ = 0;
    std::chrono::steady_clock::time_point last_;
    std::vector<double> milliseconds_;
};

}  // namespace cg::view
