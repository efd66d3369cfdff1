#pragma once
// Probes: how the grader feeds one contract function with numbers and reads its
// answer. A probe knows the function's inputs (named fields of floats), how to make
// seeded random and extreme inputs for it (grazing, L = V = N, L = -V, below the surface,
// parameter extremes, a zero normal), how to call it through a
// module's CourseApi (only the worker does that), and the usual mistakes that explain
// a wrong answer ("suspects"), which only the parent evaluates.
#include "cg/course_api.h"
#include "probes/rng.h"

#include <functional>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cg::grader {

struct Field {
    const char* name;   // as in the contract: "l", "n"; "m.kd" for a member of the Material m
    int width;          // floats
    bool shown = true;  // printed in messages (a material field the function ignores is not)
};

struct ProbeInput {
    std::vector<float> values;
    std::string label;  // extreme cases say what they are: "L = -V (no half vector)"
};

// A common mistake: `candidate` computes what a function with that mistake returns.
// When most failing inputs match it, the grader prints `hint`. A std::function, so that
// one helper can wrap each suspect's formula in the reading of its input and the
// writing of its answer (probes_a2.h).
struct Suspect {
    const char* hint;
    std::function<void(const float* in, float* out)> candidate;
};

// How a GLSL twin is run: a function of its arguments alone (A1, A2); or one that also
// reads the framework's uniforms (illuminate), a vertex shader's main() or a fragment
// shader's main() (assignment 3's stages; grader/src/worker/glsl_stage.h).
enum class GlslStage { Function, Uniforms, Vertex, Fragment };

// One input of a GLSL stage twin: what the generated shader fills from the probe's input.
struct GlslField {
    enum Slot {
        Local,      // an argument of glslCall, declared in the generated main()
        Global,     // a uniform of cg/common.glsl, a plain global in probe mode (CG_PROBE)
        Attribute,  // a vertex attribute of the student's vertex shader ("aNormal")
        Varying,    // an input of the student's fragment shader ("vWorldNormal")
        Unused,     // an input of the C++ function that the GLSL stage has no way to read
    };
    const char* name;  // "uModel", "uMaterial.kd", "uPointLightPosition[0]", "aNormal"
    const char* type;  // "float", "int", "vec2", "vec3", "vec4", "mat3", "mat4"
    Slot slot = Global;
    // Floats it takes: 1 for "float" and "int", 9 for "mat3", 16 for "mat4", n for "vecn".
    int width() const {
        const std::string t = type;
        if (t == "mat3") return 9;
        if (t == "mat4") return 16;
        if (t.rfind("vec", 0) == 0) return t[3] - '0';
        return 1;
    }
};

// One output of a vertex stage twin, captured by transform feedback.
struct GlslOutput {
    const char* name;  // "gl_Position", "vColour"
    int width;
};

struct Probe {
    std::string function;  // "reflection"
    std::string task;      // "A1T1": the CG_TODO tag and the handout's task
    std::vector<Field> fields;
    int outputWidth = 3;
    // The output's parts, where it has several (a vertex stage's Varyings): printed as
    // "clipPosition=(...), colour=(...)". Empty: one vector.
    std::vector<Field> outputFields;
    void (*evaluate)(const CourseApi& api, const float* in, float* out) = nullptr;
    std::vector<ProbeInput> (*random)(Rng& rng, int count) = nullptr;
    std::vector<ProbeInput> (*extreme)() = nullptr;
    // BRDFs: inputs for the lobe plot, labelled "lobe:<θi>:<θv>" in degrees.
    std::vector<ProbeInput> (*lobe)() = nullptr;
    std::vector<Suspect> suspects;
    // Its GLSL twin, where the contract has one (assignments/shaders/): the student file that
    // defines it and the call, in terms of the field names (a field "m.kd" is a member
    // of a Material m). Empty for C++-only functions.
    std::string glslFile;
    std::string glslCall;
    std::string glslTask;  // the CG_TODO tag of the GLSL version: "A1G1"
    // Assignment 3's stage twins (glslStage other than Function): glslFile is the student's
    // shader ("shading.glsl", "flat.vert"), glslCall the call for Uniforms, glslFields
    // what the shader reads, in order, and glslInputs turns the probe's input into those
    // floats where the GLSL contract differs (null: the same floats). Vertex twins list
    // the outputs they capture (widths adding up to outputWidth); a fragment twin answers
    // its colour output's first outputWidth components; glslAnswer adapts an answer where
    // the probe's output is not what the shader writes (a normal's direction alone).
    GlslStage glslStage = GlslStage::Function;
    std::vector<GlslField> glslFields;
    void (*glslInputs)(const float* in, float* out) = nullptr;
    std::vector<GlslOutput> glslOutputs;
    void (*glslAnswer)(float* out) = nullptr;  // one GLSL answer made the probe's output (null: as it is)
    // Assignment 4's GLSL look-up (A4G1) reads a measured table as a 3D texture: the table
    // an input names (null: the twin reads none). The worker binds each distinct table
    // as uBrdfTable (cg/brdf_table.glsl) and draws once per table (worker/glsl.cpp).
    BrdfTable (*glslTable)(const float* input) = nullptr;
    // The contract functions it calls: when their tests fail, its failure may be theirs.
    std::vector<std::string> dependsOn;
    // Whether a shown field is printed for this input (`input`: its first float; null:
    // always). Assignment 3's probes leave out the lights beyond the light counts.
    bool (*printed)(const Field& field, const float* input) = nullptr;

    int inputWidth() const;
    // An answer as a student reads it: its parts named (outputFields), or one vector.
    std::string describeOutput(const float* out) const;
    // "l=(0.1, 0.2, 0.97), n=(0, 0, 1)"
    std::string describe(const float* in) const;
};

// Throws cg::Error naming the known functions.
const Probe& findProbe(const std::string& function);
const std::vector<Probe>& allProbes();

// Per assignment (probes_a1.cpp, ...).
std::vector<Probe> assignment1Probes();
std::vector<Probe> assignment2Probes();
std::vector<Probe> assignment3Probes();
// The GLSL twin of an assignment 3 probe, by its function (probes_a3_glsl.cpp); others
// are left as they are.
void describeA3GlslTwin(Probe& probe);
// The same for assignment 4's tabulatedBrdf (probes_a4_glsl.cpp: A4G1, measured.glsl).
void describeA4GlslTwin(Probe& probe);

// A Material as probe inputs: the fields of cg::Material in order (19 floats), named
// `prefix` + member ("m.kd" for a BRDF's argument m, "u.material.kd" in assignment 3's
// uniforms), of which the members named in `shown` ("kd") are printed.
inline constexpr int kMaterialWidth = 19;
std::vector<Field> materialFields(std::initializer_list<const char*> shown, const std::string& prefix = "m.");
Material materialAt(const float* in);
void appendMaterial(const Material& m, std::vector<float>& out);
// A material with every parameter at a middle value, where the extreme cases and the
// property tests start.
Material baseMaterial();
// A name made at run time that lives as long as the program: Field and GlslField hold
// plain pointers, and the probes are built once.
const char* lastingName(const std::string& name);

// Three floats of a probe's input as a vector; a vector into three floats of an answer.
inline glm::vec3 vec(const float* p) { return glm::vec3(p[0], p[1], p[2]); }
inline void put(float* out, glm::vec3 v) {
    out[0] = v.x;
    out[1] = v.y;
    out[2] = v.z;
}

// The input record of a BRDF (assignments/include/cg/brdf.h), one layout for the probes
// and the property tests: the Material (kMaterialWidth floats), then the directions in
// the contract's argument order, three floats each: n, l, v; Ward's model also takes its
// tangent t, which stands after n.
struct BrdfInput {
    Material m;
    glm::vec3 n{0.0f}, l{0.0f}, v{0.0f};
    std::optional<glm::vec3> t;  // Ward's tangent; the other BRDFs take none
};
// Reads a record; `withTangent` for Ward's.
BrdfInput unpackBrdf(const float* in, bool withTangent = false);
// The record's floats, in the layout above.
ProbeInput packBrdf(const BrdfInput& x, std::string label = "");
// Writes the record over the one at `out` (the same layout, so the same width).
void storeBrdf(const BrdfInput& x, float* out);

// "(0.1, 0.2, 0.97)" with enough digits to tell float values apart.
std::string formatVector(const float* values, int width);

}  // namespace cg::grader
