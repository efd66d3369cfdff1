// A first run a student can read: cg-grade on the untouched stubs prints one line per
// unimplemented task with its CG_TODO, a properties table that says "not implemented",
// and the score; --verbose shows every test in full, and a
// submission with a real bug still gets its worst input and likely cause. results.json
// keeps every test.
#include "grade_support.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <sstream>

using Catch::Matchers::Contains;

namespace {

// A folder of its own per test case: CTest runs them side by side.
std::string folder(const std::string& what) {
    return "first-run-" + what + "-" +
           std::to_string(std::hash<std::string>{}(Catch::getResultCapture().getCurrentTestName()));
}

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

// Each CG_TODO a not-implemented test of results.json names: tag -> "file:line".
std::map<std::string, std::set<std::string>> todosIn(const nlohmann::json& results) {
    std::map<std::string, std::set<std::string>> todos;
    for (const auto& t : results["tests"]) {
        if (t["extra_data"]["result"] != "not implemented") continue;
        const std::string text = t["output"].get<std::string>();
        for (size_t at = text.find("CG_TODO("); at != std::string::npos; at = text.find("CG_TODO(", at + 1)) {
            const size_t close = text.find(')', at);
            const std::string tag = text.substr(at + 8, close - at - 8);
            const size_t from = close + 5;  // ") at "
            todos[tag].insert(text.substr(from, text.find_first_of(" \n", from) - from));
        }
    }
    return todos;
}

// The rows of the terminal's properties table.
std::vector<std::string> propertyRows(const std::string& output) {
    std::vector<std::string> rows;
    bool in = false;
    for (const std::string& line : linesOf(output)) {
        if (line.rfind("Properties ", 0) == 0) {
            in = true;
            continue;
        }
        if (in && line.empty()) break;
        if (in && line.find("fails*:") == std::string::npos) rows.push_back(line);
    }
    return rows;
}

}  // namespace

TEST_CASE("first run: the stubs' full run is a frame and one line per unimplemented task", "[first-run]") {
    const cg::test::Graded g = cg::test::grade("stubs", folder("stubs"));
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    const std::vector<std::string> lines = linesOf(g.output);
    // What a student's run prints: grade() adds --staff-report, and its line.
    size_t shown = 0;
    for (const std::string& line : lines) shown += line.rfind("staff report:", 0) == 0 ? 0 : 1;
    // The frame (header, the properties table of 12 functions, the score: 27 lines) and
    // one line per unimplemented task (42 of them with assignment 4): nothing per test.
    const size_t tasks = todosIn(g.results).size();
    CHECK(tasks >= 42);
    CHECK(shown <= 27 + tasks);
    CHECK(g.output.find("worst input") == std::string::npos);
    CHECK(g.output.find("likely cause") == std::string::npos);
    CHECK_THAT(g.output, Contains("Not implemented yet"));
    CHECK_THAT(g.output, Contains("total"));

    const auto todos = todosIn(g.results);
    REQUIRE(todos.size() >= 10);
    for (const auto& [tag, places] : todos) {
        INFO(tag);
        size_t found = 0;
        for (const std::string& line : lines) {
            std::istringstream words(line);
            std::string first, second;
            words >> first >> second;
            if (first != "TODO" || second != tag) continue;
            ++found;
            for (const std::string& place : places) CHECK_THAT(line, Contains(place));
        }
        CHECK(found == 1);
    }

    // results.json and junit.xml still list every test, each with its reason.
    const size_t tests = g.results["tests"].size();
    CHECK(tests == g.staffResults["tests"].size());
    CHECK(tests >= 100);
    for (const auto& t : g.results["tests"]) {
        if (t["extra_data"]["result"] == "not implemented") CHECK_THAT(t["output"].get<std::string>(), Contains("CG_TODO("));
    }
    const std::string junit = cg::test::readText(g.reportDir + "/junit.xml");
    size_t testcases = 0;
    for (size_t at = junit.find("<testcase "); at != std::string::npos; at = junit.find("<testcase ", at + 1)) ++testcases;
    CHECK(testcases == tests);
}

TEST_CASE("first run: the properties table says not implemented, never holds, for a stub", "[first-run]") {
    const cg::test::Graded g = cg::test::grade("stubs", folder("props"), "--only A2");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    const std::vector<std::string> rows = propertyRows(g.output);
    REQUIRE(!rows.empty());
    for (const std::string& row : rows) {
        INFO(row);
        CHECK(row.find("holds") == std::string::npos);
        CHECK(row.find("FAILS") == std::string::npos);
        CHECK_THAT(row, Contains("not implemented"));
    }
    // The HTML report folds the same way: a row and a closed section per task, no test's
    // details, no script.
    const std::string html = cg::test::readText(g.reportDir + "/index.html");
    CHECK(html.find("<script") == std::string::npos);
    CHECK_THAT(html, Contains("Not implemented yet"));
    CHECK(html.find("worst input") == std::string::npos);
    CHECK(html.find("class=\"props\"") != std::string::npos);
    CHECK(html.find("\">holds</a>") == std::string::npos);
    const auto todos = todosIn(g.results);
    for (const auto& [tag, places] : todos) {
        INFO(tag);
        const std::string section = "<details class=\"test todo\" id=\"todo-" + tag + "-";
        size_t n = 0;
        for (size_t at = html.find(section); at != std::string::npos; at = html.find(section, at + 1)) ++n;
        CHECK(n == 1);
    }
}

TEST_CASE("first run: --verbose shows every test in full, worst inputs included", "[first-run]") {
    const cg::test::Graded g = cg::test::grade("stubs", folder("verbose"), "--only A1T1,A2T1 --verbose");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    CHECK_THAT(g.output, Contains("Where points were lost"));
    CHECK_THAT(g.output, Contains("worst input"));
    CHECK(g.output.find("Not implemented yet") == std::string::npos);
    for (const auto& t : g.results["tests"]) CHECK_THAT(g.output, Contains(t["extra_data"]["id"].get<std::string>()));
}

TEST_CASE("first run: a submission with a real bug still shows its worst input and likely cause", "[first-run]") {
    const cg::test::Graded g = cg::test::grade("mutant_phong_exponent_on_nl", folder("mutant"), "--only A1T1,A2T2");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    CHECK_THAT(g.output, Contains("FAIL A2T2.phong.random"));
    CHECK_THAT(g.output, Contains("worst input"));
    CHECK_THAT(g.output, Contains("likely cause"));
    CHECK_THAT(g.output, Contains("exponent is on N.L"));
    CHECK(g.output.find("Not implemented yet") == std::string::npos);
}

TEST_CASE("first run: every \"also CG_TODO\" starts a line of its own", "[first-run]") {
    // A3's image tests name a GLSL CG_TODO after details that end without a newline.
    const cg::test::Graded g = cg::test::grade("stubs", folder("also"), "--only A3 --verbose");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    auto glued = [](const std::string& text) {
        for (size_t at = text.find("also CG_TODO("); at != std::string::npos; at = text.find("also CG_TODO(", at + 1)) {
            if (at > 0 && text[at - 1] != '\n' && text[at - 1] != ' ' && text[at - 1] != '>') return true;
            // In the terminal, lines are indented: what comes before the indent is a newline.
            size_t before = at;
            while (before > 0 && text[before - 1] == ' ') --before;
            if (before > 0 && before != at && text[before - 1] != '\n') return true;
        }
        return false;
    };
    CHECK(g.output.find("also CG_TODO(") != std::string::npos);
    CHECK(!glued(g.output));
    for (const auto& t : g.staffResults["tests"]) {
        INFO(t["extra_data"]["id"]);
        CHECK(!glued(t["output"].get<std::string>()));
    }
    const std::string html = cg::test::readText(g.reportDir + "/index.html");
    CHECK(html.find("more)also") == std::string::npos);
}
