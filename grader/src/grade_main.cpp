// cg-grade: grades an implementation of the assignments against the rubric.
//
//   cg-grade                         every test, the submission this build was configured with
//   cg-grade --only A1T1,A1G1        some tests (id prefixes or globs)
//   cg-grade --results results.json  Gradescope's format (also --junit FILE)
//   cg-grade --html DIR              the HTML report as DIR/index.html (the report folder
//                                    always gets one too)
//   cg-grade --staff-report DIR      also the full report for course staff: hidden tests
//                                    with their details, images and worst inputs
//   cg-grade --verbose               every test in full, also those whose CG_TODO is there
//   cg-grade bless                   make the references from solutions/ (staff)
//   cg-grade bless-suspects          render every image test with each seeded shading bug
//                                    and store their signatures beside the references
//                                    (staff; --evaluate prints how often the named cause
//                                    is right)
//
// It exits 0 whenever grading ran, whatever the score, and non-zero only when it could
// not grade, with the reason on stderr: 2; 3 when the machine could not start some
// test's worker (grade again: not the submission's 0). With --fail-if-lost, 1 when a
// test lost points (for CI checks).
#include "cg/error.h"
#include "cg/runtime_config.h"
#include "grading/grading.h"
#include "reports/html_report.h"
#include "kinds/image_explain.h"
#include "reports/report.h"
#include "rubric/rubric.h"
#include "worker/sandbox.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace cg::grader;

namespace {

// A private folder for the images of a grading whose hidden tests' images must not land
// in the report folder, even for a moment; removed with everything in it.
class StagingDir {
public:
    StagingDir() {
        std::string pattern = (fs::temp_directory_path() / "cg-grade-XXXXXX").string();
        if (!mkdtemp(pattern.data())) {
            throw cg::Error(pattern + ": cannot make a temporary folder (" + std::strerror(errno) +
                            "); set TMPDIR to a writable folder");
        }
        path_ = pattern;
    }
    ~StagingDir() {
        std::error_code error;
        fs::remove_all(path_, error);
    }
    StagingDir(const StagingDir&) = delete;
    StagingDir& operator=(const StagingDir&) = delete;
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

// Whether folder `inner` is `outer` or lies inside it (neither needs to exist yet).
bool within(const std::string& inner, const std::string& outer) {
    std::error_code error;
    const fs::path a = fs::weakly_canonical(fs::absolute(inner), error);
    const fs::path b = fs::weakly_canonical(fs::absolute(outer), error);
    auto i = a.begin();
    for (auto o = b.begin(); o != b.end(); ++o, ++i) {
        if (o->empty() && std::next(o) == b.end()) break;  // a trailing '/'
        if (i == a.end() || *i != *o) return false;
    }
    return true;
}

// The images and plots of the tests students may see, from where the tests wrote them to
// the student's report folder; those of hidden tests are not copied, and removed there
// should an earlier grading have left them.
void copyStudentFiles(const std::vector<TestResult>& results, const std::string& from, const std::string& to) {
    for (const TestResult& r : results) {
        for (const std::string& file : reportFiles(r)) {
            const fs::path target = fs::path(to) / file;
            std::error_code error;
            if (isHidden(r)) {
                fs::remove(target, error);
                continue;
            }
            fs::create_directories(target.parent_path(), error);
            fs::copy_file(fs::path(from) / file, target, fs::copy_options::overwrite_existing, error);
            if (error) {
                std::fprintf(stderr, "cg-grade: warning: %s: cannot copy it into the report folder (%s)\n",
                             (fs::path(from) / file).string().c_str(), error.message().c_str());
            }
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    // A worker that dies while we write its stdin must not take the grader with it.
    std::signal(SIGPIPE, SIG_IGN);

    CLI::App app{"Grades an implementation of the assignments: every test in a child process, scored here."};
    std::string only, impl = "submission", resultsPath, junitPath, htmlDir, reportDir, staffDir, rubricPath,
        backend = "auto";
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    double timeoutScale = 1.0, memoryMiB = GradeOptions{}.memoryMiB;
    bool list = false, noColour = false, noSandbox = false, failIfLost = false, verbose = false, workerPerTest = false;
    app.add_option("--only", only, "grade only these tests: comma-separated id prefixes or globs (A1, A1T2, *extreme)");
    app.add_option("--impl", impl, "the implementation: submission (this build's), solution, stubs, or a test module");
    app.add_option("--results", resultsPath, "also write Gradescope's results.json here");
    app.add_option("--junit", junitPath, "also write JUnit XML here");
    app.add_option("--html", htmlDir, "also write the HTML report as DIR/index.html (self-contained: images embedded)");
    app.add_option("--report-dir", reportDir, "folder for results.json, junit.xml, index.html and the images (default <build>/report)");
    app.add_option("--staff-report", staffDir,
                   "also write the full report (results.json, junit.xml, index.html, images) to DIR, hidden tests' "
                   "details included: for course staff, never for students (the other reports show a hidden test's "
                   "name, score and status only)");
    app.add_option("--rubric", rubricPath, "the rubric (default grader/rubric.json)");
    app.add_option("--backend", backend, "headless GL: auto, osmesa, egl");
    app.add_option("-j,--jobs", jobs, "tests run at once");
    app.add_option("--timeout-scale", timeoutScale, "multiply every time limit (slow machines, sanitizers)");
    app.add_option("--memory-mib", memoryMiB, "address space each test may use, in MiB (0: no limit)");
    app.add_flag("--fail-if-lost", failIfLost,
                 "exit 1 when a test loses points (CI checks; GitHub Classroom's command grader)");
    app.add_flag("--list", list, "list the tests and exit");
    app.add_flag("-v,--verbose", verbose,
                 "show every test in full, also the tests whose CG_TODO is still there (by default one line per "
                 "unimplemented task)");
    app.add_flag("--no-colour,--no-color", noColour, "plain terminal output");
    app.add_flag("--no-sandbox", noSandbox, "run the workers without Landlock, namespaces or dropping to nobody (debugging)");
    app.add_flag("--worker-per-test", workerPerTest,
                 "start a worker for each test instead of running them in a few persistent workers (slower; debugging, and the benches' comparison)");
    CLI::App* bless = app.add_subcommand("bless", "make the references from solutions/ (course staff)");
    bless->add_option("--only", only, "only these tests");
    CLI::App* blessSuspectsCmd = app.add_subcommand(
        "bless-suspects",
        "render every image test with each seeded shading bug that has a \"cause\" (tests/mutants/mutants.json; "
        "their modules must be built) and store each bug's difference from the reference in "
        "grader/references/<id>.suspects.json, for naming the nearest bug at grading (course staff; after bless)");
    std::string mutantsPath;
    bool evaluate = false, dryRun = false;
    blessSuspectsCmd->add_option("--only", only, "only these tests");
    blessSuspectsCmd->add_option("--mutants", mutantsPath, "the seeded bugs (default tests/mutants/mutants.json)");
    blessSuspectsCmd->add_flag("--evaluate", evaluate,
                               "also print how often the named cause is right: self, leave-one-out, cross-path");
    blessSuspectsCmd->add_flag("--dry-run", dryRun, "write no signatures");
    std::string keepRenders, fromRenders;
    blessSuspectsCmd->add_option("--from-renders", fromRenders,
                                 "read the renders an earlier --keep-renders DIR wrote instead of rendering");
    blessSuspectsCmd->add_option("--keep-renders", keepRenders,
                                 "also write each failing bug's render as DIR/<id>__<bug>.png (for studying them)");
    CLI11_PARSE(app, argc, argv);

    const bool blessingSuspects = blessSuspectsCmd->parsed();
    if (blessingSuspects && impl == "submission") impl = "solution";
    const bool blessing = bless->parsed();
    if (blessing && impl == "submission") impl = "solution";
    const bool colour = !noColour && isatty(fileno(stdout));

    try {
        GradeOptions options;
        options.config = cg::RuntimeConfig::load();
        options.module = options.config.module(impl);
        options.workerPath = cg::executableDir() + "/cg-grade-worker";
        options.backend = backend;
        options.jobs = std::max(1, jobs);
        options.timeoutScale = timeoutScale > 0 ? timeoutScale : 1.0;
        options.memoryMiB = std::max(0.0, memoryMiB);
        options.reportDir = reportDir.empty() ? options.config.binaryDir + "/report" : reportDir;
        if (rubricPath.empty()) rubricPath = options.config.sourceDir + "/grader/rubric.json";
        if (!fs::exists(options.workerPath)) throw cg::Error(options.workerPath + ": missing; build the project first");
        // --list needs only the rubric (run_autograder asks it for the points of a
        // submission whose module did not compile).
        if (!list && !fs::exists(options.module.library)) {
            throw cg::Error(options.module.library + ": the course module is not built; run cmake --build on this build");
        }

        const Rubric rubric = loadRubric(rubricPath, options.config.sourceDir);
        const std::vector<const RubricTest*> tests = rubric.select(only);

        if (list) {
            for (const RubricTest* t : tests) {
                std::printf("%-42s %5.1f  %-8s %s\n", t->id.c_str(), t->points, t->visibility.c_str(), t->name.c_str());
            }
            return 0;
        }

        if (!noSandbox) options.sandbox = std::make_shared<Sandbox>(sandboxPolicy(options, tests));
        options.persistentWorkers = !workerPerTest;
        const auto start = std::chrono::steady_clock::now();
        if (blessingSuspects) {
            if (!keepRenders.empty()) fs::create_directories(keepRenders);
            if (mutantsPath.empty()) mutantsPath = options.config.sourceDir + "/tests/mutants/mutants.json";
            const std::vector<SeededBug> bugs = seededBugs(mutantsPath, options.config);
            std::printf("bless-suspects: %zu seeded bugs over the image tests, %d at a time\n", bugs.size(),
                        effectiveJobs(options));
            std::fflush(stdout);
            const std::vector<SuspectBlessOutcome> outcomes = blessSuspects(tests, options, bugs, !dryRun, keepRenders, fromRenders);
            std::vector<SuspectFile> files;
            size_t failed = 0;
            for (const SuspectBlessOutcome& o : outcomes) {
                if (!o.failure.empty()) {
                    const bool leftOut = o.failure.rfind("left out", 0) == 0;
                    failed += leftOut ? 0 : 1;
                    std::printf("  %s %-36s %s\n", leftOut ? "skipped" : "FAILED ", o.id.c_str(), o.failure.c_str());
                    continue;
                }
                std::string names;
                for (const SuspectSignature& s : o.file.suspects) names += (names.empty() ? "" : " ") + s.mutant;
                std::printf("  %s %-36s %zu of %d bugs fail it: %s\n", dryRun ? "made   " : "wrote  ", o.id.c_str(),
                            o.file.suspects.size(), o.rendered, names.c_str());
                files.push_back(o.file);
            }
            if (evaluate) {
                std::printf("%s%s", describeEvaluation(evaluateSuspects(files)).c_str(),
                            describeThresholds(files).c_str());
            }
            std::printf("bless-suspects: %zu tests, %zu failed, in %.1f s%s\n", files.size(), failed,
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                        dryRun ? " (nothing written)" : "; review with `git diff --stat grader/references`");
            return failed ? 1 : 0;
        }
        if (blessing) {
            std::printf("bless: %zu references from %s (%s)\n", tests.size(), options.module.dir.c_str(),
                        options.module.library.c_str());
            const std::vector<BlessOutcome> outcomes = blessTests(tests, options);
            size_t failed = 0, changed = 0;
            for (const BlessOutcome& o : outcomes) {
                const char* what = o.what == BlessOutcome::What::New       ? "NEW      "
                                   : o.what == BlessOutcome::What::Changed ? "CHANGED  "
                                   : o.what == BlessOutcome::What::Unchanged ? "unchanged"
                                                                             : "FAILED   ";
                std::printf("  %s %-42s %s\n", what, o.id.c_str(), o.detail.c_str());
                failed += o.what == BlessOutcome::What::Failed ? 1 : 0;
                changed += (o.what == BlessOutcome::What::Changed || o.what == BlessOutcome::What::New) ? 1 : 0;
            }
            std::printf("bless: %zu written or changed, %zu failed, in %.2f s; review with `git diff grader/references`\n",
                        changed, failed,
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
            return failed ? 1 : 0;
        }

        // Where the tests write their images: the report folder, unless a hidden test's
        // would land there (its reference is the hidden answer): then the staff folder,
        // or a private one.
        const std::string studentDir = options.reportDir;
        const bool anyHidden =
            std::any_of(tests.begin(), tests.end(), [](const RubricTest* t) { return t->visibility == "hidden"; });
        std::unique_ptr<StagingDir> staging;
        if (!staffDir.empty()) {
            if (within(staffDir, studentDir) || within(studentDir, staffDir) ||
                (!htmlDir.empty() && (within(staffDir, htmlDir) || within(htmlDir, staffDir)))) {
                throw cg::Error(staffDir + ": --staff-report needs a folder of its own, neither in nor around the "
                                "report folder or the --html folder (students get those); pick another");
            }
            fs::create_directories(staffDir);
            options.reportDir = staffDir;
        } else if (anyHidden) {
            staging = std::make_unique<StagingDir>();
            options.reportDir = staging->path();
        }
        fs::create_directories(studentDir);
        std::printf("cg-grade: %zu tests of %s, %d at a time\n", tests.size(), cg::displayPath(options.module.dir).c_str(),
                    options.jobs);
        std::printf("sandbox: %s\n", options.sandbox ? options.sandbox->describe().c_str() : "off (--no-sandbox)");
        std::fflush(stdout);
        const std::vector<TestResult> results =
            gradeTests(tests, options, [&](const TestResult& r, size_t done, size_t total) {
                // A test of code not written yet gets its line in the summary's list of
                // tasks, not one here each.
                if (!verbose && isFolded(r)) return;
                std::printf("%s\n", progressLine(forStudents(r), done, total, colour).c_str());
                std::fflush(stdout);
            });
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        // Everything a student may read shows hidden tests by name, score and status only.
        const std::vector<TestResult> shown = forStudents(results);
        printSummary(stdout, shown, seconds, colour, verbose);

        HtmlReportInfo html;
        html.title = rubric.title;
        html.implementation = options.module.name + " (" + cg::displayPath(options.module.dir) + ")";
        html.sandbox = options.sandbox ? options.sandbox->describe() : "off (--no-sandbox)";
        html.seconds = seconds;
        if (!staffDir.empty()) {
            writeGradescopeResults(staffDir + "/results.json", results, seconds);
            writeJUnit(staffDir + "/junit.xml", results, seconds);
            HtmlReportInfo staffInfo = html;
            staffInfo.title = (html.title.empty() ? std::string("Grading report") : html.title) +
                              " (staff report: hidden tests in full)";
            writeHtmlFile(staffDir + "/index.html", renderHtmlReport(results, staffInfo, staffDir));
        }
        if (options.reportDir != studentDir) copyStudentFiles(results, options.reportDir, studentDir);

        writeGradescopeResults(studentDir + "/results.json", shown, seconds);
        writeJUnit(studentDir + "/junit.xml", shown, seconds);
        if (!resultsPath.empty()) writeGradescopeResults(resultsPath, shown, seconds);
        if (!junitPath.empty()) writeJUnit(junitPath, shown, seconds);
        // The HTML report embeds its images, so a copy elsewhere (--html) is as complete.
        const std::string page = renderHtmlReport(shown, html, studentDir);
        writeHtmlFile(studentDir + "/index.html", page);
        if (!htmlDir.empty()) writeHtmlFile((fs::path(htmlDir) / "index.html").string(), page);
        // Right under the score, no blank line: the stubs' first run fits a screen.
        std::printf("report: %s/index.html (also results.json, junit.xml, images/)\n",
                    cg::displayPath(studentDir).c_str());
        if (!htmlDir.empty()) std::printf("html: %s/index.html\n", cg::displayPath(htmlDir).c_str());
        if (!staffDir.empty()) {
            std::printf("staff report: %s/index.html (hidden tests in full: for course staff only)\n",
                        cg::displayPath(staffDir).c_str());
        }
        // A test whose worker the grading machine could not start is not the student's
        // 0: the reports are written, but the grading must be run again.
        size_t machineFailures = 0;
        for (const TestResult& r : results) machineFailures += r.graderFault ? 1 : 0;
        if (machineFailures > 0) {
            std::fprintf(stderr,
                         "cg-grade: %zu test(s) could not be run: this machine could not start their workers "
                         "(not the submission's fault); grade again\n",
                         machineFailures);
            return 3;
        }
        if (failIfLost) {
            for (const TestResult& r : results) {
                if (r.status != Status::Passed) return 1;
            }
        }
        return 0;
    } catch (const cg::Error& e) {
        std::fprintf(stderr, "cg-grade: cannot grade: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cg-grade: cannot grade: %s\n", e.what());
        return 2;
    }
}
