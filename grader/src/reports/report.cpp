#include "reports/report.h"
#include "common/text.h"

#include "cg/error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <unistd.h>

namespace cg::grader {

namespace {

const char* colourOf(Status status) {
    switch (status) {
        case Status::Passed: return "\033[32m";
        case Status::Skipped: return "\033[36m";
        case Status::NotImplemented: return "\033[33m";
        default: return "\033[31m";
    }
}

// Everything a student needs to see for one test, as plain text.
std::string explanation(const TestResult& r) {
    std::string text = r.summary;
    if (!r.details.empty()) text += "\n" + r.details;
    if (!r.output.empty()) text += "\n--- what your code printed ---\n" + r.output;
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
}

std::vector<TestResult> eachOf(const std::vector<TestResult>& results, TestResult (*f)(const TestResult&)) {
    std::vector<TestResult> out;
    out.reserve(results.size());
    for (const TestResult& r : results) out.push_back(f(r));
    return out;
}

void writeFile(const std::string& path, const std::string& content) {
    std::ofstream out(path, std::ios::binary);
    out << content;
    if (!out) throw Error(path + ": cannot write");
}

}  // namespace

std::string points(double value) {
    char buffer[32];
    if (std::fabs(value - std::round(value)) < 1e-9) {
        std::snprintf(buffer, sizeof buffer, "%.0f", value);
    } else {
        std::snprintf(buffer, sizeof buffer, "%.2f", value);
    }
    return buffer;
}

const char* label(Status status) {
    switch (status) {
        case Status::Passed: return "PASS";
        case Status::Failed: return "FAIL";
        case Status::NotImplemented: return "TODO";
        case Status::Crashed: return "CRASH";
        case Status::TimedOut: return "TIME";
        case Status::Skipped: return "SKIP";
        case Status::Error: return "ERROR";
    }
    return "?";
}

TestResult bounded(const TestResult& result) {
    TestResult r = result;
    r.summary = capText(r.summary, kMaxSummaryBytes);
    r.details = capText(r.details, kMaxDetailBytes);
    r.output = capText(r.output, kMaxOutputBytes);
    return r;
}

std::vector<TestResult> bounded(const std::vector<TestResult>& results) {
    return eachOf(results, static_cast<TestResult (*)(const TestResult&)>(&bounded));
}

bool isHidden(const TestResult& result) { return result.visibility == "hidden"; }

TestResult forStudents(const TestResult& r) {
    if (!isHidden(r)) return r;
    // What the rubric already tells a student (the name and the points), and whether it
    // passed; no numbers, inputs, images, nor what the code printed (it may echo its
    // inputs).
    TestResult h = r;
    h.summary = r.status == Status::Passed ? std::string() : std::string(toString(r.status)) + ": hidden test";
    // Which CG_TODO is still there says where the student's own code stands, nothing
    // about the test: kept, as the reason it got no points.
    if (r.status == Status::NotImplemented) h.summary = r.summary;
    h.details.clear();
    h.output.clear();
    h.renderImage.clear();
    h.referenceImage.clear();
    h.errorImage.clear();
    h.plotImage.clear();
    h.metrics = nlohmann::json::object();
    return h;
}

std::vector<TestResult> forStudents(const std::vector<TestResult>& results) {
    return eachOf(results, static_cast<TestResult (*)(const TestResult&)>(&forStudents));
}

std::vector<std::string> reportFiles(const TestResult& result) {
    std::vector<std::string> files;
    for (const std::string* f : {&result.renderImage, &result.referenceImage, &result.errorImage, &result.plotImage}) {
        if (!f->empty()) files.push_back(*f);
    }
    return files;
}

Totals totals(const std::vector<TestResult>& results) {
    Totals t;
    for (const TestResult& r : results) {
        t.score += r.score;
        t.maxScore += r.maxScore;
        (r.status == Status::Passed ? t.passed : t.failed)++;
    }
    return t;
}

std::string progressLine(const TestResult& r, size_t done, size_t total, bool colour) {
    char line[512];
    const int width = static_cast<int>(std::to_string(total).size());
    // done = 0: a test run again alone after a timeout (grading.cpp).
    const std::string count = done == 0 ? std::string(2 * width + 1, ' ').replace(0, 5, "alone")
                                        : std::to_string(done) + "/" + std::to_string(total);
    std::snprintf(line, sizeof line, "[%*s] %s%-5s%s %-40s %5s/%-3s %6.0f ms", 2 * width + 1, count.c_str(),
                  colour ? colourOf(r.status) : "", label(r.status), colour ? "\033[0m" : "", r.id.c_str(),
                  points(r.score).c_str(), points(r.maxScore).c_str(), r.seconds * 1000.0);
    std::string text = line;
    // The summary on one line of its own, indented, its controls and newlines escaped: a
    // submission's message can neither act on the terminal nor pass for a progress line.
    if (r.status != Status::Passed) text += "\n         " + terminalText(capText(r.summary, kMaxSummaryBytes), true);
    return text;
}

bool isFolded(const TestResult& result) { return result.status == Status::NotImplemented; }

namespace {

struct TodoRef {
    std::string tag, place;
};

// "CG_TODO(A2T1) at assignments/a2_brdf/brdf.cpp:12 (lambert)", as markNotImplemented
// (worker/client.cpp) writes it, at `at` in one line of `text`.
bool readTodo(const std::string& text, size_t at, TodoRef& ref) {
    static const std::string open = "CG_TODO(";
    if (text.compare(at, open.size(), open) != 0) return false;
    const size_t close = text.find(')', at);
    const size_t end = std::min(text.find('\n', at), text.size());
    if (close == std::string::npos || close > end || text.compare(close + 1, 4, " at ") != 0) return false;
    ref.tag = text.substr(at + open.size(), close - at - open.size());
    const size_t from = close + 5;
    const size_t space = std::min(text.find(' ', from), end);
    ref.place = text.substr(from, space - from);
    if (text.compare(space, 2, " (") == 0) {
        const size_t paren = text.find(')', space);
        if (paren < end) ref.place += text.substr(space, paren + 1 - space);
    }
    return !ref.tag.empty() && !ref.place.empty();
}

// The CG_TODOs a not-implemented result names: the first in its summary, the others in
// "also" lines of its details.
std::vector<TodoRef> todosOf(const TestResult& r) {
    std::vector<TodoRef> refs;
    TodoRef ref;
    const size_t first = r.summary.find("CG_TODO(");
    if (first != std::string::npos && readTodo(r.summary, first, ref)) refs.push_back(ref);
    static const std::string also = "also ";
    for (size_t line = 0; line < r.details.size();) {
        if (r.details.compare(line, also.size(), also) == 0 && readTodo(r.details, line + also.size(), ref)) {
            refs.push_back(ref);
        }
        const size_t next = r.details.find('\n', line);
        line = next == std::string::npos ? r.details.size() : next + 1;
    }
    return refs;
}

}  // namespace

std::vector<TodoTask> foldTodos(const std::vector<TestResult>& results) {
    std::vector<TodoTask> tasks;
    std::map<std::string, size_t> byTag;
    for (size_t i = 0; i < results.size(); ++i) {
        const TestResult& r = results[i];
        if (!isFolded(r)) continue;
        std::vector<TodoRef> refs = todosOf(r);
        // A summary that names no CG_TODO the usual way still gets its line, as it is.
        if (refs.empty()) refs.push_back({r.summary, ""});
        for (size_t k = 0; k < refs.size(); ++k) {
            auto [it, added] = byTag.emplace(refs[k].tag, tasks.size());
            if (added) tasks.push_back({refs[k].tag, {}, {}, 0.0, 0.0});
            TodoTask& task = tasks[it->second];
            if (!refs[k].place.empty() &&
                std::find(task.places.begin(), task.places.end(), refs[k].place) == task.places.end()) {
                task.places.push_back(refs[k].place);
            }
            if (std::find(task.tests.begin(), task.tests.end(), i) == task.tests.end()) task.tests.push_back(i);
            if (k == 0) {
                task.score += r.score;
                task.maxScore += r.maxScore;
            }
        }
    }
    return tasks;
}

const std::vector<std::string>& propertyColumns() {
    static const std::vector<std::string> columns = {"nonnegative", "reciprocity", "isotropy", "energy"};
    return columns;
}

std::string propertyCell(const TestResult& r) {
    const std::vector<std::string>& columns = propertyColumns();
    if (r.property.empty() || std::find(columns.begin(), columns.end(), r.property) == columns.end()) return "";
    // A placeholder's property says nothing of the model it stands in for.
    if (r.status == Status::NotImplemented) return "not implemented";
    if (!r.metrics.is_object()) return "";
    if (r.metrics.contains("trivial")) return "trivial";
    if (!r.metrics.contains("holds") || !r.metrics["holds"].is_boolean()) return "";
    return r.metrics["holds"].get<bool>() ? "holds" : (r.expectHolds ? "FAILS" : "fails*");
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
        std::fprintf(out, "\n%s%s%s %s (%s/%s): %s\n", colour ? colourOf(r.status) : "", label(r.status),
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
                std::fprintf(out, "  %s%-4s%s %-6s %-56s %s\n", colour ? colourOf(Status::NotImplemented) : "",
                             label(Status::NotImplemented), colour ? "\033[0m" : "",
                             terminalText(task.tag, true).c_str(), terminalText(places, true).c_str(), tests.c_str());
            }
        }
    }
    // The lecture's table: which model has which property.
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
        std::fprintf(out, "\n%-24s", "Properties of your BRDFs");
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

void writeGradescopeResults(const std::string& path, const std::vector<TestResult>& graded, double seconds) {
    const std::vector<TestResult> results = bounded(graded);
    nlohmann::json tests = nlohmann::json::array();
    int number = 0;
    for (const TestResult& r : results) {
        ++number;
        nlohmann::json t = {
            {"name", r.name},
            {"number", std::to_string(number)},
            {"score", r.score},
            {"max_score", r.maxScore},
            {"status", r.status == Status::Passed ? "passed" : "failed"},
            {"output", explanation(r)},
            {"output_format", "text"},
            {"tags", nlohmann::json::array({r.assignment})},
            {"visibility", r.visibility},
            {"extra_data", {{"id", r.id}, {"result", toString(r.status)}, {"seconds", r.seconds}, {"metrics", r.metrics}}},
        };
        if (!r.renderImage.empty()) {
            t["extra_data"]["images"] = {{"render", r.renderImage}, {"reference", r.referenceImage},
                                         {"error", r.errorImage}};
        }
        tests.push_back(t);
    }
    const Totals t = totals(results);
    nlohmann::json document = {
        {"score", t.score},
        {"execution_time", seconds},
        {"output", "Graded " + std::to_string(results.size()) + " tests: " + points(t.score) + " of " +
                       points(t.maxScore) + " points."},
        {"output_format", "text"},
        {"test_output_format", "text"},
        {"visibility", "visible"},
        {"stdout_visibility", "hidden"},
        {"tests", tests},
    };
    // The strings are valid UTF-8 already; the handler is there so that no byte can
    // ever stop the report from being written.
    writeFile(path, document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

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
    size_t failures = 0, errors = 0, skipped = 0;
    for (const TestResult& r : results) {
        failures += (r.status == Status::Failed || r.status == Status::NotImplemented) ? 1 : 0;
        errors += (r.status == Status::Crashed || r.status == Status::TimedOut || r.status == Status::Error) ? 1 : 0;
        skipped += r.status == Status::Skipped ? 1 : 0;
    }
    char line[512];
    std::snprintf(line, sizeof line, "<testsuites name=\"cg-grade\" tests=\"%zu\" failures=\"%zu\" errors=\"%zu\" skipped=\"%zu\" time=\"%.3f\">\n",
                  results.size(), failures, errors, skipped, seconds);
    xml += line;
    for (const auto& [name, list] : suites) {
        size_t f = 0, e = 0, s = 0;
        double time = 0.0;
        for (const TestResult* r : list) {
            f += (r->status == Status::Failed || r->status == Status::NotImplemented) ? 1 : 0;
            e += (r->status == Status::Crashed || r->status == Status::TimedOut || r->status == Status::Error) ? 1 : 0;
            s += r->status == Status::Skipped ? 1 : 0;
            time += r->seconds;
        }
        std::snprintf(line, sizeof line,
                      "  <testsuite name=\"%s\" tests=\"%zu\" failures=\"%zu\" errors=\"%zu\" skipped=\"%zu\" time=\"%.3f\" timestamp=\"%s\" hostname=\"%s\">\n",
                      xmlText(name, true).c_str(), list.size(), f, e, s, time, stamp, xmlText(host, true).c_str());
        xml += line;
        for (const TestResult* r : list) {
            std::snprintf(line, sizeof line, "    <testcase name=\"%s\" classname=\"cg-grade.%s\" time=\"%.3f\">\n",
                          xmlText(r->id, true).c_str(), xmlText(name, true).c_str(), r->seconds);
            xml += line;
            xml += "      <properties><property name=\"score\" value=\"" + points(r->score) +
                   "\"/><property name=\"max_score\" value=\"" + points(r->maxScore) + "\"/></properties>\n";
            const std::string message = xmlText(r->summary, true);
            const std::string body = xmlText(explanation(*r));
            switch (r->status) {
                case Status::Passed: break;
                case Status::Skipped: xml += "      <skipped message=\"" + message + "\"/>\n"; break;
                case Status::Failed:
                case Status::NotImplemented:
                    xml += "      <failure message=\"" + message + "\" type=\"" + toString(r->status) + "\">" + body +
                           "</failure>\n";
                    break;
                default:
                    xml += "      <error message=\"" + message + "\" type=\"" + toString(r->status) + "\">" + body +
                           "</error>\n";
            }
            if (!r->output.empty()) xml += "      <system-out>" + xmlText(r->output) + "</system-out>\n";
            xml += "    </testcase>\n";
        }
        xml += "  </testsuite>\n";
    }
    xml += "</testsuites>\n";
    writeFile(path, xml);
}

}  // namespace cg::grader
