#include "report.h"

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

std::string xmlEscape(const std::string& text) {
    std::string out;
    for (unsigned char c : text) {
        switch (c) {
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '&': out += "&amp;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            default:
                // XML 1.0 allows no control characters but tab, newline and return.
                if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
                    out += '?';
                } else {
                    out += static_cast<char>(c);
                }
        }
    }
    return out;
}

// Submissions print anything; JSON and XML need valid UTF-8.
std::string validUtf8(const std::string& text) {
    std::string out;
    for (size_t i = 0; i < text.size();) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        size_t length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        bool ok = length > 0 && i + length <= text.size();
        for (size_t k = 1; ok && k < length; ++k) ok = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
        if (ok) {
            out.append(text, i, length);
            i += length;
        } else {
            out += '?';
            ++i;
        }
    }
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
    if (r.status != Status::Passed) text += "\n         " + r.summary;
    return text;
}

void printSummary(std::FILE* out, const std::vector<TestResult>& results, double seconds, bool colour) {
    bool header = false;
    for (const TestResult& r : results) {
        if (r.status == Status::Passed) continue;
        if (!header) {
            std::fprintf(out, "\nWhere points were lost:\n");
            header = true;
        }
        std::fprintf(out, "\n%s%s%s %s (%s/%s): %s\n", colour ? colourOf(r.status) : "", label(r.status),
                     colour ? "\033[0m" : "", r.id.c_str(), points(r.score).c_str(), points(r.maxScore).c_str(),
                     r.name.c_str());
        std::string text = explanation(r);
        size_t start = 0;
        while (start < text.size()) {
            const size_t end = text.find('\n', start);
            std::fprintf(out, "    %s\n", text.substr(start, end - start).c_str());
            if (end == std::string::npos) break;
            start = end + 1;
        }
    }
    // The lecture's table: which model has which property (holds / fails / not run).
    std::map<std::string, std::map<std::string, std::string>> properties;
    const std::vector<std::string> columns = {"nonnegative", "reciprocity", "isotropy", "energy"};
    for (const TestResult& r : results) {
        if (r.property.empty() || !r.metrics.contains("holds")) continue;
        if (std::find(columns.begin(), columns.end(), r.property) == columns.end()) continue;
        const bool holds = r.metrics["holds"].get<bool>();
        properties[r.function][r.property] = holds ? "holds" : (r.expectHolds ? "FAILS" : "fails*");
    }
    if (!properties.empty()) {
        std::fprintf(out, "\nProperties of your reflection models (fails*: as the lecture teaches, the classic Phong and "
                          "Blinn-Phong models do not conserve energy)\n");
        std::fprintf(out, "  %-22s", "");
        for (const std::string& c : columns) std::fprintf(out, " %-12.12s", c.c_str());
        std::fprintf(out, "\n");
        for (const auto& [function, row] : properties) {
            std::fprintf(out, "  %-22s", function.c_str());
            for (const std::string& c : columns) {
                auto it = row.find(c);
                std::fprintf(out, " %-12s", it == row.end() ? "-" : it->second.c_str());
            }
            std::fprintf(out, "\n");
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

void writeGradescopeResults(const std::string& path, const std::vector<TestResult>& results, double seconds) {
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
            {"output", validUtf8(explanation(r))},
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
    writeFile(path, document.dump(2) + "\n");
}

void writeJUnit(const std::string& path, const std::vector<TestResult>& results, double seconds) {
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
                      xmlEscape(name).c_str(), list.size(), f, e, s, time, stamp, xmlEscape(host).c_str());
        xml += line;
        for (const TestResult* r : list) {
            std::snprintf(line, sizeof line, "    <testcase name=\"%s\" classname=\"cg-grade.%s\" time=\"%.3f\">\n",
                          xmlEscape(r->id).c_str(), xmlEscape(name).c_str(), r->seconds);
            xml += line;
            xml += "      <properties><property name=\"score\" value=\"" + points(r->score) +
                   "\"/><property name=\"max_score\" value=\"" + points(r->maxScore) + "\"/></properties>\n";
            const std::string message = xmlEscape(validUtf8(r->summary));
            const std::string body = xmlEscape(validUtf8(explanation(*r)));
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
            if (!r->output.empty()) xml += "      <system-out>" + xmlEscape(validUtf8(r->output)) + "</system-out>\n";
            xml += "    </testcase>\n";
        }
        xml += "  </testsuite>\n";
    }
    xml += "</testsuites>\n";
    writeFile(path, xml);
}

}  // namespace cg::grader
