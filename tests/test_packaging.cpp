// Staging a submission (scripts/gradescope/stage_submission.py) against crafted ones:
// zip bombs, too many entries, paths out of the zip, links and special files where a
// student file should be, huge or binary files. Each is refused by name, costs only
// the files it touches (the stub stands in), and the script ends quickly with exit 0.
// Also: run_autograder writes a results.json when staging or building fails.
#include "test_support.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <sys/sysmacros.h>

using Catch::Matchers::Contains;

namespace {

namespace fs = std::filesystem;

std::string source(const std::string& rel) { return cg::test::sourcePath(rel); }

// A student's own version of a file: recognisably not the stub.
std::string mine(const std::string& rel) { return "// the student's own " + rel + "\n"; }

// A folder for one case: sub/ is the submission, stage/ and report.json what it gives.
struct Case {
    std::string dir, sub, stage, report;
    explicit Case(const std::string& name)
        : dir(cg::test::tempDir("packaging-" + name)), sub(dir + "/sub"), stage(dir + "/stage"),
          report(dir + "/report.json") {
        fs::create_directories(sub);
    }
    void put(const std::string& rel, const std::string& text) const { cg::test::writeText(sub + "/" + rel, text); }
    // Runs python3 with `code` in the case's folder (to write zips, sockets, ...).
    void python(const std::string& code) const {
        cg::test::writeText(dir + "/make.py", code);
        const cg::test::CommandResult r = cg::test::run("cd " + cg::test::shellQuote(dir) + " && python3 make.py");
        INFO(r.output);
        REQUIRE(r.exitCode == 0);
    }
};

struct Staged {
    int exitCode = -1;
    std::string output;
    double seconds = 0;
    nlohmann::json report;
    std::string notes;  // one per line
    const Case* c = nullptr;

    bool isStub(const std::string& rel) const {
        return cg::test::readText(c->stage + "/" + rel) == cg::test::readText(source("assignments/" + rel));
    }
    bool isMine(const std::string& rel) const { return cg::test::readText(c->stage + "/" + rel) == mine(rel); }
    std::string how(const std::string& rel) const { return report["files"].value(rel, std::string("?")); }
};

// Stages the case's submission; a timeout stops a script that hangs (on a FIFO, say).
Staged stage(const Case& c, const std::string& options = "") {
    Staged s;
    s.c = &c;
    const auto start = std::chrono::steady_clock::now();
    const cg::test::CommandResult r = cg::test::run(
        "timeout -k 5 60 python3 " + cg::test::shellQuote(source("scripts/gradescope/stage_submission.py")) +
        " " + cg::test::shellQuote(c.sub) + " " + cg::test::shellQuote(CG_TEST_SOURCE_DIR) + " " +
        cg::test::shellQuote(c.stage) + " " + cg::test::shellQuote(c.report) + " " + options);
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    s.exitCode = r.exitCode;
    s.output = r.output;
    if (fs::exists(c.report)) {
        s.report = nlohmann::json::parse(cg::test::readText(c.report));
        for (const auto& n : s.report["notes"]) s.notes += n.get<std::string>() + "\n";
    }
    return s;
}

// What every case checks: exit 0, quickly, a report, and every student file staged.
void checkStaged(const Staged& s) {
    INFO(s.output);
    CHECK(s.exitCode == 0);
    CHECK(s.seconds < 30);
    REQUIRE(s.report.contains("files"));
    for (const std::string& rel : cg::test::studentFiles()) {
        INFO(rel);
        CHECK(fs::is_regular_file(s.c->stage + "/" + rel));
        CHECK(s.report["files"].contains(rel));
    }
}

// A Python string literal (a JSON string is one).
std::string py(const std::string& s) { return nlohmann::json(s).dump(); }

// A zip of `entries` (name, text) written by python's zipfile.
std::string zipScript(const std::string& zip, const std::vector<std::pair<std::string, std::string>>& entries,
                      const std::string& more = "") {
    std::string code = "import zipfile, stat\nz = zipfile.ZipFile(" + py(zip) + ", 'w', zipfile.ZIP_DEFLATED)\n";
    for (const auto& [name, text] : entries) code += "z.writestr(" + py(name) + ", " + py(text) + ")\n";
    return code + more + "z.close()\n";
}

}  // namespace

TEST_CASE("packaging: a good submission in a subfolder is staged as before", "[packaging]") {
    const Case c("subfolder");
    for (const std::string& rel : cg::test::studentFiles()) c.put("my-project/assignments/" + rel, mine(rel));
    c.put("my-project/assignments/include/cg/extra.h", "// not a student file: never taken\n");
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    for (const std::string& rel : cg::test::studentFiles()) {
        CHECK(s.isMine(rel));
        CHECK(s.how(rel) == "submitted");
    }
    CHECK_FALSE(fs::exists(c.stage + "/include"));
    CHECK_THAT(s.notes, Contains("Your files were found in the folder my-project/assignments/ of your submission."));
}

TEST_CASE("packaging: a good zipped submission is unpacked and staged as before", "[packaging]") {
    const Case c("zipped");
    std::vector<std::pair<std::string, std::string>> entries;
    for (const std::string& rel : cg::test::studentFiles()) entries.emplace_back("handin/" + rel, mine(rel));
    entries.emplace_back("handin/README.txt", "not a student file\n");
    c.python(zipScript(c.sub + "/handin.zip", entries));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    for (const std::string& rel : cg::test::studentFiles()) CHECK(s.isMine(rel));
    CHECK_THAT(s.notes, Contains("Unpacked handin.zip."));
    // Only what could be a student file is unpacked.
    CHECK_FALSE(fs::exists(c.stage + ".unzipped/handin.zip/handin/README.txt"));
}

TEST_CASE("packaging: loose files are taken by their names", "[packaging]") {
    const Case c("loose");
    c.put("vectors.cpp", mine("a1_vectors/vectors.cpp"));
    c.put("stuff/brdf.glsl", mine("shaders/brdf.glsl"));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    CHECK(s.isMine("a1_vectors/vectors.cpp"));
    CHECK(s.isMine("shaders/brdf.glsl"));
    CHECK(s.isStub("a2_brdf/brdf.cpp"));
    CHECK_THAT(s.notes, Contains("a1_vectors/vectors.cpp: taken from vectors.cpp"));
    CHECK_THAT(s.notes, Contains("Not in your submission"));
}

TEST_CASE("packaging: a zip bomb (1 GiB of zeros in 1 MB) is not unpacked, and the rest is graded", "[packaging]") {
    const Case c("bomb");
    // Streamed into the zip a MiB at a time: the test never holds the gigabyte.
    c.python("import zipfile\n"
             "with zipfile.ZipFile('sub/submission.zip', 'w', zipfile.ZIP_DEFLATED, compresslevel=9) as z:\n"
             "    z.writestr('a1_vectors/vectors.cpp', 'int stolen;\\n')\n"
             "    with z.open('a1_vectors/zeros.bin', 'w') as f:\n"
             "        chunk = bytes(1 << 20)\n"
             "        for _ in range(1024): f.write(chunk)\n");
    CHECK(fs::file_size(c.sub + "/submission.zip") < (4u << 20));
    c.put("brdf.cpp", mine("a2_brdf/brdf.cpp"));  // loose, beside the zip
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    WARN("refusing the zip bomb took " << s.seconds << " s");
    CHECK(s.seconds < 10);
    CHECK_THAT(s.notes, Contains("submission.zip: more than 64 MiB unpacked: not unpacked; submit the source files only"));
    CHECK(s.isStub("a1_vectors/vectors.cpp"));
    CHECK(s.isMine("a2_brdf/brdf.cpp"));
    // Nothing of it was written.
    CHECK_FALSE(fs::exists(c.stage + ".unzipped/submission.zip"));
}

TEST_CASE("packaging: a zip whose headers lie about its sizes is cut off by the byte count", "[packaging]") {
    const Case c("lying");
    // 100 MiB of zeros named like a student file, whose central directory claims 100
    // bytes: the script must count what it unpacks, not believe the header.
    c.python("import zipfile, struct\n"
             "with zipfile.ZipFile('sub/lies.zip', 'w', zipfile.ZIP_DEFLATED) as z:\n"
             "    with z.open('shaders/brdf.glsl', 'w') as f:\n"
             "        for _ in range(100): f.write(bytes(1 << 20))\n"
             "data = bytearray(open('sub/lies.zip', 'rb').read())\n"
             "cd = data.rfind(b'PK\\x01\\x02')\n"
             "struct.pack_into('<I', data, cd + 24, 100)\n"  // the uncompressed size
             "lh = data.find(b'PK\\x03\\x04')\n"
             "struct.pack_into('<I', data, lh + 22, 100)\n"
             "open('sub/lies.zip', 'wb').write(data)\n");
    c.put("vectors.cpp", mine("a1_vectors/vectors.cpp"));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    CHECK(s.seconds < 20);
    CHECK_THAT(s.notes, Contains("lies.zip: "));
    CHECK(s.isStub("shaders/brdf.glsl"));
    CHECK(s.isMine("a1_vectors/vectors.cpp"));
    // At most the cap was ever on disk.
    if (fs::exists(c.stage + ".unzipped/lies.zip/shaders/brdf.glsl"))
        CHECK(fs::file_size(c.stage + ".unzipped/lies.zip/shaders/brdf.glsl") <= (16u << 20));
}

TEST_CASE("packaging: a zip of too many entries is not unpacked", "[packaging]") {
    const Case c("entries");
    c.python(zipScript(c.sub + "/many.zip", {{"a1_vectors/vectors.cpp", "int stolen;\n"}},
                       "for i in range(10001): z.writestr('junk/%d.txt' % i, '')\n"));
    c.put("brdf.cpp", mine("a2_brdf/brdf.cpp"));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    CHECK_THAT(s.notes, Contains("many.zip: more than 10000 entries: not unpacked; submit the source files only"));
    CHECK(s.isStub("a1_vectors/vectors.cpp"));
    CHECK(s.isMine("a2_brdf/brdf.cpp"));
    // The cap is an option.
    const Staged more = stage(c, "--max-entries 20000");
    CHECK(more.exitCode == 0);
    CHECK(cg::test::readText(c.stage + "/a1_vectors/vectors.cpp") == "int stolen;\n");
}

TEST_CASE("packaging: a zip compressed too many times is not unpacked, though under the size cap", "[packaging]") {
    const Case c("ratio");
    c.python(zipScript(c.sub + "/dense.zip", {{"a1_vectors/vectors.cpp", "int stolen;\n"}},
                       "z.writestr('padding.bin', bytes(32 << 20))\n"));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    CHECK_THAT(s.notes, Contains("dense.zip: compressed more than 100 times (a zip bomb?): not unpacked"));
    CHECK(s.isStub("a1_vectors/vectors.cpp"));
    // The environment sets the caps too.
    const cg::test::CommandResult help =
        cg::test::run("python3 " + cg::test::shellQuote(source("scripts/gradescope/stage_submission.py")) + " --help");
    CHECK_THAT(help.output, Contains("CG_STAGE_MAX_RATIO"));
    const cg::test::CommandResult loose = cg::test::run(
        "CG_STAGE_MAX_RATIO=100000 python3 " + cg::test::shellQuote(source("scripts/gradescope/stage_submission.py")) + " " +
        cg::test::shellQuote(c.sub) + " " + cg::test::shellQuote(CG_TEST_SOURCE_DIR) + " " + cg::test::shellQuote(c.stage) + " " + cg::test::shellQuote(c.report));
    CHECK(loose.exitCode == 0);
    CHECK(cg::test::readText(c.stage + "/a1_vectors/vectors.cpp") == "int stolen;\n");
}

TEST_CASE("packaging: zip entries with .. or absolute paths, and links in a zip, are refused by name",
          "[packaging]") {
    const Case c("traversal");
    const std::string outside = c.dir + "/escaped";
    c.python(zipScript(c.sub + "/evil.zip",
                       {{"a1_vectors/vectors.cpp", mine("a1_vectors/vectors.cpp")},
                        {"../../escaped/a2_brdf/brdf.cpp", "int evil;\n"},
                        {outside + "/shaders/brdf.glsl", "evil\n"}},
                       "i = zipfile.ZipInfo('shaders/flat.vert')\n"
                       "i.external_attr = (stat.S_IFLNK | 0o777) << 16\n"
                       "z.writestr(i, " + py(source("solutions/shaders/flat.vert")) + ")\n"));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    CHECK_THAT(s.notes, Contains("evil.zip: ../../escaped/a2_brdf/brdf.cpp: a path that climbs out of the zip (..): not unpacked"));
    CHECK_THAT(s.notes, Contains("evil.zip: " + outside + "/shaders/brdf.glsl: an absolute path in the zip: not unpacked"));
    CHECK_THAT(s.notes, Contains("evil.zip: shaders/flat.vert: a symbolic link in the zip: not unpacked"));
    CHECK(s.isMine("a1_vectors/vectors.cpp"));
    CHECK(s.isStub("a2_brdf/brdf.cpp"));
    CHECK(s.isStub("shaders/brdf.glsl"));
    CHECK(s.isStub("shaders/flat.vert"));
    CHECK_FALSE(fs::exists(outside));
    // Not a link on disk either.
    CHECK_FALSE(fs::is_symlink(c.stage + ".unzipped/evil.zip/shaders/flat.vert"));
}

TEST_CASE("packaging: a FIFO named like a student file is never opened, and nothing hangs", "[packaging]") {
    const Case c("fifo");
    fs::create_directories(c.sub + "/a1_vectors");
    REQUIRE(mkfifo((c.sub + "/a1_vectors/vectors.cpp").c_str(), 0644) == 0);
    REQUIRE(mkfifo((c.sub + "/brdf.glsl").c_str(), 0644) == 0);  // loose, by name
    c.put("a2_brdf/brdf.cpp", mine("a2_brdf/brdf.cpp"));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    CHECK(s.seconds < 20);
    CHECK_THAT(s.notes, Contains("a1_vectors/vectors.cpp: a FIFO (named pipe), not a file: ignored; submit the file itself"));
    CHECK_THAT(s.notes, Contains("brdf.glsl: a FIFO (named pipe), not a file: ignored"));
    CHECK(s.isStub("a1_vectors/vectors.cpp"));
    CHECK(s.isStub("shaders/brdf.glsl"));
    CHECK(s.isMine("a2_brdf/brdf.cpp"));
    CHECK_THAT(s.how("a1_vectors/vectors.cpp"), Contains("missing: the stub (refused"));
    // A refused file is not also listed as simply missing.
    CHECK_THAT(s.notes, !Contains("Not in your submission (graded as the untouched stubs, so their tests score 0): a1_vectors"));
}

TEST_CASE("packaging: a symlinked student file is not followed", "[packaging]") {
    const Case c("link-file");
    // Stand-ins for the grader's solutions, beside the submission.
    cg::test::writeText(c.dir + "/solutions/shaders/brdf.glsl", "// the solution: must never be staged\n");
    fs::create_directories(c.sub + "/shaders");
    fs::create_symlink(c.dir + "/solutions/shaders/brdf.glsl", c.sub + "/shaders/brdf.glsl");
    c.put("a2_brdf/brdf.cpp", mine("a2_brdf/brdf.cpp"));
    c.put("shaders/phong.frag", mine("shaders/phong.frag"));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    CHECK_THAT(s.notes, Contains("shaders/brdf.glsl: a symbolic link, not a file: ignored; submit the file itself"));
    CHECK(s.isStub("shaders/brdf.glsl"));
    CHECK(s.isMine("a2_brdf/brdf.cpp"));
    CHECK(s.isMine("shaders/phong.frag"));
}

TEST_CASE("packaging: a symlinked folder pointing at solutions/ is not followed", "[packaging]") {
    const Case c("link-folder");
    cg::test::writeText(c.dir + "/solutions/a1_vectors/vectors.cpp", "// the solution: must never be staged\n");
    cg::test::writeText(c.dir + "/solutions/a3_shading/shading.cpp", "// the solution: must never be staged\n");
    fs::create_directory_symlink(c.dir + "/solutions/a1_vectors", c.sub + "/a1_vectors");
    // A link as the extra top folder, holding the whole layout, is refused the same way.
    fs::create_directory_symlink(c.dir + "/solutions", c.sub + "/backup");
    c.put("a2_brdf/brdf.cpp", mine("a2_brdf/brdf.cpp"));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    CHECK_THAT(s.notes, Contains("a1_vectors: a symbolic link, not a folder: ignored; submit the files themselves"));
    CHECK_THAT(s.notes, Contains("backup: a symbolic link, not a folder: ignored"));
    CHECK(s.isStub("a1_vectors/vectors.cpp"));
    CHECK(s.isStub("a3_shading/shading.cpp"));  // not taken by name from behind the link
    CHECK(s.isMine("a2_brdf/brdf.cpp"));
    CHECK_THAT(s.output, !Contains("must never be staged"));
}

TEST_CASE("packaging: a socket or a device named like a student file is never opened", "[packaging]") {
    const Case c("special");
    fs::create_directories(c.sub + "/shaders");
    c.python("import os, socket\nos.chdir('sub/shaders')\ns = socket.socket(socket.AF_UNIX)\ns.bind('phong.frag')\n");
    // /dev/zero's numbers: read, it would never end. Only root may make one.
    const bool device = mknod((c.sub + "/shaders/gouraud.frag").c_str(), S_IFCHR | 0644, makedev(1, 5)) == 0;
    c.put("shaders/flat.frag", mine("shaders/flat.frag"));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    CHECK(s.seconds < 20);
    CHECK_THAT(s.notes, Contains("shaders/phong.frag: a socket, not a file: ignored; submit the file itself"));
    CHECK(s.isStub("shaders/phong.frag"));
    if (device) {
        CHECK_THAT(s.notes, Contains("shaders/gouraud.frag: a device, not a file: ignored"));
        CHECK(s.isStub("shaders/gouraud.frag"));
    } else {
        WARN("mknod is not allowed here (not root): the device case is left out");
    }
    CHECK(s.isMine("shaders/flat.frag"));
}

TEST_CASE("packaging: a huge student file, or one that is not text, is refused by name", "[packaging]") {
    const Case c("huge");
    c.put("a3_shading/shading.cpp", std::string(2 << 20, 'x'));
    c.put("shaders/shading.glsl", std::string("void main() {}\n\0\0\0binary", 24));
    c.put("a1_vectors/vectors.cpp", mine("a1_vectors/vectors.cpp"));
    const Staged s = stage(c);
    checkStaged(s);
    INFO(s.notes);
    CHECK_THAT(s.notes, Contains("a3_shading/shading.cpp: more than 1 MiB: ignored; submit the source file only"));
    CHECK_THAT(s.notes, Contains("shaders/shading.glsl: not text (it holds NUL bytes): ignored"));
    CHECK(s.isStub("a3_shading/shading.cpp"));
    CHECK(s.isStub("shaders/shading.glsl"));
    CHECK(s.isMine("a1_vectors/vectors.cpp"));
    // A larger cap takes it.
    const Staged more = stage(c, "--max-file 4M");
    CHECK(more.exitCode == 0);
    CHECK(fs::file_size(c.stage + "/a3_shading/shading.cpp") == (2u << 20));
}

TEST_CASE("packaging: the caps' defaults are in --help, and a bad cap is a usage error", "[packaging]") {
    const std::string script = "python3 " + cg::test::shellQuote(source("scripts/gradescope/stage_submission.py"));
    const cg::test::CommandResult help = cg::test::run(script + " --help");
    CHECK(help.exitCode == 0);
    for (const char* s : {"--max-unpacked  CG_STAGE_MAX_UNPACKED  64M", "--max-entry     CG_STAGE_MAX_ENTRY     16M",
                          "--max-entries   CG_STAGE_MAX_ENTRIES   10000", "--max-ratio     CG_STAGE_MAX_RATIO     100",
                          "--max-file      CG_STAGE_MAX_FILE      1M", "--max-scan      CG_STAGE_MAX_SCAN      20000"}) {
        CHECK_THAT(help.output, Contains(s));
    }
    const Case c("bad-cap");
    const cg::test::CommandResult bad = cg::test::run("CG_STAGE_MAX_UNPACKED=lots " + script + " " + cg::test::shellQuote(c.sub) +
                                                      " " + cg::test::shellQuote(CG_TEST_SOURCE_DIR) + " " + cg::test::shellQuote(c.stage) + " " +
                                                      cg::test::shellQuote(c.report));
    CHECK(bad.exitCode == 2);
    CHECK_THAT(bad.output, Contains("CG_STAGE_MAX_UNPACKED"));
}

namespace {

// run_autograder on a submission, with a build folder of its own and no Gradescope
// layout; returns its results.json.
nlohmann::json autograde(const Case& c, const std::string& env, const std::string& sourceTree, std::string& output) {
    const std::string build = c.dir + "/build";
    fs::remove_all(build);
    fs::create_directories(build);
    const std::string results = c.dir + "/results/results.json";
    const cg::test::CommandResult r = cg::test::run(
        "cd " + cg::test::shellQuote(c.dir) + " && " + env + " AUTOGRADER_ROOT=" + cg::test::shellQuote(c.dir) + " CG_GRADER_SOURCE=" +
        cg::test::shellQuote(sourceTree) + " CG_GRADER_BUILD=" + cg::test::shellQuote(build) + " CG_GRADER_SUBMISSION=" + cg::test::shellQuote(c.sub) +
        " CG_GRADER_RESULTS=" + cg::test::shellQuote(results) + " timeout -k 5 100 " +
        cg::test::shellQuote(source("scripts/gradescope/run_autograder")));
    output = r.output;
    INFO(output);
    CHECK(r.exitCode == 0);
    REQUIRE(fs::exists(results));
    const nlohmann::json doc = nlohmann::json::parse(cg::test::readText(results));
    CHECK(doc["score"] == 0);
    REQUIRE(doc["tests"].size() == 1);
    CHECK(doc["tests"][0]["status"] == "failed");
    CHECK(doc["output"].is_string());
    return doc;
}

}  // namespace

TEST_CASE("packaging: run_autograder writes results.json when staging fails", "[packaging][autograder]") {
    const Case c("autograder-stage");
    c.put("a1_vectors/vectors.cpp", mine("a1_vectors/vectors.cpp"));
    std::string output;
    SECTION("the staging script stops with an error: the course's side") {
        const nlohmann::json doc = autograde(c, "CG_STAGE_MAX_ENTRIES=bogus", CG_TEST_SOURCE_DIR, output);
        INFO(output);
        CHECK(doc["tests"][0]["extra_data"]["result"] == "grader error");
        CHECK_THAT(doc["output"].get<std::string>(), Contains("could not read your submission"));
        CHECK_THAT(doc["output"].get<std::string>(), Contains("a problem on the course's side"));
        CHECK_THAT(doc["output"].get<std::string>(), Contains("CG_STAGE_MAX_ENTRIES"));  // the reason
    }
    SECTION("the staging runs out of time: said so, not blamed on the course") {
        const nlohmann::json doc = autograde(c, "CG_GRADER_STAGE_TIMEOUT=0.01", CG_TEST_SOURCE_DIR, output);
        INFO(output);
        CHECK(doc["tests"][0]["extra_data"]["result"] == "submission error");
        CHECK_THAT(doc["output"].get<std::string>(), Contains("could not read your submission in 0.01 s"));
        CHECK_THAT(doc["output"].get<std::string>(), !Contains("a problem on the course's side"));
    }
}

TEST_CASE("packaging: run_autograder writes results.json, with the staging's notes, when the grader cannot build",
          "[packaging][autograder]") {
    const Case c("autograder-build");
    // A grader tree with assignments/ only: staging works, configuring fails at once.
    const std::string tree = c.dir + "/course";
    fs::create_directories(tree);
    fs::copy(source("assignments"), tree + "/assignments", fs::copy_options::recursive);
    cg::test::writeText(c.dir + "/solutions/a1_vectors/vectors.cpp", "// the solution\n");
    fs::create_directory_symlink(c.dir + "/solutions/a1_vectors", c.sub + "/a1_vectors");
    c.put("a2_brdf/brdf.cpp", mine("a2_brdf/brdf.cpp"));
    std::string output;
    const nlohmann::json doc = autograde(c, "", tree, output);
    INFO(output);
    CHECK(doc["tests"][0]["extra_data"]["result"] == "grader error");
    const std::string text = doc["output"].get<std::string>();
    CHECK_THAT(text, Contains("The autograder failed to build"));
    CHECK_THAT(text, Contains("a1_vectors: a symbolic link, not a folder: ignored; submit the files themselves"));
    CHECK(doc["extra_data"]["files"]["a2_brdf/brdf.cpp"] == "submitted");
    CHECK_THAT(doc["extra_data"]["files"]["a1_vectors/vectors.cpp"].get<std::string>(), Contains("the stub"));
}
