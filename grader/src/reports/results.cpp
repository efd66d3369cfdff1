#include "reports/results.h"
#include "common/text.h"

#include "cg/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

namespace cg::grader {

namespace {

std::vector<TestResult> eachOf(const std::vector<TestResult>& results, TestResult (*f)(const TestResult&)) {
    std::vector<TestResult> out;
    out.reserve(results.size());
    for (const TestResult& r : results) out.push_back(f(r));
    return out;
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

std::string explanation(const TestResult& r) {
    std::string text = r.summary;
    if (!r.details.empty()) text += "\n" + r.details;
    if (!r.output.empty()) text += "\n--- what your code printed ---\n" + r.output;
    while (!text.empty() && text.back() == '\n') text.pop_back();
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

void writeReportFile(const std::string& path, const std::string& content) {
    std::ofstream out(path, std::ios::binary);
    out << content;
    if (!out) throw Error(path + ": cannot write");
}

}  // namespace cg::grader
