// The terminal's report: a line as each test finishes, then where points were lost, the
// unimplemented tasks, the lecture's property table and the score. Whatever a submission
// printed is shown through terminalText (common/text.h): it cannot act on the terminal.
#include "reports/report.h"
#include "common/text.h"

#include <algorithm>
#include <map>

namespace cg::grader {

std::string progressLine(const TestResult& r, size_t done, size_t total, bool colour) {
    char line[512];
    const int width = static_cast<int>(std::to_string(total).size());
    // done = 0: a test run again alone after a timeout (grading.cpp).
    const std::string count = done == 0 ? std::string(2 * width + 1, ' ').replace(0, 5, "alone")
                                        : std::to_string(done) + "/" + std::to_string(total);
    std::snprintf(line, sizeof line, "[%*s] %s%-5s%s %-40s %5s/%-3s %6.0f ms", 2 * width + 1, count.c_str(),
                  colour ? statusInfo(r.status).colour : "", label(r.status), colour ? "\033[0m" : "", r.id.c_str(),
                  points(r.score).c_str(), points(r.maxScore).c_str(), r.seconds * 1000.0);
    std::string text = line;
    // The summary on one line of its own, indented, its controls and newlines escaped: a
    // submission's message can neither act on the terminal nor pass for a progress line.
    if (r.status != Status::Passed) text += "\n         " + terminalText(capText(r.summary, kMaxSummaryBytes), true);
    return text;
}

void printSummary(std::FILE* out, const std::vector<TestResult>& graded, double seconds, bool colour, bool verbose) {
    const std::vector<TestResult> results = bounded(graded);
    bool header = false;
    for (const TestResult& r : results) {
        if (r.status == Status::Passed || (!verbose && isFolded(r))) continue;
        if (!header) {
            std::fprintf(out, "\nWhere points were lost:\n");
            header = true;
        }
        std::fprintf(out, "\n%s%s%s %s (%s/%s): %s\n", colour ? statusInfo(r.status).colour : "", label(r.status),
                     colour ? "\033[0m" : "", terminalText(r.id, true).c_str(), points(r.score).c_str(),
                     points(r.maxScore).c_str(), terminalText(r.name, true).c_str());
        // Every line indented under its test, nothing in it that a terminal acts on.
        const std::string text = explanation(r);
        if (!text.empty()) std::fprintf(out, "    %s\n", terminalText(text, false, "    ").c_str());
    }
    if (!verbose) {
        const std::vector<TodoTask> tasks = foldTodos(results);
        if (!tasks.empty()) {
            size_t count = 0;
            double lost = 0.0;
            for (const TestResult& r : results) {
                if (!isFolded(r)) continue;
                ++count;
                lost += r.maxScore - r.score;
            }
            std::fprintf(out, "\nNot implemented yet: %zu tests, %s points (delete each CG_TODO line once its "
                              "function is written; --verbose shows every test in full)\n",
                         count, points(lost).c_str());
            for (const TodoTask& task : tasks) {
                std::string places;
                for (const std::string& p : task.places) places += (places.empty() ? "" : ", ") + p;
                const std::string tests = std::to_string(task.tests.size()) + (task.tests.size() == 1 ? " test" : " tests");
                std::fprintf(out, "  %s%-4s%s %-6s %-56s %s\n", colour ? statusInfo(Status::NotImplemented).colour : "",
                             label(Status::NotImplemented), colour ? "\033[0m" : "",
                             terminalText(task.tag, true).c_str(), terminalText(places, true).c_str(), tests.c_str());
            }
        }
    }
    // The lecture's table: which model (and which of assignment 4's functions) has which
    // property.
    std::map<std::string, std::map<std::string, std::string>> properties;
    const std::vector<std::string>& columns = propertyColumns();
    for (const TestResult& r : results) {
        const std::string cell = propertyCell(r);
        if (cell.empty()) continue;
        std::string& slot = properties[r.function][r.property];
        if (slot != "not implemented") slot = cell;
    }
    if (!properties.empty()) {
        // The title in the corner of its table, and the lecture's note only where it
        // applies: a first run on the stubs has many lines to show already.
        std::fprintf(out, "\n%-24s", "Properties");
        for (const std::string& c : columns) std::fprintf(out, " %-15.15s", c.c_str());
        std::fprintf(out, "\n");
        bool expectedFailure = false;
        for (const auto& [function, row] : properties) {
            std::fprintf(out, "  %-22s", function.c_str());
            for (const std::string& c : columns) {
                auto it = row.find(c);
                std::fprintf(out, " %-15s", it == row.end() ? "-" : it->second.c_str());
                expectedFailure = expectedFailure || (it != row.end() && it->second == "fails*");
            }
            std::fprintf(out, "\n");
        }
        if (expectedFailure) {
            std::fprintf(out, "  fails*: as the lecture teaches, the classic Phong and Blinn-Phong models do not "
                              "conserve energy\n");
        }
    }

    std::map<std::string, std::pair<double, double>> byAssignment;
    for (const TestResult& r : results) {
        byAssignment[r.assignment].first += r.score;
        byAssignment[r.assignment].second += r.maxScore;
    }
    // One column for the names, as wide as the longest ("A2-extension").
    int width = 10;
    for (const auto& [name, score] : byAssignment) width = std::max(width, static_cast<int>(name.size()));
    std::fprintf(out, "\nScore\n");
    for (const auto& [name, score] : byAssignment) {
        std::fprintf(out, "  %-*s %6s / %s\n", width, name.c_str(), points(score.first).c_str(),
                     points(score.second).c_str());
    }
    const Totals t = totals(results);
    std::fprintf(out, "  %-*s %6s / %s   (%zu of %zu tests passed, %.2f s)\n", width, "total", points(t.score).c_str(),
                 points(t.maxScore).c_str(), t.passed, results.size(), seconds);
}

}  // namespace cg::grader
