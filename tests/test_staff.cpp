// The course staff's workflow: bless, the student release, the Gradescope bundle in
// Gradescope's directory layout, the GitHub Classroom workflow, and grading a class.
// The release and bundle tests build the project again from scratch (as a clean clone
// and Gradescope's image would); they and the class tests (batches of cage builds) are
// the slow ones, tagged [slow] (tests/cmake/staff.cmake).
#include "grade_support.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <vector>

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

namespace fs = std::filesystem;

std::string source(const std::string& rel) { return cg::test::sourcePath(rel); }

// A fresh, empty folder under <build>/test-tmp (the export refuses a non-empty one).
std::string freshDir(const std::string& name) {
    const std::string dir = cg::test::tempDir(name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void copySolutionFiles(const std::string& to) {
    for (const std::string& f : cg::test::studentFiles()) {
        fs::create_directories(fs::path(to + "/" + f).parent_path());
        fs::copy_file(source("solutions/" + f), to + "/" + f, fs::copy_options::overwrite_existing);
    }
}

nlohmann::json rubricAt(const std::string& path) { return nlohmann::json::parse(cg::test::readText(path)); }

std::string visibilityOf(const nlohmann::json& rubric, const nlohmann::json& test) {
    return test.value("visibility", rubric["defaults"].value("visibility", std::string("visible")));
}

double pointsOf(const nlohmann::json& rubric, const std::set<std::string>& leaveOut) {
    double sum = 0;
    for (const auto& t : rubric["tests"]) {
        if (!leaveOut.count(visibilityOf(rubric, t))) sum += t["points"].get<double>();
    }
    return sum;
}

// The release of the working tree (its uncommitted changes too), made once per process,
// in a folder of that process's own: CTest runs the test cases that use it side by side.
const std::string& release() {
    static const std::string dir = [] {
        const std::string d = freshDir("staff-release-" + std::to_string(getpid()));
        const cg::test::CommandResult r =
            cg::test::run(source("scripts/export-student-release.sh") + " --worktree " + d);
        INFO(r.output);
        REQUIRE(r.exitCode == 0);
        return d;
    }();
    return dir;
}

}  // namespace

TEST_CASE("bless writes the references that are new or changed, says which, and leaves the others alone",
          "[staff][bless]") {
    // A rubric of three tests beside a references folder of its own (references live next
    // to the rubric), so that the staff tree's grader/references is never touched.
    const std::string dir = freshDir("staff-bless");
    fs::create_directories(dir + "/grader/references");
    nlohmann::json rubric = rubricAt(source("grader/rubric.json"));
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& t : rubric["tests"]) {
        const std::string id = t["id"];
        if (id == "A1T1.reflection.random" || id == "A1T2.halfway.random" || id == "A1G1.lit_sphere.gl") kept.push_back(t);
    }
    REQUIRE(kept.size() == 3);
    rubric["tests"] = kept;
    cg::test::writeText(dir + "/grader/rubric.json", rubric.dump(2));
    const std::string refs = source("grader/references/");
    fs::copy_file(refs + "A1T1.reflection.random.json", dir + "/grader/references/A1T1.reflection.random.json");
    // A changed reference: one expected value off (the first of the first "out").
    std::string text = cg::test::readText(refs + "A1T2.halfway.random.json");
    const size_t out = text.find("\"out\":[");
    REQUIRE(out != std::string::npos);
    const size_t first = out + 7, comma = text.find(',', first);
    text.replace(first, comma - first, "0.123456");
    cg::test::writeText(dir + "/grader/references/A1T2.halfway.random.json", text);
    // A1G1.lit_sphere.gl.png: missing, so new.

    const cg::test::CommandResult r = cg::test::run(cg::test::program("cg-grade") + " --rubric " + dir +
                                                    "/grader/rubric.json bless");
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    CHECK(std::regex_search(r.output, std::regex("unchanged\\s+A1T1\\.reflection\\.random")));
    CHECK(std::regex_search(r.output,
                            std::regex("CHANGED\\s+A1T2\\.halfway\\.random\\s+1 of 3000 values changed, by up to")));
    if (cg::test::headlessGl()) {
        CHECK(std::regex_search(r.output, std::regex("NEW\\s+A1G1\\.lit_sphere\\.gl")));
        CHECK(fs::exists(dir + "/grader/references/A1G1.lit_sphere.gl.png"));
    }
    CHECK_THAT(r.output, Contains("written or changed"));
    // The changed one is the solution's again; the unchanged one was not rewritten.
    CHECK(cg::test::readText(dir + "/grader/references/A1T2.halfway.random.json") ==
          cg::test::readText(refs + "A1T2.halfway.random.json"));
    CHECK(cg::test::readText(dir + "/grader/references/A1T1.reflection.random.json") ==
          cg::test::readText(refs + "A1T1.reflection.random.json"));
    // Blessing again changes nothing.
    const cg::test::CommandResult again = cg::test::run(cg::test::program("cg-grade") + " --rubric " + dir +
                                                        "/grader/rubric.json bless");
    CHECK_THAT(again.output, Contains("0 written or changed"));
}

TEST_CASE("the student release leaves out solutions/, staff tests and the hidden tests with their references",
          "[staff][release]") {
    const std::string& dir = release();
    CHECK_FALSE(fs::exists(dir + "/solutions"));
    CHECK_FALSE(fs::exists(dir + "/tests/mutants"));
    CHECK_FALSE(fs::exists(dir + "/tests/hostile"));
    CHECK_FALSE(fs::exists(dir + "/tests/submissions"));
    CHECK_FALSE(fs::exists(dir + "/scripts/gradescope"));
    CHECK_FALSE(fs::exists(dir + "/build"));
    CHECK(fs::exists(dir + "/assignments/student-files.txt"));
    CHECK(fs::exists(dir + "/.github/workflows/classroom.yml"));
    // The rubric: every test but the hidden ones; their references gone, the others there.
    const nlohmann::json staff = rubricAt(source("grader/rubric.json"));
    const nlohmann::json students = rubricAt(dir + "/grader/rubric.json");
    std::set<std::string> kept;
    for (const auto& t : students["tests"]) kept.insert(t["id"].get<std::string>());
    size_t hidden = 0;
    for (const auto& t : staff["tests"]) {
        const std::string id = t["id"];
        INFO(id);
        const bool isHidden = visibilityOf(staff, t) == "hidden";
        hidden += isHidden ? 1 : 0;
        CHECK(kept.count(id) == (isHidden ? 0u : 1u));
        if (t["kind"] == "image") CHECK(fs::exists(dir + "/grader/references/" + id + ".png") == !isHidden);
    }
    CHECK(hidden >= 1);
    // No solution code in it: no file of the release is (or holds) a file of solutions/.
    std::vector<std::string> solutions;
    for (const std::string& f : cg::test::studentFiles()) solutions.push_back(cg::test::readText(source("solutions/" + f)));
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
        if (!entry.is_regular_file()) continue;
        const std::string text = cg::test::readText(entry.path().string());
        for (size_t i = 0; i < solutions.size(); ++i) {
            INFO(entry.path().string() << " holds solutions/" << cg::test::studentFiles()[i]);
            CHECK(text.find(solutions[i]) == std::string::npos);
        }
    }
    // The README has no staff section.
    CHECK_THAT(cg::test::readText(dir + "/README.md"), !Contains("## Course staff"));
}

TEST_CASE("the student release builds and grades from a clean clone: stubs score 0, the solutions' files full marks",
          "[staff][release][slow]") {
    const std::string& dir = release();
    // A clean clone of it, as a student gets from GitHub Classroom.
    const std::string repo = freshDir("staff-release-repo");
    const std::string clone = cg::test::tempDir("staff-release-clone");
    fs::remove_all(clone);
    const cg::test::CommandResult init = cg::test::run(
        "cp -a " + dir + "/. " + repo + " && cd " + repo +
        " && git init -q && git add -A && git -c user.name=t -c user.email=t@t commit -q -m release && git clone -q " +
        repo + " " + clone);
    INFO(init.output);
    REQUIRE(init.exitCode == 0);
    const cg::test::CommandResult build = cg::test::run(
        "cd " + clone + " && cmake --preset student > configure.log 2>&1 && "
        "cmake --build --preset student --target cg-grade cg-grade-worker cg_course > build.log 2>&1 || "
        "{ tail -40 configure.log build.log; exit 1; }");
    INFO(build.output);
    REQUIRE(build.exitCode == 0);
    const std::string grade = clone + "/build/student/bin/cg-grade --no-colour --report-dir " + clone + "/report";
    const cg::test::CommandResult stubs = cg::test::run(grade);
    INFO(stubs.output.substr(0, 3000));
    REQUIRE(stubs.exitCode == 0);
    const nlohmann::json zero = rubricAt(clone + "/report/results.json");
    CHECK(zero["score"].get<double>() == 0.0);
    const nlohmann::json students = rubricAt(clone + "/grader/rubric.json");
    CHECK(zero["tests"].size() == students["tests"].size());
    // A student who did everything: full marks on every test the release has.
    copySolutionFiles(clone + "/assignments");
    const cg::test::CommandResult rebuild =
        cg::test::run("cd " + clone + " && cmake --build --preset student --target cg_course 2>&1 | tail -20");
    INFO(rebuild.output);
    const cg::test::CommandResult full = cg::test::run(grade);
    INFO(full.output.substr(0, 6000));
    REQUIRE(full.exitCode == 0);
    const nlohmann::json results = rubricAt(clone + "/report/results.json");
    double max = 0;
    for (const auto& t : results["tests"]) max += t["max_score"].get<double>();
    CHECK(max == Approx(pointsOf(students, {})));
    if (cg::test::headlessGl()) CHECK(results["score"].get<double>() == Approx(max));
}

namespace {

// The bundle, unpacked where Gradescope unpacks it and set up by its setup.sh: once per
// process (Catch2 runs a test case again for each SECTION).
const std::string& gradescopeRoot() {
    static const std::string root = [] {
        const std::string r = freshDir("staff-gradescope/autograder");
        const std::string zip = cg::test::tempDir("staff-gradescope") + "/autograder.zip";
        const cg::test::CommandResult bundle =
            cg::test::run(source("scripts/gradescope/make-bundle.sh") + " " + zip + " --worktree");
        INFO(bundle.output);
        REQUIRE(bundle.exitCode == 0);
        // Gradescope unpacks the zip into /autograder/source and runs setup.sh there.
        fs::create_directories(r + "/source");
        const cg::test::CommandResult unpack = cg::test::run(
            "cd " + r + "/source && python3 -c \"import zipfile,sys; zipfile.ZipFile(sys.argv[1]).extractall('.')\" " +
            zip + " && chmod +x setup.sh run_autograder");
        INFO(unpack.output);
        REQUIRE(unpack.exitCode == 0);
        const cg::test::CommandResult setup = cg::test::run("AUTOGRADER_ROOT=" + r + " " + r + "/source/setup.sh > " +
                                                            r + "/setup.log 2>&1 || tail -40 " + r + "/setup.log");
        INFO(setup.output);
        REQUIRE(setup.exitCode == 0);
        // Gradescope copies run_autograder to /autograder/ and runs it there.
        fs::copy_file(r + "/source/run_autograder", r + "/run_autograder", fs::copy_options::overwrite_existing);
        return r;
    }();
    return root;
}

}  // namespace

TEST_CASE("the Gradescope bundle in Gradescope's layout: setup.sh builds once, run_autograder grades each submission",
          "[staff][gradescope][slow]") {
    const std::string& root = gradescopeRoot();
    const std::string env = "AUTOGRADER_ROOT=" + root + " ";
    CHECK_FALSE(fs::exists(root + "/source/course/solutions"));
    // The bundle keeps the hidden tests (the release leaves them out).
    const nlohmann::json rubric = rubricAt(root + "/source/course/grader/rubric.json");
    CHECK(pointsOf(rubric, {}) == Approx(pointsOf(rubricAt(source("grader/rubric.json")), {})));
    auto gradeSubmission = [&](const std::string& label) {
        fs::remove_all(root + "/results");
        const cg::test::CommandResult r = cg::test::run(env + root + "/run_autograder");
        INFO(label << ":\n" << r.output.substr(0, 4000));
        CHECK(r.exitCode == 0);
        REQUIRE(fs::exists(root + "/results/results.json"));
        return rubricAt(root + "/results/results.json");
    };

    SECTION("a zipped submission with its files in a folder of its own scores full marks, hidden tests marked hidden") {
        const std::string work = freshDir("staff-gradescope/work");
        copySolutionFiles(work + "/my-project/assignments");
        fs::remove_all(root + "/submission");
        fs::create_directories(root + "/submission");
        const cg::test::CommandResult z = cg::test::run(
            "cd " + work + " && python3 -c \"import shutil; shutil.make_archive('" + root +
            "/submission/handin', 'zip', '.', 'my-project')\"");
        REQUIRE(z.exitCode == 0);
        const nlohmann::json r = gradeSubmission("solution zip");
        double max = 0;
        size_t hidden = 0;
        for (const auto& t : r["tests"]) {
            max += t["max_score"].get<double>();
            if (t["visibility"] == "hidden") ++hidden;
        }
        CHECK(max == Approx(pointsOf(rubric, {})));
        CHECK(hidden >= 1);
        if (cg::test::headlessGl()) CHECK(r["score"].get<double>() == Approx(max));
        CHECK_THAT(r["output"].get<std::string>(), Contains("Unpacked"));
        CHECK(r["extra_data"]["build_seconds"].is_number());
    }
    SECTION("a submission that does not compile scores 0 and shows the compiler's message with the student's path") {
        fs::remove_all(root + "/submission");
        copySolutionFiles(root + "/submission");
        std::ofstream(root + "/submission/a2_brdf/brdf.cpp", std::ios::app) << "\nthis does not compile\n";
        const nlohmann::json r = gradeSubmission("compile error");
        CHECK(r["score"].get<double>() == 0.0);
        REQUIRE(r["tests"].size() == 1);
        CHECK(r["tests"][0]["extra_data"]["result"] == "compile error");
        CHECK_THAT(r["tests"][0]["output"].get<std::string>(), Contains("a2_brdf/brdf.cpp"));
        CHECK(r["tests"][0]["max_score"].get<double>() == Approx(pointsOf(rubric, {})));
    }
    SECTION("an empty submission is graded as the stubs: 0 points, each file named as missing") {
        fs::remove_all(root + "/submission");
        fs::create_directories(root + "/submission");
        const nlohmann::json r = gradeSubmission("empty");
        CHECK(r["score"].get<double>() == 0.0);
        CHECK_THAT(r["output"].get<std::string>(), Contains("Not in your submission"));
        CHECK(r["tests"].size() == rubric["tests"].size());
    }
}

TEST_CASE("the GitHub Classroom workflow is generated from the rubric, and each step passes or fails on its task",
          "[staff][classroom]") {
    const cg::test::CommandResult check = cg::test::run(source("scripts/classroom-workflow.py") + " --check");
    INFO(check.output);
    CHECK(check.exitCode == 0);
    const std::string yml = cg::test::readText(source(".github/workflows/classroom.yml"));
    // Its points are those of the tests students get.
    double sum = 0;
    const std::regex maxScore("max-score: ([0-9.]+)");
    for (auto it = std::sregex_iterator(yml.begin(), yml.end(), maxScore); it != std::sregex_iterator(); ++it) {
        sum += std::stod((*it)[1]);
    }
    CHECK(sum == Approx(pointsOf(rubricAt(source("grader/rubric.json")), {"hidden"})));
    // Every runner has its step and its _RESULTS variable.
    std::smatch m;
    REQUIRE(std::regex_search(yml, m, std::regex("runners: ([a-z0-9,-]+)")));
    std::istringstream runners(m[1].str());
    size_t count = 0;
    for (std::string id; std::getline(runners, id, ',');) {
        INFO(id);
        CHECK_THAT(yml, Contains("id: " + id + "\n"));
        std::string upper = id;
        for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        CHECK_THAT(yml, Contains(upper + "_RESULTS: \"${{steps." + id + ".outputs.result}}\""));
        ++count;
    }
    CHECK(count >= 30);
    // A step's command: exit 0 when the task's tests all pass, 1 when one loses points.
    const std::string grade = cg::test::program("cg-grade") + " --no-colour --only A1T2 --fail-if-lost --report-dir " +
                              cg::test::tempDir("staff-classroom");
    CHECK(cg::test::run(grade + " --impl solution").exitCode == 0);
    CHECK(cg::test::run(grade + " --impl stubs").exitCode == 1);
}

TEST_CASE("grade-class.sh grades one job per submission, and one that does not compile costs only its student",
          "[staff][class][slow]") {
    const std::string subs = freshDir("staff-class/submissions");
    copySolutionFiles(subs + "/alice");
    fs::create_directories(subs + "/bob");  // nothing handed in: the stubs
    copySolutionFiles(subs + "/carol");
    std::ofstream(subs + "/carol/a1_vectors/vectors.cpp", std::ios::app) << "\nnot C++\n";
    const std::string out = freshDir("staff-class/out");
    // This build's own programs (CG_CLASS_PREBUILT): the script's jobs are the point here,
    // and building the grader again is what the release and Gradescope tests prove.
    const cg::test::CommandResult r =
        cg::test::run("CG_CLASS_BUILD=" + cg::test::shellQuote(CG_TEST_BINARY_DIR) + " CG_CLASS_PREBUILT=1 " +
                      source("scripts/grade-class.sh") + " " + subs + " " + out + " -j 2 --only A1,A2T1");
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    CHECK_THAT(r.output, Contains("submissions per minute"));
    const std::string csv = cg::test::readText(out + "/scores.csv");
    INFO(csv);
    CHECK_THAT(csv, StartsWith("student,score,max_score,tests_passed,status\n"));
    CHECK(std::regex_search(csv, std::regex("\nbob,0,[0-9.]+,0/[0-9]+,graded")));
    CHECK(std::regex_search(csv, std::regex("\ncarol,0,,0,compile error")));
    CHECK_THAT(cg::test::readText(out + "/carol/compile-errors.txt"), Contains("vectors.cpp"));
    if (cg::test::headlessGl()) {
        std::smatch m;
        REQUIRE(std::regex_search(csv, m, std::regex("\nalice,([0-9.]+),([0-9.]+),")));
        CHECK(m[1] == m[2]);
    }
    CHECK(fs::exists(out + "/alice/index.html"));
}

namespace {

// grade-class.sh's progress lines, "[k/n] student ...", in the order printed.
struct Progress {
    int k, n;
    std::string student, line;
};
std::vector<Progress> progressLines(const std::string& output) {
    std::vector<Progress> lines;
    const std::regex line(R"((^|\n)\[([0-9]+)/([0-9]+)\] ([^ ]+) [^\n]*)");
    for (auto it = std::sregex_iterator(output.begin(), output.end(), line); it != std::sregex_iterator(); ++it) {
        lines.push_back({std::stoi((*it)[2]), std::stoi((*it)[3]), (*it)[4], (*it)[0]});
    }
    return lines;
}

// Counted 1..n in order, n the number to grade, each naming one of `students` once,
// with an ETA on all but the last.
void checkProgress(const std::vector<Progress>& lines, const std::set<std::string>& students) {
    REQUIRE(lines.size() == students.size());
    std::set<std::string> seen;
    for (size_t i = 0; i < lines.size(); ++i) {
        INFO(lines[i].line);
        CHECK(lines[i].k == int(i) + 1);
        CHECK(lines[i].n == int(students.size()));
        CHECK(students.count(lines[i].student) == 1);
        CHECK(seen.insert(lines[i].student).second);
        CHECK_THAT(lines[i].line, Contains("); elapsed "));
        CHECK((lines[i].line.find(", ETA ") != std::string::npos) == (i + 1 < lines.size()));
    }
}

struct Stamp {
    ino_t inode;
    std::int64_t mtime;
    bool operator==(const Stamp& o) const { return inode == o.inode && mtime == o.mtime; }
};
Stamp stampOf(const std::string& path) {
    struct stat st {};
    REQUIRE(stat(path.c_str(), &st) == 0);
    return {st.st_ino, std::int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec};
}

}  // namespace

TEST_CASE("grade-class.sh prints a line per student, resumes after SIGTERM without regrading the finished, "
          "regrades a changed submission, and --fresh regrades all",
          "[staff][class][slow]") {
    // Names of their own: the other class test stages its students in the same build's class/.
    const std::string subs = freshDir("staff-class-resume/submissions");
    copySolutionFiles(subs + "/dana");
    fs::create_directories(subs + "/erin");  // the stubs
    copySolutionFiles(subs + "/finn");
    const std::string out = freshDir("staff-class-resume/out");
    const std::string log = freshDir("staff-class-resume/log") + "/first.log";
    const std::string command = "CG_CLASS_BUILD=" + cg::test::shellQuote(CG_TEST_BINARY_DIR) + " CG_CLASS_PREBUILT=1 " +
                                source("scripts/grade-class.sh") + " " + subs + " " + out + " -j 1 --only A1T2";
    const std::vector<std::string> students = {"dana", "erin", "finn"};
    auto finished = [&] {
        std::set<std::string> done;
        for (const std::string& s : students) {
            if (fs::exists(out + "/" + s + "/.inputs.sha256")) done.insert(s);
        }
        return done;
    };

    // 1. The first run, stopped by SIGTERM once its first student has a finished report.
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        execl("/bin/bash", "bash", "-c", ("exec env " + command + " >" + cg::test::shellQuote(log) + " 2>&1").c_str(),
              static_cast<char*>(nullptr));
        _exit(127);
    }
    int status = 0;
    bool exited = false;
    while (finished().empty()) {
        if (waitpid(pid, &status, WNOHANG) == pid) {
            exited = true;
            break;
        }
        usleep(20000);
    }
    if (!exited) {
        kill(pid, SIGTERM);
        REQUIRE(waitpid(pid, &status, 0) == pid);
    }
    const std::string first = cg::test::readText(log);
    INFO(first);
    REQUIRE_FALSE(exited);  // it ran to the end before any report was finished: a script error
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 143);
    CHECK_THAT(first, Contains("interrupted") && Contains("run the same command again"));
    CHECK_FALSE(fs::exists(out + "/.tmp"));  // nothing half done left behind
    const std::set<std::string> done = finished();
    REQUIRE(done.size() < students.size());  // -j 1: the next student was still being graded
    REQUIRE(done.count("dana") == 1);        // in the order of their folders
    const Stamp dana = stampOf(out + "/dana/results.json");
    const Stamp danaDir = stampOf(out + "/dana");

    // 2. The same command again: only the others are graded, dana's report untouched.
    std::set<std::string> rest;
    for (const std::string& s : students) {
        if (!done.count(s)) rest.insert(s);
    }
    cg::test::CommandResult r = cg::test::run(command);
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    CHECK_THAT(r.output, Contains("resuming: " + std::to_string(done.size()) + " of 3 already graded (unchanged), " +
                                  std::to_string(rest.size()) + " to grade"));
    checkProgress(progressLines(r.output), rest);
    CHECK(stampOf(out + "/dana/results.json") == dana);
    CHECK(stampOf(out + "/dana") == danaDir);
    CHECK(finished().size() == students.size());
    const std::string csv = cg::test::readText(out + "/scores.csv");
    // The solutions full marks, the stubs none, whoever graded them.
    CHECK(std::regex_match(csv, std::regex("student,score,max_score,tests_passed,status\n"
                                           "dana,([0-9.]+),\\1,([0-9]+)/\\2,graded\n"
                                           "erin,0,\\1,0/\\2,graded\n"
                                           "finn,\\1,\\1,\\2/\\2,graded\n")));

    // 3. A changed submission is graded again, and only it.
    std::ofstream(subs + "/finn/a1_vectors/vectors.cpp", std::ios::app) << "\n// handed in again\n";
    r = cg::test::run(command);
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    CHECK_THAT(r.output, Contains("resuming: 2 of 3 already graded (unchanged), 1 to grade"));
    checkProgress(progressLines(r.output), {"finn"});
    CHECK(stampOf(out + "/dana/results.json") == dana);

    // 4. --fresh grades everyone again.
    r = cg::test::run(command + " --fresh");
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    CHECK_THAT(r.output, !Contains("resuming"));
    checkProgress(progressLines(r.output), {"dana", "erin", "finn"});
    CHECK_FALSE(stampOf(out + "/dana/results.json") == dana);
    CHECK(cg::test::readText(out + "/scores.csv") == csv);
}
