#include "reports/html_report.h"
#include "reports/report.h"
#include "common/text.h"

#include "cg/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace cg::grader {

namespace {

// At most `limit` bytes, cut where a character starts, with a note of what was left out.
std::string truncated(const std::string& text, size_t limit) { return capText(text, limit); }

// The first line, at most `limit` bytes of it (cut where a character starts).
std::string oneLine(const std::string& text, size_t limit) {
    const std::string line = validUtf8(std::string_view(text).substr(0, text.find('\n')));
    if (line.size() <= limit) return line;
    size_t cut = limit;
    while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) --cut;
    return line.substr(0, cut) + "\xE2\x80\xA6";
}

std::string format(const char* pattern, double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, pattern, value);
    return buffer;
}

const char* cssClass(Status status) {
    switch (status) {
        case Status::Passed: return "pass";
        case Status::Failed: return "fail";
        case Status::NotImplemented: return "todo";
        case Status::Skipped: return "skip";
        default: return "crash";  // crashed, timed out, could not run
    }
}

// An id usable as a fragment: letters, digits, '.', '-' and '_' (rubric ids already are).
std::string anchorOf(const std::string& id, size_t index) {
    std::string anchor = "t-";
    for (char c : id) {
        const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                           c == '-' || c == '_';
        anchor += plain ? c : '_';
    }
    return anchor + "-" + std::to_string(index);
}

std::string badge(Status status) {
    return std::string("<span class=\"badge ") + cssClass(status) + "\">" + label(status) + "</span>";
}

const char* kStyle = R"css(
:root{--pass:#1f7a3a;--fail:#c62828;--todo:#b26a00;--crash:#7b1fa2;--skip:#546e7a;--line:#d9dde3;--soft:#f5f7fa}
*{box-sizing:border-box}
body{font:15px/1.45 system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;color:#1d232b;margin:0;background:#fff}
main{max-width:1180px;margin:0 auto;padding:20px 24px 60px}
h1{font-size:26px;margin:0 0 4px}
h2{font-size:20px;margin:34px 0 10px;padding-bottom:4px;border-bottom:2px solid var(--line)}
h3{font-size:16px;margin:0 0 6px;display:flex;gap:10px;align-items:baseline;flex-wrap:wrap}
a{color:#1558b0;text-decoration:none}a:hover{text-decoration:underline}
code,pre,.mono{font-family:"DejaVu Sans Mono",Menlo,Consolas,monospace;font-size:13px}
.meta{color:#4a5563;margin:2px 0}
.meta b{color:#1d232b;font-weight:600}
header{display:flex;gap:28px;align-items:flex-start;flex-wrap:wrap;border-bottom:2px solid var(--line);padding-bottom:16px}
header .info{flex:1 1 520px}
.total{min-width:230px;text-align:center;background:var(--soft);border:1px solid var(--line);border-radius:8px;padding:10px 18px}
.total .big{font-size:34px;font-weight:700}
.total .of{color:#4a5563}
.bar{height:8px;background:#e3e7ec;border-radius:4px;overflow:hidden;min-width:80px}
.bar span{display:block;height:100%;background:var(--pass)}
.bar.low span{background:var(--fail)}.bar.mid span{background:var(--todo)}
table{border-collapse:collapse;width:100%}
th,td{text-align:left;padding:4px 8px;border-bottom:1px solid var(--line);vertical-align:top}
th{background:var(--soft);font-weight:600;font-size:13px}
td.num,th.num{text-align:right;white-space:nowrap}
table.assignments{width:auto;margin-top:10px}
table.assignments td{border:0;padding:2px 10px 2px 0}
table.tests{table-layout:fixed}
table.tests td{white-space:nowrap;overflow:hidden;text-overflow:ellipsis;padding:3px 8px}
table.tests td.why{color:#38414d;font-size:13px}
table.tests tr.pass td.why{color:#6b7583}
table.tests tr:not(.pass) td{background:#fff8f7}
.badge{display:inline-block;min-width:52px;text-align:center;font:700 11px/18px system-ui,sans-serif;color:#fff;border-radius:3px;padding:0 6px;letter-spacing:.04em}
.pass{--c:var(--pass)}.fail{--c:var(--fail)}.todo{--c:var(--todo)}.crash{--c:var(--crash)}.skip{--c:var(--skip)}
.badge{background:var(--c)}
section.test{border:1px solid var(--line);border-left:5px solid var(--c);border-radius:6px;padding:12px 16px;margin:14px 0;background:#fff}
section.test .pts{margin-left:auto;font-weight:600;white-space:nowrap}
.summary{margin:4px 0 8px;font-weight:500}
pre{background:var(--soft);border:1px solid var(--line);border-radius:4px;padding:8px 10px;margin:6px 0;white-space:pre-wrap;overflow-wrap:anywhere;max-height:26em;overflow:auto}
pre.output{background:#1e2228;color:#e6e6e6;border-color:#1e2228}
.label{font-size:12px;font-weight:600;color:#4a5563;text-transform:uppercase;letter-spacing:.05em;margin-top:10px}
.images{display:flex;gap:12px;flex-wrap:wrap;margin:8px 0}
figure{margin:0;text-align:center}
figure img{display:block;max-width:100%;height:auto;border:1px solid var(--line);background:#000;image-rendering:pixelated}
figure.plot img{background:#fff}
figcaption{font-size:12px;color:#4a5563;margin-top:3px}
.missing{display:flex;align-items:center;justify-content:center;width:256px;height:120px;border:1px dashed #aab;color:#667;font-size:12px;padding:8px}
table.metrics{width:auto;margin:6px 0}
table.metrics td,table.metrics th{padding:2px 12px 2px 0;border-bottom:1px solid #eceff3}
.ok{color:var(--pass);font-weight:600}.over{color:var(--fail);font-weight:600}
details.test{border:1px solid var(--line);border-left:5px solid var(--c);border-radius:6px;margin:6px 0;padding:4px 12px}
details.test>summary{cursor:pointer;display:flex;gap:10px;align-items:baseline;flex-wrap:wrap;list-style:none}
details.test>summary::before{content:"\25B8";color:#889}
details.test[open]>summary::before{content:"\25BE"}
details.test[open]{padding-bottom:10px}
details.output>summary{cursor:pointer;font-size:13px;color:#4a5563}
table.props td.holds{color:var(--pass)}table.props td.notrun{color:var(--todo)}table.props td.fails{color:var(--fail);font-weight:700}table.props td.expected{color:var(--todo)}
.note{color:#4a5563;font-size:13px}
.lostlist{margin-top:10px;font-size:13px}.lostlist a{color:var(--c)}
footer{margin-top:40px;color:#7a8492;font-size:12px}
)css";

class Embedder {
public:
    Embedder(std::string dir, const HtmlReportLimits& limits) : dir_(std::move(dir)), limits_(limits) {}

    // An <img> with the file inside it, or a box that says why it is not there.
    std::string image(const std::string& relative, const std::string& alt) {
        std::string why;
        const std::string uri = dataUri(relative, why);
        if (uri.empty()) {
            return "<div class=\"missing\">" + htmlEscape(relative.empty() ? why : relative + ": " + why) + "</div>";
        }
        std::string tag = "<img src=\"" + uri + "\" alt=\"" + htmlEscape(alt) + "\"";
        if (width_ > 0 && height_ > 0) {
            tag += " width=\"" + std::to_string(width_) + "\" height=\"" + std::to_string(height_) + "\"";
        }
        return tag + ">";
    }

private:
    std::string dataUri(const std::string& relative, std::string& why) {
        width_ = height_ = 0;
        const fs::path path(relative);
        if (relative.empty()) {
            why = "no image";
            return {};
        }
        // Paths come from the grader, relative to the report folder; nothing else is read.
        if (path.is_absolute() || std::any_of(path.begin(), path.end(), [](const fs::path& p) { return p == ".."; })) {
            why = "not a path inside the report folder";
            return {};
        }
        const std::string extension = path.extension().string();
        const char* mime = extension == ".png" ? "image/png" : extension == ".svg" ? "image/svg+xml" : nullptr;
        if (!mime) {
            why = "not a PNG or SVG file";
            return {};
        }
        const fs::path full = fs::path(dir_) / path;
        std::error_code error;
        const uintmax_t size = fs::file_size(full, error);
        if (error) {
            why = "missing";
            return {};
        }
        if (size > limits_.maxImageBytes) {
            why = "too large to embed (" + std::to_string(size / 1024) + " KB); it is in the report folder";
            return {};
        }
        if (used_ + size > limits_.maxEmbeddedBytes) {
            why = "not embedded: the report is at its size limit; it is in the report folder";
            return {};
        }
        std::ifstream in(full, std::ios::binary);
        std::ostringstream bytes;
        bytes << in.rdbuf();
        const std::string data = bytes.str();
        if (!in || data.size() != size) {
            why = "unreadable";
            return {};
        }
        if (extension == ".png") {
            if (data.size() < 24 || data.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) {
                why = "not a PNG file";
                return {};
            }
            auto be32 = [&](size_t at) {
                return (static_cast<uint32_t>(static_cast<unsigned char>(data[at])) << 24) |
                       (static_cast<uint32_t>(static_cast<unsigned char>(data[at + 1])) << 16) |
                       (static_cast<uint32_t>(static_cast<unsigned char>(data[at + 2])) << 8) |
                       static_cast<uint32_t>(static_cast<unsigned char>(data[at + 3]));
            };
            const uint32_t w = be32(16), h = be32(20);  // IHDR comes first
            if (w > 0 && h > 0 && w <= 16384 && h <= 16384) {
                width_ = static_cast<int>(w);
                height_ = static_cast<int>(h);
            }
        }
        used_ += size;
        return std::string("data:") + mime + ";base64," + base64Encode(data);
    }

    std::string dir_;
    const HtmlReportLimits& limits_;
    size_t used_ = 0;
    int width_ = 0, height_ = 0;
};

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
        text = truncated(text, 2048);
        const bool multiline = text.find('\n') != std::string::npos;
        rows += "<tr><td>" + htmlEscape(it == names.end() ? key : it->second) + "</td><td>" +
                (multiline ? "<pre>" + htmlEscape(text) + "</pre>" : "<span class=\"mono\">" + htmlEscape(text) + "</span>") +
                "</td></tr>";
    }
    return rows.empty() ? std::string() : "<table class=\"metrics\">" + rows + "</table>";
}

std::string testBody(const TestResult& r, Embedder& embed, const HtmlReportLimits& limits, bool failed) {
    std::string html;
    if (!r.summary.empty()) html += "<div class=\"summary\">" + htmlEscape(r.summary) + "</div>";
    if (!r.details.empty()) {
        html += "<div class=\"label\">details</div><pre class=\"details\">" +
                htmlEscape(truncated(r.details, limits.maxDetailBytes)) + "</pre>";
    }
    if (isImageTest(r)) {
        html += "<div class=\"images\">";
        html += "<figure>" + embed.image(r.renderImage, "your render") + "<figcaption>yours</figcaption></figure>";
        if (failed) {
            html += "<figure>" + embed.image(r.referenceImage, "the reference") +
                    "<figcaption>reference</figcaption></figure>";
            html += "<figure>" + embed.image(r.errorImage, "error map") +
                    "<figcaption>error map (FLIP; bright = more different)</figcaption></figure>";
        }
        html += "</div>" + imageMetrics(r);
    } else {
        html += otherMetrics(r);
    }
    if (!r.plotImage.empty()) {
        html += "<div class=\"label\">lobe plot: yours against the reference</div><div class=\"images\"><figure class=\"plot\">" +
                embed.image(r.plotImage, "lobe plot") + "</figure></div>";
    }
    if (!r.output.empty()) {
        html += std::string("<details class=\"output\"") + (failed ? " open" : "") + "><summary>what your code printed (" +
                std::to_string(r.output.size()) + " bytes)</summary><pre class=\"output\">" +
                htmlEscape(truncated(r.output, limits.maxOutputBytes)) + "</pre></details>";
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
    std::string html = "<h2 id=\"properties\">Properties of your reflection models</h2><table class=\"props\"><tr><th>model</th>";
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

std::string htmlEscape(const std::string& text) {
    std::string out;
    out.reserve(text.size() + text.size() / 8);
    for (size_t i = 0; i < text.size();) {
        const Utf8Char c = decodeUtf8(text, i);
        switch (c.code) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&#39;"; break;
            case '\t':
            case '\n': out += static_cast<char>(c.code); break;
            case '\r': break;  // a CRLF line ends once
            default:
                // Controls and noncharacters are parse errors in HTML: shown as U+FFFD.
                if (!c.valid || c.code < 0x20 || (c.code >= 0x7F && c.code <= 0x9F) || c.code == 0xFFFE || c.code == 0xFFFF) {
                    appendUtf8(out, 0xFFFD);
                } else {
                    out.append(text, i, c.length);
                }
        }
        i += c.length;
    }
    return out;
}

std::string base64Encode(const std::string& bytes) {
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = (static_cast<uint32_t>(static_cast<unsigned char>(bytes[i])) << 16) |
                           (static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8) |
                           static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 2]));
        out += alphabet[(v >> 18) & 63];
        out += alphabet[(v >> 12) & 63];
        out += alphabet[(v >> 6) & 63];
        out += alphabet[v & 63];
    }
    if (i < bytes.size()) {
        uint32_t v = static_cast<uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
        out += alphabet[(v >> 18) & 63];
        out += alphabet[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? alphabet[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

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
            kStyle + "</style>\n</head>\n<body>\n<main>\n";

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
            html += std::string(listed > 1 ? ", " : "") + "<a class=\"mono " + cssClass(results[i].status) + "\" href=\"#" +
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
        const std::string why = oneLine(r.summary, 200);
        html += std::string("<tr class=\"") + cssClass(r.status) + "\"><td>" + badge(r.status) + "</td><td><a class=\"mono\" href=\"#" +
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
            html += std::string("<section class=\"test ") + cssClass(r.status) + "\" id=\"" + anchors[i] + "\">\n<h3>" +
                    badge(r.status) + "<span class=\"mono\">" + htmlEscape(r.id) + "</span><span>" + htmlEscape(r.name) +
                    "</span><span class=\"pts\">" + points(r.score) + " / " + points(r.maxScore) + "</span></h3>\n" +
                    testBody(r, embed, limits, true) + "\n</section>\n";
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
                        points(r.maxScore) + "): " + htmlEscape(oneLine(r.summary, 300)) + "</li>\n";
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
                    testBody(r, embed, limits, false) + "\n</details>\n";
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
