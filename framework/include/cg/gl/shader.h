#pragma once
// GLSL sources: where each file comes from, #include between them, and compile
// errors mapped back to file:line.
//
// A name listed in assignments/student-files.txt (under shaders/) is a student's
// file and resolves in the implementation's shader folders (falling back to the
// stub in assignments/shaders); every other name resolves in framework/shaders, so a
// submission cannot replace the framework's own shaders.
#include "cg/course.h"
#include "cg/error.h"

#include <nlohmann/json_fwd.hpp>
#include <set>
#include <string>
#include <vector>

namespace cg {
struct RuntimeConfig;
struct ModuleInfo;
}  // namespace cg

namespace cg::gl {

// Where shader names resolve: a student's file (one of studentNames) in the first of
// studentDirs that has it, else its stub in stubDir; every other name in frameworkDir.
// One value, made in one place (shaderSearch below), that also travels to the grader's
// worker inside its request (to_json / from_json).
struct ShaderSearch {
    std::vector<std::string> studentDirs;
    std::string stubDir;
    std::string frameworkDir;
    std::set<std::string> studentNames;  // relative to shaders/, e.g. "brdf.glsl"

    // Every folder a file may come from, in the order searched (for a watch on them).
    std::vector<std::string> folders() const;
};

// The search of a course module of this build: its shader folders, the stubs, the
// framework. `firstDir`, when not empty, is searched before the module's folders
// (cg-render and cg-view --shader-dir).
ShaderSearch shaderSearch(const RuntimeConfig& config, const ModuleInfo& module, const std::string& firstDir = "");

// The JSON of the worker request's "shaders" (keys student_dirs, stub_dir,
// framework_dir, student_names); nlohmann::json finds these by argument lookup.
void to_json(nlohmann::json& out, const ShaderSearch& search);
void from_json(const nlohmann::json& in, ShaderSearch& search);

// One GLSL source, every #include resolved and inlined, with a table that says which
// file and line each line of `text` came from.
//
// The table, not "#line L S" directives, is what maps the driver's messages back: Mesa
// keeps S only on single tokens (syntax errors) and reports every error found on a
// larger construct (a type error, an undeclared name, a bad call) against source 0, so
// S cannot tell the files apart. The line of `text` is right for every kind of error
// and on every driver.
struct ShaderSource {
    // One line of `text`: files[file] and its line; file -1 for the generated prologue
    // (#version and the specialisation #defines).
    struct Origin {
        int file = -1;
        int line = 0;
    };
    // Where files[i] is #included: files[from] at line `line` (from -1: the file
    // compiled, files[0]).
    struct Inclusion {
        int from = -1;
        int line = 0;
    };

    std::string text;
    std::vector<std::string> files;    // files[0]: the file (or generated text) compiled
    std::vector<bool> studentFiles;    // whether files[i] is a student's file
    std::vector<Inclusion> includedFrom;
    std::vector<Origin> lines;         // lines[k]: line k + 1 of text
    std::vector<TodoHit> todos;  // the CG_TODOs in its student files (function empty)

    // Rewrites a driver log ("0:12(5): error: ..." from Mesa, "0(12) : error ..." from
    // others) as "path/to/file.glsl:12:5: error: ...", the file and line found from the
    // line of `text` the driver names.
    std::string mapLog(const std::string& driverLog) const;
    // Where line `textLine` of text came from (file -1: the prologue, or out of range).
    Origin origin(int textLine) const;
    // "path:line" of an origin, "<generated prologue>" for file -1.
    std::string where(const Origin& o) const;
};

// A compile or link error; what() is the mapped log, ready to print.
class ShaderError : public Error {
public:
    using Error::Error;
};

class ShaderLibrary {
public:
    explicit ShaderLibrary(ShaderSearch search);

    const ShaderSearch& search() const { return search_; }
    bool isStudentFile(const std::string& name) const { return search_.studentNames.count(name) > 0; }
    // The file a name stands for; throws cg::Error when there is none.
    std::string resolve(const std::string& name) const;

    // `name` with everything it includes (each file once), after "#version 330 core"
    // and `prologue` (e.g. "#define CG_NUM_POINT_LIGHTS 2\n").
    ShaderSource assemble(const std::string& name, const std::string& prologue = "") const;

    // The same for source text that is not a file (generated code); `displayName` names
    // it in messages.
    ShaderSource assembleText(const std::string& text, const std::string& displayName,
                              const std::string& prologue = "") const;

private:
    ShaderSearch search_;
};

// Compiles and links a program (needs a current GL context); throws ShaderError with
// the mapped log. Returns the GL program name. Free it with releaseProgram.
unsigned compileProgram(const ShaderSource& vertex, const ShaderSource& fragment);
// Deletes a program of compileProgram, unless programs are kept.
void releaseProgram(unsigned program);

// Keeps every program compileProgram links, by its two sources, for as long as the
// current context lives (for one that is never destroyed: the grader's persistent GL
// worker, which runs many tests of one submission on one context). A program asked for
// again is the same GL program, so llvmpipe's machine code for it is made once; its
// uniforms are set back to zero, as in a program just linked, so that nothing of the
// test before shows. Off by default.
void keepPrograms(bool on);

// Time spent in compileProgram by this process so far: wall and process CPU seconds,
// and the programs compiled (the grader's worker reports it as a test's shader-compile
// share; llvmpipe generates the machine code later, at the first draw).
struct CompileTime {
    double wallSeconds = 0.0;
    double cpuSeconds = 0.0;
    int programs = 0;
};
CompileTime compileTimeSoFar();

}  // namespace cg::gl
