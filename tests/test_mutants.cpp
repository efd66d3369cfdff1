// Seeded bugs (tests/mutants/mutants.json): each must lose the points of the tests it
// names, with the hint it names, while the solution scores full marks.
#include "grade_support.h"
#include "test_support.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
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
            // Optional: "hint_in" {test id: text} for hints in other tests than the first,
            // "not_hint" (a text or a list): a wrong claim none of its tests may make.
            const nlohmann::json hintIn = mutant.value("hint_in", nlohmann::json::object());
            nlohmann::json notHints = mutant.value("not_hint", nlohmann::json::array());
            if (notHints.is_string()) notHints = nlohmann::json::array({notHints});
            bool first = true;
            for (const nlohmann::json& idJson : mutant["fails"]) {
                const std::string id = idJson;
                INFO("test " << id);
                REQUIRE(byId.count(id) == 1);
                const std::string output = byId[id]["output"].get<std::string>();
                CHECK(byId[id]["score"].get<double>() < byId[id]["max_score"].get<double>());
                CHECK(byId[id]["extra_data"]["result"] != "not implemented");
                if (first) CHECK_THAT(output, Contains(mutant["hint"].get<std::string>()));
                if (hintIn.contains(id)) CHECK_THAT(output, Contains(hintIn[id].get<std::string>()));
                for (const nlohmann::json& wrong : notHints) CHECK_THAT(output, !Contains(wrong.get<std::string>()));
                first = false;
            }
            for (const auto& [id, text] : hintIn.items()) {
                INFO("hint_in names " << id << ", which is not in \"fails\"");
                CHECK(std::find(mutant["fails"].begin(), mutant["fails"].end(), id) != mutant["fails"].end());
            }
        }
    }
}

// The seeded shading bugs with a "cause": each image test they fail should say "looks like:
// <its cause>", as far as the signatures of grader/references/<id>.suspects.json tell the
// bugs apart. Some bugs look alike in some scenes (a view vector and a directional light
// both backwards move the same highlight), and then the message is rightly silent; so
// this holds the measured rate (bench/image_causes.sh) rather than every case, never
// accepts another bug's cause, and lists the silent cases.
TEST_CASE("the seeded shading bugs' image tests name their cause, at the measured rate", "[mutants][image]") {
    // Measured by bench/image_causes.sh (end to end): 21 of 28 pairs named their cause, none
    // another cause, 7 silent (gouraud_highlight: Gouraud/Phong swapped, the normal not made
    // unit and the directional light backwards look alike there). Slack for bugs added later.
    constexpr double kMeasuredRate = 0.75 - 0.05;
    const nlohmann::json mutants =
        nlohmann::json::parse(cg::test::readText(cg::test::sourcePath("tests/mutants/mutants.json")));
    int right = 0, wrong = 0, silent = 0;
    for (const nlohmann::json& mutant : mutants["mutants"]) {
        if (!mutant.contains("cause")) continue;
        const std::string name = mutant["name"], cause = mutant["cause"];
        std::string only;
        std::vector<std::string> images;
        for (const nlohmann::json& idJson : mutant["fails"]) {
            const std::string id = idJson;
            // Only tests with signatures (not those hidden from students).
            if (!std::ifstream(cg::test::sourcePath("grader/references/" + id + ".suspects.json"))) continue;
            images.push_back(id);
            only += (only.empty() ? "" : ",") + id;
        }
        if (images.empty()) continue;
        const cg::test::Graded g = cg::test::grade("mutant_" + name, "mutant-cause-" + name, "--only '" + only + "'");
        INFO(g.output);
        REQUIRE(g.exitCode == 0);
        for (const std::string& id : images) {
            REQUIRE(g.staffById.count(id) == 1);
            const std::string output = g.staffById.at(id)["output"].get<std::string>();
            const size_t at = output.find("looks like: ");
            if (at == std::string::npos) {
                ++silent;
                WARN(id << " with " << name << ": no cause named (" << cause << ")");
            } else if (output.compare(at + 12, cause.size() + 2, cause + " (") == 0) {
                ++right;
            } else {
                ++wrong;
                FAIL_CHECK(id << " with " << name << " names another cause: " << output.substr(at, 200));
            }
        }
    }
    const int total = right + wrong + silent;
    INFO(right << " of " << total << " named their cause, " << wrong << " another, " << silent << " none");
    REQUIRE(total > 0);
    CHECK(static_cast<double>(right) / total >= kMeasuredRate);
}
