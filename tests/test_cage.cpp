// The compiler's cage (cg-build-submission, grader/src/submission/build_main.cpp): a submission is
// staged and compiled so that nothing it names at compile time reaches the grader's
// tree, a classmate's files, /dev or /proc, and a compile that would run for ever or
// eat the machine stops at its limits as a compile error. The attacks are the entries
// of tests/hostile/compile/attacks.json, each its own test case; a correct submission
// built in the cage grades as the solution does.
#include "grade_support.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <deque>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const nlohmann::json& attacks() {
    static const nlohmann::json cases = nlohmann::json::parse(
        cg::test::readText(cg::test::sourcePath("tests/hostile/compile/attacks.json")))["compile"];
    return cases;
}

void replaceAll(std::string& text, const std::string& key, const std::string& value) {
    for (size_t at; (at = text.find(key)) != std::string::npos;) text.replace(at, key.size(), value);
}

// A submission folder with the solution's student files (or none).
void makeSubmission(const std::string& dir, bool withSolution) {
    fs::create_directories(dir);
    if (!withSolution) return;
    for (const std::string& file : cg::test::studentFiles()) {
        cg::test::writeText(dir + "/" + file, cg::test::readText(cg::test::sourcePath("solutions/" + file)));
    }
}

struct Built {
    int exitCode;
    std::string output;
    double seconds;
};

Built buildCaged(const std::string& submission, const std::string& out, const std::string& options = "") {
    const auto start = std::chrono::steady_clock::now();
    const cg::test::CommandResult r = cg::test::run(cg::test::program("cg-build-submission") + " --submission '" +
                                                    submission + "' --out '" + out + "' " + options);
    return {r.exitCode, r.output, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

void runAttack() {
    const std::string testName = Catch::getResultCapture().getCurrentTestName();
    const std::string name = testName.substr(testName.find(": ") + 2);
    const nlohmann::json* found = nullptr;
    for (const nlohmann::json& c : attacks()) {
        if (c["name"] == name) found = &c;
    }
    REQUIRE(found);
    const nlohmann::json& c = *found;
    INFO("attack " << name << ": " << c["about"].get<std::string>());
    const std::string root = cg::test::tempDir("cage-" + name);
    const std::string submission = root + "/submissions/attacker", classmate = root + "/submissions/classmate";
    const std::string out = root + "/builds/attacker";
    makeSubmission(submission, c["base"] == "solutions");
    makeSubmission(classmate, true);
    // The staged file's folder is <out>/src/<folder>: from there, ../ climbs to the tree.
    const fs::path stagedFolder = fs::path(out) / "src" / "a1_vectors";
    const std::string relSource = fs::relative(CG_TEST_SOURCE_DIR, stagedFolder).string();
    const nlohmann::json files = c.value("files", nlohmann::json::object());
    for (const auto& [file, text] : files.items()) {
        std::string t = text;
        replaceAll(t, "@SOLUTION@", cg::test::readText(cg::test::sourcePath("solutions/" + file)));
        replaceAll(t, "@CG_SOURCE_DIR@", CG_TEST_SOURCE_DIR);
        replaceAll(t, "@REL_SOURCE_DIR@", relSource);
        replaceAll(t, "@CLASSMATE@", classmate);
        cg::test::writeText(submission + "/" + file, t);
    }
    const nlohmann::json setup = c.value("setup", nlohmann::json::object());
    const nlohmann::json symlinks = setup.value("symlink", nlohmann::json::object());
    const nlohmann::json bigFiles = setup.value("big", nlohmann::json::object());
    for (const auto& [path, target] : symlinks.items()) {
        std::string t = target;
        replaceAll(t, "@CG_SOURCE_DIR@", CG_TEST_SOURCE_DIR);
        fs::remove_all(submission + "/" + path);
        fs::create_directories(fs::path(submission + "/" + path).parent_path());
        fs::create_symlink(t, submission + "/" + path);
    }
    for (const std::string path : setup.value("fifo", nlohmann::json::array())) {
        fs::remove(submission + "/" + path);
        fs::create_directories(fs::path(submission + "/" + path).parent_path());
        REQUIRE(mkfifo((submission + "/" + path).c_str(), 0644) == 0);
    }
    for (const auto& [path, kib] : bigFiles.items()) {
        cg::test::writeText(submission + "/" + path, "// " + std::string(kib.get<size_t>() * 1024, 'x') + "\n");
    }

    const Built b = buildCaged(submission, out, c.value("options", ""));
    INFO(b.output.substr(0, 8000));
    CHECK(b.seconds < c.value("seconds", 60.0));
    const std::string expect = c["expect"];
    if (expect == "compile error") {
        CHECK(b.exitCode == 1);
        CHECK_FALSE(fs::exists(out + "/module.json"));
        const std::string errors = cg::test::readText(out + "/compile-errors.txt");
        INFO(errors.substr(0, 4000));
        CHECK_FALSE(errors.empty());
        if (c.contains("says")) CHECK_THAT(errors, Contains(c["says"].get<std::string>()));
        // Whatever it tried, nothing of the tree came through into the objects.
        return;
    }
    REQUIRE(expect == "built");
    REQUIRE(b.exitCode == 0);
    const nlohmann::json stage = nlohmann::json::parse(cg::test::readText(out + "/stage.json"));
    INFO(stage.dump(2));
    for (const std::string file : c.value("refused", nlohmann::json::array())) {
        CHECK_THAT(stage["files"][file].get<std::string>(), Contains("refused"));
        std::string notes;
        for (const auto& n : stage["notes"]) notes += n.get<std::string>() + "\n";
        CHECK_THAT(notes, Contains(file.substr(0, file.find('/'))));
        if (c.contains("says")) CHECK_THAT(notes, Contains(c["says"].get<std::string>()));
        // The stub stands in its place, byte for byte.
        CHECK(cg::test::readText(out + "/src/" + file) == cg::test::readText(cg::test::sourcePath("assignments/" + file)));
    }
    if (c.contains("grade")) {
        const cg::test::Graded g = cg::test::grade(out + "/", "cage-" + name, "--only '" + c["grade"]["only"].get<std::string>() + "'");
        INFO(g.output.substr(0, 8000));
        REQUIRE(g.exitCode == 0);
        const nlohmann::json& expected = c["grade"]["result"];
        for (const auto& [id, t] : g.byId) {
            const std::string want = expected.is_string() ? expected.get<std::string>() : expected.value(id, "passed");
            INFO("test " << id);
            CHECK(t["extra_data"]["result"].get<std::string>() == want);
        }
    }
}

const bool registered = [] {
    static std::deque<std::string> names;  // Catch2 keeps pointers into these
    for (const nlohmann::json& c : attacks()) {
        names.push_back("compile attack: " + c["name"].get<std::string>());
        Catch::AutoReg(Catch::makeTestInvoker(&runAttack), Catch::SourceLineInfo(__FILE__, __LINE__), Catch::StringRef(),
                       Catch::NameAndTags(names.back(), "[cage]"));
    }
    return true;
}();

}  // namespace

TEST_CASE("every compile attack of tests/hostile/compile/attacks.json is registered", "[cage]") {
    CHECK(registered);
    CHECK(attacks().size() >= 10);
}

TEST_CASE("a correct submission built in the cage scores as the solution does", "[cage]") {
    const std::string root = cg::test::tempDir("cage-correct");
    makeSubmission(root + "/alice", true);
    const Built b = buildCaged(root + "/alice", root + "/build");
    INFO(b.output);
    REQUIRE(b.exitCode == 0);
    CHECK_THAT(b.output, Contains("Landlock"));
    // As root the compiler runs as nobody, or says why not (a checkout nobody cannot
    // reach, such as a mktemp clone; Landlock holds either way).
    if (geteuid() == 0) CHECK((b.output.find("runs as nobody") != std::string::npos ||
                               b.output.find("nobody cannot reach") != std::string::npos));
    const cg::test::Graded g = cg::test::grade(root + "/build/", "cage-correct", "--only 'A1T1,A1T2,A2T1,A2T4,A3.materials'");
    INFO(g.output.substr(0, 8000));
    REQUIRE(g.exitCode == 0);
    REQUIRE(g.byId.size() >= 8);
    for (const auto& [id, t] : g.byId) {
        INFO(id << ": " << t["output"].get<std::string>());
        const std::string result = t["extra_data"]["result"];
        CHECK((result == "passed" || (result == "skipped" && !cg::test::headlessGl())));
    }
    // The compiler's messages and __FILE__ name the student's own paths.
    const nlohmann::json stage = nlohmann::json::parse(cg::test::readText(root + "/build/stage.json"));
    CHECK(stage["files"]["a1_vectors/vectors.cpp"] == "submitted");
}

TEST_CASE("a compile error is reported in the student's own paths", "[cage]") {
    const std::string root = cg::test::tempDir("cage-error");
    makeSubmission(root + "/bob", true);
    std::string text = cg::test::readText(root + "/bob/a2_brdf/brdf.cpp");
    text += "\nint cg_broken() { return undeclared_name; }\n";
    cg::test::writeText(root + "/bob/a2_brdf/brdf.cpp", text);
    const Built b = buildCaged(root + "/bob", root + "/build");
    CHECK(b.exitCode == 1);
    const std::string errors = cg::test::readText(root + "/build/compile-errors.txt");
    INFO(errors);
    CHECK_THAT(errors, Contains("a2_brdf/brdf.cpp:"));
    CHECK_THAT(errors, Contains("undeclared_name"));
    CHECK_THAT(errors, !Contains(root));
}

TEST_CASE("the cage will not clear a folder it did not make", "[cage]") {
    const std::string root = cg::test::tempDir("cage-foreign-out");
    makeSubmission(root + "/carol", true);
    cg::test::writeText(root + "/precious/keep.txt", "staff notes");
    const Built b = buildCaged(root + "/carol", root + "/precious");
    CHECK(b.exitCode == 2);
    CHECK_THAT(b.output, Contains("is not a folder this program made"));
    CHECK(cg::test::readText(root + "/precious/keep.txt") == "staff notes");
}
