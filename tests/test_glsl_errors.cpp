// GLSL errors of every kind reported at the student's file and line: each student
// shader file of assignments/student-files.txt, broken at a known line, compiled the way
// cg-render, cg-view and cg-grade's worker do (ShaderLibrary, compileProgram), and the
// two programs end to end.
#include "cg/gl/context.h"
#include "cg/gl/shader.h"
#include "cg/reflection_models.h"
#include "worker/glsl_stage.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <regex>
#include <set>

using Catch::Matchers::Contains;

namespace {

namespace fs = std::filesystem;

// The shaders that compile: the solutions where this tree has them, else the stubs.
std::string workingShaders() {
    const std::string solutions = cg::test::sourcePath("solutions/shaders");
    return fs::is_directory(solutions) ? solutions : cg::test::sourcePath("assignments/shaders");
}

std::set<std::string> studentNames() {
    std::set<std::string> names;
    std::istringstream in(cg::test::readText(cg::test::sourcePath("assignments/student-files.txt")));
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("shaders/", 0) == 0) names.insert(line.substr(8));
    }
    return names;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

std::string joined(const std::vector<std::string>& ls) {
    std::string s;
    for (const std::string& l : ls) s += l + "\n";
    return s;
}

// A call with one argument too few: of a contract function the file sees where it has
// one, else of a built-in.
std::string wrongCall(const std::string& file) {
    if (file == "vectors.glsl") return "vec3 cgBroken = halfway(vec3(1.0));";  // after reflection: see break below
    if (file == "brdf.glsl") return "vec3 cgBroken = reflection(vec3(1.0));";
    if (file == "shading.glsl") return "vec3 cgBroken = reflection(vec3(1.0));";
    if (file == "flat.vert" || file == "gouraud.vert" || file == "phong.frag") return "vec3 cgBroken = illuminate(vec3(0.0));";
    return "float cgBroken = dot(vec3(1.0));";
}

struct Broken {
    std::string dir;     // the student folder
    int line = 0;        // the broken line
    int declared = 0;    // link errors: the declaration's line
};

// The working shaders copied to a fresh folder, `file` broken inside its last function
// (the last line that opens a function body; for vectors.glsl that is halfway, which
// may call reflection, defined above it).
Broken breakFile(const std::string& file, const std::string& kind) {
    Broken b;
    b.dir = cg::test::tempDir("glsl-errors-" + kind + "-" + file);
    for (const auto& entry : fs::directory_iterator(workingShaders())) {
        fs::copy_file(entry.path(), fs::path(b.dir) / entry.path().filename());
    }
    std::vector<std::string> ls = lines(cg::test::readText(b.dir + "/" + file));
    static const std::regex opening(R"(^[A-Za-z_]\w*\s+[A-Za-z_]\w*\s*\(.*\)\s*\{\s*$)");
    int open = -1;
    for (size_t i = 0; i < ls.size(); ++i) {
        if (std::regex_match(ls[i], opening)) open = static_cast<int>(i);
    }
    REQUIRE(open >= 0);
    std::string statement;
    if (kind == "syntax") statement = "    float cgBroken = 1.0 +;";
    if (kind == "type") statement = "    vec3 cgBroken = 1.0;";
    if (kind == "undeclared") statement = "    float cgBroken = cgUndeclaredName;";
    if (kind == "arguments") statement = "    " + wrongCall(file);
    if (kind == "link") statement = "    vec3 cgBroken = cgNeverDefined(vec3(0.0));";
    if (statement.empty()) {  // the caller breaks the file itself
        cg::test::writeText(b.dir + "/" + file, joined(ls));
        return b;
    }
    ls.insert(ls.begin() + open + 1, statement);
    b.line = open + 2;
    if (kind == "link") {
        ls.insert(ls.begin() + open, "vec3 cgNeverDefined(vec3 n);");
        b.declared = open + 1;
        b.line += 1;
    }
    cg::test::writeText(b.dir + "/" + file, joined(ls));
    return b;
}

cg::gl::ShaderLibrary libraryOf(const Broken& b) {
    return cg::gl::ShaderLibrary(cg::gl::ShaderSearch{{b.dir}, cg::test::sourcePath("assignments/shaders"),
                                                      cg::test::sourcePath("framework/shaders"), studentNames()});
}

// The message of the GLSL stage harness (cg-grade's A3G* tests) running the GLSL twin of
// `function` on two of its inputs, "" when it compiles.
std::string stageError(const Broken& b, const std::string& function) {
    const cg::grader::Probe& probe = cg::grader::findProbe(function);
    cg::grader::Rng rng(1);
    std::vector<float> inputs;
    for (const cg::grader::ProbeInput& in : probe.random(rng, 2)) {
        inputs.insert(inputs.end(), in.values.begin(), in.values.end());
    }
    std::vector<cg::TodoHit> todos;
    try {
        cg::grader::evaluateGlslStage(probe, inputs.data(), 2, libraryOf(b), todos);
    } catch (const cg::gl::ShaderError& e) {
        return e.what();
    }
    return "";
}

// The message of the first of the three programs that fails, "" when all compile. For
// measured.glsl, the programs of a material with a measured table: the renderer puts
// measured.glsl first and defines CG_TABULATED (renderer.cpp).
std::string firstError(const Broken& b, const std::string& file) {
    const cg::gl::ShaderLibrary library = libraryOf(b);
    const bool tabulated = file == "measured.glsl";
    // What the renderer defines for a scene with one point light (renderer.cpp).
    const std::string prologue =
        "#define CG_NUM_POINT_LIGHTS 1\n#define CG_POINT_LIGHT_CAPACITY 1\n#define CG_NUM_DIR_LIGHTS 0\n"
        "#define CG_DIR_LIGHT_CAPACITY 1\n#define CG_MODEL " +
        std::to_string(cg::glslModelNumber(tabulated ? cg::ReflectionModel::Tabulated
                                                                           : cg::ReflectionModel::Lambert)) +
        (tabulated ? "\n#define CG_TABULATED 1\n" : "\n");
    const auto assemble = [&](const std::string& name) {
        if (!tabulated) return library.assemble(name, prologue);
        return library.assembleText("#include \"measured.glsl\"\n#include \"" + name + "\"\n", name, prologue);
    };
    for (const char* mode : {"flat", "gouraud", "phong"}) {
        const std::string name = mode;
        try {
            cg::gl::compileProgram(assemble(name + ".vert"), assemble(name + ".frag"));
        } catch (const cg::gl::ShaderError& e) {
            return e.what();
        }
    }
    return "";
}

// `stageFunction`: through the stage harness on that function's GLSL twin, not the
// programs of cg-render.
void checkError(const std::string& file, const std::string& kind, const std::string& stageFunction = "") {
    std::string why;
    if (!cg::test::headlessGl(&why)) {
        WARN("skipped: " << why);
        return;
    }
    auto context = cg::gl::OffscreenContext::create();
    const Broken b = breakFile(file, kind);
    const std::string message = stageFunction.empty() ? firstError(b, file) : stageError(b, stageFunction);
    INFO(message);
    REQUIRE_FALSE(message.empty());
    CHECK_THAT(message, !Contains("<generated prologue>"));
    // The first line: path:line[:column]: error: ..., the path that of the broken file.
    const std::string first = message.substr(0, message.find('\n'));
    std::smatch m;
    REQUIRE(std::regex_search(first, m, std::regex(R"(^(\S+?):(\d+)(:\d+)?: error: )")));
    CHECK(fs::path(m[1].str()).filename() == file);
    CHECK(fs::path(m[1].str()).parent_path().filename() == fs::path(b.dir).filename());
    if (kind == "link") {
        CHECK(std::stoi(m[2]) == b.declared);
        CHECK_THAT(first, Contains("cgNeverDefined is declared here and called at " + m[1].str() + ":" +
                                   std::to_string(b.line)));
        CHECK_THAT(first, Contains("never defined"));
    } else {
        CHECK(std::stoi(m[2]) == b.line);
    }
}

}  // namespace

#define CG_GLSL_ERROR_TESTS(file)                                                                                \
    TEST_CASE("a syntax error in " file " is reported at its file and line", "[glsl-errors][gl]") {              \
        checkError(file, "syntax");                                                                              \
    }                                                                                                            \
    TEST_CASE("a type error in " file " is reported at its file and line", "[glsl-errors][gl]") {                \
        checkError(file, "type");                                                                                \
    }                                                                                                            \
    TEST_CASE("an undeclared name in " file " is reported at its file and line", "[glsl-errors][gl]") {          \
        checkError(file, "undeclared");                                                                          \
    }                                                                                                            \
    TEST_CASE("a call with too few arguments in " file " is reported at its file and line", "[glsl-errors][gl]") { \
        checkError(file, "arguments");                                                                           \
    }                                                                                                            \
    TEST_CASE("a function declared and called but never defined in " file " is reported at its declaration",     \
              "[glsl-errors][gl]") {                                                                             \
        checkError(file, "link");                                                                                \
    }

CG_GLSL_ERROR_TESTS("vectors.glsl")
CG_GLSL_ERROR_TESTS("brdf.glsl")
CG_GLSL_ERROR_TESTS("shading.glsl")
CG_GLSL_ERROR_TESTS("flat.vert")
CG_GLSL_ERROR_TESTS("flat.frag")
CG_GLSL_ERROR_TESTS("gouraud.vert")
CG_GLSL_ERROR_TESTS("gouraud.frag")
CG_GLSL_ERROR_TESTS("phong.vert")
CG_GLSL_ERROR_TESTS("phong.frag")
CG_GLSL_ERROR_TESTS("measured.glsl")

// The same errors met by cg-grade's GLSL stage tests, where the student's main() is
// renamed and called from generated code: still at the student's file and line.
#define CG_GLSL_STAGE_ERROR_TESTS(file, function)                                                                  \
    TEST_CASE("a syntax error in " file " is reported at its file and line by the stage test of " function,         \
              "[glsl-errors][gl]") {                                                                                \
        checkError(file, "syntax", function);                                                                       \
    }                                                                                                               \
    TEST_CASE("a type error in " file " is reported at its file and line by the stage test of " function,           \
              "[glsl-errors][gl]") {                                                                                \
        checkError(file, "type", function);                                                                         \
    }                                                                                                               \
    TEST_CASE("an undeclared name in " file " is reported at its file and line by the stage test of " function,     \
              "[glsl-errors][gl]") {                                                                                \
        checkError(file, "undeclared", function);                                                                   \
    }                                                                                                               \
    TEST_CASE("a call with too few arguments in " file " is reported at its file and line by the stage test of "    \
              function, "[glsl-errors][gl]") {                                                                      \
        checkError(file, "arguments", function);                                                                    \
    }                                                                                                               \
    TEST_CASE("a function never defined in " file " is reported at its declaration by the stage test of " function, \
              "[glsl-errors][gl]") {                                                                                \
        checkError(file, "link", function);                                                                         \
    }

CG_GLSL_STAGE_ERROR_TESTS("shading.glsl", "illuminate")
CG_GLSL_STAGE_ERROR_TESTS("flat.vert", "flatColour")
CG_GLSL_STAGE_ERROR_TESTS("gouraud.vert", "gouraudVertex")
CG_GLSL_STAGE_ERROR_TESTS("phong.vert", "phongVertex")
CG_GLSL_STAGE_ERROR_TESTS("phong.frag", "phongFragment")

TEST_CASE("every student shader file of student-files.txt has its error tests here", "[glsl-errors]") {
    const std::set<std::string> tested = {"vectors.glsl", "brdf.glsl",    "shading.glsl", "flat.vert",  "flat.frag",
                                          "gouraud.vert", "gouraud.frag", "phong.vert",   "phong.frag",
                                          "measured.glsl"};
    CHECK(studentNames() == tested);
}

TEST_CASE("a contract function with the wrong parameters is reported at its definition in the student's file",
          "[glsl-errors][gl]") {
    std::string why;
    if (!cg::test::headlessGl(&why)) {
        WARN("skipped: " << why);
        return;
    }
    auto context = cg::gl::OffscreenContext::create();
    Broken b = breakFile("brdf.glsl", "signature");
    std::vector<std::string> ls = lines(cg::test::readText(b.dir + "/brdf.glsl"));
    int at = -1;
    for (size_t i = 0; i < ls.size(); ++i) {
        if (ls[i].rfind("vec3 lambert(", 0) == 0) at = static_cast<int>(i);
    }
    REQUIRE(at >= 0);
    ls[static_cast<size_t>(at)] = "vec3 lambert(Material m, vec3 n, vec3 l) {";  // v dropped
    cg::test::writeText(b.dir + "/brdf.glsl", joined(ls));
    const std::string message = firstError(b, "brdf.glsl");
    INFO(message);
    const std::string first = message.substr(0, message.find('\n'));
    CHECK_THAT(first, Contains("/brdf.glsl:" + std::to_string(at + 1) + ": error: lambert does not take the arguments"));
    CHECK_THAT(message, !Contains("<generated prologue>"));
}

namespace {

// brdf.glsl of the working shaders with a type error in lambert's body, in a folder of
// its own; `line` is the broken line.
std::string brokenBrdf(const std::string& name, int& line) {
    const std::string dir = cg::test::tempDir(name);
    std::vector<std::string> ls = lines(cg::test::readText(workingShaders() + "/brdf.glsl"));
    for (size_t i = 0; i < ls.size(); ++i) {
        if (ls[i].rfind("vec3 lambert(", 0) == 0) {
            ls.insert(ls.begin() + static_cast<long>(i) + 1, "    vec3 cgBroken = 1.0;");
            line = static_cast<int>(i) + 2;
            break;
        }
    }
    REQUIRE(line > 0);
    cg::test::writeText(dir + "/brdf.glsl", joined(ls));
    return dir;
}

}  // namespace

TEST_CASE("cg-render names brdf.glsl and its line for a type error there, reached from phong.frag",
          "[glsl-errors][gl]") {
    if (!cg::test::headlessGl()) {
        WARN("skipped: no headless GL");
        return;
    }
    int line = 0;
    const std::string dir = brokenBrdf("glsl-errors-render", line);
    const std::string out = cg::test::tempDir("glsl-errors-render-out") + "/out.png";
    const cg::test::CommandResult r =
        cg::test::run(cg::test::program("cg-render") + " " + cg::test::sourcePath("meshes/scenes/a3_bunny.json") +
                      " -o " + out + " --shader-dir " + dir + " --impl solution");
    INFO(r.output);
    CHECK(r.exitCode == 1);
    CHECK_THAT(r.output, Contains(dir.substr(dir.rfind('/') + 1) + "/brdf.glsl:" + std::to_string(line) + ":"));
    CHECK_THAT(r.output, Contains(": error: "));
    CHECK_THAT(r.output, !Contains("<generated prologue>"));
    // The first line of the error names brdf.glsl, not the fragment shader that includes it.
    std::istringstream in(r.output);
    std::string first;
    std::getline(in, first);
    std::getline(in, first);
    CHECK_THAT(first, Contains("/brdf.glsl:" + std::to_string(line) + ":"));
}

TEST_CASE("cg-grade's worker names brdf.glsl and its line for a GLSL numeric test and an image",
          "[glsl-errors][gl]") {
    if (!cg::test::headlessGl()) {
        WARN("skipped: no headless GL");
        return;
    }
    int line = 0;
    const std::string dir = brokenBrdf("glsl-errors-worker", line);
    const std::string shaders = R"({"student_dirs": [")" + dir + R"("], "stub_dir": ")" +
                                cg::test::sourcePath("assignments/shaders") + R"(", "framework_dir": ")" +
                                cg::test::sourcePath("framework/shaders") +
                                R"(", "student_names": ["vectors.glsl", "brdf.glsl", "shading.glsl", "flat.vert", )"
                                R"("flat.frag", "gouraud.vert", "gouraud.frag", "phong.vert", "phong.frag"]})";
    std::string module;
    for (const char* name : {"libcg_course_solution.so", "libcg_course_stubs.so", "libcg_course.so"}) {
        const std::string path = std::string(CG_TEST_BINARY_DIR) + "/lib/" + name;
        if (module.empty() && fs::exists(path)) module = path;
    }
    REQUIRE_FALSE(module.empty());
    const std::string tmp = cg::test::tempDir("glsl-errors-worker-io");
    // Numeric: lambert at one (all-zero) input, in GLSL.
    cg::test::writeText(tmp + "/numeric.json",
                        R"({"kind": "numeric", "language": "glsl", "module": ")" + module +
                            R"(", "batches": [{"function": "lambert", "count": 1}], "payload_bytes": 256, "shaders": )" +
                            shaders + "}\n" + std::string(256, '\0'));
    // Image: a scene drawn with Phong shading, phong.frag including brdf.glsl.
    cg::test::writeText(tmp + "/image.json", R"({"kind": "image", "module": ")" + module + R"(", "scene": ")" +
                                                 cg::test::sourcePath("meshes/scenes/a3_bunny.json") +
                                                 R"(", "shaders": )" + shaders + "}\n");
    for (const char* kind : {"numeric", "image"}) {
        const std::string k = kind;
        cg::test::run(cg::test::program("cg-grade-worker") + " < " + tmp + "/" + k + ".json 3> " + tmp + "/" + k +
                      ".out");
        const std::string answer = cg::test::readText(tmp + "/" + k + ".out");
        INFO(kind << ": " << answer);
        CHECK_THAT(answer, Contains("\"failed\""));
        CHECK_THAT(answer, Contains("glsl-errors-worker/brdf.glsl:" + std::to_string(line) + ":"));
        CHECK_THAT(answer, !Contains("<generated prologue>"));
    }
}
