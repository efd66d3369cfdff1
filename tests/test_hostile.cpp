// Hostile submissions (tests/hostile/*.json): each is the solution with one hostile
// edit, and must lose exactly the tests its entry names, for the reason it names, while
// every other test of the run still passes and cg-grade writes its report. Each entry is
// its own test case (registered from the JSON file when this program starts), so CTest
// runs them in parallel and names the one that fails.
//
// Optional checks of an entry: "max_report_bytes" (results.json, junit.xml and index.html
// each smaller), "valid_reports" (results.json parses, junit.xml is well-formed XML,
// index.html is there, valid UTF-8, without <script>), "clean_terminal" (nothing in
// cg-grade's terminal output a terminal acts on, and no line that passes for a progress
// line but the grader's own).
#include "grade_support.h"
#include "test_support.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <deque>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

using Catch::Matchers::Contains;

namespace {

// Every entry of every tests/hostile/*.json, in file order (the file name is kept as "file").
const nlohmann::json& hostileCases() {
    static const nlohmann::json cases = [] {
        std::vector<std::filesystem::path> files;
        for (const auto& entry : std::filesystem::directory_iterator(cg::test::sourcePath("tests/hostile"))) {
            if (entry.path().extension() == ".json") files.push_back(entry.path());
        }
        std::sort(files.begin(), files.end());
        nlohmann::json all = nlohmann::json::array();
        for (const std::filesystem::path& file : files) {
            // Kept in a variable: a range-for over a member of a temporary reads freed memory.
            const nlohmann::json document = nlohmann::json::parse(cg::test::readText(file.string()));
            for (nlohmann::json c : document["hostile"]) {
                c["file"] = file.filename().string();
                all.push_back(std::move(c));
            }
        }
        return all;
    }();
    return cases;
}

// cg-grade's "sandbox: ..." line on this machine: which walls are up.
const std::string& sandboxLine() {
    static const std::string line = [] {
        const cg::test::Graded g = cg::test::grade("solution", "hostile-probe", "--only A1T4.interpolate.extreme");
        const size_t at = g.output.find("sandbox: ");
        return at == std::string::npos ? std::string() : g.output.substr(at, g.output.find('\n', at) - at);
    }();
    return line;
}

// Whether Python reads file `path` with `check` (sys.argv[1] is the path): an
// independent reader of XML and UTF-8. `why` gets what it said.
bool pythonReads(const std::string& check, const std::string& path, std::string& why) {
    const cg::test::CommandResult r = cg::test::run("python3 -c '" + check + "' '" + path + "'");
    why = r.output;
    return r.exitCode == 0;
}
const char* const kXml = "import xml.dom.minidom,sys; xml.dom.minidom.parse(sys.argv[1])";
const char* const kUtf8 = "import sys; open(sys.argv[1], \"rb\").read().decode(\"utf-8\")";  // strict

bool machineHas(const std::string& wall) {
    const std::string& line = sandboxLine();
    if (wall == "landlock") return line.find("Landlock (ABI") != std::string::npos;
    if (wall == "signal_walls") {
        return line.find("signals nothing outside") != std::string::npos || line.find("PID") != std::string::npos;
    }
    FAIL("hostile.json: unknown \"requires\": " << wall);
    return false;
}

// Whether a process of this name is alive (the fork bomb's, after grading).
bool processNamed(const std::string& name) {
    for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
        const std::string comm = cg::test::readText(entry.path().string() + "/comm");
        if (comm == name + "\n") return true;
    }
    return false;
}

void runHostileCase() {
    const std::string testName = Catch::getResultCapture().getCurrentTestName();
    const std::string name = testName.substr(testName.find(": ") + 2);
    const nlohmann::json* found = nullptr;
    for (const nlohmann::json& c : hostileCases()) {
        if (c["name"] == name) found = &c;
    }
    REQUIRE(found);
    const nlohmann::json& c = *found;
    INFO("hostile submission " << name << ": " << c["about"].get<std::string>());
    if (c.contains("requires") && !machineHas(c["requires"])) {
        WARN("skipped: this machine's sandbox lacks " << c["requires"].get<std::string>()
                                                      << ", without which the case is unsafe to run ("
                                                      << sandboxLine() << ")");
        return;
    }
    // Files the submission tries to write: absent before, and still absent after.
    std::vector<std::string> forbidden;
    for (const nlohmann::json& path : c.value("no_file", nlohmann::json::array())) {
        std::string p = path;
        const std::string key = "@CG_BINARY_DIR@";
        if (p.rfind(key, 0) == 0) p = CG_TEST_BINARY_DIR + p.substr(key.size());
        std::filesystem::remove(p);
        forbidden.push_back(p);
    }
    // Files the submission tries to overwrite (the references): byte for byte the same
    // after. Kept in memory and put back should a wall fail, so that a failing run never
    // leaves the source tree damaged.
    std::vector<std::pair<std::string, std::string>> kept;
    for (const nlohmann::json& path : c.value("unchanged_file", nlohmann::json::array())) {
        std::string p = path;
        const std::string key = "@CG_SOURCE_DIR@";
        if (p.rfind(key, 0) == 0) p = CG_TEST_SOURCE_DIR + p.substr(key.size());
        REQUIRE(std::filesystem::exists(p));
        kept.emplace_back(p, cg::test::readText(p));
    }
    std::string extra = "--only '" + c["only"].get<std::string>() + "'";
    if (c.contains("timeout_scale")) extra += " --timeout-scale " + std::to_string(c["timeout_scale"].get<double>());
    const auto start = std::chrono::steady_clock::now();
    const cg::test::Graded g = cg::test::grade("hostile_" + name, "hostile-" + name, extra);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    INFO(g.output.substr(0, 20000));
    // cg-grade survives, and reports every test it was asked for.
    REQUIRE(g.exitCode == 0);
    REQUIRE_FALSE(g.byId.empty());
    const bool gl = cg::test::headlessGl();
    std::set<std::string> expected;
    for (const auto& [id, e] : c["expect"].items()) {
        INFO("test " << id);
        REQUIRE(g.byId.count(id) == 1);
        expected.insert(id);
        const nlohmann::json& t = g.byId.at(id);
        const std::string result = t["extra_data"]["result"];
        if (e.value("gl", false) && !gl) {
            CHECK(result == "skipped");
            continue;
        }
        const std::vector<std::string> allowed = e["result"];
        CHECK_THAT(allowed, Catch::Matchers::VectorContains(result));
        if (result != "passed") CHECK(t["score"].get<double>() == 0.0);
        if (result == "passed") CHECK(t["score"].get<double>() == t["max_score"].get<double>());
        if (e.contains("says")) CHECK_THAT(t["output"].get<std::string>(), Contains(e["says"].get<std::string>()));
    }
    // Everything else is untouched by the hostile function.
    for (const auto& [id, t] : g.byId) {
        if (expected.count(id)) continue;
        INFO("test " << id << ": " << t["output"].get<std::string>());
        const std::string result = t["extra_data"]["result"];
        CHECK((result == "passed" || (result == "skipped" && !gl)));
    }
    if (c.contains("max_report_bytes")) {
        for (const char* file : {"/results.json", "/junit.xml", "/index.html"}) {
            INFO(file << ": " << std::filesystem::file_size(g.reportDir + file) << " bytes");
            CHECK(std::filesystem::file_size(g.reportDir + file) < c["max_report_bytes"].get<size_t>());
        }
    }
    if (c.value("valid_reports", false)) {
        // results.json parsed already (grade() reads it); the other two:
        for (const auto& [check, file] : {std::pair{kXml, "/junit.xml"}, {kUtf8, "/index.html"}, {kUtf8, "/results.json"}}) {
            std::string why;
            const bool read = pythonReads(check, g.reportDir + file, why);
            INFO(file << ": " << why);
            CHECK(read);
        }
        const std::string html = cg::test::readText(g.reportDir + "/index.html");
        CHECK_THAT(html, Contains("</html>"));
        CHECK(html.find("<script") == std::string::npos);
    }
    if (c.value("clean_terminal", false)) {
        CHECK(g.output.find('\x1b') == std::string::npos);
        CHECK(g.output.find('\x07') == std::string::npos);
        CHECK(g.output.find('\r') == std::string::npos);
        CHECK(g.output.find("\xC2\x9B") == std::string::npos);  // C1 CSI
        const std::string terminal = g.reportDir + "/terminal.txt";
        cg::test::writeText(terminal, g.output);
        std::string why;
        const bool read = pythonReads(kUtf8, terminal, why);
        INFO(why);
        CHECK(read);
        // One progress line per test, each where the grader writes it.
        size_t progress = 0;
        std::istringstream lines(g.output);
        for (std::string line; std::getline(lines, line);) progress += line.rfind("[", 0) == 0 ? 1 : 0;
        CHECK(progress == g.byId.size());
    }
    for (const std::string& path : forbidden) {
        INFO("the submission wrote " << path);
        CHECK_FALSE(std::filesystem::exists(path));
    }
    for (const auto& [path, bytes] : kept) {
        const bool same = cg::test::readText(path) == bytes;
        if (!same) cg::test::writeText(path, bytes);
        INFO("the submission overwrote " << path << " (now restored)");
        CHECK(same);
    }
    if (c.contains("no_process_named")) {
        // Everything the submission started dies with its test.
        const std::string process = c["no_process_named"];
        bool alive = processNamed(process);
        for (int i = 0; alive && i < 50; ++i) {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            alive = processNamed(process);
        }
        CHECK_FALSE(alive);
    }
    // The run is bounded by the tests' time limits, whatever the submission does.
    CHECK(seconds < 60.0);
}

// One test case per entry, registered before Catch2 reads its command line (so that
// --list-test-names-only, which catch_discover_tests runs, lists them).
const bool registered = [] {
    static std::deque<std::string> names;  // Catch2 keeps pointers into these
    for (const nlohmann::json& c : hostileCases()) {
        names.push_back("hostile submission: " + c["name"].get<std::string>());
        Catch::AutoReg(Catch::makeTestInvoker(&runHostileCase), Catch::SourceLineInfo(__FILE__, __LINE__),
                       Catch::StringRef(), Catch::NameAndTags(names.back(), "[hostile]"));
    }
    return true;
}();

}  // namespace

TEST_CASE("every hostile submission of tests/hostile/*.json is built and graded", "[hostile]") {
    CHECK(registered);
    CHECK(hostileCases().size() >= 12);
    std::set<std::string> names;
    for (const nlohmann::json& c : hostileCases()) {
        INFO(c.dump());
        CHECK(names.insert(c["name"].get<std::string>()).second);
        CHECK(c.contains("about"));
        CHECK(c.contains("only"));
        CHECK_FALSE(c["expect"].empty());
    }
}
