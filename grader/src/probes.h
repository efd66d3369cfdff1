#pragma once
// Probes: how the grader feeds one contract function with numbers and reads its
// answer. A probe knows the function's inputs (named fields of floats), how to make
// seeded random and extreme inputs for it (DESIGN.md 3.4), how to call it through a
// module's CourseApi (only the worker does that), and the usual mistakes that explain
// a wrong answer ("suspects"), which only the parent evaluates.
#include "cg/course_api.h"
#include "rng.h"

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
// When most failing inputs match it, the grader prints `hint`.
struct Suspect {
    const char* hint;
    void (*candidate)(const float* in, float* out);
};

struct Probe {
    std::string function;  // "reflection"
    std::string task;      // "A1T1": the CG_TODO tag and the handout's task
    std::vector<Field> fields;
    int outputWidth = 3;
    void (*evaluate)(const CourseApi& api, const float* in, float* out) = nullptr;
    std::vector<ProbeInput> (*random)(Rng& rng, int count) = nullptr;
    std::vector<ProbeInput> (*extreme)() = nullptr;
    // BRDFs: inputs for the lobe plot, labelled "lobe:<θi>:<θv>" in degrees.
    std::vector<ProbeInput> (*lobe)() = nullptr;
    std::vector<Suspect> suspects;
    // Its GLSL twin, where the contract has one (DESIGN.md 3.3): the student file that
    // defines it and the call, in terms of the field names (a field "m.kd" is a member
    // of a Material m). Empty for C++-only functions.
    std::string glslFile;
    std::string glslCall;
    std::string glslTask;  // the CG_TODO tag of the GLSL version: "A1T5"
    // The contract functions it calls: when their tests fail, its failure may be theirs.
    std::vector<std::string> dependsOn;

    int inputWidth() const;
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

// A Material as probe inputs: the fields of cg::Material in order (19 floats), of which
// those named in `shown` are printed.
inline constexpr int kMaterialWidth = 19;
std::vector<Field> materialFields(std::initializer_list<const char*> shown);
Material materialAt(const float* in);
void appendMaterial(const Material& m, std::vector<float>& out);

// "(0.1, 0.2, 0.97)" with enough digits to tell float values apart.
std::string formatVector(const float* values, int width);

}  // namespace cg::grader
