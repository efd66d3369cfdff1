#pragma once
// The results as the reports shape them before writing (results.cpp): capped, with hidden
// tests reduced for students, totalled, the unimplemented tests folded per task, the
// lecture's property table. Every writer (terminal.cpp, gradescope.cpp, junit.cpp,
// html_report.cpp) starts from these, so that they agree on what a result says.
#include "grading/result.h"

#include <string>
#include <vector>

namespace cg::grader {

// Points as a report shows them: "3", "0.50".
std::string points(double value);

// A result as every report shows it: its summary, details and output (strings a
// submission can fill) as valid UTF-8, cut to kMaxSummaryBytes, kMaxDetailBytes and
// kMaxOutputBytes (text.h) with a note of what was left out.
TestResult bounded(const TestResult& result);
std::vector<TestResult> bounded(const std::vector<TestResult>& results);

// A hidden test (rubric "visibility": "hidden"): students see that it exists, its points
// and whether it passed, never its inputs, references or what went wrong.
bool isHidden(const TestResult& result);
// The results as a report that may reach a student shows them (results.json, junit.xml,
// index.html, the terminal): each hidden test reduced to its id, name, assignment, score
// and a one-line status ("failed: hidden test"; not implemented: which CG_TODO is still
// there), with no details, output, metrics or images. Course staff get the full results with --staff-report.
TestResult forStudents(const TestResult& result);
std::vector<TestResult> forStudents(const std::vector<TestResult>& results);
// The files of the report folder a result refers to (images, lobe plot), relative to it.
std::vector<std::string> reportFiles(const TestResult& result);

// Everything a student needs to see for one test, as plain text: its summary, details and
// what the code printed (the terminal's indented block, results.json's output, the body
// of a JUnit failure).
std::string explanation(const TestResult& result);

struct Totals {
    double score = 0.0, maxScore = 0.0;
    size_t passed = 0, failed = 0;
};
Totals totals(const std::vector<TestResult>& results);

// A test whose CG_TODO is still there: the terminal and the HTML report show it folded
// into one line per task (foldTodos) unless --verbose, so that a first run on the
// stubs reads as a list of what to write, not a hundred dumps of code nobody wrote.
// results.json and junit.xml list every test in full regardless.
bool isFolded(const TestResult& result);

// One unimplemented task (a CG_TODO tag) and the tests it holds back.
struct TodoTask {
    std::string tag;                  // "A2T1"; the summary itself when no tag can be read
    std::vector<std::string> places;  // "assignments/a2_brdf/brdf.cpp:12 (lambert)", in order
    std::vector<size_t> tests;        // indices into the results, each test once
    double score = 0.0, maxScore = 0.0;  // of the tests whose first CG_TODO this is
};
// The folded tests grouped by task, in the order the results first name each task. A
// test names its first CG_TODO in its summary and any others in "also" lines.
std::vector<TodoTask> foldTodos(const std::vector<TestResult>& results);

// The lecture's table of properties, one cell: "holds", "FAILS" (should hold, does not),
// "fails*" (fails as the lecture teaches), "trivial" (a placeholder: nothing judged),
// "not implemented" (its CG_TODO is there); "" when the result is not in the table.
std::string propertyCell(const TestResult& result);
// The columns of that table, in order.
const std::vector<std::string>& propertyColumns();

// A report written whole to `path` (results.json, junit.xml); throws cg::Error naming
// the path when it cannot.
void writeReportFile(const std::string& path, const std::string& content);

}  // namespace cg::grader
