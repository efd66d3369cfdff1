// Seeded bugs (tests/mutants/mutants.json): each must lose the points of the tests it
// names, with the hint it names, while the solution scores full marks.
#include "grade_support.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>

using Catch::Matchers::Contains;

TEST_CASE("every seeded bug loses points in the tests that name it, with the likely cause", "[mutants]") {
    const nlohmann::json mutants =
        nlohmann::json::parse(cg::test::readText(cg::test::sourcePath("tests/mutants/mutants.json")));
    REQUIRE(mutants["mutants"].size() >= 12);
    for (const nlohmann::json& mutant : mutants["mutants"]) {
        const std::string name = mutant["name"];
        DYNAMIC_SECTION("mutant " << name) {
            std::string only;
            for (const nlohmann::json& id : mutant["fails"]) only += (only.empty() ? "" : ",") + id.get<std::string>();
            // The staff's report: a hidden test's likely cause is not in the student's.
            const cg::test::Graded g = cg::test::grade("mutant_" + name, "mutant-" + name, "--only '" + only + "'");
            INFO(g.output);
            REQUIRE(g.exitCode == 0);
            std::map<std::string, nlohmann::json> byId = g.staffById;
            bool first = true;
            for (const nlohmann::json& idJson : mutant["fails"]) {
                const std::string id = idJson;
                INFO("test " << id);
                REQUIRE(byId.count(id) == 1);
                CHECK(byId[id]["score"].get<double>() < byId[id]["max_score"].get<double>());
                CHECK(byId[id]["extra_data"]["result"] != "not implemented");
                if (first) CHECK_THAT(byId[id]["output"].get<std::string>(), Contains(mutant["hint"].get<std::string>()));
                first = false;
            }
        }
    }
}
