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

struct Totals {
    double score = 0.0, maxScore = 0.0;
    size_t passed = 0, failed = 0;
};
Totals totals(const std::vector<TestResult>& results);

// One line as a test finishes: "[ 3/10] PASS  A1T1.reflection.random   2/2   12 ms".
std::string progressLine(const TestResult& result, size_t done, size_t total, bool colour);
// Everything that lost points, with the reasons, then the score per assignment and in all.
void printSummary(std::FILE* out, const std::vector<TestResult>& results, double seconds, bool colour);

// Gradescope's results.json (../shared/FORMATS.md).
void writeGradescopeResults(const std::string& path, const std::vector<TestResult>& results, double seconds);
// JUnit XML, one testsuite per assignment.
void writeJUnit(const std::string& path, const std::vector<TestResult>& results, double seconds);

}  // namespace cg::grader
