#include "cg/gl/shader.h"

#include "cg/runtime_config.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <glad/gl.h>
#include <regex>
#include <sstream>
#include <system_error>
#include <time.h>

namespace cg::gl {

namespace fs = std::filesystem;

namespace {

// The code of one line with its comments blanked out; `inBlock` carries a /* */
// comment over line ends.
std::string stripComments(const std::string& line, bool& inBlock) {
    std::string code;
    code.reserve(line.size());
    for (size_t i = 0; i < line.size(); ++i) {
        if (inBlock) {
            if (line.compare(i, 2, "*/") == 0) {
                inBlock = false;
                ++i;
            }
            continue;
        }
        if (line.compare(i, 2, "//") == 0) break;
        if (line.compare(i, 2, "/*") == 0) {
            inBlock = true;
            ++i;
            continue;
        }
        code += line[i];
    }
    return code;
}

const std::regex& includePattern() {
    static const std::regex pattern(R"re(^\s*#\s*include\s*"([^"]+)"\s*$)re");
    return pattern;
}
const std::regex& versionPattern() {
    static const std::regex pattern(R"(^\s*#\s*version\b.*)");
    return pattern;
}
const std::regex& todoPattern() {
    static const std::regex pattern(R"(\bCG_TODO\s*\(\s*([A-Za-z0-9_]+)\s*\))");
    return pattern;
}

class Assembler {
public:
    explicit Assembler(const ShaderLibrary& library) : library_(library) {}

    void include(const std::string& name, const std::string& fromFile, int fromLine, int fromIndex = -1) {
        std::string path;
        try {
            path = library_.resolve(name);
        } catch (const Error& e) {
            if (fromFile.empty()) throw;
            throw Error(fromFile + ":" + std::to_string(fromLine) + ": cannot #include \"" + name +
                        "\": " + e.what());
        }
        const fs::path canonical = fs::weakly_canonical(path);
        if (!seen_.insert(canonical.string()).second) return;  // each file once (include guards not needed)
        std::ifstream in(path);
        if (!in) throw Error(displayPath(path) + ": cannot open the shader file");
        std::ostringstream text;
        text << in.rdbuf();
        addSource(text.str(), displayPath(canonical.string()), library_.isStudentFile(name), fromIndex, fromLine);
    }

    // One file's text (or generated text) with its includes expanded. `from` and
    // `fromLine`: the file (index in out.files) and line that include it, -1 for the
    // file compiled.
    void addSource(const std::string& text, const std::string& shown, bool student, int from = -1,
                   int fromLine = 0) {
        const int index = static_cast<int>(out.files.size());
        out.files.push_back(shown);
        out.studentFiles.push_back(student);
        out.includedFrom.push_back({from, fromLine});
        bool inBlock = false;
        std::istringstream in(text);
        std::string line;
        for (int number = 1; std::getline(in, line); ++number) {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            const std::string code = stripComments(line, inBlock);
            std::smatch match;
            if (std::regex_match(code, match, includePattern())) {
                // The included text takes the place of this line, so that every line
                // of out.text still has exactly one origin.
                include(match[1].str(), shown, number, index);
                continue;
            }
            if (std::regex_match(code, versionPattern())) {
                append("// (#version is set by the framework) " + line, index, number);
                continue;
            }
            if (student) {
                for (std::sregex_iterator it(code.begin(), code.end(), todoPattern()), end; it != end; ++it) {
                    out.todos.push_back({(*it)[1].str(), shown, number, ""});
                }
            }
            append(line, index, number);
        }
    }

    // Generated lines (the prologue), each its own line of out.text.
    void appendGenerated(const std::string& text) {
        std::istringstream in(text);
        std::string line;
        while (std::getline(in, line)) append(line, -1, 0);
    }

    ShaderSource out;

private:
    void append(const std::string& line, int file, int number) {
        out.text += line;
        out.text += '\n';
        out.lines.push_back({file, number});
    }

    const ShaderLibrary& library_;
    std::set<std::string> seen_;
};

}  // namespace

ShaderSource::Origin ShaderSource::origin(int textLine) const {
    if (textLine < 1 || textLine > static_cast<int>(lines.size())) return {};
    const Origin o = lines[static_cast<size_t>(textLine - 1)];
    if (o.file < 0 || o.file >= static_cast<int>(files.size())) return {};
    return o;
}

std::string ShaderSource::where(const Origin& o) const {
    if (o.file < 0 || o.file >= static_cast<int>(files.size())) return "<generated prologue>";
    return files[static_cast<size_t>(o.file)] + ":" + std::to_string(o.line);
}

std::string ShaderSource::mapLog(const std::string& driverLog) const {
    // Mesa: "0:12(5): error: ..."; NVIDIA: "0(12) : error ..."; AMD/Intel: "ERROR: 0:12: ...".
    // The source number is ignored (see the header): the line of `text` says it all.
    static const std::regex mesa(R"((\d+):(\d+)\((\d+)\))");
    static const std::regex nvidia(R"((\d+)\((\d+)\) ?)");
    static const std::regex generic(R"((ERROR|WARNING): (\d+):(\d+):)");
    auto at = [this](const std::string& line) {
        const int number = std::stoi(line);
        const Origin o = origin(number);
        return o.file < 0 ? "<generated prologue>:" + std::to_string(number) : where(o);
    };
    std::istringstream in(driverLog);
    std::string line, mapped;
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_search(line, m, mesa) && m.position(0) == 0) {
            line = at(m[2]) + ":" + m[3].str() + m.suffix().str();
        } else if (std::regex_search(line, m, nvidia) && m.position(0) == 0) {
            line = at(m[2]) + m.suffix().str();
        } else if (std::regex_search(line, m, generic)) {
            line = m.prefix().str() + at(m[3]) + ": " + (m[1] == "ERROR" ? "error" : "warning") + m.suffix().str();
        }
        mapped += line + "\n";
    }
    return mapped;
}

std::vector<std::string> ShaderSearch::folders() const {
    std::vector<std::string> all = studentDirs;
    all.push_back(stubDir);
    all.push_back(frameworkDir);
    return all;
}

ShaderSearch shaderSearch(const RuntimeConfig& config, const ModuleInfo& module, const std::string& firstDir) {
    ShaderSearch search;
    if (!firstDir.empty()) search.studentDirs.push_back(firstDir);
    search.studentDirs.insert(search.studentDirs.end(), module.shaderDirs.begin(), module.shaderDirs.end());
    search.stubDir = config.stubShaderDir();
    search.frameworkDir = config.frameworkShaderDir();
    // assignments/student-files.txt names every student file from the assignments
    // folder; the shaders among them are named here as the shaders #include them.
    const std::string prefix = "shaders/";
    for (const std::string& file : config.studentFiles()) {
        if (file.rfind(prefix, 0) == 0) search.studentNames.insert(file.substr(prefix.size()));
    }
    return search;
}

void to_json(nlohmann::json& out, const ShaderSearch& search) {
    out = {{"student_dirs", search.studentDirs},
           {"stub_dir", search.stubDir},
           {"framework_dir", search.frameworkDir},
           {"student_names", search.studentNames}};
}

void from_json(const nlohmann::json& in, ShaderSearch& search) {
    search.studentDirs = in.at("student_dirs").get<std::vector<std::string>>();
    search.stubDir = in.at("stub_dir").get<std::string>();
    search.frameworkDir = in.at("framework_dir").get<std::string>();
    search.studentNames = in.at("student_names").get<std::set<std::string>>();
}

ShaderLibrary::ShaderLibrary(ShaderSearch search) : search_(std::move(search)) {}

namespace {

// A shader name is relative to the search folders and stays inside them: "dir / name"
// with an absolute name is that name alone, and ".." climbs out, so either would read
// any file of the machine into a program whose compile errors are shown to the student.
void checkName(const std::string& name) {
    const fs::path p(name);
    if (p.is_absolute() || p.has_root_directory() || p.has_root_name()) {
        throw Error("\"" + name + "\" is an absolute path, which shader names may not be: name the file " +
                    "relative to the shader folders (e.g. #include \"brdf.glsl\" or \"cg/common.glsl\")");
    }
    for (const fs::path& part : p) {
        if (part == "..") {
            throw Error("\"" + name + "\" climbs out of the shader folders: shader names may not contain .. " +
                        "(name the file relative to the shader folders, e.g. #include \"brdf.glsl\")");
        }
    }
}

// Whether `path`, links resolved, is inside `dir`: a link in a shader folder must not
// lead out of it either.
bool inside(const fs::path& dir, const fs::path& path) {
    std::error_code ec;
    const fs::path base = fs::weakly_canonical(dir, ec);
    if (ec) return false;
    const fs::path real = fs::weakly_canonical(path, ec);
    if (ec) return false;
    const fs::path rel = real.lexically_relative(base);
    return !rel.empty() && *rel.begin() != "..";
}

// The file `name` stands for in `dir`, if there is one and it stays inside.
bool findIn(const std::string& dir, const std::string& name, std::string& found) {
    const fs::path path = fs::path(dir) / name;
    if (!fs::is_regular_file(path)) return false;
    if (!inside(dir, path)) {
        throw Error("\"" + name + "\" in " + dir + " is a link to a file outside the shader folders: " +
                    "replace the link by the file itself");
    }
    found = path.string();
    return true;
}

}  // namespace

std::string ShaderLibrary::resolve(const std::string& name) const {
    checkName(name);
    std::string found;
    if (isStudentFile(name)) {
        for (const std::string& dir : search_.studentDirs) {
            if (findIn(dir, name, found)) return found;
        }
        if (findIn(search_.stubDir, name, found)) return found;
        throw Error("the student shader \"" + name + "\" is in neither the submission nor assignments/shaders");
    }
    if (findIn(search_.frameworkDir, name, found)) return found;
    throw Error("no shader \"" + name + "\" in " + search_.frameworkDir +
                " (student files are only those listed in assignments/student-files.txt)");
}

ShaderSource ShaderLibrary::assemble(const std::string& name, const std::string& prologue) const {
    Assembler assembler(*this);
    assembler.appendGenerated("#version 330 core\n" + prologue + "#define CG_TODO(tag)\n");
    assembler.include(name, "", 0);
    return std::move(assembler.out);
}

ShaderSource ShaderLibrary::assembleText(const std::string& text, const std::string& displayName,
                                         const std::string& prologue) const {
    Assembler assembler(*this);
    assembler.appendGenerated("#version 330 core\n" + prologue + "#define CG_TODO(tag)\n");
    assembler.addSource(text, displayName, false);
    return std::move(assembler.out);
}

namespace {

std::string infoLog(GLuint object, bool program) {
    GLint length = 0;
    if (program) {
        glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
    } else {
        glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    }
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    if (program) {
        glGetProgramInfoLog(object, length, nullptr, log.data());
    } else {
        glGetShaderInfoLog(object, length, nullptr, log.data());
    }
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

// Where a function is declared, defined and called in a source, found in its text with
// comments blanked (one line at a time: a declaration split over lines is found by its
// first line).
struct FunctionSites {
    std::vector<ShaderSource::Origin> prototypes, definitions, calls;
};

FunctionSites findFunction(const ShaderSource& source, const std::string& name) {
    FunctionSites sites;
    if (!std::regex_match(name, std::regex(R"([A-Za-z_]\w*)"))) return sites;
    const std::regex declaration(R"(^\s*(?:(?:in|out|inout|const|highp|mediump|lowp)\s+)*[A-Za-z_]\w*\s+)" + name +
                                 R"(\s*\()");
    const std::regex use("\\b" + name + R"(\s*\()");
    std::istringstream in(source.text);
    std::string line;
    bool inBlock = false;
    for (int number = 1; std::getline(in, line); ++number) {
        const std::string code = stripComments(line, inBlock);
        const ShaderSource::Origin o = source.origin(number);
        std::smatch m;
        if (std::regex_search(code, m, declaration) && m.prefix().str().find_first_not_of(" \t") == std::string::npos &&
            code.compare(m.position(0), 6, "return") != 0) {
            const std::string rest = m.suffix().str();
            const size_t semicolon = rest.find(';'), brace = rest.find('{');
            (semicolon != std::string::npos && (brace == std::string::npos || semicolon < brace) ? sites.prototypes
                                                                                                : sites.definitions)
                .push_back(o);
            continue;
        }
        for (std::sregex_iterator it(code.begin(), code.end(), use), end; it != end; ++it) sites.calls.push_back(o);
    }
    return sites;
}

// The first of `sites` in a student's file, else the first of all.
const ShaderSource::Origin* preferStudent(const ShaderSource& source, const std::vector<ShaderSource::Origin>& sites) {
    for (const ShaderSource::Origin& o : sites) {
        if (o.file >= 0 && source.studentFiles[static_cast<size_t>(o.file)]) return &o;
    }
    return sites.empty() ? nullptr : &sites.front();
}

bool isStudent(const ShaderSource& source, const ShaderSource::Origin& o) {
    return o.file >= 0 && o.file < static_cast<int>(source.studentFiles.size()) &&
           source.studentFiles[static_cast<size_t>(o.file)];
}

// The function a driver message names: "call to `lambert(Material, ...)'" or
// "function `foo'" (Mesa), "'foo' : no matching overloaded function" (others).
std::string functionNamed(const std::string& message) {
    static const std::regex call(R"(call to [`'"]([A-Za-z_]\w*)\s*\()");
    static const std::regex function(R"(function [`'"]([A-Za-z_]\w*)['`"(])");
    static const std::regex overload(R"('([A-Za-z_]\w*)' : no matching overloaded function)");
    std::smatch m;
    if (std::regex_search(message, m, call) || std::regex_search(message, m, function) ||
        std::regex_search(message, m, overload)) {
        return m[1];
    }
    return {};
}

// "a.glsl is #included by b.glsl:7, which is #included by c.frag:2", or "" for the
// file compiled itself.
std::string inclusionChain(const ShaderSource& source, int file) {
    std::string chain;
    for (int f = file, guard = 0; f > 0 && f < static_cast<int>(source.files.size()) && guard < 64; ++guard) {
        const ShaderSource::Inclusion& inc = source.includedFrom[static_cast<size_t>(f)];
        if (inc.from < 0) break;
        chain += (chain.empty() ? source.files[static_cast<size_t>(f)] + " is #included by "
                                : std::string(", which is #included by ")) +
                 source.where({inc.from, inc.line});
        f = inc.from;
    }
    return chain;
}

// The mapped compile log, and for an error at a call in the framework's (or the
// grader's) code of a function a student's file defines, one more error at that
// definition: its parameters are what the student has to fix.
std::string compileMessage(GLenum stage, const ShaderSource& source, const std::string& driverLog) {
    static const std::regex located(R"(^\d+[:(](\d+)\)?)");
    const std::string mapped = source.mapLog(driverLog);
    std::string extra;
    int firstFile = -1;
    std::istringstream in(driverLog);
    for (std::string line; std::getline(in, line);) {
        std::smatch m;
        if (!std::regex_search(line, m, located)) continue;
        const ShaderSource::Origin at = source.origin(std::stoi(m[1]));
        if (firstFile < 0) firstFile = at.file;
        if (isStudent(source, at)) continue;
        const std::string name = functionNamed(line);
        if (name.empty()) continue;
        const FunctionSites sites = findFunction(source, name);
        const ShaderSource::Origin* defined = preferStudent(source, sites.definitions);
        if (!defined) defined = preferStudent(source, sites.prototypes);
        if (!defined || !isStudent(source, *defined)) continue;
        extra += source.where(*defined) + ": error: " + name + " does not take the arguments " + source.where(at) +
                 " passes it: give it the parameters of the contract (the handout and assignments/include/cg/)\n";
    }
    const std::string kind = stage == GL_VERTEX_SHADER ? "vertex" : "fragment";
    const std::string main = source.files.empty() ? "?" : source.files.front();
    std::string message = extra + mapped + "the " + kind + " shader does not compile (" + main +
                          "): fix the first error above first, later ones often follow from it";
    const std::string chain = inclusionChain(source, firstFile);
    if (!chain.empty()) message += "; " + chain;
    return message;
}

GLuint compileStage(GLenum stage, const ShaderSource& source) {
    const GLuint shader = glCreateShader(stage);
    const char* text = source.text.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        const std::string message = compileMessage(stage, source, infoLog(shader, false));
        glDeleteShader(shader);
        throw ShaderError(message);
    }
    return shader;
}

// A link log read for what the driver gives no line: a function declared and called but
// never defined, found by its name in the sources of both stages.
std::string linkMessage(const std::string& log, const ShaderSource& vertex, const ShaderSource& fragment) {
    std::string located;
    std::set<std::string> done;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);) {
        const std::string name = functionNamed(line);
        if (name.empty() || !done.insert(name).second) continue;
        for (const ShaderSource* source : {&vertex, &fragment}) {
            const FunctionSites sites = findFunction(*source, name);
            if (!sites.definitions.empty()) continue;  // defined in this stage: the other one lacks it
            const ShaderSource::Origin* declared = preferStudent(*source, sites.prototypes);
            const ShaderSource::Origin* called = preferStudent(*source, sites.calls);
            if (!declared && !called) continue;
            const std::string stage = source == &vertex ? "vertex" : "fragment";
            if (declared) {
                located += source->where(*declared) + ": error: " + name + " is declared here" +
                           (called ? " and called at " + source->where(*called) : std::string()) +
                           ", but never defined (in the " + stage + " shader " + source->files.front() +
                           "): write its body, or remove the declaration and its calls\n";
            } else {
                located += source->where(*called) + ": error: " + name + " is called here but never defined (in the " +
                           stage + " shader " + source->files.front() + "): write its body, or remove the call\n";
            }
            break;  // once a function: both stages usually include the same file
        }
    }
    if (!located.empty()) return located + "the shader program does not link: " + log;
    // Nothing to point at (an input the vertex shader does not write, ...): the files.
    std::string files;
    for (const ShaderSource* source : {&vertex, &fragment}) {
        for (const std::string& f : source->files) files += "  " + f + "\n";
    }
    return "the shader program does not link (a function declared but not defined, or an input the vertex "
           "shader does not write?):\n" + log + "\nfiles of the program:\n" + files;
}

}  // namespace

namespace {

CompileTime gCompileTime;

double clockSeconds(clockid_t clock) {
    timespec t{};
    clock_gettime(clock, &t);
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

// Adds the time from its construction to its end (a throw included) to gCompileTime.
struct CompileTimer {
    double wall = clockSeconds(CLOCK_MONOTONIC), cpu = clockSeconds(CLOCK_PROCESS_CPUTIME_ID);
    ~CompileTimer() {
        gCompileTime.wallSeconds += clockSeconds(CLOCK_MONOTONIC) - wall;
        gCompileTime.cpuSeconds += clockSeconds(CLOCK_PROCESS_CPUTIME_ID) - cpu;
        ++gCompileTime.programs;
    }
};

}  // namespace

CompileTime compileTimeSoFar() { return gCompileTime; }

namespace {

bool gKeepPrograms = false;
std::map<std::pair<std::string, std::string>, GLuint> gKeptPrograms;
std::set<GLuint> gKept;

// Every active uniform back to zero (samplers to unit 0), as glLinkProgram leaves them.
void zeroUniforms(GLuint program) {
    GLint count = 0, longest = 0;
    glGetProgramiv(program, GL_ACTIVE_UNIFORMS, &count);
    glGetProgramiv(program, GL_ACTIVE_UNIFORM_MAX_LENGTH, &longest);
    std::vector<char> name(static_cast<size_t>(std::max(longest, 1)) + 16);
    GLint previous = 0;
    glGetIntegerv(GL_CURRENT_PROGRAM, &previous);
    glUseProgram(program);
    const std::vector<float> zeros(16 * 1024, 0.0f);
    const std::vector<GLint> intZeros(16 * 1024, 0);
    for (GLint i = 0; i < count; ++i) {
        GLint size = 0;
        GLenum type = 0;
        GLsizei length = 0;
        glGetActiveUniform(program, static_cast<GLuint>(i), static_cast<GLsizei>(name.size()), &length, &size, &type,
                           name.data());
        const GLint location = glGetUniformLocation(program, name.data());
        if (location < 0) continue;  // in a uniform block
        const GLsizei n = std::min<GLsizei>(size, 1024);
        switch (type) {
            case GL_FLOAT: glUniform1fv(location, n, zeros.data()); break;
            case GL_FLOAT_VEC2: glUniform2fv(location, n, zeros.data()); break;
            case GL_FLOAT_VEC3: glUniform3fv(location, n, zeros.data()); break;
            case GL_FLOAT_VEC4: glUniform4fv(location, n, zeros.data()); break;
            case GL_FLOAT_MAT2: glUniformMatrix2fv(location, n, GL_FALSE, zeros.data()); break;
            case GL_FLOAT_MAT3: glUniformMatrix3fv(location, n, GL_FALSE, zeros.data()); break;
            case GL_FLOAT_MAT4: glUniformMatrix4fv(location, n, GL_FALSE, zeros.data()); break;
            case GL_INT_VEC2: case GL_BOOL_VEC2: glUniform2iv(location, n, intZeros.data()); break;
            case GL_INT_VEC3: case GL_BOOL_VEC3: glUniform3iv(location, n, intZeros.data()); break;
            case GL_INT_VEC4: case GL_BOOL_VEC4: glUniform4iv(location, n, intZeros.data()); break;
            case GL_UNSIGNED_INT: glUniform1uiv(location, n, reinterpret_cast<const GLuint*>(intZeros.data())); break;
            case GL_UNSIGNED_INT_VEC2: glUniform2uiv(location, n, reinterpret_cast<const GLuint*>(intZeros.data())); break;
            case GL_UNSIGNED_INT_VEC3: glUniform3uiv(location, n, reinterpret_cast<const GLuint*>(intZeros.data())); break;
            case GL_UNSIGNED_INT_VEC4: glUniform4uiv(location, n, reinterpret_cast<const GLuint*>(intZeros.data())); break;
            default: glUniform1iv(location, n, intZeros.data()); break;  // int, bool, the samplers
        }
    }
    glUseProgram(static_cast<GLuint>(previous));
    // A type left out above (a double, say) must not leave an error for the next caller
    // of glGetError.
    for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
    }
}

}  // namespace

void keepPrograms(bool on) { gKeepPrograms = on; }

void releaseProgram(unsigned program) {
    if (program && !gKept.count(program)) glDeleteProgram(program);
}

unsigned compileProgram(const ShaderSource& vertex, const ShaderSource& fragment) {
    if (gKeepPrograms) {
        const auto kept = gKeptPrograms.find({vertex.text, fragment.text});
        if (kept != gKeptPrograms.end()) {
            zeroUniforms(kept->second);
            return kept->second;
        }
    }
    const CompileTimer timer;
    const GLuint vs = compileStage(GL_VERTEX_SHADER, vertex);
    GLuint fsh = 0;
    try {
        fsh = compileStage(GL_FRAGMENT_SHADER, fragment);
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    const GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fsh);
    // The framework's fixed attribute locations (framework/shaders/cg/README.md).
    glBindAttribLocation(program, 0, "aPosition");
    glBindAttribLocation(program, 1, "aNormal");
    glBindAttribLocation(program, 2, "aTexcoord");
    glBindAttribLocation(program, 3, "aFaceNormal");
    glBindAttribLocation(program, 4, "aCentroid");
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fsh);
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        const std::string message = linkMessage(infoLog(program, true), vertex, fragment);
        glDeleteProgram(program);
        throw ShaderError(message);
    }
    if (gKeepPrograms) {
        gKeptPrograms[{vertex.text, fragment.text}] = program;
        gKept.insert(program);
    }
    return program;
}

}  // namespace cg::gl
