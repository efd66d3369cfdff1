// Bad input gets a clear error that names the file, the line and what to do, and loses
// nothing else:
// - the OBJ files of Debian's assimp-testmodels, invalid and edge cases included;
// - the fuzzers' seeds and what the fuzzers found (tests/fuzz, tests/cmake/bad_inputs.cmake);
// - damaged references, scenes, meshes and rubrics, through cg-grade's command line as
//   CI runs it: each costs its own test, and the others in the same rubric still pass.
#include "test_support.h"

#include <catch2/catch.hpp>

#include "cg/error.h"
#include "cg/image.h"
#include "cg/mesh.h"
#include "cg/scene.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace fs = std::filesystem;

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What Mesh promises, as plain checks: the reason it is broken, or "" when it is not.
std::string meshProblem(const cg::Mesh& mesh) {
    const size_t n = mesh.positions.size();
    if (mesh.triangles.empty()) return "no triangles";
    if (mesh.normals.size() != n) return "not one normal per position";
    if (!mesh.texcoords.empty() && mesh.texcoords.size() != n) return "texcoords neither empty nor one per position";
    for (const glm::uvec3& t : mesh.triangles) {
        if (t.x >= n || t.y >= n || t.z >= n) return "a triangle index out of range";
    }
    for (const glm::vec3& p : mesh.positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return "a position that is not finite";
    }
    for (const glm::vec3& v : mesh.normals) {
        const double length = std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z);
        if (!std::isfinite(length) || std::fabs(length - 1.0) > 1e-4) return "a normal that is not a finite unit vector";
    }
    return "";
}

// "<file>:<line>: ..." -> line, "<file>: ..." -> 0, anything else -> -1.
int lineOf(const std::string& message, const std::string& file) {
    if (message.rfind(file + ":", 0) != 0) return -1;
    const std::string rest = message.substr(file.size() + 1);
    std::smatch m;
    if (std::regex_search(rest, m, std::regex("^(\\d+): ")) && m.position(0) == 0) return std::stoi(m[1]);
    return rest.rfind(" ", 0) == 0 ? 0 : -1;
}

bool isRoot() { return geteuid() == 0; }

bool packageInstalled(const std::string& package) {
    const cg::test::CommandResult r = cg::test::run("dpkg-query -W -f='${Status}' " + package);
    return r.exitCode == 0 && r.output.find("install ok installed") != std::string::npos;
}

std::string corpusDir(const std::string& target) {
    return cg::test::sourcePath("tests/fuzz/corpus/" + target);
}

std::vector<std::string> filesIn(const std::string& dir) {
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.is_regular_file()) files.push_back(entry.path().string());
    }
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace

// ---------------------------------------------------------------------------------
// The assimp corpus

TEST_CASE("assimp corpus: every OBJ file of assimp-testmodels loads as a valid mesh or is refused by file and line",
          "[bad_inputs][assimp]") {
    const std::string package = "assimp-testmodels";
    if (!packageInstalled(package)) {
        if (!isRoot()) {
            WARN("skipped: " << package << " is not installed; install it with `sudo apt-get install -y " << package
                             << "` and run this test again");
            return;
        }
        const cg::test::CommandResult install =
            cg::test::run("DEBIAN_FRONTEND=noninteractive timeout 600 apt-get install -y -q -o DPkg::Lock::Timeout=60 " +
                          package);
        if (install.exitCode != 0 || !packageInstalled(package)) {
            WARN("skipped: " << package << " is not installed and `apt-get install -y " << package
                             << "` failed (no network or no package lists?); run `apt-get update && apt-get install -y "
                             << package << "` as root and run this test again. apt-get said:\n"
                             << install.output.substr(install.output.size() > 2000 ? install.output.size() - 2000 : 0));
            return;
        }
    }

    std::vector<std::string> files;
    {
        std::istringstream list(cg::test::run("dpkg -L " + package).output);
        for (std::string line; std::getline(list, line);) {
            std::string lower = line;
            std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
            if (lower.size() > 4 && lower.compare(lower.size() - 4, 4, ".obj") == 0 && fs::is_regular_file(line)) {
                files.push_back(line);
            }
        }
    }
    std::sort(files.begin(), files.end());
    INFO(files.size() << " OBJ files in " << package);
    REQUIRE(files.size() >= 10);

    // What we know of the files of assimp-testmodels 5.2.5: the ones refused, each with
    // the line at fault (0: the whole file) and why; every other one must load. Files a
    // later version adds are held to the general rule only.
    struct Refusal {
        int line;
        const char* says;
    };
    const std::map<std::string, Refusal> refused = {
        {"OBJ/box_UTF16BE.obj", {1, "UTF-16"}},
        {"OBJ/concave_polygon.obj", {77, "not convex"}},
        {"OBJ/space_in_material_name.obj", {77, "not convex"}},  // the same polygon
        {"OBJ/number_formats.obj", {11, "'3.1+e2' is not a number"}},
        {"OBJ/point_cloud.obj", {0, "has no faces"}},
        {"OBJ/testline.obj", {0, "has no faces"}},
        {"OBJ/testpoints.obj", {0, "has no faces"}},
        {"invalid/empty.obj", {0, "is empty"}},
        {"invalid/malformed.obj", {23, "face refers to vertex 12 of 8"}},
        {"invalid/malformed2.obj", {23, "face has 0 vertices"}},
    };
    const std::vector<std::string> mustLoad = {
        "OBJ/WusonOBJ.obj", "OBJ/box.obj", "OBJ/box_longline.obj", "OBJ/box_mat_with_spaces.obj",
        "OBJ/box_without_lineending.obj", "OBJ/cube_mtllib_after_g.obj", "OBJ/cube_usemtl.obj",
        "OBJ/cube_with_vertexcolors.obj", "OBJ/cube_with_vertexcolors_uni.obj", "OBJ/empty_mat.obj",
        "OBJ/multiple_spaces.obj", "OBJ/regr01.obj", "OBJ/regr_3429812.obj", "OBJ/spider.obj", "OBJ/testmixed.obj"};
    auto known = [](const std::string& path, const std::string& key) {
        return path.size() >= key.size() + 1 && path.compare(path.size() - key.size() - 1, key.size() + 1, "/" + key) == 0;
    };

    const auto start = std::chrono::steady_clock::now();
    size_t loaded = 0;
    std::string refusedList;
    for (const std::string& path : files) {
        INFO(path);
        const auto fileStart = std::chrono::steady_clock::now();
        std::string message;
        bool ok = false;
        try {
            const cg::Mesh mesh = cg::loadObj(path);
            CHECK(meshProblem(mesh) == "");
            ok = true;
            ++loaded;
        } catch (const cg::Error& e) {
            message = e.what();
        } catch (const std::exception& e) {
            FAIL_CHECK("threw something other than cg::Error: " << e.what());
            continue;
        }
        CHECK(secondsSince(fileStart) < 5.0);
        if (!ok) {
            INFO(message);
            const int line = lineOf(message, path);
            // Starts with the path, then a line number, or (for the whole file) none.
            CHECK(line >= 0);
            if (line == 0) {
                CHECK_THAT(message, Contains("is empty") || Contains("has no faces") || Contains("cannot") ||
                                        Contains("tinyobjloader"));
            }
            refusedList += "\n  " + message;
        }
        for (const auto& [key, refusal] : refused) {
            if (!known(path, key)) continue;
            CHECK_FALSE(ok);
            CHECK(lineOf(message, path) == refusal.line);
            CHECK_THAT(message, Contains(refusal.says));
        }
        for (const std::string& key : mustLoad) {
            if (known(path, key)) CHECK(ok);
        }
    }
    const double seconds = secondsSince(start);
    CHECK(seconds < 30.0);
    WARN(package << ": " << files.size() << " OBJ files, " << loaded << " loaded, " << files.size() - loaded
                 << " refused, in " << seconds << " s:" << refusedList);
}

// ---------------------------------------------------------------------------------
// The fuzzers' seeds and findings, run as plain tests (also where there is no clang)

TEST_CASE("fuzz corpus: every seed and regression input loads or fails with an error naming its file",
          "[bad_inputs][fuzz]") {
    const std::string emptyDir = cg::test::tempDir("bad-inputs-corpus-empty");
    size_t count = 0;
    for (const std::string& path : filesIn(corpusDir("obj"))) {
        INFO(path);
        const std::string text = cg::test::readText(path);
        try {
            const cg::Mesh mesh = cg::parseObj(text, path);
            CHECK(meshProblem(mesh) == "");
        } catch (const cg::Error& e) {
            CHECK(lineOf(e.what(), path) >= 0);
        }
        ++count;
    }
    for (const std::string& path : filesIn(corpusDir("scene"))) {
        INFO(path);
        try {
            const cg::Scene scene = cg::parseScene(cg::test::readText(path), path, emptyDir);
            CHECK_FALSE(scene.objects.empty());
        } catch (const cg::Error& e) {
            CHECK_THAT(e.what(), StartsWith(path + ":"));
        }
        ++count;
    }
    for (const std::string& path : filesIn(corpusDir("png"))) {
        INFO(path);
        try {
            const cg::Image image = cg::readPng(path);
            CHECK(image.pixels.size() == static_cast<size_t>(image.width) * static_cast<size_t>(image.height));
        } catch (const cg::Error& e) {
            CHECK_THAT(e.what(), StartsWith(path + ": "));
        }
        ++count;
    }
    CHECK(count >= 20);
}

TEST_CASE("fuzz regression: subdivision tags no longer make a 4 KB OBJ take 40 s and 5 GB", "[bad_inputs][fuzz]") {
    // tinyobjloader keeps up to 3 x 8192 values for each 't' line and copies all tags into
    // every later shape: 150 tags and 100 groups were 40 s and 4.9 GB. The tags are now
    // hidden from it (turned into comments, on the same lines).
    std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (int i = 0; i < 150; ++i) text += "t crease 8192/8192/8192\n";
    for (int i = 0; i < 100; ++i) text += "g g" + std::to_string(i) + "\nf 1 2 3\n";
    const auto start = std::chrono::steady_clock::now();
    const cg::Mesh mesh = cg::parseObj(text, "tags.obj");
    CHECK(secondsSince(start) < 2.0);
    CHECK(mesh.triangleCount() == 100);
    CHECK(meshProblem(mesh) == "");
    // Line numbers are those of the file as written.
    CHECK_THAT(cg::test::errorOf([&] { cg::parseObj(text + "f 1 2 9\n", "tags.obj"); }),
               StartsWith("tags.obj:354: ") && Contains("vertex 9 of 3"));
}

TEST_CASE("fuzz regression: a face with thousands of corners is refused by line, not triangulated for minutes",
          "[bad_inputs][fuzz]") {
    // tinyobjloader's ear clipping is quadratic in the corners: 20,000 took 1 s, 100,000 25 s.
    const int corners = 5000;
    std::string text;
    for (int i = 0; i < corners; ++i) {
        const double a = 6.283185307179586 * i / corners;
        text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
    }
    text += "f";
    for (int i = 1; i <= corners; ++i) text += " " + std::to_string(i);
    const auto start = std::chrono::steady_clock::now();
    CHECK_THAT(cg::test::errorOf([&] { cg::parseObj(text + "\n", "ngon.obj"); }),
               StartsWith("ngon.obj:5001: face has 5000 vertices") && Contains("triangulate"));
    CHECK(secondsSince(start) < 1.0);
}

TEST_CASE("fuzz regression: UTF-16 OBJ text is refused as UTF-16", "[bad_inputs][fuzz]") {
    std::string text;
    for (char c : std::string("v 0 0 0\n")) text += std::string(1, '\0') + c;
    CHECK_THAT(cg::test::errorOf([&] { cg::parseObj("\xFE\xFF" + text, "utf16.obj"); }),
               StartsWith("utf16.obj:1: ") && Contains("UTF-16"));
}

TEST_CASE("fuzz regression: a JSON value nested a million deep is quoted in a message without overflowing the stack",
          "[bad_inputs][fuzz]") {
    // Node::describe() used nlohmann's dump(), which recurses once per level.
    const size_t depth = 1000000;
    const std::string deep = std::string(depth, '[') + std::string(depth, ']');
    CHECK_THAT(cg::test::errorOf([&] { cg::parseScene(deep, "deep.json", "."); }),
               StartsWith("deep.json: top level: expected an object, got [[[[") && Contains("..."));
    CHECK_THAT(cg::test::errorOf([&] { cg::parseScene("{\"objects\": [" + deep + "]}", "deep.json", "."); }),
               StartsWith("deep.json: objects[0]: expected an object, got [[[["));
    // Long strings are cut too, and messages stay short.
    const std::string message = cg::test::errorOf(
        [&] { cg::parseScene("{\"objects\": \"" + std::string(1000000, 'x') + "\"}", "long.json", "."); });
    CHECK_THAT(message, StartsWith("long.json: objects: expected an array, got \"xxxx"));
    CHECK(message.size() < 200);
}

TEST_CASE("fuzz regression: a scene naming a folder as its mesh says so, by scene file and key", "[bad_inputs][fuzz]") {
    const std::string dir = cg::test::tempDir("bad-inputs-folder-mesh");
    fs::create_directories(dir + "/sub.obj");
    for (const std::string& mesh : {std::string("\"sub.obj\""), std::string("{\"type\": \"obj\", \"file\": \"\"}")}) {
        INFO(mesh);
        const std::string text = "{\"objects\": [{\"mesh\": " + mesh + ", \"material\": {\"model\": \"lambert\"}}]}";
        CHECK_THAT(cg::test::errorOf([&] { cg::parseScene(text, "folder.json", dir); }),
                   StartsWith("folder.json: objects[0].mesh: ") && Contains("is a folder"));
    }
}

TEST_CASE("fuzz regression: a JSON number too large for a double is refused by file, line and column",
          "[bad_inputs][fuzz]") {
    // nlohmann::json raises out_of_range, not parse_error, for it: it used to escape the
    // loaders as an exception that is no cg::Error.
    const std::string text = "{\n  \"image\": {\"width\": 1e999, \"height\": 4}\n}\n";
    CHECK_THAT(cg::test::errorOf([&] { cg::parseScene(text, "big.json", "."); }),
               StartsWith("big.json:2:22: invalid JSON: a number too large for a double"));
}

TEST_CASE("fuzz regression: OBJ numbers that tinyobjloader misreads are refused by line, and its 'vw' lines are ignored",
          "[bad_inputs][fuzz]") {
    const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    // "0e400" is 0 to strtod and NaN to tinyobjloader (digits times 10^400).
    CHECK_THAT(cg::test::errorOf([&] { cg::parseObj(triangle + "v 0e400 0 0\nf 1 2 3\n", "exp.obj"); }),
               StartsWith("exp.obj:4: ") && Contains("'0e400'"));
    // A skin weight with a joint id beyond int: tinyobjloader converted it with undefined
    // behaviour. The framework draws no skins, so the line is a comment to it now.
    const cg::Mesh mesh = cg::parseObj(triangle + "vw 1e30 0 1\nf 1 2 3\n", "vw.obj");
    CHECK(mesh.triangleCount() == 1);
    CHECK(meshProblem(mesh) == "");
}

TEST_CASE("fuzz regression: a PNG that claims more pixels than its data can hold is refused before decoding",
          "[bad_inputs][fuzz]") {
    // stb_image allocates the whole image before it finds that the data is short: a
    // 118-byte file claiming 16000 x 16000 RGBA at 16 bits asked for 2 GB, twice.
    const std::string good = cg::test::readText(corpusDir("png") + "/rgba16.png");
    REQUIRE(good.size() > 33);
    // IHDR's width and height (big-endian, bytes 16 to 23) and its CRC (bytes 29 to 32).
    std::string big = good;
    auto put32 = [&](size_t at, uint32_t value) {
        for (int i = 0; i < 4; ++i) big[at + i] = static_cast<char>((value >> (24 - 8 * i)) & 0xFF);
    };
    put32(16, 16000);
    put32(20, 16000);
    uint32_t crc = 0xFFFFFFFFu;
    for (size_t i = 12; i < 29; ++i) {
        crc ^= static_cast<unsigned char>(big[i]);
        for (int k = 0; k < 8; ++k) crc = (crc & 1u) ? 0xEDB88320u ^ (crc >> 1) : crc >> 1;
    }
    put32(29, crc ^ 0xFFFFFFFFu);
    const std::string path = cg::test::tempDir("bad-inputs-png-bomb") + "/bomb.png";
    cg::test::writeText(path, big);
    const auto start = std::chrono::steady_clock::now();
    CHECK_THAT(cg::test::errorOf([&] { cg::readPng(path); }),
               StartsWith(path + ": ") && Contains("16000x16000") && Contains("truncated or corrupt"));
    CHECK(secondsSince(start) < 1.0);
}

// ---------------------------------------------------------------------------------
// Bad inputs through cg-grade

namespace {

struct Graded {
    int exitCode = -1;
    std::string output;  // stdout and stderr
    std::string stderrText;
    bool wroteResults = false;
    nlohmann::json results;
    std::map<std::string, nlohmann::json> byId;
};

// The entry of the real rubric with this id, as a template.
nlohmann::json rubricEntry(const std::string& id) {
    const nlohmann::json rubric = nlohmann::json::parse(cg::test::readText(cg::test::sourcePath("grader/rubric.json")));
    for (const nlohmann::json& t : rubric.at("tests")) {
        if (t.value("id", "") == id) return t;
    }
    FAIL("grader/rubric.json has no test " << id << " to use as a template; update tests/test_bad_inputs.cpp");
    return {};
}

std::string realReference(const std::string& file) { return cg::test::sourcePath("grader/references/" + file); }

// A rubric of its own in a temporary folder, its references in <folder>/references,
// always with one numeric and one image test that must pass whatever else is broken.
class TempRubric {
public:
    static constexpr const char* kGoodNumeric = "A1T1.reflection.extreme";
    static constexpr const char* kGoodImage = "A3.shading_modes.software";

    explicit TempRubric(const std::string& name) : dir_(cg::test::tempDir("bad-inputs-" + name)) {
        fs::create_directories(references());
        add(rubricEntry(kGoodNumeric));
        copyReference(std::string(kGoodNumeric) + ".json");
        add(rubricEntry(kGoodImage));
        copyReference(std::string(kGoodImage) + ".png");
    }

    const std::string& dir() const { return dir_; }
    std::string references() const { return dir_ + "/references"; }
    std::string file(const std::string& relative) const { return dir_ + "/" + relative; }

    void add(const nlohmann::json& entry) { tests_.push_back(entry); }
    void copyReference(const std::string& name, const std::string& as = "") {
        fs::copy_file(realReference(name), references() + "/" + (as.empty() ? name : as),
                      fs::copy_options::overwrite_existing);
    }
    void writeReference(const std::string& name, const std::string& bytes) {
        cg::test::writeText(references() + "/" + name, bytes);
    }
    // An image test like the good one, under another id and possibly another scene.
    nlohmann::json imageTest(const std::string& id, const std::string& scene = "") const {
        nlohmann::json t = rubricEntry(kGoodImage);
        t["id"] = id;
        t["name"] = id;
        if (!scene.empty()) t["scene"] = scene;
        return t;
    }

    Graded grade(const std::string& rubricText = "") const {
        const std::string rubricPath = file("rubric.json");
        cg::test::writeText(rubricPath, rubricText.empty()
                                            ? nlohmann::json({{"title", "bad inputs"}, {"tests", tests_}}).dump(2)
                                            : rubricText);
        const std::string report = file("report");
        const std::string errFile = file("stderr.txt");
        fs::remove_all(report);
        Graded g;
        const cg::test::CommandResult r = cg::test::run("(" + cg::test::program("cg-grade") + " --rubric " + rubricPath +
                                                        " --impl solution --report-dir " + report +
                                                        " --no-colour 2>" + errFile + ")");
        g.exitCode = r.exitCode;
        g.stderrText = cg::test::readText(errFile);
        g.output = r.output + g.stderrText;
        g.wroteResults = fs::exists(report + "/results.json");
        if (g.wroteResults) {
            g.results = nlohmann::json::parse(cg::test::readText(report + "/results.json"));
            for (const auto& t : g.results["tests"]) g.byId[t["extra_data"]["id"].get<std::string>()] = t;
        }
        return g;
    }

private:
    std::string dir_;
    std::vector<nlohmann::json> tests_;
};

bool gradingAvailable() {
#if CG_TEST_HAVE_SOLUTIONS
    return true;
#else
    WARN("skipped: no solutions/ in this tree, so no solution module to grade");
    return false;
#endif
}

// Grading ran (exit 0), the good tests passed with full marks, and `id` lost its points
// with one of `results`; returns its output (what the student and staff read).
std::string onlyThisFails(const Graded& g, const std::string& id, std::initializer_list<const char*> results) {
    INFO(g.output);
    REQUIRE(g.exitCode == 0);
    REQUIRE(g.wroteResults);
    for (const char* good : {TempRubric::kGoodNumeric, TempRubric::kGoodImage}) {
        INFO(good);
        REQUIRE(g.byId.count(good) == 1);
        CHECK(g.byId.at(good)["extra_data"]["result"] == "passed");
        CHECK(g.byId.at(good)["score"].get<double>() == g.byId.at(good)["max_score"].get<double>());
    }
    REQUIRE(g.byId.count(id) == 1);
    const nlohmann::json& t = g.byId.at(id);
    INFO(t.dump(2));
    CHECK(t["score"].get<double>() == 0.0);
    CHECK(t["status"] == "failed");
    const std::string result = t["extra_data"]["result"];
    CHECK(std::find(results.begin(), results.end(), result) != results.end());
    return t["output"].get<std::string>();
}

// A valid reference image, but for the wrong size: a 7x5 grey picture.
std::string smallPng(const std::string& dir) {
    const std::string path = dir + "/small.png";
    cg::writePng(cg::Image(7, 5, glm::vec3(0.5f)), path);
    return cg::test::readText(path);
}

}  // namespace

TEST_CASE("bad input: a truncated reference PNG costs only its test, which names the file and says to bless",
          "[bad_inputs][grader]") {
    if (!gradingAvailable()) return;
    TempRubric rubric("truncated-png");
    const std::string png = cg::test::readText(realReference("A3.shading_modes.software.png"));
    REQUIRE(png.size() > 1000);
    rubric.writeReference("bad.truncated.software.png", png.substr(0, png.size() / 2));
    rubric.add(rubric.imageTest("bad.truncated.software"));
    const std::string output = onlyThisFails(rubric.grade(), "bad.truncated.software", {"error"});
    CHECK_THAT(output, Contains("references/bad.truncated.software.png"));
    CHECK_THAT(output, Contains("truncated"));
    CHECK_THAT(output, Contains("cg-grade bless"));
}

TEST_CASE("bad input: a reference PNG of the wrong size costs only its test, which names both sizes",
          "[bad_inputs][grader]") {
    if (!gradingAvailable()) return;
    TempRubric rubric("wrong-size-png");
    rubric.writeReference("bad.size.software.png", smallPng(rubric.dir()));
    rubric.add(rubric.imageTest("bad.size.software"));
    const std::string output = onlyThisFails(rubric.grade(), "bad.size.software", {"error"});
    CHECK_THAT(output, Contains("references/bad.size.software.png"));
    CHECK_THAT(output, Contains("7x5"));
    // The size the good image test's scene renders at (its "image" entry).
    const cg::Scene scene = cg::loadScene(cg::test::sourcePath("meshes/scenes/a3_shading_modes.json"));
    CHECK_THAT(output, Contains(std::to_string(scene.width) + "x" + std::to_string(scene.height)));
    CHECK_THAT(output, Contains("cg-grade bless"));
}

TEST_CASE("bad input: a reference that is no PNG at all costs only its test, which says what it is",
          "[bad_inputs][grader]") {
    if (!gradingAvailable()) return;
    TempRubric rubric("not-png");
    rubric.writeReference("bad.jpeg.software.png", std::string("\xFF\xD8\xFF\xE0\0\x10JFIF\0", 11) + std::string(200, 'x'));
    rubric.add(rubric.imageTest("bad.jpeg.software"));
    rubric.writeReference("bad.text.software.png", "version https://git-lfs.github.com/spec/v1\noid sha256:0\nsize 9\n");
    rubric.add(rubric.imageTest("bad.text.software"));
    const Graded g = rubric.grade();
    const std::string jpeg = onlyThisFails(g, "bad.jpeg.software", {"error"});
    CHECK_THAT(jpeg, Contains("references/bad.jpeg.software.png"));
    CHECK_THAT(jpeg, Contains("not a PNG file"));
    CHECK_THAT(jpeg, Contains("JPEG"));
    const std::string text = onlyThisFails(g, "bad.text.software", {"error"});
    CHECK_THAT(text, Contains("references/bad.text.software.png"));
    CHECK_THAT(text, Contains("not a PNG file"));
    CHECK_THAT(text, Contains("git lfs pull"));
}

TEST_CASE("bad input: a scene file with malformed JSON costs only its test, named by file, line and column",
          "[bad_inputs][grader]") {
    if (!gradingAvailable()) return;
    TempRubric rubric("scene-json");
    cg::test::writeText(rubric.file("scenes/malformed.json"),
                        "{\n  \"objects\": [\n    {\"mesh\": \"cube\" \"material\": {\"model\": \"lambert\"}}\n  ]\n}\n");
    rubric.copyReference("A3.shading_modes.software.png", "bad.scene_json.software.png");
    rubric.add(rubric.imageTest("bad.scene_json.software", rubric.file("scenes/malformed.json")));
    const std::string output = onlyThisFails(rubric.grade(), "bad.scene_json.software", {"error", "crashed"});
    CHECK_THAT(output, Contains("scenes/malformed.json:3:"));
    CHECK_THAT(output, Contains("invalid JSON"));
}

TEST_CASE("bad input: a scene naming a missing OBJ file costs only its test, which names the OBJ path",
          "[bad_inputs][grader]") {
    if (!gradingAvailable()) return;
    TempRubric rubric("missing-obj");
    cg::test::writeText(rubric.file("scenes/missing_obj.json"),
                        "{\"objects\": [{\"mesh\": \"../meshes/nowhere.obj\", \"material\": {\"model\": \"lambert\"}}]}\n");
    rubric.copyReference("A3.shading_modes.software.png", "bad.missing_obj.software.png");
    rubric.add(rubric.imageTest("bad.missing_obj.software", rubric.file("scenes/missing_obj.json")));
    const std::string output = onlyThisFails(rubric.grade(), "bad.missing_obj.software", {"error", "crashed"});
    CHECK_THAT(output, Contains("missing_obj.json: objects[0].mesh"));
    CHECK_THAT(output, Contains("meshes/nowhere.obj does not exist"));
}

TEST_CASE("bad input: a scene naming a malformed OBJ costs only its test, which names the OBJ's file and line",
          "[bad_inputs][grader]") {
    if (!gradingAvailable()) return;
    TempRubric rubric("malformed-obj");
    cg::test::writeText(rubric.file("scenes/broken.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 7\n");
    cg::test::writeText(rubric.file("scenes/malformed_obj.json"),
                        "{\"objects\": [{\"mesh\": \"broken.obj\", \"material\": {\"model\": \"lambert\"}}]}\n");
    rubric.copyReference("A3.shading_modes.software.png", "bad.malformed_obj.software.png");
    rubric.add(rubric.imageTest("bad.malformed_obj.software", rubric.file("scenes/malformed_obj.json")));
    const std::string output = onlyThisFails(rubric.grade(), "bad.malformed_obj.software", {"error", "crashed"});
    CHECK_THAT(output, Contains("scenes/broken.obj:5: face refers to vertex 7 of 3"));
}

TEST_CASE("bad input: a missing scene file costs only its test, which names it", "[bad_inputs][grader]") {
    if (!gradingAvailable()) return;
    TempRubric rubric("missing-scene");
    rubric.copyReference("A3.shading_modes.software.png", "bad.no_scene.software.png");
    rubric.add(rubric.imageTest("bad.no_scene.software", rubric.file("scenes/not_there.json")));
    const std::string output = onlyThisFails(rubric.grade(), "bad.no_scene.software", {"error"});
    CHECK_THAT(output, Contains("scenes/not_there.json does not exist"));
}

TEST_CASE("bad input: a rubric with a JSON syntax error stops cg-grade with exit 2, file:line on stderr, no results",
          "[bad_inputs][grader]") {
    if (!gradingAvailable()) return;
    TempRubric rubric("rubric-syntax");
    const Graded g = rubric.grade("{\n  \"title\": \"broken\",\n  \"tests\": [\n    {\"id\": \"x\",, \"kind\": \"numeric\"}\n  ]\n}\n");
    INFO(g.output);
    CHECK(g.exitCode == 2);
    CHECK_THAT(g.stderrText, Contains("rubric.json:4:"));
    CHECK_THAT(g.stderrText, Contains("cannot grade"));
    CHECK_FALSE(g.wroteResults);
}

TEST_CASE("bad input: a rubric entry with an unknown key costs only that entry, named by its key path",
          "[bad_inputs][grader]") {
    if (!gradingAvailable()) return;
    TempRubric rubric("rubric-unknown-key");
    nlohmann::json entry = rubricEntry("A1T2.halfway.extreme");
    entry["tolerence"] = entry["tolerance"];  // a typo
    rubric.add(entry);
    rubric.copyReference("A1T2.halfway.extreme.json");
    const std::string output = onlyThisFails(rubric.grade(), "A1T2.halfway.extreme", {"error"});
    CHECK_THAT(output, Contains("rubric.json: tests[2].tolerence: unknown key"));
    CHECK_THAT(output, Contains("did you mean \"tolerance\""));
}

TEST_CASE("bad input: a malformed or misshapen numeric reference costs only its test, named by file and place",
          "[bad_inputs][grader]") {
    if (!gradingAvailable()) return;
    TempRubric rubric("numeric-reference");
    // Cut in the middle: a JSON syntax error.
    const std::string halfway = cg::test::readText(realReference("A1T2.halfway.extreme.json"));
    REQUIRE(halfway.size() > 200);
    rubric.writeReference("A1T2.halfway.extreme.json", halfway.substr(0, halfway.size() / 2));
    rubric.add(rubricEntry("A1T2.halfway.extreme"));
    // Valid JSON of the wrong shape: cases with too few values, and cases that are no list.
    rubric.writeReference("A1T3.faceNormal.extreme.json",
                          "{\"function\": \"faceNormal\", \"cases\": [{\"in\": [0, 0, 0], \"out\": [0, 0, 1]}]}\n");
    rubric.add(rubricEntry("A1T3.faceNormal.extreme"));
    rubric.writeReference("A1T4.interpolate.extreme.json", "{\"function\": \"interpolate\", \"cases\": {\"in\": 1}}\n");
    rubric.add(rubricEntry("A1T4.interpolate.extreme"));
    const Graded g = rubric.grade();

    const std::string syntax = onlyThisFails(g, "A1T2.halfway.extreme", {"error"});
    CHECK_THAT(syntax, Contains("references/A1T2.halfway.extreme.json:"));
    CHECK_THAT(syntax, Contains("invalid JSON"));
    CHECK(std::regex_search(syntax, std::regex("A1T2\\.halfway\\.extreme\\.json:\\d+:\\d+: ")));

    const std::string width = onlyThisFails(g, "A1T3.faceNormal.extreme", {"error"});
    CHECK_THAT(width, Contains("references/A1T3.faceNormal.extreme.json: cases[0]: has the wrong number of values"));
    CHECK_THAT(width, Contains("cg-grade bless"));

    const std::string shape = onlyThisFails(g, "A1T4.interpolate.extreme", {"error"});
    CHECK_THAT(shape, Contains("references/A1T4.interpolate.extreme.json: cases: expected an array"));
}
