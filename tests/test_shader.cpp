// Shader files: where each name resolves, #include with a line table, CG_TODO markers, and
// compile errors mapped back to file:line.
#include "cg/gl/context.h"
#include "cg/gl/shader.h"
#include "test_support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using Catch::Matchers::Contains;

namespace {

struct Tree {
    std::string root, student, stub, framework;
};

Tree makeTree(const std::string& name) {
    Tree t;
    t.root = cg::test::tempDir(name);
    t.student = t.root + "/submission/shaders";
    t.stub = t.root + "/assignments/shaders";
    t.framework = t.root + "/framework/shaders";
    cg::test::writeText(t.framework + "/cg/common.glsl", "const float PI = 3.14159;\n");
    cg::test::writeText(t.framework + "/cg/main.frag",
                        "#include \"cg/common.glsl\"\n#include \"brdf.glsl\"\nout vec4 c;\nvoid main() { c = vec4(f()); }\n");
    cg::test::writeText(t.stub + "/brdf.glsl", "float f() {\n    CG_TODO(A2T1);\n    return 0.0;\n}\n");
    return t;
}

cg::gl::ShaderLibrary library(const Tree& t) {
    return cg::gl::ShaderLibrary(cg::gl::ShaderSearch{{t.student}, t.stub, t.framework, {"brdf.glsl"}});
}

}  // namespace

TEST_CASE("student names resolve in the submission, then the stubs, others only in the framework", "[shader]") {
    const Tree t = makeTree("shader-resolve");
    const auto lib = library(t);
    CHECK(lib.resolve("brdf.glsl") == t.stub + "/brdf.glsl");  // the submission has none yet
    cg::test::writeText(t.student + "/brdf.glsl", "float f() { return 1.0; }\n");
    CHECK(lib.resolve("brdf.glsl") == t.student + "/brdf.glsl");
    // A submission cannot replace a framework file by shipping one of the same name.
    cg::test::writeText(t.student + "/cg/common.glsl", "garbage\n");
    CHECK(lib.resolve("cg/common.glsl") == t.framework + "/cg/common.glsl");
    CHECK_THROWS_WITH(lib.resolve("nothing.glsl"), Contains("no shader \"nothing.glsl\""));
    CHECK_THROWS_WITH(lib.resolve("../secret.glsl"), Contains("may not contain .."));
}

TEST_CASE("a shader search travels as JSON and comes back the same", "[shader]") {
    const cg::gl::ShaderSearch search{{"/sub/shaders", "/module/shaders"}, "/stubs", "/framework", {"brdf.glsl", "phong.frag"}};
    const nlohmann::json json = search;
    CHECK(json.at("student_dirs").size() == 2);
    CHECK(json.at("stub_dir") == "/stubs");
    const cg::gl::ShaderSearch back = json.get<cg::gl::ShaderSearch>();
    CHECK(back.studentDirs == search.studentDirs);
    CHECK(back.stubDir == search.stubDir);
    CHECK(back.frameworkDir == search.frameworkDir);
    CHECK(back.studentNames == search.studentNames);
    CHECK(search.folders() == std::vector<std::string>{"/sub/shaders", "/module/shaders", "/stubs", "/framework"});
}

TEST_CASE("includes are inlined once each, each line of the text knowing its file and line", "[shader]") {
    const Tree t = makeTree("shader-include");
    cg::test::writeText(t.framework + "/cg/twice.frag",
                        "#include \"cg/common.glsl\"\n#include \"cg/common.glsl\"\nvoid main() {}\n");
    const cg::gl::ShaderSource s = library(t).assemble("cg/twice.frag", "#define X 1\n");
    CHECK(s.text.rfind("#version 330 core\n#define X 1\n", 0) == 0);
    REQUIRE(s.files.size() == 2);
    CHECK_THAT(s.files[0], Contains("cg/twice.frag"));
    CHECK_THAT(s.files[1], Contains("cg/common.glsl"));
    // No #line: the driver's line of the text is mapped through the table instead.
    CHECK_THAT(s.text, !Contains("#line"));
    // #version, #define X, #define CG_TODO, PI (common.glsl:1), main (twice.frag:3).
    REQUIRE(s.lines.size() == 5);
    CHECK(s.where(s.origin(1)) == "<generated prologue>");
    CHECK(s.where(s.origin(4)) == s.files[1] + ":1");
    CHECK(s.where(s.origin(5)) == s.files[0] + ":3");
    CHECK(s.includedFrom[1].from == 0);
    CHECK(s.includedFrom[1].line == 1);
    // One copy of PI, though it is included twice.
    CHECK(s.text.find("const float PI") == s.text.rfind("const float PI"));
}

TEST_CASE("a missing include names the including file and line", "[shader]") {
    const Tree t = makeTree("shader-missing");
    cg::test::writeText(t.framework + "/cg/bad.frag", "// a comment\n#include \"cg/nope.glsl\"\n");
    CHECK_THROWS_WITH(library(t).assemble("cg/bad.frag"), Contains("cg/bad.frag:2: cannot #include \"cg/nope.glsl\""));
}

TEST_CASE("a shader #include of an absolute path or one that climbs out with .. is refused, naming file and line",
          "[shader]") {
    const Tree t = makeTree("shader-escape");
    // A file beside the search folders that no shader may read.
    cg::test::writeText(t.root + "/secret.glsl", "const float SECRET = 1.0;\n");
    const auto lib = library(t);
    cg::test::writeText(t.framework + "/cg/abs.frag", "void f();\n#include \"" + t.root + "/secret.glsl\"\n");
    const std::string abs = cg::test::errorOf([&] { lib.assemble("cg/abs.frag"); });
    CHECK_THAT(abs, Contains("cg/abs.frag:2: cannot #include \"" + t.root + "/secret.glsl\""));
    CHECK_THAT(abs, Contains("is an absolute path"));
    CHECK_THAT(abs, Contains("relative to the shader folders"));
    CHECK_THAT(abs, !Contains("SECRET"));
    // A student's file (the stub here) climbing out of its folder: refused the same way.
    cg::test::writeText(t.stub + "/brdf.glsl", "// mine\n\n#include \"../../secret.glsl\"\nfloat f() { return SECRET; }\n");
    const std::string up = cg::test::errorOf([&] { lib.assemble("cg/main.frag"); });
    CHECK_THAT(up, Contains("brdf.glsl:3: cannot #include \"../../secret.glsl\""));
    CHECK_THAT(up, Contains("climbs out of the shader folders"));
    CHECK_THAT(up, Contains("may not contain .."));
    // Also hidden inside a name that starts in a search folder.
    CHECK_THROWS_WITH(lib.resolve("cg/../../secret.glsl"), Contains("climbs out"));
    // A link in a shader folder that leads out of it is refused too.
    std::error_code ec;
    std::filesystem::create_symlink(t.root + "/secret.glsl", t.framework + "/cg/link.glsl", ec);
    if (!ec) CHECK_THROWS_WITH(lib.resolve("cg/link.glsl"), Contains("a link to a file outside the shader folders"));
}

TEST_CASE("CG_TODO markers are found in student files, outside comments", "[shader]") {
    const Tree t = makeTree("shader-todo");
    cg::gl::ShaderSource s = library(t).assemble("cg/main.frag");
    REQUIRE(s.todos.size() == 1);
    CHECK(s.todos[0].tag == "A2T1");
    CHECK(s.todos[0].line == 2);
    CHECK_THAT(s.todos[0].file, Contains("assignments/shaders/brdf.glsl"));
    cg::test::writeText(t.student + "/brdf.glsl", "// CG_TODO(A2T1) done\n/* CG_TODO(A2T1)\n*/ float f() { return 1.0; }\n");
    s = library(t).assemble("cg/main.frag");
    CHECK(s.todos.empty());
}

TEST_CASE("driver logs are mapped back to file:line by the line of the text, whatever source number they name",
          "[shader]") {
    cg::gl::ShaderSource s;
    s.files = {"framework/shaders/cg/mirror.frag", "assignments/shaders/vectors.glsl"};
    s.studentFiles = {false, true};
    s.includedFrom = {{-1, 0}, {0, 2}};
    // Text lines 1-2: prologue; 3-4: mirror.frag:1-2 (its #include is replaced by
    // vectors.glsl, lines 5-7); 8: mirror.frag:3.
    s.lines = {{-1, 0}, {-1, 0}, {0, 1}, {1, 1}, {1, 2}, {1, 3}, {0, 3}};
    CHECK(s.mapLog("0:3(5): error: `foo' undeclared\n") == "framework/shaders/cg/mirror.frag:1:5: error: `foo' undeclared\n");
    // Mesa names source 0 for errors found on an expression: the line still says where.
    CHECK(s.mapLog("0:5(1): error: syntax error\n") == "assignments/shaders/vectors.glsl:2:1: error: syntax error\n");
    CHECK(s.mapLog("2:5(1): error: syntax error\n") == "assignments/shaders/vectors.glsl:2:1: error: syntax error\n");
    CHECK(s.mapLog("0(6) : error C0000: syntax error\n") == "assignments/shaders/vectors.glsl:3: error C0000: syntax error\n");
    CHECK(s.mapLog("ERROR: 0:7: 'x' : undeclared identifier\n") ==
          "framework/shaders/cg/mirror.frag:3: error 'x' : undeclared identifier\n");
    CHECK_THAT(s.mapLog("0:1(1): error: bad define\n"), Contains("<generated prologue>:1:1"));
    CHECK_THAT(s.mapLog("0:99(1): error: x\n"), Contains("<generated prologue>"));
}

TEST_CASE("a shader that does not compile throws with the student's file and line", "[shader][gl]") {
    std::string why;
    if (!cg::test::headlessGl(&why)) {
        WARN("skipped: " << why);
        return;
    }
    auto context = cg::gl::OffscreenContext::create();
    const Tree t = makeTree("shader-compile");
    cg::test::writeText(t.student + "/brdf.glsl", "float f() {\n    return 1.0\n}\n");
    cg::test::writeText(t.framework + "/cg/plain.vert", "in vec3 aPosition;\nvoid main() { gl_Position = vec4(aPosition, 1.0); }\n");
    const auto lib = library(t);
    try {
        cg::gl::compileProgram(lib.assemble("cg/plain.vert"), lib.assemble("cg/main.frag"));
        FAIL("compiled");
    } catch (const cg::gl::ShaderError& e) {
        // The first line names the student's file, not main.frag that includes it.
        const std::string what = e.what();
        CHECK_THAT(what.substr(0, what.find('\n')), Contains("submission/shaders/brdf.glsl:3:"));
        CHECK_THAT(e.what(), Contains("fragment shader does not compile"));
    }
    // Fixed, it compiles and links.
    cg::test::writeText(t.student + "/brdf.glsl", "float f() {\n    return 1.0;\n}\n");
    const unsigned program = cg::gl::compileProgram(lib.assemble("cg/plain.vert"), lib.assemble("cg/main.frag"));
    CHECK(program != 0);
}
