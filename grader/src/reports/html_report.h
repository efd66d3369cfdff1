#pragma once
// The HTML report: one self-contained file (index.html) that opens from the file system
// with nothing else: CSS inline, images embedded as data: URIs, no script, no network.
// A student reads it top down: the score, a table of every test, then each test that
// lost points with its worst input, its images or lobe plot, and what the code printed.
//
// Everything that comes from a test (names, summaries, details, what the submission
// printed) goes through htmlEscape (common/text.h): a submission that prints markup shows
// it as text. The page's style is report.css, embedded when the grader is built.
#include "grading/result.h"
#include "common/text.h"

#include <ctime>
#include <string>
#include <vector>

namespace cg::grader {

struct HtmlReportInfo {
    std::string title;           // the rubric's title; "" for a generic one
    std::string implementation;  // what was graded: "solution (solutions/)"
    std::string sandbox;         // the walls around the workers, as cg-grade prints them
    double seconds = 0.0;        // how long grading took
    std::time_t when = 0;        // when it ran; 0 for now
};

// Limits that keep the file small enough to mail or upload (100 tests, a few MB).
struct HtmlReportLimits {
    size_t maxOutputBytes = kMaxOutputBytes;  // of what one test printed
    size_t maxDetailBytes = kMaxDetailBytes;  // of one test's details
    size_t maxImageBytes = 4 * 1024 * 1024;  // one embedded file
    size_t maxEmbeddedBytes = 24 * 1024 * 1024;  // all embedded files together (before base64)
};

// The report as a string. Image and plot paths in the results are relative to
// `reportDir`, where the grader wrote them; a missing or unreadable file is shown as
// such and does not stop the report.
std::string renderHtmlReport(const std::vector<TestResult>& results, const HtmlReportInfo& info,
                             const std::string& reportDir, const HtmlReportLimits& limits = {});

// renderHtmlReport, written to `path` (its folder made if need be); throws cg::Error
// naming the path when it cannot.
void writeHtmlReport(const std::string& path, const std::vector<TestResult>& results, const HtmlReportInfo& info,
                     const std::string& reportDir);
// A page renderHtmlReport made, written to `path` (to write one report to several places).
void writeHtmlFile(const std::string& path, const std::string& html);

}  // namespace cg::grader
