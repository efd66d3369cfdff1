// cg-grade: grades an implementation of the assignments against the rubric.
//
//   cg-grade                         every test, the submission this build was configured with
//   cg-grade --only A1T1,A1T5        some tests (id prefixes or globs)
//   cg-grade --results results.json  Gradescope's format (also --junit FILE)
//   cg-grade --html DIR              the HTML report as DIR/index.html (the report folder
//                                    always gets one too)
//   cg-grade bless                   make the references from solutions/ (staff)
//
// It exits 0 whenever grading ran, whatever the score, and non-zero only when it could
// not grade, with the reason on stderr (DESIGN.md §4): 2. With --fail-if-lost, 1 when
// a test lost points (for CI checks).
#include "cg/error.h"
#include "cg/runtime_config.h"
#include "grading.h"
#include "html_report.h"
#include "report.h"
#include "rubric.h"
#include "sandbox.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace cg::grader;

int main(int argc, char** argv) {
    // A worker that dies while we write its stdin must not take the grader with it.
    std::signal(SIGPIPE, SIG_IGN);

    CLI::App app{"Grades an implementation of the assignments: every test in a child process, scored here."};
    std::string only, impl = "submission", resultsPath, junitPath, htmlDir, reportDir, rubricPath, backend = "auto";
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    double timeoutScale = 1.0, memoryMiB = GradeOptions{}.memoryMiB;
    bool list = false, noColour = false, noSandbox = false, failIfLost = false;
    app.add_option("--only", only, "grade only these tests: comma-separated id prefixes or globs (A1, A1T2, *extreme)");
    app.add_option("--impl", impl, "the implementation: submission (this build's), solution, stubs, or a test module");
    app.add_option("--results", resultsPath, "also write Gradescope's results.json here");
    app.add_option("--junit", junitPath, "also write JUnit XML here");
    app.add_option("--html", htmlDir, "also write the HTML report as DIR/index.html (self-contained: images embedded)");
    app.add_option("--report-dir", reportDir, "folder for results.json, junit.xml, index.html and the images (default <build>/report)");
    app.add_option("--rubric", rubricPath, "the rubric (default grader/rubric.json)");
    app.add_option("--backend", backend, "headless GL: auto, osmesa, egl");
    app.add_option("-j,--jobs", jobs, "tests run at once");
    app.add_option("--timeout-scale", timeoutScale, "multiply every time limit (slow machines, sanitizers)");
    app.add_option("--memory-mib", memoryMiB, "address space each test may use, in MiB (0: no limit)");
    app.add_flag("--fail-if-lost", failIfLost,
                 "exit 1 when a test loses points (CI checks; GitHub Classroom's command grader)");
    app.add_flag("--list", list, "list the tests and exit");
    app.add_flag("--no-colour,--no-color", noColour, "plain terminal output");
    app.add_flag("--no-sandbox", noSandbox, "run the workers without Landlock, namespaces or dropping to nobody (debugging)");
    CLI::App* bless = app.add_subcommand("bless", "make the references from solutions/ (course staff)");
    bless->add_option("--only", only, "only these tests");
    CLI11_PARSE(app, argc, argv);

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
        const auto start = std::chrono::steady_clock::now();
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

        fs::create_directories(options.reportDir);
        std::printf("cg-grade: %zu tests of %s, %d at a time\n", tests.size(), cg::displayPath(options.module.dir).c_str(),
                    options.jobs);
        std::printf("sandbox: %s\n", options.sandbox ? options.sandbox->describe().c_str() : "off (--no-sandbox)");
        std::fflush(stdout);
        const std::vector<TestResult> results =
            gradeTests(tests, options, [&](const TestResult& r, size_t done, size_t total) {
                std::printf("%s\n", progressLine(r, done, total, colour).c_str());
                std::fflush(stdout);
            });
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        printSummary(stdout, results, seconds, colour);

        const std::string reportResults = options.reportDir + "/results.json";
        writeGradescopeResults(reportResults, results, seconds);
        writeJUnit(options.reportDir + "/junit.xml", results, seconds);
        if (!resultsPath.empty()) writeGradescopeResults(resultsPath, results, seconds);
        if (!junitPath.empty()) writeJUnit(junitPath, results, seconds);
        // The HTML report embeds its images, so a copy elsewhere (--html) is as complete.
        HtmlReportInfo html;
        html.title = rubric.title;
        html.implementation = options.module.name + " (" + cg::displayPath(options.module.dir) + ")";
        html.sandbox = options.sandbox ? options.sandbox->describe() : "off (--no-sandbox)";
        html.seconds = seconds;
        const std::string page = renderHtmlReport(results, html, options.reportDir);
        writeHtmlFile(options.reportDir + "/index.html", page);
        if (!htmlDir.empty()) writeHtmlFile((fs::path(htmlDir) / "index.html").string(), page);
        std::printf("\nreport: %s/index.html (also results.json, junit.xml, images/)\n",
                    cg::displayPath(options.reportDir).c_str());
        if (!htmlDir.empty()) std::printf("html: %s/index.html\n", cg::displayPath(htmlDir).c_str());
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
