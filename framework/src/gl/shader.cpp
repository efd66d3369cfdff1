#include "cg/gl/shader.h"

#include "cg/runtime_config.h"

#include <filesystem>
#include <fstream>
#include <glad/gl.h>
#include <regex>
#include <sstream>
#include <system_error>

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

    void include(const std::string& name, const std::string& fromFile, int fromLine) {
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
        addSource(text.str(), displayPath(canonical.string()), library_.isStudentFile(name));
    }

    // One file's text (or generated text) with its includes expanded.
    void addSource(const std::string& text, const std::string& shown, bool student) {
        out.files.push_back(shown);
        const int index = static_cast<int>(out.files.size());
        out.text += "#line 1 " + std::to_string(index) + "\n";
        bool inBlock = false;
        std::istringstream in(text);
        std::string line;
        for (int number = 1; std::getline(in, line); ++number) {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            const std::string code = stripComments(line, inBlock);
            std::smatch match;
            if (std::regex_match(code, match, includePattern())) {
                include(match[1].str(), shown, number);
                out.text += "#line " + std::to_string(number + 1) + " " + std::to_string(index) + "\n";
                continue;
            }
            if (std::regex_match(code, versionPattern())) {
                out.text += "// (#version is set by the framework) " + line + "\n";
                continue;
            }
            if (student) {
                for (std::sregex_iterator it(code.begin(), code.end(), todoPattern()), end; it != end; ++it) {
                    out.todos.push_back({(*it)[1].str(), shown, number});
                }
            }
            out.text += line + "\n";
        }
    }

    ShaderSource out;

private:
    const ShaderLibrary& library_;
    std::set<std::string> seen_;
};

}  // namespace

std::string ShaderSource::mapLog(const std::string& driverLog) const {
    // Mesa: "0:12(5): error: ..."; NVIDIA: "0(12) : error ..."; AMD/Intel: "ERROR: 0:12: ...".
    static const std::regex mesa(R"((\d+):(\d+)\((\d+)\))");
    static const std::regex nvidia(R"((\d+)\((\d+)\) ?)");
    static const std::regex generic(R"((ERROR|WARNING): (\d+):(\d+):)");
    auto fileOf = [this](int source) {
        if (source >= 1 && source <= static_cast<int>(files.size())) return files[source - 1];
        return std::string("<generated prologue>");
    };
    std::istringstream in(driverLog);
    std::string line, mapped;
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_search(line, m, mesa) && m.position(0) == 0) {
            line = fileOf(std::stoi(m[1])) + ":" + m[2].str() + ":" + m[3].str() + m.suffix().str();
        } else if (std::regex_search(line, m, nvidia) && m.position(0) == 0) {
            line = fileOf(std::stoi(m[1])) + ":" + m[2].str() + m.suffix().str();
        } else if (std::regex_search(line, m, generic)) {
            line = m.prefix().str() + fileOf(std::stoi(m[2])) + ":" + m[3].str() + ": " +
                   (m[1] == "ERROR" ? "error" : "warning") + m.suffix().str();
        }
        mapped += line + "\n";
    }
    return mapped;
}

ShaderLibrary::ShaderLibrary(std::vector<std::string> studentDirs, std::string stubDir,
                             std::string frameworkDir, std::set<std::string> studentNames)
    : studentDirs_(std::move(studentDirs)),
      stubDir_(std::move(stubDir)),
      frameworkDir_(std::move(frameworkDir)),
      studentNames_(std::move(studentNames)) {}

ShaderLibrary ShaderLibrary::forModule(const RuntimeConfig& config, const ModuleInfo& module) {
    std::set<std::string> names;
    const std::string prefix = "shaders/";
    for (const std::string& file : config.studentFiles()) {
        if (file.rfind(prefix, 0) == 0) names.insert(file.substr(prefix.size()));
    }
    return ShaderLibrary(module.shaderDirs, config.stubShaderDir(), config.frameworkShaderDir(), names);
}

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
        for (const std::string& dir : studentDirs_) {
            if (findIn(dir, name, found)) return found;
        }
        if (findIn(stubDir_, name, found)) return found;
        throw Error("the student shader \"" + name + "\" is in neither the submission nor assignments/shaders");
    }
    if (findIn(frameworkDir_, name, found)) return found;
    throw Error("no shader \"" + name + "\" in " + frameworkDir_ +
                " (student files are only those listed in assignments/student-files.txt)");
}

ShaderSource ShaderLibrary::assemble(const std::string& name, const std::string& prologue) const {
    Assembler assembler(*this);
    assembler.out.text = "#version 330 core\n" + prologue + "#define CG_TODO(tag)\n";
    assembler.include(name, "", 0);
    return std::move(assembler.out);
}

ShaderSource ShaderLibrary::assembleText(const std::string& text, const std::string& displayName,
                                         const std::string& prologue) const {
    Assembler assembler(*this);
    assembler.out.text = "#version 330 core\n" + prologue + "#define CG_TODO(tag)\n";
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

GLuint compileStage(GLenum stage, const ShaderSource& source) {
    const GLuint shader = glCreateShader(stage);
    const char* text = source.text.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        const std::string log = source.mapLog(infoLog(shader, false));
        glDeleteShader(shader);
        const std::string main = source.files.empty() ? "?" : source.files.front();
        throw ShaderError(main + ": the " + (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                          " shader does not compile:\n" + log);
    }
    return shader;
}

}  // namespace

unsigned compileProgram(const ShaderSource& vertex, const ShaderSource& fragment) {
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
        // Link errors name no line; the files involved are what helps.
        std::string files;
        for (const std::string& f : fragment.files) files += "  " + f + "\n";
        const std::string log = infoLog(program, true);
        glDeleteProgram(program);
        throw ShaderError("the shader program does not link (a function declared but not defined, or "
                          "an input the vertex shader does not write?):\n" + log +
                          "\nfiles of the fragment shader:\n" + files);
    }
    return program;
}

}  // namespace cg::gl
