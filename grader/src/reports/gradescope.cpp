// Gradescope's results.json (its autograder's format): one entry per test, the score, and
// what the student reads under each test.
#include "reports/report.h"

#include <nlohmann/json.hpp>

namespace cg::grader {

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
            {"status", statusInfo(r.status).gradescope},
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
    writeReportFile(path, document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace cg::grader
