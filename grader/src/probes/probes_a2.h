#pragma once
// What the probes of assignment 2 share (private to grader/src/probes/). The probes
// follow the lecture: the lobe models (probes_a2_lobes.cpp), the microfacet terms and
// Cook-Torrance as their product (probes_a2_microfacet.cpp), Fresnel
// (probes_a2_fresnel.cpp); probes_a2.cpp makes the BRDFs' inputs and lists the probes.
#include "cg/math.h"
#include "probes/probes.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace cg::grader::a2 {

// --- the inputs of a BRDF (probes_a2.cpp) ------------------------------------

float logUniform(Rng& rng, float lo, float hi);
Material randomMaterial(Rng& rng);
// The material of the lobe plots: a white specular lobe on gold, roughness 0.25.
Material lobeMaterial();
// An orthonormal basis t, b around the unit vector n.
void basis(glm::vec3 n, glm::vec3& t, glm::vec3& b);
// Directions that reach every part of a lobe, and a few below the surface.
void randomDirections(Rng& rng, glm::vec3& n, glm::vec3& l, glm::vec3& v);
std::vector<ProbeInput> brdfRandom(Rng& rng, int count);

// The material parameters an extreme case varies, so that each BRDF gets only the cases
// of what it reads (Phong's test has no "eta = 1e3").
enum Reads : unsigned { kDirections = 0, kShininess = 1, kRoughness = 2, kFresnel = 4 };
// The extreme cases of the directions and of the parameters in `reads`.
std::vector<ProbeInput> brdfExtreme(unsigned reads);
// The same as a plain function, as Probe::extreme takes one.
template <unsigned reads>
std::vector<ProbeInput> brdfExtremeOf() {
    return brdfExtreme(reads);
}
// The plane of incidence at 30 and 60 degrees, for the lobe plot.
std::vector<ProbeInput> lobeFor(const Material& m);

// A probe of a BRDF f(m, n, l, v) of brdf.glsl, printing the material fields in
// `materialShown`, with the lobe plot of lobeMaterial().
Probe brdfProbe(const char* function, const char* task, const char* glslTag,
                std::initializer_list<const char*> materialShown,
                void (*evaluate)(const CourseApi&, const float*, float*), std::vector<ProbeInput> (*extreme)());

// A probe of another function of brdf.glsl (a term of a BRDF), whose arguments are
// `fields` in order.
Probe termProbe(const char* function, const char* task, const char* glslTag, std::vector<Field> fields,
                int outputWidth, void (*evaluate)(const CourseApi&, const float*, float*),
                std::vector<ProbeInput> (*random)(Rng&, int), std::vector<ProbeInput> (*extreme)());

// Probe::evaluate of the BRDF `call` of the CourseApi (a macro: each BRDF is another
// member, and evaluate is a plain function).
#define CG_BRDF_EVALUATE(call)                                                                \
    [](const CourseApi& api, const float* in, float* out) {                                   \
        const BrdfInput x = unpackBrdf(in);                                                   \
        put(out, api.call(x.m, x.n, x.l, x.v));                                               \
    }

// A scalar function's input: its floats as they are.
ProbeInput floats(std::initializer_list<float> values, std::string label = "");

// --- reference pieces, for the suspects ---------------------------------------

inline bool above(const BrdfInput& x) { return aboveSurface(x.n, x.l, x.v); }
inline float lobe(float c, float s) { return std::pow(std::max(c, 0.0f), s); }
inline glm::vec3 mirror(glm::vec3 l, glm::vec3 n) { return 2.0f * glm::dot(l, n) * n - l; }
inline glm::vec3 half(glm::vec3 l, glm::vec3 v) {
    const glm::vec3 s = l + v;
    const float length = glm::length(s);
    return length < 1e-6f ? glm::vec3(0.0f) : s / length;
}
// The contract's Beckmann D and Cook-Torrance G (probes_a2_microfacet.cpp).
float beckmannOf(float c, float m);
float geometryOf(glm::vec3 n, glm::vec3 h, glm::vec3 l, glm::vec3 v);
// The exact Fresnel reflectances (probes_a2_fresnel.cpp).
float dielectricOf(float cosI, float eta);
glm::vec3 conductor3(float c, glm::vec3 eta, glm::vec3 k);

// --- the suspect helper ----------------------------------------------------------
// A suspect states only its formula, as a lambda of one of the records below; the helper
// reads the record from the probe's input, asks the formula where the record says it
// applies (answering 0 elsewhere) and writes the answer.

// A BRDF's input, for a suspect that keeps the contract's rule: 0 unless the light and
// the viewer are both above the surface.
struct Above : BrdfInput {
    static Above read(const float* in) { return {unpackBrdf(in)}; }
    bool applies() const { return above(*this); }
};
// A BRDF's input, for a suspect whose mistake is that very rule: its formula everywhere.
struct AnySide : BrdfInput {
    static AnySide read(const float* in) { return {unpackBrdf(in)}; }
    bool applies() const { return true; }
};
// Ward's input (with its tangent), keeping the rule.
struct WardAbove : BrdfInput {
    static WardAbove read(const float* in) { return {unpackBrdf(in, true)}; }
    bool applies() const { return above(*this); }
};
// The scalar functions' inputs, in the contract's argument order; their formulas state
// their own domain.
struct BeckmannArgs {
    float cosThetaH, m;
    static BeckmannArgs read(const float* in) { return {in[0], in[1]}; }
    bool applies() const { return true; }
};
struct GeometryArgs {
    glm::vec3 n, h, l, v;
    static GeometryArgs read(const float* in) { return {vec(in), vec(in + 3), vec(in + 6), vec(in + 9)}; }
    bool applies() const { return true; }
};
struct SchlickArgs {
    float cosTheta;
    glm::vec3 f0;
    static SchlickArgs read(const float* in) { return {in[0], vec(in + 1)}; }
    bool applies() const { return true; }
};
struct DielectricArgs {
    float cosThetaI, eta;
    static DielectricArgs read(const float* in) { return {in[0], in[1]}; }
    bool applies() const { return true; }
};
struct ConductorArgs {
    float cosThetaI;
    glm::vec3 eta, k;
    static ConductorArgs read(const float* in) { return {in[0], vec(in + 1), vec(in + 4)}; }
    bool applies() const { return true; }
};

inline void store(float* out, float value) { out[0] = value; }
inline void store(float* out, glm::vec3 value) { put(out, value); }

// The record and the answer type of a formula, from its lambda's call operator.
template <class F>
struct FormulaOf : FormulaOf<decltype(&F::operator())> {};
template <class C, class R, class A>
struct FormulaOf<R (C::*)(const A&) const> {
    using In = A;
    using Out = R;
};

template <class F>
Suspect suspect(const char* hint, F formula) {
    using In = typename FormulaOf<F>::In;
    using Out = typename FormulaOf<F>::Out;
    return {hint, [formula](const float* in, float* out) {
                const In x = In::read(in);
                store(out, x.applies() ? formula(x) : Out(0.0f));
            }};
}

// --- the probes, by part of the lecture -------------------------------------------

// Lambert, Phong, normalized Phong, Blinn-Phong, normalized Blinn-Phong; Ward.
std::vector<Probe> lobeProbes();
Probe wardProbe();
// Beckmann D, the geometric attenuation G; Cook-Torrance, D G F over 4 (N.L)(N.V).
std::vector<Probe> microfacetTermProbes();
Probe cookTorranceProbe();
// Schlick, the exact dielectric and conductor reflectances.
std::vector<Probe> fresnelProbes();

}  // namespace cg::grader::a2
