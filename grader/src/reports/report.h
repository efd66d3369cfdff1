#pragma once
// The reports cg-grade writes besides index.html (html_report.h): the terminal's lines
// (terminal.cpp), Gradescope's results.json (gradescope.cpp), JUnit XML (junit.cpp). Each
// starts from the shaped results of results.h and reads a status's word, colour and
// meaning from its one table (grading/status.h).
#include "grading/result.h"
#include "reports/results.h"

#include <cstdio>
#include <string>
#include <vector>

namespace cg::grader {

// One line as a test finishes: "[ 3/10] PASS  A1T1.reflection.random   2/2   12 ms".
std::string progressLine(const TestResult& result, size_t done, size_t total, bool colour);

// Everything that lost points, with the reasons, then the score per assignment and in all.
// Unless `verbose`, the tests isFolded() picks are one line per task with its CG_TODO.
void printSummary(std::FILE* out, const std::vector<TestResult>& results, double seconds, bool colour,
                  bool verbose = false);

// Gradescope's results.json.
void writeGradescopeResults(const std::string& path, const std::vector<TestResult>& results, double seconds);
// JUnit XML, one testsuite per assignment.
void writeJUnit(const std::string& path, const std::vector<TestResult>& results, double seconds);

}  // namespace cg::grader
