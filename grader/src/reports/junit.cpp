// JUnit XML, as CI systems read it: one testsuite per assignment, one testcase per test,
// its points as properties; a status's element (<failure>, <error>, <skipped>) comes from
// the status table (grading/status.h). Every string goes through xmlText (common/text.h).
#include "reports/report.h"
#include "common/text.h"

#include <ctime>
#include <map>
#include <unistd.h>

namespace cg::grader {

namespace {

// The counts a <testsuite> or <testsuites> element carries.
struct Counts {
    size_t failures = 0, errors = 0, skipped = 0;
    void add(const TestResult& r) {
        const JUnitOutcome outcome = statusInfo(r.status).junit;
        failures += outcome == JUnitOutcome::Failure ? 1 : 0;
        errors += outcome == JUnitOutcome::Error ? 1 : 0;
        skipped += outcome == JUnitOutcome::Skipped ? 1 : 0;
    }
};

// What a testcase holds besides its properties: nothing when it passed, else its element
// with the summary as its message and (for a failure or an error) the explanation.
std::string outcomeElement(const TestResult& r) {
    const std::string message = xmlText(r.summary, true);
    const char* element = nullptr;
    switch (statusInfo(r.status).junit) {
        case JUnitOutcome::Passed: return {};
        case JUnitOutcome::Skipped: return "      <skipped message=\"" + message + "\"/>\n";
        case JUnitOutcome::Failure: element = "failure"; break;
        case JUnitOutcome::Error: element = "error"; break;
    }
    return std::string("      <") + element + " message=\"" + message + "\" type=\"" + toString(r.status) + "\">" +
           xmlText(explanation(r)) + "</" + element + ">\n";
}

}  // namespace

void writeJUnit(const std::string& path, const std::vector<TestResult>& graded, double seconds) {
    const std::vector<TestResult> results = bounded(graded);
    std::map<std::string, std::vector<const TestResult*>> suites;
    for (const TestResult& r : results) suites[r.assignment].push_back(&r);
    char host[256] = "localhost";
    gethostname(host, sizeof host - 1);
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
    std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    Counts all;
    for (const TestResult& r : results) all.add(r);
    char line[512];
    std::snprintf(line, sizeof line, "<testsuites name=\"cg-grade\" tests=\"%zu\" failures=\"%zu\" errors=\"%zu\" skipped=\"%zu\" time=\"%.3f\">\n",
                  results.size(), all.failures, all.errors, all.skipped, seconds);
    xml += line;
    for (const auto& [name, list] : suites) {
        Counts suite;
        double time = 0.0;
        for (const TestResult* r : list) {
            suite.add(*r);
            time += r->seconds;
        }
        std::snprintf(line, sizeof line,
                      "  <testsuite name=\"%s\" tests=\"%zu\" failures=\"%zu\" errors=\"%zu\" skipped=\"%zu\" time=\"%.3f\" timestamp=\"%s\" hostname=\"%s\">\n",
                      xmlText(name, true).c_str(), list.size(), suite.failures, suite.errors, suite.skipped, time, stamp,
                      xmlText(host, true).c_str());
        xml += line;
        for (const TestResult* r : list) {
            std::snprintf(line, sizeof line, "    <testcase name=\"%s\" classname=\"cg-grade.%s\" time=\"%.3f\">\n",
                          xmlText(r->id, true).c_str(), xmlText(name, true).c_str(), r->seconds);
            xml += line;
            xml += "      <properties><property name=\"score\" value=\"" + points(r->score) +
                   "\"/><property name=\"max_score\" value=\"" + points(r->maxScore) + "\"/></properties>\n";
            xml += outcomeElement(*r);
            if (!r->output.empty()) xml += "      <system-out>" + xmlText(r->output) + "</system-out>\n";
            xml += "    </testcase>\n";
        }
        xml += "  </testsuite>\n";
    }
    xml += "</testsuites>\n";
    writeReportFile(path, xml);
}

}  // namespace cg::grader
