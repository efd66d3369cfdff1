#pragma once
// The forms results take: the terminal summary, Gradescope's results.json, JUnit XML.
#include "result.h"

#include <cstdio>
#include <string>
#include <vector>

namespace cg::grader {

// Points as a report shows them: "3", "0.50".
std::string points(double value);
// A result in one word: PASS, FAIL, TODO, CRASH, TIME, SKIP, ERROR.
const char* label(Status status);

// A result as every report shows it: its summary, details and output (strings a
// submission can fill) as valid UTF-8, cut to kMaxSummaryBytes, kMaxDetailBytes and
// kMaxOutputBytes (text.h) with a note of what was left out. Every writer here starts
// from it.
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

struct Totals {
    double score = 0.0, maxScore = 0.0;
    size_t passed = 0, failed = 0;
};
Totals totals(const std::vector<TestResult>& results);

// One line as a test finishes: "[ 3/10] PASS  A1T1.reflection.random   2/2   12 ms".
std::string progressLine(const TestResult& result, size_t done, size_t total, bool colour);
// Everything that lost points, with the reasons, then the score per assignment and in all.
void printSummary(std::FILE* out, const std::vector<TestResult>& results, double seconds, bool colour);

// Gradescope's results.json.
void writeGradescopeResults(const std::string& path, const std::vector<TestResult>& results, double seconds);
// JUnit XML, one testsuite per assignment.
void writeJUnit(const std::string& path, const std::vector<TestResult>& results, double seconds);

}  // namespace cg::grader
