// cg-build-submission: builds one submission's course module in a cage, for grading.
//
//   cg-build-submission --submission DIR --out DIR      stage, compile, link
//   then: cg-grade --impl DIR/                           grade the module it made
//
// A submission's code is the student's: compiled as it comes, it could #include the
// staff's solutions, .incbin a hidden test's reference image, read a classmate's files,
// or hang the machine (#include "/dev/zero", a constexpr bomb). So:
//   1. the files a student edits are staged into OUT/src (stage.h: regular files only,
//      each file and the total capped; a symbolic link, FIFO or device is refused by
//      name and replaced by the stub), with a copy of the contract's headers;
//   2. each source file is compiled, and the module linked, by a child process under
//      the grader's sandbox (sandbox.h): Landlock lets the compiler read the system's
//      toolchain and headers and OUT/src only, and write OUT/obj only; no /proc, no
//      devices but /dev/null, no network; nobody instead of root; a CPU time limit over
//      the compiler and everything it starts, a wall-clock backstop, an address-space
//      limit per process and a process count of its own. A file that begins with a
//      stub's #include lines is compiled with those headers precompiled once per grader
//      build (pch.h: the same objects, half the time); its compile error, if any, is
//      reported from a compile without them, so the messages are those of before. A
//      file that is its stub byte for byte is linked from the stub's object, compiled
//      once per build in the same way.
// Nothing a submission names in an #include, __has_include or .incbin reaches the
// grader's tree, another submission, /dev or /proc. A compile stopped by a limit is a
// compile error with its reason, and costs only this submission.
//
// Exit status: 0 built (OUT/module.json names the module), 1 the submission does not
// compile (OUT/compile-errors.txt says why, in the student's paths), 2 the grader could
// not build it (usage, a missing toolchain, no Landlock: not the student's fault).
// OUT/stage.json lists each student file ("submitted", "missing: the stub", "refused:
// ...") and the notes for the student.
#include "cg/error.h"
#include "cg/json_util.h"
#include "cg/runtime_config.h"
#include "worker/child.h"
#include "worker/sandbox.h"
#include "submission/pch.h"
#include "submission/stage.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/resource.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace cg::grader;

namespace {

// The folders the compiler may read: the toolchain's and the system headers. Those
// that exist, through any symbolic link (Debian's /lib is /usr/lib).
std::vector<std::string> toolchainFolders() {
    std::vector<std::string> found;
    for (const char* dir : {"/usr/bin", "/usr/lib", "/usr/lib64", "/usr/libexec", "/usr/include", "/usr/local/include",
                            "/lib", "/lib64", "/bin"}) {
        std::error_code ec;
        const fs::path real = fs::canonical(dir, ec);
        if (ec) continue;
        if (std::find(found.begin(), found.end(), real.string()) == found.end()) found.push_back(real.string());
    }
    return found;
}

bool beneath(const fs::path& path, const fs::path& folder) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(path, ec), f = fs::weakly_canonical(folder, ec);
    auto pi = p.begin();
    for (auto fi = f.begin(); fi != f.end(); ++fi, ++pi) {
        if (fi->empty()) continue;
        if (pi == p.end() || *pi != *fi) return false;
    }
    return true;
}

struct Limits {
    double cpuSeconds = 60.0;
    double wallSeconds = 240.0;
    double memoryMiB = 2048.0;
    int processes = 32;
};

struct Step {
    bool ok = false;
    std::string output;  // the compiler's messages
    std::string stopped; // why a limit stopped it, or ""
    // For --timings: wall and CPU seconds of the run (the compiler and all it started),
    // and the part of the wall time spent putting the cage up in the child.
    double seconds = 0.0, cpuSeconds = 0.0, cageSeconds = 0.0;
};

double childrenCpuSeconds() {
    struct rusage usage {};
    getrusage(RUSAGE_CHILDREN, &usage);
    return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
           static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// One compiler run in the cage, from `cwd` (OUT/src), writing into OUT/obj.
Step runCaged(const std::vector<std::string>& argv, const std::string& cwd, const std::string& tmp,
              const Sandbox* sandbox, const Limits& limits) {
    ChildSpec spec;
    // The compiler runs in OUT/src so that its messages and __FILE__ name the student's
    // own paths (a1_vectors/vectors.cpp); a shell's `cd` would need a shell, so env -C.
    spec.argv = {"/usr/bin/env", "-C", cwd, "--"};
    spec.argv.insert(spec.argv.end(), argv.begin(), argv.end());
    spec.cpuLimitSeconds = limits.cpuSeconds;
    spec.timeoutSeconds = limits.wallSeconds;
    spec.limits.cpuSeconds = limits.cpuSeconds + 5.0;
    spec.limits.addressSpaceMiB = limits.memoryMiB;
    spec.limits.fileSizeMiB = 256.0;
    spec.limits.processes = limits.processes;
    spec.maxOutputBytes = 64u << 10;
    spec.onlyThisEnvironment = true;  // no CPATH, GCC_EXEC_PREFIX, LD_PRELOAD from the caller
    spec.environment = {"PATH=/usr/bin:/bin", "LC_ALL=C", "TMPDIR=" + tmp, "HOME=" + tmp};
    spec.sandbox = sandbox;
    // Its messages go to a file, and it has no pipe to reopen: an #include of
    // /proc/self/fd/1 would otherwise read the compiler's own output pipe and wait for
    // ever (Landlock does not guard pipes).
    spec.outputFile = tmp + "/compiler-messages.txt";
    const auto start = std::chrono::steady_clock::now();
    const double cpuBefore = childrenCpuSeconds();
    const ChildResult r = runChild(spec);
    Step step;
    step.seconds = secondsSince(start);
    step.cpuSeconds = childrenCpuSeconds() - cpuBefore;
    if (r.timing.exec > 0.0) step.cageSeconds = r.timing.exec - r.timing.forked;
    step.output = r.output;
    if (r.outputBytes > r.output.size()) {
        step.output += "\n[... " + std::to_string(r.outputBytes - r.output.size()) + " more bytes of messages]\n";
    }
    char buffer[256];
    switch (r.outcome) {
        case ChildResult::Outcome::CpuLimit:
            std::snprintf(buffer, sizeof buffer,
                          "the compiler was stopped after %g s of CPU time, its limit (code that takes the compiler "
                          "that long: a template or constexpr computation without end?)",
                          limits.cpuSeconds);
            step.stopped = buffer;
            break;
        case ChildResult::Outcome::TimedOut:
            std::snprintf(buffer, sizeof buffer,
                          "the compiler was stopped after %g s of wall-clock time (did an #include wait for input?)",
                          limits.wallSeconds);
            step.stopped = buffer;
            break;
        case ChildResult::Outcome::Signaled:
            step.stopped = "the compiler was killed by " + signalName(r.signal) +
                           (r.signal == SIGKILL || r.signal == SIGSEGV
                                ? " (over its memory limit of " + std::to_string(static_cast<long>(limits.memoryMiB)) +
                                      " MiB?)"
                                : "");
            break;
        case ChildResult::Outcome::SpawnFailed: throw cg::Error("cannot start the compiler: " + r.spawnError);
        case ChildResult::Outcome::Exited:
            if (r.exitCode == 126 && r.output.rfind("cg-grade: ", 0) == 0) {
                throw cg::Error("cannot cage the compiler: " + r.output.substr(10, r.output.find('\n') - 10));
            }
            step.ok = r.exitCode == 0;
            // cc1plus killed for memory shows as g++'s "internal compiler error: Killed".
            if (!step.ok && (r.output.find("Killed signal terminated program") != std::string::npos ||
                             r.output.find("virtual memory exhausted") != std::string::npos ||
                             r.output.find("out of memory allocating") != std::string::npos)) {
                step.stopped = "the compiler ran out of memory (its limit is " +
                               std::to_string(static_cast<long>(limits.memoryMiB)) + " MiB a process)";
            }
            break;
    }
    return step;
}

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw cg::Error(path.string() + ": cannot write");
}

}  // namespace

int main(int argc, char** argv) {
    std::signal(SIGPIPE, SIG_IGN);
    CLI::App app{"Builds one submission's course module in a cage, for grading (then: cg-grade --impl OUT/)."};
    std::string submission, out, name = "submission";
    Limits limits;
    StageLimits stageLimits;
    double maxFileKiB = static_cast<double>(stageLimits.maxFileBytes) / 1024.0;
    double maxTotalKiB = static_cast<double>(stageLimits.maxTotalBytes) / 1024.0;
    bool allowUncaged = false, quiet = false, noPch = false, timings = false;
    app.add_option("--submission", submission, "the submission, in the assignments/ layout")->required();
    app.add_option("--out", out, "the build's own folder (made anew): src/, obj/, module.json")->required();
    app.add_option("--name", name, "the module's name in reports");
    app.add_option("--cpu-seconds", limits.cpuSeconds, "CPU time of each compiler run and all it starts")
        ->capture_default_str();
    app.add_option("--wall-seconds", limits.wallSeconds, "wall-clock backstop of each compiler run")->capture_default_str();
    app.add_option("--memory-mib", limits.memoryMiB, "address space of each compiler process, MiB")->capture_default_str();
    app.add_option("--max-file-kib", maxFileKiB, "largest student file taken, KiB")->capture_default_str();
    app.add_option("--max-total-kib", maxTotalKiB, "all student files together, KiB")->capture_default_str();
    app.add_flag("--allow-uncaged", allowUncaged,
                 "build even where the kernel has no Landlock (the compiler could then read any file the user can)");
    app.add_flag("-q,--quiet", quiet, "print only errors");
    app.add_flag("--no-pch", noPch,
                 "compile every file, without the precompiled headers and the stubs' objects of cg-cage-pch (the same "
                 "code, slower)");
    app.add_flag("--timings", timings,
                 "write OUT/timings.json: staging, the cage's set-up, each compiler run (its command, wall and CPU "
                 "seconds), the link");
    CLI11_PARSE(app, argc, argv);
    stageLimits.maxFileBytes = static_cast<size_t>(maxFileKiB * 1024.0);
    stageLimits.maxTotalBytes = static_cast<size_t>(maxTotalKiB * 1024.0);

    try {
        const cg::RuntimeConfig config = cg::RuntimeConfig::load();
        const Toolchain toolchain = toolchainOf(config);
        const fs::path outDir = fs::absolute(out).lexically_normal();
        const fs::path src = outDir / "src", obj = outDir / "obj", tmp = outDir / "tmp";
        const std::vector<std::string> system = toolchainFolders();
        // The cage is only as good as what it hides: the grader's tree and the other
        // submissions must not lie inside a folder the compiler may read.
        for (const std::string& dir : system) {
            for (const fs::path& hidden : {fs::path(config.sourceDir), outDir.parent_path()}) {
                if (beneath(hidden, dir)) {
                    throw cg::Error(hidden.string() + " lies inside " + dir +
                                    ", which the compiler must read: move it (and the build) out of " + dir);
                }
            }
        }
        // A fresh folder each time: nothing of an earlier build may stand in for this one.
        if (fs::exists(outDir)) {
            if (!fs::is_directory(outDir) || (!fs::is_empty(outDir) && !fs::exists(outDir / ".cg-build"))) {
                throw cg::Error(outDir.string() + ": exists and is not a folder this program made; give another --out");
            }
            fs::remove_all(outDir);
        }
        fs::create_directories(obj);
        fs::create_directories(tmp);
        writeText(outDir / ".cg-build", "made by cg-build-submission; removed and made anew by each build\n");

        const auto stageStart = std::chrono::steady_clock::now();
        std::vector<std::string> wanted = config.studentFiles();
        const StageReport staged = stageSubmission(submission, config.sourceDir + "/assignments",
                                                   config.sourceDir + "/assignments/include", wanted, src.string(),
                                                   stageLimits);
        nlohmann::json stageJson = {{"files", nlohmann::json::object()}, {"notes", staged.notes}};
        for (const auto& [rel, how] : staged.files) stageJson["files"][rel] = how;
        writeText(outDir / "stage.json", stageJson.dump(2) + "\n");
        for (const std::string& note : staged.notes) std::printf("cg-build-submission: %s\n", note.c_str());
        nlohmann::json timing = {{"staging_s", secondsSince(stageStart)}, {"runs", nlohmann::json::array()}};

        // The precompiled headers of this grader build (pch.h), checked against this
        // submission's staged contract headers.
        const auto cageStart = std::chrono::steady_clock::now();
        PchSet pchs;
        if (!noPch) {
            pchs = PchSet::load(config.binaryDir + "/cage-pch", toolchain, (src / "include").string());
            if (pchs.empty() && !quiet) {
                std::printf("cg-build-submission: compiling without precompiled headers: %s\n", pchs.problem().c_str());
            }
        }

        SandboxPolicy policy;
        policy.systemDefaults = false;
        policy.executable = system;
        policy.executable.push_back("/usr/bin/env");
        policy.readable = {src.string(), "/etc/ld.so.cache", "/dev/null"};
        for (const std::string& o : toolchain.glueObjects) policy.readable.push_back(o);
        // Only the grader's own headers and what it precompiled from them, never a submission's.
        if (!pchs.empty()) policy.readable.push_back(pchs.dir());
        policy.writable = {obj.string(), tmp.string()};
        policy.readsText = "the toolchain, the system headers and its own staged files (no /proc, /dev or /etc)";
        policy.writesText = "only its object folder";
        const Sandbox sandbox(policy);
        if (sandbox.landlockAbi() <= 0 && !allowUncaged) {
            throw cg::Error(
                "this kernel has no Landlock (Linux 5.13+ with landlock among its LSMs), so the compiler cannot be "
                "kept from reading the grader's files; grade on a machine that has it, or pass --allow-uncaged "
                "where the submissions are trusted");
        }
        if (sandbox.dropsPrivileges()) {
            // The unprivileged compiler writes its objects here, and nowhere else.
            for (const fs::path& dir : {obj, tmp}) {
                if (chown(dir.c_str(), sandbox.workerUid(), sandbox.workerGid()) != 0) {
                    throw cg::Error(dir.string() + ": cannot hand it to the unprivileged compiler");
                }
            }
        }
        if (!quiet) std::printf("cg-build-submission: cage: %s\n", sandbox.describe().c_str());
        timing["cage_setup_s"] = secondsSince(cageStart);
        auto record = [&](const std::string& what, const std::vector<std::string>& command, const Step& step) {
            timing["runs"].push_back({{"what", what},
                                      {"command", command},
                                      {"ok", step.ok},
                                      {"wall_s", step.seconds},
                                      {"cpu_s", step.cpuSeconds},
                                      {"cage_s", step.cageSeconds}});
        };

        const auto start = std::chrono::steady_clock::now();
        std::string messages;
        std::string stopped;
        std::vector<std::string> objects;
        bool ok = true;
        int withPch = 0, fromStubs = 0, sources = 0;
        for (const auto& [rel, how] : staged.files) {
            if (fs::path(rel).extension() != ".cpp") continue;
            ++sources;
            const std::string object = (obj / (fs::path(rel).stem().string() + ".o")).string();
            std::vector<std::string> command = {toolchain.cxx};
            command.insert(command.end(), toolchain.flags.begin(), toolchain.flags.end());
            // No -pipe: the compiler proper would write to a pipe of its own that an #include of
            // /proc/self/fd/1 could read and wait on for ever; temporary files go to OUT/tmp.
            command.insert(command.end(), {"-Iinclude", "-c", rel, "-o", object});
            const PchPrefix* prefix = nullptr;
            if (!pchs.empty()) {
                std::ifstream in(src / rel, std::ios::binary);
                const std::string text(std::istreambuf_iterator<char>(in), {});
                // The stub as it is: its object from this build, the one this compile would make.
                if (const std::string stub = pchs.stubObject(rel, text); !stub.empty()) {
                    objects.push_back(stub);
                    ++fromStubs;
                    record(rel + ": the stub's object", {stub}, Step{true, "", "", 0.0, 0.0, 0.0});
                    continue;
                }
                prefix = pchs.match(leadingIncludes(text));
            }
            Step step;
            if (prefix) {
                std::vector<std::string> pchCommand = command;
                // -Winvalid-pch: a .gch that GCC will not use (then it reads the prefix
                // header's text, the same headers) says so in the build log.
                pchCommand.insert(pchCommand.begin() + 1 + static_cast<long>(toolchain.flags.size()),
                                  {"-Winvalid-pch", "-include", prefix->header});
                step = runCaged(pchCommand, src.string(), tmp.string(), &sandbox, limits);
                record("compile " + rel + " (precompiled headers)", pchCommand, step);
                // A compile error is reported from a compile without it, so that its
                // messages are those of before; a limit would stop that one too.
                if (!step.ok && step.stopped.empty()) {
                    prefix = nullptr;
                } else {
                    ++withPch;
                }
            }
            if (!prefix) {
                step = runCaged(command, src.string(), tmp.string(), &sandbox, limits);
                record("compile " + rel, command, step);
            }
            messages += step.output;
            if (!step.stopped.empty()) stopped += (stopped.empty() ? "" : "\n") + rel + ": " + step.stopped;
            ok = ok && step.ok;
            objects.push_back(object);
        }
        const std::string library = (obj / "libcg_course.so").string();
        if (ok) {
            std::vector<std::string> command = {toolchain.cxx, "-shared", "-o", library};
            command.insert(command.end(), objects.begin(), objects.end());
            command.insert(command.end(), toolchain.glueObjects.begin(), toolchain.glueObjects.end());
            const Step step = runCaged(command, src.string(), tmp.string(), &sandbox, limits);
            record("link", command, step);
            messages += step.output;
            if (!step.stopped.empty()) stopped += (stopped.empty() ? "" : "\n") + std::string("linking: ") + step.stopped;
            ok = step.ok;
        }
        const double seconds = secondsSince(start);
        if (timings) {
            timing["compile_and_link_s"] = seconds;
            timing["files_with_pch"] = withPch;
            timing["files_from_stubs"] = fromStubs;
            timing["files"] = sources;
            if (!pchs.empty()) timing["pch_dir"] = pchs.dir();
            writeText(outDir / "timings.json", timing.dump(2) + "\n");
        }
        if (!quiet && !pchs.empty()) {
            std::printf("cg-build-submission: of %d files, %d compiled with the precompiled headers of %s, %d the "
                        "stubs' objects from there\n",
                        sources, withPch, pchs.dir().c_str(), fromStubs);
        }
        if (!ok) {
            std::string text = stopped.empty() ? messages : stopped + "\n\n" + messages;
            writeText(outDir / "compile-errors.txt", text);
            std::fprintf(stderr, "cg-build-submission: %s does not compile:\n%s", submission.c_str(), text.c_str());
            return 1;
        }
        const nlohmann::json module = {{"name", name},
                                       {"library", library},
                                       {"dir", fs::absolute(submission).lexically_normal().string()},
                                       {"shader_dirs", {(src / "shaders").string()}}};
        writeText(outDir / "module.json", module.dump(2) + "\n");
        if (!messages.empty() && !quiet) std::printf("%s", messages.c_str());
        if (!quiet) {
            std::printf("cg-build-submission: built %s in %.1f s; grade it with cg-grade --impl %s\n", library.c_str(),
                        seconds, outDir.c_str());
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cg-build-submission: cannot build: %s\n", e.what());
        return 2;
    }
}
