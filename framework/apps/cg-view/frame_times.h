#pragma once
// Frame times for --print-frame-time: the interval between successive frame starts
// (render, UI, swap: what a person sees), without the first frames, which compile
// shaders and upload meshes; and where each frame spends that interval, stage by stage.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>
#include <time.h>
#include <vector>

namespace cg::view {

// The stages of one frame of App::run, in order. The GL stages (scene, present, ui)
// end with a glFinish when stages are timed: llvmpipe rasterizes on its own threads
// when a frame's commands are flushed, so without the finish their cost would land in
// whichever later call happens to wait for it (the blit's read of the target, the swap).
enum class FrameStage {
    Input,     // window events, ImGui's new frame, mouse and keys
    Prepare,   // the CPU's per-frame work: tables, the views' scenes, the shader files' poll
    Scene,     // the scene drawn into the view's target (llvmpipe's rasterization included)
    Present,   // the target shown in the window (sRGB encoding, the blit)
    Panel,     // ImGui's windows built: labels, bars, the panel, plots, A4 panels (CPU)
    Ui,        // ImGui's triangles drawn into the window
    Readback,  // screenshots (glReadPixels), when a frame takes one
    Swap,      // the back buffer to the window (under Xvfb: a copy into the X server)
    Count
};

inline const char* toString(FrameStage stage) {
    static const char* const names[] = {"input", "prepare", "scene", "present", "panel", "ui", "readback", "swap"};
    return names[static_cast<size_t>(stage)];
}

class FrameTimes {
public:
    static constexpr int kWarmUpFrames = 5;
    static constexpr size_t kStages = static_cast<size_t>(FrameStage::Count);
    using Clock = std::chrono::steady_clock;

    // `finish` (glFinish) is called before a GL stage's end is read: stages are timed
    // from then on (--print-frame-time).
    void timeStages(void (*finish)()) { finish_ = finish; }
    bool timingStages() const { return finish_ != nullptr; }

    void frameStarted() {
        const auto now = Clock::now();
        if (started_ && ++seen_ > kWarmUpFrames) {
            milliseconds_.push_back(std::chrono::duration<double, std::milli>(now - last_).count());
            if (finish_) {
                for (size_t s = 0; s < kStages; ++s) stageMilliseconds_[s].push_back(current_[s]);
                for (size_t s = 0; s < kStages; ++s) stageCpu_[s] += currentCpu_[s];
            }
        }
        started_ = true;
        last_ = now;
        mark_ = now;
        cpuMark_ = processCpuMilliseconds();
        current_.fill(0.0);
        currentCpu_.fill(0.0);
    }
    // The stage that ends now: the time since the previous mark (or the frame's start)
    // is counted to it. A stage marked twice in a frame (two views) adds up.
    void mark(FrameStage stage) {
        if (!finish_) return;
        if (stage == FrameStage::Scene || stage == FrameStage::Present || stage == FrameStage::Ui) finish_();
        const auto now = Clock::now();
        const double cpu = processCpuMilliseconds();
        current_[static_cast<size_t>(stage)] += std::chrono::duration<double, std::milli>(now - mark_).count();
        currentCpu_[static_cast<size_t>(stage)] += cpu - cpuMark_;
        mark_ = now;
        cpuMark_ = cpu;
    }

    size_t count() const { return milliseconds_.size(); }
    double mean() const { return meanOf(milliseconds_); }
    // The nearest-rank 95th percentile.
    double p95() const { return p95Of(milliseconds_); }
    double stageMean(FrameStage stage) const { return meanOf(stageMilliseconds_[static_cast<size_t>(stage)]); }
    double stageP95(FrameStage stage) const { return p95Of(stageMilliseconds_[static_cast<size_t>(stage)]); }
    // The CPU time the whole process (llvmpipe's threads too) spent in a stage, per frame:
    // the work, which a loaded machine stretches in wall time but does not change.
    double stageCpuMean(FrameStage stage) const {
        return milliseconds_.empty() ? 0.0 : stageCpu_[static_cast<size_t>(stage)] / static_cast<double>(count());
    }

    // One line, "stages (ms, mean/p95): input 0.10/0.20, prepare ...", for the bench to
    // read. What the marks do not cover (between the swap's end and the next frame's
    // start: the loop's test) is "other".
    std::string stageLine() const {
        if (!finish_) return "stages: not timed";
        if (milliseconds_.empty()) return "stages: no frame after the warm-up";
        std::string line = "stages (ms, mean/p95):";
        double covered = 0.0;
        char buffer[64];
        for (size_t s = 0; s < kStages; ++s) {
            const FrameStage stage = static_cast<FrameStage>(s);
            covered += stageMean(stage);
            std::snprintf(buffer, sizeof buffer, "%s %s %.2f/%.2f", s == 0 ? "" : ",", toString(stage), stageMean(stage),
                          stageP95(stage));
            line += buffer;
        }
        std::snprintf(buffer, sizeof buffer, ", other %.2f", std::max(0.0, mean() - covered));
        line += buffer;
        line += "; cpu (ms, mean):";
        for (size_t s = 0; s < kStages; ++s) {
            const FrameStage stage = static_cast<FrameStage>(s);
            std::snprintf(buffer, sizeof buffer, "%s %s %.2f", s == 0 ? "" : ",", toString(stage), stageCpuMean(stage));
            line += buffer;
        }
        return line;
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
    static double meanOf(const std::vector<double>& values) {
        double sum = 0.0;
        for (double ms : values) sum += ms;
        return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
    }
    static double p95Of(const std::vector<double>& values) {
        if (values.empty()) return 0.0;
        std::vector<double> sorted = values;
        std::sort(sorted.begin(), sorted.end());
        const size_t rank = (sorted.size() * 95 + 99) / 100;
        return sorted[std::max<size_t>(rank, 1) - 1];
    }

    bool started_ = false;
    int seen_ = 0;
    Clock::time_point last_, mark_;
    std::vector<double> milliseconds_;
    void (*finish_)() = nullptr;
    std::array<double, kStages> current_{};
    std::array<std::vector<double>, kStages> stageMilliseconds_;
    double cpuMark_ = 0.0;
    std::array<double, kStages> currentCpu_{}, stageCpu_{};

    static double processCpuMilliseconds() {
        timespec t{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
        return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
    }
};

}  // namespace cg::view
