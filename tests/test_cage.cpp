// The compiler's cage (cg-build-submission, grader/src/submission/build_main.cpp): a submission is
// staged and compiled so that nothing it names at compile time reaches the grader's
// tree, a classmate's files, /dev or /proc, and a compile that would run for ever or
// eat the machine stops at its limits as a compile error. The attacks are the entries
// of tests/hostile/compile/attacks.json, each its own test case; a correct submission
// built in the cage grades as the solution does.
#include "grade_support.h"
#include "submission/pch.h"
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
    // The same words as from a compile without the precompiled headers (pch.h): a
    // failed compile with them is run again without.
    CHECK_THAT(errors, !Contains("cage-pch"));
    const Built plain = buildCaged(root + "/bob", root + "/plain", "--no-pch");
    CHECK(plain.exitCode == 1);
    CHECK(errors == cg::test::readText(root + "/plain/compile-errors.txt"));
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

// The precompiled headers of the cage's compiles (grader/src/submission/pch.h): a file
// takes one only where the compiler's state after it is the same as without it.
TEST_CASE("a file's leading #include lines are read as the compiler reads them, and stop at anything else",
          "[cage][pch]") {
    using cg::grader::leadingIncludes;
    using V = std::vector<std::string>;
    CHECK(leadingIncludes(cg::test::readText(cg::test::sourcePath("assignments/a1_vectors/vectors.cpp"))) ==
          V{"\"cg/vectors.h\"", "\"cg/todo.h\"", "<glm/glm.hpp>"});
    CHECK(leadingIncludes("// a\n\n/* b\n   c */\n#include \"cg/brdf.h\"  // d\r\n#  include <cmath>\nint x;\n"
                          "#include <vector>\n") == V{"\"cg/brdf.h\"", "<cmath>"});
    // A macro, a pragma or code before a header ends the prefix there.
    CHECK(leadingIncludes("#include \"cg/brdf.h\"\n#define GLM_FORCE_SWIZZLE\n#include <glm/glm.hpp>\n") ==
          V{"\"cg/brdf.h\""});
    CHECK(leadingIncludes("#pragma GCC optimize(\"fast-math\")\n#include <glm/glm.hpp>\n").empty());
    CHECK(leadingIncludes("static int n; /* x */\n#include <glm/glm.hpp>\n").empty());
    // A splice (even inside a comment, which it would end early) or a trigraph stops it.
    CHECK(leadingIncludes("#include <cmath>\n// a \\\n#include <vector>\n") == V{"<cmath>"});
    CHECK(leadingIncludes("#include <cmath>\n/* a *\\\n/ int x;\n#include <vector>\n") == V{"<cmath>"});
    CHECK(leadingIncludes("#include <cmath>\n// ?\?/\n#include <vector>\n") == V{"<cmath>"});
    // Code after a comment on its line, a header name the compiler reads by rules of its
    // own, an include by macro, a byte-order mark: the prefix ends.
    CHECK(leadingIncludes("#include <cmath>\n/* a */ int x;\n#include <vector>\n") == V{"<cmath>"});
    CHECK(leadingIncludes("#include <a/*b.h>\n#include <vector>\n").empty());
    CHECK(leadingIncludes("#include \"cg/brdf.h\" int x;\n").empty());
    CHECK(leadingIncludes("#define H <cmath>\n#include H\n").empty());
    CHECK(leadingIncludes("\xEF\xBB\xBF#include <cmath>\n").empty());
}

namespace {

// The submission's objects without their debug information (which names the folders
// the headers were read from): the code and data the grading runs.
std::string strippedObject(const std::string& object, const std::string& into) {
    const cg::test::CommandResult r = cg::test::run("objcopy --strip-debug " + cg::test::shellQuote(object) + " " +
                                                    cg::test::shellQuote(into));
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    return cg::test::readText(into);
}

}  // namespace

TEST_CASE("with the precompiled headers and the stubs' objects, the solution and the stubs build the same objects as without",
          "[cage][pch]") {
    const std::string root = cg::test::tempDir("cage-pch-same");
    makeSubmission(root + "/solution", true);
    makeSubmission(root + "/stubs", false);
    for (const char* who : {"solution", "stubs"}) {
        INFO(who);
        const std::string with = root + "/" + who + "-pch", without = root + "/" + who + "-plain";
        const Built a = buildCaged(root + "/" + who, with, "--timings");
        const Built b = buildCaged(root + "/" + who, without, "--no-pch --timings");
        INFO(a.output << b.output);
        REQUIRE(a.exitCode == 0);
        REQUIRE(b.exitCode == 0);
        // Every student file of the solution has a precompiled prefix; the stubs' files
        // are linked from the stubs' objects of this build.
        const nlohmann::json ta = nlohmann::json::parse(cg::test::readText(with + "/timings.json"));
        const nlohmann::json tb = nlohmann::json::parse(cg::test::readText(without + "/timings.json"));
        const bool stubs = std::string(who) == "stubs";
        CHECK(ta[stubs ? "files_from_stubs" : "files_with_pch"] == ta["files"]);
        CHECK(tb["files_with_pch"] == 0);
        CHECK(tb["files_from_stubs"] == 0);
        // GCC used them (-Winvalid-pch would say why not).
        CHECK_THAT(a.output, !Contains("invalid-pch") && !Contains(".gch"));
        int objects = 0;
        for (const nlohmann::json& run : ta["runs"]) {
            const std::string what = run["what"];
            if (what == "link") continue;
            ++objects;
            // "compile a1_vectors/vectors.cpp ..." or "a1_vectors/vectors.cpp: the stub's object"
            const std::string rel = what.rfind("compile ", 0) == 0 ? what.substr(8, what.find(' ', 8) - 8)
                                                                   : what.substr(0, what.find(':'));
            const std::string name = fs::path(rel).stem().string() + ".o";
            INFO(what);
            const std::string made = stubs ? run["command"][0].get<std::string>() : with + "/obj/" + name;
            CHECK(strippedObject(made, root + "/a.o") == strippedObject(without + "/obj/" + name, root + "/b.o"));
        }
        CHECK(objects == ta["files"].get<int>());
    }
}

TEST_CASE("precompiled headers that are out of date are not used", "[cage][pch]") {
    const cg::RuntimeConfig config = cg::RuntimeConfig::loadFile(std::string(CG_TEST_BINARY_DIR) + "/cg-config.json");
    const cg::grader::Toolchain toolchain = cg::grader::toolchainOf(config);
    const std::string dir = std::string(CG_TEST_BINARY_DIR) + "/cage-pch";
    const std::string contract = cg::test::sourcePath("assignments/include");
    const cg::grader::PchSet current = cg::grader::PchSet::load(dir, toolchain, contract);
    INFO(current.problem());
    REQUIRE_FALSE(current.empty());
    CHECK(current.match(cg::grader::leadingIncludes(
              cg::test::readText(cg::test::sourcePath("assignments/a2_brdf/brdf.cpp")))) != nullptr);
    CHECK(current.match({"<iostream>", "\"cg/brdf.h\""}) == nullptr);
    // A stub's object stands in only for the stub's own text, byte for byte.
    const std::string stub = cg::test::readText(cg::test::sourcePath("assignments/a1_vectors/vectors.cpp"));
    CHECK_FALSE(current.stubObject("a1_vectors/vectors.cpp", stub).empty());
    CHECK(current.stubObject("a1_vectors/vectors.cpp", stub + "\n").empty());
    CHECK(current.stubObject("a2_brdf/brdf.cpp", stub).empty());

    // A contract header that differs from the one they were made from.
    const std::string root = cg::test::tempDir("cage-pch-stale");
    fs::create_directories(root + "/include/cg");
    for (const auto& entry : fs::directory_iterator(contract + "/cg")) {
        cg::test::writeText(root + "/include/cg/" + entry.path().filename().string(),
                            cg::test::readText(entry.path().string()));
    }
    cg::test::writeText(root + "/include/cg/brdf.h",
                        cg::test::readText(contract + "/cg/brdf.h") + "\nvoid cg_added();\n");
    const cg::grader::PchSet changedHeader = cg::grader::PchSet::load(dir, toolchain, root + "/include");
    CHECK(changedHeader.empty());
    CHECK_THAT(changedHeader.problem(), Contains("contract headers changed"));

    // Other flags, and a system header changed since (its size or time is not the one
    // the manifest holds).
    cg::grader::Toolchain other = toolchain;
    other.flags.push_back("-ffast-math");
    CHECK(cg::grader::PchSet::load(dir, other, contract).empty());
    // The manifest and the contract headers are all that load() reads (not the .gch files).
    const std::string copy = root + "/pch";
    fs::create_directories(copy);
    fs::copy(dir + "/include", copy + "/include", fs::copy_options::recursive);
    fs::copy_file(dir + "/manifest.json", copy + "/manifest.json");
    nlohmann::json manifest = nlohmann::json::parse(cg::test::readText(copy + "/manifest.json"));
    REQUIRE(manifest["inputs"].size() > 10);
    std::string changed;
    for (auto& input : manifest["inputs"]) {
        if (input["path"].get<std::string>().find("/glm/") != std::string::npos) {
            input["mtime_ns"] = input["mtime_ns"].get<long long>() - 1;
            changed = input["path"];
            break;
        }
    }
    REQUIRE_FALSE(changed.empty());
    cg::test::writeText(copy + "/manifest.json", manifest.dump());
    const cg::grader::PchSet changedSystem = cg::grader::PchSet::load(copy, toolchain, contract);
    CHECK(changedSystem.empty());
    CHECK_THAT(changedSystem.problem(), Contains(changed));
}
