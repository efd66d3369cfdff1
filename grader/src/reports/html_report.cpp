#include "reports/html_report.h"
#include "reports/embed.h"
#include "reports/report_css.h"
#include "reports/results.h"
#include "common/text.h"

#include "cg/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

namespace fs = std::filesystem;

namespace cg::grader {

namespace {

std::string format(const char* pattern, double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, pattern, value);
    return buffer;
}

// An id usable as a fragment (safeFileName's letters), unique by its index.
std::string anchorOf(const std::string& id, size_t index) { return "t-" + safeFileName(id) + "-" + std::to_string(index); }

std::string badge(Status status) {
    return std::string("<span class=\"badge ") + statusInfo(status).htmlClass + "\">" + label(status) + "</span>";
}

bool isImageTest(const TestResult& r) { return !r.renderImage.empty(); }

double metric(const TestResult& r, const char* key) {
    if (!r.metrics.is_object() || !r.metrics.contains(key) || !r.metrics[key].is_number()) return NAN;
    return r.metrics[key].get<double>();
}

// FLIP and RMSE against their tolerances, as the image test judged them.
std::string imageMetrics(const TestResult& r) {
    std::string html = "<table class=\"metrics\"><tr><th>metric</th><th class=\"num\">yours</th>"
                       "<th class=\"num\">tolerance</th><th></th></tr>";
    auto row = [&](const char* name, const char* key, const char* toleranceKey) {
        const double value = metric(r, key);
        if (std::isnan(value)) return;
        html += std::string("<tr><td>") + name + "</td><td class=\"num mono\">" + format("%.4f", value) + "</td>";
        const double tolerance = toleranceKey ? metric(r, toleranceKey) : NAN;
        if (std::isnan(tolerance)) {
            html += "<td></td><td></td></tr>";
        } else {
            const bool ok = value <= tolerance;
            html += "<td class=\"num mono\">" + format("%.4f", tolerance) + "</td><td class=\"" +
                    (ok ? "ok\">within" : "over\">" + format("%.1f", value / std::max(tolerance, 1e-12)) + "&times; over") +
                    "</td></tr>";
        }
    };
    row("FLIP mean", "flip_mean", "flip_mean_tolerance");
    row("RMSE", "rmse", "rmse_tolerance");
    row("FLIP max", "flip_max", nullptr);
    const double psnr = metric(r, "psnr");
    if (!std::isnan(psnr)) {
        html += "<tr><td>PSNR</td><td class=\"num mono\">" + (psnr >= 999.0 ? std::string("&infin;") : format("%.1f dB", psnr)) +
                "</td><td></td><td></td></tr>";
    }
    html += "</table>";
    if (r.metrics.contains("renderer") && r.metrics["renderer"].is_string() && !r.metrics["renderer"].get<std::string>().empty()) {
        html += "<div class=\"note\">rendered by " + htmlEscape(r.metrics["renderer"].get<std::string>()) + "</div>";
    }
    return html;
}

// The other measurements (numeric and property tests), as a small table.
std::string otherMetrics(const TestResult& r) {
    if (!r.metrics.is_object() || r.metrics.empty()) return {};
    static const std::map<std::string, std::string> names = {
        {"inputs", "inputs"},
        {"wrong", "wrong"},
        {"non_finite", "NaN or infinite"},
        {"worst_error_over_tolerance", "worst error / tolerance"},
        {"property", "property"},
        {"holds", "holds"},
    };
    std::string rows;
    for (const auto& [key, value] : r.metrics.items()) {
        if (key == "likely_cause") continue;  // the details say it
        auto it = names.find(key);
        std::string text;
        if (value.is_string()) {
            text = value.get<std::string>();
        } else if (value.is_number_float()) {
            const double v = value.get<double>();
            text = v < 0 ? "-" : format(std::fabs(v) >= 1000 ? "%.0f" : "%.3g", v);
        } else {
            text = value.dump();
        }
        text = capText(text, 2048);
        const bool multiline = text.find('\n') != std::string::npos;
        rows += "<tr><td>" + htmlEscape(it == names.end() ? key : it->second) + "</td><td>" +
                (multiline ? "<pre>" + htmlEscape(text) + "</pre>" : "<span class=\"mono\">" + htmlEscape(text) + "</span>") +
                "</td></tr>";
    }
    return rows.empty() ? std::string() : "<table class=\"metrics\">" + rows + "</table>";
}

// One of a test's images, shown at its own size and, clicked, large over the page: a
// lightbox made of CSS alone (:target; the report runs no script, see report.css). The
// figure's id is the link's target; anywhere in the opened view links back to the test.
// An image that is not embedded is its box saying why, with nothing to click.
std::string zoomableFigure(Embedder& embed, const std::string& relative, const std::string& alt,
                           const std::string& caption, const std::string& id, const std::string& back,
                           const char* extraClass = "") {
    const std::string image = embed.image(relative, alt);
    const std::string figcaption = caption.empty() ? std::string() : "<figcaption>" + caption + "</figcaption>";
    if (image.rfind("<img", 0) != 0) return "<figure>" + image + figcaption + "</figure>";
    return std::string("<figure class=\"zoom") + extraClass + "\" id=\"" + id + "\"><a class=\"open\" href=\"#" + id +
           "\" title=\"click to enlarge\">" + image + "</a><a class=\"close\" href=\"#" + back +
           "\" title=\"back to the test\"></a>" + figcaption + "</figure>";
}

std::string testBody(const TestResult& r, const std::string& anchor, Embedder& embed, const HtmlReportLimits& limits,
                     bool failed) {
    std::string html;
    if (!r.summary.empty()) html += "<div class=\"summary\">" + htmlEscape(r.summary) + "</div>";
    if (!r.details.empty()) {
        html += "<div class=\"label\">details</div><pre class=\"details\">" +
                htmlEscape(capText(r.details, limits.maxDetailBytes)) + "</pre>";
    }
    if (isImageTest(r)) {
        html += "<div class=\"images\">";
        html += zoomableFigure(embed, r.renderImage, "your render", "yours", anchor + "-yours", anchor);
        if (failed) {
            html += zoomableFigure(embed, r.referenceImage, "the reference", "reference", anchor + "-reference", anchor);
            html += zoomableFigure(embed, r.errorImage, "error map", "error map (FLIP; bright = more different)",
                                   anchor + "-error", anchor);
        }
        html += "</div>" + imageMetrics(r);
    } else {
        html += otherMetrics(r);
    }
    if (!r.plotImage.empty()) {
        html += "<div class=\"label\">lobe plot: yours against the reference</div><div class=\"images\">" +
                zoomableFigure(embed, r.plotImage, "lobe plot", "", anchor + "-plot", anchor, " plot") + "</div>";
    }
    if (!r.output.empty()) {
        html += std::string("<details class=\"output\"") + (failed ? " open" : "") + "><summary>what your code printed (" +
                std::to_string(r.output.size()) + " bytes)</summary><pre class=\"output\">" +
                htmlEscape(capText(r.output, limits.maxOutputBytes)) + "</pre></details>";
    }
    html += "<div class=\"note\">" + htmlEscape(r.id);
    if (!r.function.empty()) html += " &middot; tests <code>" + htmlEscape(r.function) + "</code>";
    html += " &middot; " + htmlEscape(toString(r.status)) + " &middot; " + format("%.0f ms", r.seconds * 1000.0) + "</div>";
    return html;
}

// Where a task's CG_TODO lines are: "CG_TODO(A2T1) at assignments/a2_brdf/brdf.cpp:12 (lambert)".
std::string todoPlaces(const TodoTask& task) {
    std::string places;
    for (const std::string& p : task.places) places += (places.empty() ? "" : ", ") + p;
    return places.empty() ? task.tag : "CG_TODO(" + task.tag + ") at " + places;
}

std::string scoreBar(double score, double maxScore) {
    const double fraction = maxScore > 0 ? std::clamp(score / maxScore, 0.0, 1.0) : 1.0;
    const char* level = fraction >= 0.999 ? "" : fraction >= 0.6 ? " mid" : " low";
    return std::string("<div class=\"bar") + level + "\"><span style=\"width:" + format("%.1f", fraction * 100.0) +
           "%\"></span></div>";
}

// The lecture's table: which model has which property (propertyCell: holds, fails, not
// implemented, trivial).
std::string propertiesTable(const std::vector<TestResult>& results, const std::vector<std::string>& anchors) {
    const std::vector<std::string>& columns = propertyColumns();
    struct Cell {
        std::string text, css, anchor;
    };
    static const std::map<std::string, std::string> css = {{"holds", "holds"},
                                                           {"FAILS", "fails"},
                                                           {"fails*", "expected"},
                                                           {"trivial", "notrun"},
                                                           {"not implemented", "notrun"}};
    std::map<std::string, std::map<std::string, Cell>> rows;
    for (size_t i = 0; i < results.size(); ++i) {
        const TestResult& r = results[i];
        const std::string text = propertyCell(r);
        if (text.empty()) continue;
        Cell& cell = rows[r.function][r.property];
        if (cell.text != "not implemented") cell = {text, css.at(text), anchors[i]};
    }
    if (rows.empty()) return {};
    std::string html = "<h2 id=\"properties\">Properties of your functions</h2><table class=\"props\"><tr><th>function</th>";
    for (const std::string& c : columns) html += "<th>" + htmlEscape(c) + "</th>";
    html += "</tr>";
    for (const auto& [function, row] : rows) {
        html += "<tr><td><code>" + htmlEscape(function) + "</code></td>";
        for (const std::string& c : columns) {
            auto it = row.find(c);
            if (it == row.end()) {
                html += "<td class=\"note\">&ndash;</td>";
            } else {
                html += "<td class=\"" + it->second.css + "\"><a class=\"" + it->second.css + "\" href=\"#" +
                        it->second.anchor + "\">" + it->second.text + "</a></td>";
            }
        }
        html += "</tr>";
    }
    html += "</table><p class=\"note\">fails*: as the lecture teaches, the classic Phong and Blinn-Phong models do not "
            "conserve energy; that they fail here is the expected answer. FAILS: the property should hold and does not. "
            "not implemented: its CG_TODO is still there; trivial: the function ignores its inputs, so nothing of "
            "its model could be judged.</p>";
    return html;
}

}  // namespace

std::string renderHtmlReport(const std::vector<TestResult>& graded, const HtmlReportInfo& info,
                             const std::string& reportDir, const HtmlReportLimits& limits) {
    const std::vector<TestResult> results = bounded(graded);
    Embedder embed(reportDir, limits);
    std::vector<std::string> anchors;
    for (size_t i = 0; i < results.size(); ++i) anchors.push_back(anchorOf(results[i].id, i + 1));
    // Tests of code not written yet: one row and one folded section per task, as in the
    // terminal; each test keeps its anchor, on its line inside its task's section.
    const std::vector<TodoTask> tasks = foldTodos(results);
    std::vector<std::string> taskAnchors;
    std::vector<std::vector<size_t>> tasksOfTest(results.size());
    for (size_t k = 0; k < tasks.size(); ++k) {
        taskAnchors.push_back("todo-" + anchorOf(tasks[k].tag, k + 1).substr(2));
        for (size_t i : tasks[k].tests) tasksOfTest[i].push_back(k);
    }
    size_t folded = 0;
    for (const TestResult& r : results) folded += isFolded(r) ? 1 : 0;

    double score = 0, maxScore = 0;
    size_t passed = 0;
    std::vector<std::string> order;  // assignments as the rubric lists them
    std::map<std::string, std::pair<double, double>> byAssignment;
    std::map<std::string, std::pair<size_t, size_t>> countByAssignment;
    for (const TestResult& r : results) {
        score += r.score;
        maxScore += r.maxScore;
        passed += r.status == Status::Passed ? 1 : 0;
        if (!byAssignment.count(r.assignment)) order.push_back(r.assignment);
        byAssignment[r.assignment].first += r.score;
        byAssignment[r.assignment].second += r.maxScore;
        countByAssignment[r.assignment].first += r.status == Status::Passed ? 1 : 0;
        countByAssignment[r.assignment].second += 1;
    }
    const std::string title = info.title.empty() ? std::string("Grading report") : info.title;
    char date[64] = "";
    const std::time_t when = info.when ? info.when : std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&when));

    std::string html;
    html.reserve(1 << 20);
    html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            // No script, no network: the report shows what it holds and nothing else.
            "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; style-src 'unsafe-inline'\">\n"
            "<title>" + htmlEscape(title) + " &ndash; " + points(score) + " / " + points(maxScore) + "</title>\n<style>" +
            kReportCss + "</style>\n</head>\n<body>\n<main>\n";

    // The header: what was graded, when, how, and the score.
    html += "<header>\n<div class=\"info\"><h1>" + htmlEscape(title) + "</h1>\n";
    html += "<p class=\"meta\">graded: <b>" + htmlEscape(info.implementation.empty() ? "?" : info.implementation) + "</b></p>\n";
    html += "<p class=\"meta\">on " + htmlEscape(date) + " &middot; " + std::to_string(results.size()) + " tests in " +
            format("%.1f s", info.seconds) + "</p>\n";
    if (!info.sandbox.empty()) html += "<p class=\"meta\">sandbox: " + htmlEscape(info.sandbox) + "</p>\n";
    html += "<table class=\"assignments\">";
    for (const std::string& a : order) {
        const auto [s, m] = byAssignment[a];
        const auto [p, n] = countByAssignment[a];
        html += "<tr><td><b>" + htmlEscape(a.empty() ? "(none)" : a) + "</b></td><td class=\"num mono\">" + points(s) + " / " +
                points(m) + "</td><td style=\"width:160px\">" + scoreBar(s, m) + "</td><td class=\"note\">" +
                std::to_string(p) + " of " + std::to_string(n) + " tests passed</td></tr>";
    }
    html += "</table>\n";
    if (passed < results.size()) {
        html += "<p class=\"meta lostlist\">lost points in <a href=\"#lost\">" + std::to_string(results.size() - passed) +
                " tests</a>: ";
        size_t listed = 0;
        for (size_t i = 0; i < results.size(); ++i) {
            if (results[i].status == Status::Passed || isFolded(results[i])) continue;
            if (++listed > 12) {
                html += " &hellip;";
                break;
            }
            html += std::string(listed > 1 ? ", " : "") + "<a class=\"mono " + statusInfo(results[i].status).htmlClass + "\" href=\"#" +
                    anchors[i] + "\">" + htmlEscape(results[i].id) + "</a>";
        }
        if (!tasks.empty()) {
            html += std::string(listed > 0 ? "; " : "") + "<a class=\"todo\" href=\"#todo\">" + std::to_string(folded) +
                    " not implemented</a> (" + std::to_string(tasks.size()) + " tasks)";
        }
        html += "</p>\n";
    }
    html += "</div>\n";
    html += "<div class=\"total\"><div class=\"note\">total score</div><div class=\"big\">" + points(score) +
            "</div><div class=\"of\">of " + points(maxScore) + " points" +
            (maxScore > 0 ? format(" (%.0f%%)", 100.0 * score / maxScore) : std::string()) + "</div>" +
            scoreBar(score, maxScore) + "<div class=\"note\">" + std::to_string(passed) + " of " +
            std::to_string(results.size()) + " tests passed</div></div>\n</header>\n";

    // Every test, one line each.
    html += "<h2 id=\"tests\">All tests</h2>\n<table class=\"tests\">\n<colgroup><col style=\"width:72px\">"
            "<col style=\"width:280px\"><col style=\"width:310px\"><col style=\"width:104px\"><col></colgroup>\n"
            "<tr><th>result</th><th>test</th><th>name</th><th class=\"num\">points</th><th>why</th></tr>\n";
    std::vector<bool> taskListed(tasks.size(), false);
    for (size_t i = 0; i < results.size(); ++i) {
        const TestResult& r = results[i];
        if (isFolded(r)) {
            for (size_t k : tasksOfTest[i]) {
                if (taskListed[k]) continue;
                taskListed[k] = true;
                html += std::string("<tr class=\"todo\"><td>") + badge(Status::NotImplemented) +
                        "</td><td><a class=\"mono\" href=\"#" + taskAnchors[k] + "\">" + htmlEscape(tasks[k].tag) +
                        "</a></td><td>" + std::to_string(tasks[k].tests.size()) +
                        (tasks[k].tests.size() == 1 ? " test" : " tests") + " not implemented</td><td class=\"num mono\">" +
                        points(tasks[k].score) + "/" + points(tasks[k].maxScore) + "</td><td class=\"why\">" +
                        htmlEscape(todoPlaces(tasks[k])) + "</td></tr>\n";
            }
            continue;
        }
        const std::string why = firstLine(r.summary, 200);
        html += std::string("<tr class=\"") + statusInfo(r.status).htmlClass + "\"><td>" + badge(r.status) + "</td><td><a class=\"mono\" href=\"#" +
                anchors[i] + "\">" + htmlEscape(r.id) + "</a></td><td title=\"" + htmlEscape(r.name) + "\">" + htmlEscape(r.name) +
                "</td><td class=\"num mono\">" + points(r.score) + "/" + points(r.maxScore) + "</td><td class=\"why\" title=\"" +
                htmlEscape(why) + "\">" + htmlEscape(why) + "</td></tr>\n";
    }
    html += "</table>\n";

    // Where points were lost, in full.
    const size_t lost = results.size() - passed - folded;
    if (lost > 0) {
        html += "<h2 id=\"lost\">Where points were lost (" + std::to_string(lost) + ")</h2>\n";
        for (size_t i = 0; i < results.size(); ++i) {
            const TestResult& r = results[i];
            if (r.status == Status::Passed || isFolded(r)) continue;
            html += std::string("<section class=\"test ") + statusInfo(r.status).htmlClass + "\" id=\"" + anchors[i] + "\">\n<h3>" +
                    badge(r.status) + "<span class=\"mono\">" + htmlEscape(r.id) + "</span><span>" + htmlEscape(r.name) +
                    "</span><span class=\"pts\">" + points(r.score) + " / " + points(r.maxScore) + "</span></h3>\n" +
                    testBody(r, anchors[i], embed, limits, true) + "\n</section>\n";
        }
    }

    // Not written yet: a task per section, closed; its tests one line each.
    if (!tasks.empty()) {
        html += "<h2 id=\"todo\">Not implemented yet (" + std::to_string(folded) + " tests, " +
                std::to_string(tasks.size()) + " tasks)</h2>\n<p class=\"note\">Delete each CG_TODO line once its "
                "function is written; the tests below run then.</p>\n";
        std::vector<bool> anchored(results.size(), false);
        for (size_t k = 0; k < tasks.size(); ++k) {
            const TodoTask& task = tasks[k];
            html += "<details class=\"test todo\" id=\"" + taskAnchors[k] + "\"><summary>" +
                    badge(Status::NotImplemented) + "<span class=\"mono\">" + htmlEscape(task.tag) +
                    "</span><span class=\"mono\">" + htmlEscape(todoPlaces(task)) + "</span><span class=\"pts\">" +
                    std::to_string(task.tests.size()) + (task.tests.size() == 1 ? " test" : " tests") + ", " +
                    points(task.score) + " / " + points(task.maxScore) + "</span></summary>\n<ul>\n";
            for (size_t i : task.tests) {
                const TestResult& r = results[i];
                html += "<li" + (anchored[i] ? std::string() : " id=\"" + anchors[i] + "\"") + "><span class=\"mono\">" +
                        htmlEscape(r.id) + "</span> " + htmlEscape(r.name) + " (" + points(r.score) + " / " +
                        points(r.maxScore) + "): " + htmlEscape(firstLine(r.summary, 300)) + "</li>\n";
                anchored[i] = true;
            }
            html += "</ul>\n</details>\n";
        }
    }

    html += propertiesTable(results, anchors);

    // The rest, folded.
    if (passed > 0) {
        html += "<h2 id=\"passed\">Passed tests (" + std::to_string(passed) + ")</h2>\n";
        for (size_t i = 0; i < results.size(); ++i) {
            const TestResult& r = results[i];
            if (r.status != Status::Passed) continue;
            html += std::string("<details class=\"test pass\" id=\"") + anchors[i] + "\"><summary>" + badge(r.status) +
                    "<span class=\"mono\">" + htmlEscape(r.id) + "</span><span>" + htmlEscape(r.name) +
                    "</span><span class=\"pts\">" + points(r.score) + " / " + points(r.maxScore) + "</span></summary>\n" +
                    testBody(r, anchors[i], embed, limits, false) + "\n</details>\n";
        }
    }
    html += "<footer>Written by cg-grade. The same results are in results.json (Gradescope) and junit.xml in the "
            "report folder; this file holds its images and needs nothing else.</footer>\n</main>\n</body>\n</html>\n";
    return html;
}

void writeHtmlFile(const std::string& path, const std::string& html) {
    const fs::path parent = fs::path(path).parent_path();
    std::error_code error;
    if (!parent.empty()) fs::create_directories(parent, error);
    std::ofstream out(path, std::ios::binary);
    out << html;
    out.close();
    if (!out) throw Error(path + ": cannot write the HTML report");
}

void writeHtmlReport(const std::string& path, const std::vector<TestResult>& results, const HtmlReportInfo& info,
                     const std::string& reportDir) {
    writeHtmlFile(path, renderHtmlReport(results, info, reportDir));
}

}  // namespace cg::grader
