// cg-brdf-dispatch-glsl: writes cg/brdf_dispatch.glsl, GLSL's evaluateBrdf, from the list
// of reflection models (cg/reflection_models.h), so that its specialised (CG_MODEL) and
// uber-shader (uReflectionModel) branches and the C++ dispatch cannot drift apart.
//
//   cg-brdf-dispatch-glsl OUT            writes OUT (the build does, into its own folder)
//   cg-brdf-dispatch-glsl --check FILE   exit 1, naming the first differing line, when
//                                        FILE is not what the list makes (a CTest case
//                                        checks the copy in framework/shaders/cg/)
//
// The programs and the grader's sandbox read the checked-in copy: the shader search
// knows only the source tree's framework/shaders (cg/runtime_config.h).
#include "cg/reflection_models.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

// The C++ call expressions of cg/reflection_models.h, spelled out as text: the same
// tokens, with GLSL's tangent helper.
#define CG_TEXT_OF(...) #__VA_ARGS__
#define CG_EXPANDED_TEXT_OF(...) CG_TEXT_OF(__VA_ARGS__)

struct GlslRow {
    const char* enumerator;  // "BlinnPhong"
    int number;              // CG_MODEL, uReflectionModel
    const char* call;        // "lambert(m, n, l, v) + blinnPhong(m, n, l, v)"
    cg::BrdfForm form;
};

constexpr GlslRow kRows[] = {
#define CG_GLSL_ROW(model, name, function, form) \
    {#model, cg::glslModelNumber(cg::ReflectionModel::model), CG_EXPANDED_TEXT_OF(CG_BRDF_CALL_##form(function, cgWardTangent)), cg::BrdfForm::form},
    CG_REFLECTION_MODELS(CG_GLSL_ROW)
#undef CG_GLSL_ROW
};

// "BlinnPhongNormalized" -> "CG_MODEL_BLINN_PHONG_NORMALIZED".
std::string macroName(const std::string& enumerator) {
    std::string name = "CG_MODEL_";
    for (size_t i = 0; i < enumerator.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(enumerator[i]);
        if (i > 0 && std::isupper(c) && std::islower(static_cast<unsigned char>(enumerator[i - 1]))) name += '_';
        name += static_cast<char>(std::toupper(c));
    }
    return name;
}

std::string dispatchText() {
    // The tabulated models' branches read a table the framework binds only for a material
    // that has one, through the student's measured.glsl, which the framework includes only
    // then (defining CG_TABULATED): they come first, their call under that guard, so that
    // every other program compiles without measured.glsl and the last branch stays the
    // default.
    std::vector<GlslRow> tabulated, branches;
    bool needsTangent = false;
    for (const GlslRow& row : kRows) {
        if (!cg::hasGlslBranch(row.form)) continue;
        (row.form == cg::BrdfForm::Tabulated ? tabulated : branches).push_back(row);
        needsTangent = needsTangent || row.form == cg::BrdfForm::WithTangent;
    }
    std::ostringstream out;
    out << "// Written by the build from framework/include/cg/reflection_models.h, the list of\n"
           "// reflection models (framework/src/brdf_dispatch_glsl.cpp): edit the list, not this\n"
           "// file, and build the target update_brdf_dispatch to rewrite it.\n"
           "//\n"
           "// evaluateBrdf(): f_r of the model the material names, calling your brdf.glsl. The lobe\n"
           "// models reflect with a Lambertian diffuse part too (kd/pi + the lobe), as the lecture's\n"
           "// Phong model does; the others carry their own. The framework #defines CG_MODEL per\n"
           "// material, so only that model is compiled in; the uber-shader (CG_DYNAMIC, for\n"
           "// comparison) carries all of them and switches on uReflectionModel.\n"
           "// framework/module_glue/dispatch.cpp is the same in C++.\n"
           "#include \"brdf.glsl\"\n\n";
    for (const GlslRow& row : kRows) {
        if (cg::hasGlslBranch(row.form)) out << "#define " << macroName(row.enumerator) << ' ' << row.number << '\n';
    }
    if (needsTangent) {
        out << "\n// Ward's tangent: y projected onto the tangent plane (x where n is parallel to y), as in\n"
               "// the C++ evaluateBrdf.\n"
               "vec3 cgWardTangent(vec3 n) {\n"
               "    vec3 t = vec3(0.0, 1.0, 0.0) - n.y * n;\n"
               "    if (dot(t, t) < 1e-8) t = vec3(1.0, 0.0, 0.0) - n.x * n;\n"
               "    return normalize(t);\n"
               "}\n";
    }
    if (!tabulated.empty()) {
        out << "\n// A measured table's model: your measured.glsl's tabulatedBrdf(n, l, v) reads the table\n"
               "// the framework binds (cg/brdf_table.glsl), not a field of the material. The framework\n"
               "// includes measured.glsl and defines CG_TABULATED only for a material with a table.\n"
               "#ifdef CG_TABULATED\n"
               "vec3 tabulatedBrdf(Material m, vec3 n, vec3 l, vec3 v) { return tabulatedBrdf(n, l, v); }\n"
               "#endif\n";
    }
    out << "\n#if defined(CG_DYNAMIC) && !defined(CG_PROBE)  // the grader's probes declare it in cg/common.glsl\n"
           "uniform int uReflectionModel;\n"
           "#endif\n\n"
           "vec3 evaluateBrdf(Material m, vec3 n, vec3 l, vec3 v) {\n"
           "#ifdef CG_DYNAMIC\n";
    // Without a table (CG_TABULATED undefined) a tabulated material reflects nothing, as the
    // C++ evaluateBrdf gives black for a material whose table is null.
    const auto tabulatedBody = [&out](const GlslRow& row, const char* indent) {
        out << "#ifdef CG_TABULATED\n"
            << indent << "return " << row.call << ";\n"
            << "#else\n"
            << indent << "return vec3(0.0);\n"
            << "#endif\n";
    };
    for (const GlslRow& row : tabulated) {
        out << "    if (uReflectionModel == " << macroName(row.enumerator) << ") {\n";
        tabulatedBody(row, "        ");
        out << "    }\n";
    }
    // The last branch takes every other number too, as a default.
    for (size_t i = 0; i < branches.size(); ++i) {
        if (i + 1 < branches.size()) {
            out << "    if (uReflectionModel == " << macroName(branches[i].enumerator) << ") return " << branches[i].call << ";\n";
        } else {
            out << "    return " << branches[i].call << ";\n";
        }
    }
    for (const GlslRow& row : tabulated) {
        out << "#elif CG_MODEL == " << macroName(row.enumerator) << '\n';
        tabulatedBody(row, "    ");
    }
    for (size_t i = 0; i < branches.size(); ++i) {
        if (i + 1 < branches.size()) {
            out << "#elif CG_MODEL == " << macroName(branches[i].enumerator) << '\n';
        } else {
            out << "#else\n";
        }
        out << "    return " << branches[i].call << ";\n";
    }
    out << "#endif\n"
           "}\n";
    return out.str();
}

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

int check(const std::string& path, const std::string& expected) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::cerr << path << ": cannot open\n";
        return 1;
    }
    std::ostringstream read;
    read << in.rdbuf();
    const std::string actual = read.str();
    if (actual == expected) return 0;
    const std::vector<std::string> want = linesOf(expected), have = linesOf(actual);
    size_t line = 0;
    while (line < want.size() && line < have.size() && want[line] == have[line]) ++line;
    std::cerr << path << ":" << line + 1 << ": not what the list of reflection models "
              << "(framework/include/cg/reflection_models.h) makes:\n"
              << "  the list makes: " << (line < want.size() ? want[line] : "(the end of the file)") << "\n"
              << "  the file has:   " << (line < have.size() ? have[line] : "(the end of the file)") << "\n"
              << "Rewrite it with: cmake --build <build> --target update_brdf_dispatch\n";
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string text = dispatchText();
    if (argc == 3 && std::string(argv[1]) == "--check") return check(argv[2], text);
    if (argc != 2 || argv[1][0] == '-') {
        std::cerr << "usage: " << argv[0] << " OUT | --check FILE\n";
        return 2;
    }
    const std::filesystem::path out = argv[1];
    // Make's rules, unlike Ninja's, do not create an output's folder.
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    std::ofstream file(out, std::ios::binary);
    file << text;
    if (!file.flush()) {
        std::cerr << out.string() << ": cannot write\n";
        return 1;
    }
    return 0;
}
