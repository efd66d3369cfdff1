// No points without work: the stubs of assignments/ with every CG_TODO line deleted
// (tests/cmake/free_points.cmake makes them) still return their placeholders, 0 and
// black, and so must score 0 on every test of every assignment, each test saying why.
// Without the CG_TODO lines the grader cannot say "not implemented": the property tests,
// which a function returning 0 passes trivially, must find that out from the values.
#include "grade_support.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

using Catch::Matchers::Contains;

namespace {

// `text` less its lines that hold only a CG_TODO(...); statement.
std::string withoutTodoLines(const std::string& text) {
    std::string out;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        const size_t start = line.find_first_not_of(" \t");
        const bool todo = start != std::string::npos && line.compare(start, 8, "CG_TODO(") == 0 &&
                          line.size() >= 2 && line.compare(line.size() - 2, 2, ");") == 0;
        if (!todo) out += line + "\n";
    }
    return out;
}

}  // namespace

TEST_CASE("the stubs without CG_TODO lines are the stubs, less every CG_TODO statement", "[free_points]") {
    // Every file of assignments/student-files.txt (a missing one would fall back to its
    // stub, CG_TODOs and all, which the grading below would show as "not implemented").
    const std::filesystem::path root = std::string(CG_TEST_BINARY_DIR) + "/stubs_no_todo";
    size_t files = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
        if (!entry.is_regular_file()) continue;
        ++files;
        const std::string file = std::filesystem::relative(entry.path(), root).generic_string();
        INFO(file);
        const std::string stub = cg::test::readText(cg::test::sourcePath("assignments/" + file));
        const std::string edited = cg::test::readText(entry.path().string());
        REQUIRE_FALSE(edited.empty());
        CHECK(edited.find("CG_TODO(") == std::string::npos);
        CHECK(edited == withoutTodoLines(stub));
    }
    CHECK(files >= 12);
}

TEST_CASE("the stubs without CG_TODO lines score 0 on every test, each saying why", "[free_points]") {
    const cg::test::Graded g = cg::test::grade("stubs_no_todo", "stubs-no-todo");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    REQUIRE(g.results["tests"].size() >= 90);
    CHECK(g.results["score"].get<double>() == 0.0);
    for (const auto& [id, t] : g.byId) {
        INFO(id << ": " << t["output"].get<std::string>());
        CHECK(t["score"].get<double>() == 0.0);
        const std::string result = t["extra_data"]["result"];
        CHECK((result == "failed" || result == "skipped"));
        // No CG_TODO is left to explain it: the reason is the values themselves.
        CHECK_THAT(t["output"].get<std::string>(), !Contains("not implemented"));
        CHECK_FALSE(t["output"].get<std::string>().empty());
    }
}

TEST_CASE("every property test of the stubs without CG_TODO lines says the function returns 0", "[free_points]") {
    // The property tests are all in assignment 2, its extension and assignment 4's C++.
    const cg::test::Graded g = cg::test::grade("stubs_no_todo", "stubs-no-todo-a2",
                                               "--only A2,A4T1.tableLookup,A4T1.tabulatedBrdf,A4T3");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    const nlohmann::json rubric = nlohmann::json::parse(cg::test::readText(cg::test::sourcePath("grader/rubric.json")));
    size_t properties = 0;
    for (const nlohmann::json& test : rubric["tests"]) {
        if (test["kind"] != "property") continue;
        ++properties;
        const std::string id = test["id"], function = test["function"];
        REQUIRE(g.byId.count(id) == 1);
        const nlohmann::json& t = g.byId.at(id);
        INFO(id << ": " << t["output"].get<std::string>());
        CHECK(t["extra_data"]["result"] == "failed");
        CHECK_THAT(t["output"].get<std::string>(), Contains(function + " returns 0 at every input tried"));
        CHECK_THAT(t["output"].get<std::string>(), Contains("implement the function first"));
    }
    // Every property test of the rubric (assignment 2, its extension and assignment 4).
    CHECK(properties >= 30);
}

TEST_CASE("lambert returning 0 gets no points for the energy it conserves trivially", "[free_points]") {
    const cg::test::Graded g = cg::test::grade("stubs_no_todo", "stubs-no-todo-lambert", "--only A2T1.lambert.energy");
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    REQUIRE(g.byId.count("A2T1.lambert.energy") == 1);
    const nlohmann::json& t = g.byId.at("A2T1.lambert.energy");
    CHECK(t["score"].get<double>() == 0.0);
    CHECK_THAT(t["output"].get<std::string>(),
               Contains("lambert returns 0 at every input tried: the property holds trivially; implement the "
                        "function first"));
}
