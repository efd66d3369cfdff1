// Probes of assignment 2 (assignments/include/cg/brdf.h): inputs that cover the
// parameter ranges of assignments/include/cg/material.h, extreme cases that are well defined (so that every
// correct implementation agrees on them; the broader extremes are checked for finiteness
// by the property tests), and the common mistakes that explain wrong answers.
// This file makes the BRDFs' inputs and lists the probes; the probes stand in
// probes_a2_lobes.cpp, probes_a2_microfacet.cpp and probes_a2_fresnel.cpp.
#include "probes/probes_a2.h"

#include "probes/lobe.h"

namespace cg::grader {
namespace a2 {

float logUniform(Rng& rng, float lo, float hi) { return lo * std::pow(hi / lo, rng.uniform()); }

Material randomMaterial(Rng& rng) {
    Material m;
    m.ka = glm::vec3(rng.uniform(), rng.uniform(), rng.uniform());
    m.kd = glm::vec3(rng.uniform(), rng.uniform(), rng.uniform());
    m.ks = glm::vec3(rng.uniform(), rng.uniform(), rng.uniform());
    // Up to 1000: beyond, float rounding of R·V alone moves pow(R·V, s) by more than any
    // tolerance that still separates right from wrong.
    m.shininess = logUniform(rng, 0.5f, 1000.0f);
    m.roughness = logUniform(rng, 0.02f, 1.0f);
    m.eta = glm::vec3(rng.uniform(0.2f, 3.0f), rng.uniform(0.2f, 3.0f), rng.uniform(0.2f, 3.0f));
    if (rng.uniform() < 0.5f) m.k = glm::vec3(rng.uniform(0, 5), rng.uniform(0, 5), rng.uniform(0, 5));
    m.alpha = glm::vec2(logUniform(rng, 0.05f, 0.8f), logUniform(rng, 0.05f, 0.8f));
    return m;
}

// An orthonormal basis around a unit vector (Duff et al. 2017).
void basis(glm::vec3 n, glm::vec3& t, glm::vec3& b) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

namespace {

glm::vec3 perturb(Rng& rng, glm::vec3 d, float angle) {
    glm::vec3 t, b;
    basis(d, t, b);
    const float a = angle * rng.uniform(), phi = 6.2831853f * rng.uniform();
    return glm::normalize(std::cos(a) * d + std::sin(a) * (std::cos(phi) * t + std::sin(phi) * b));
}

}  // namespace

// Directions that reach every part of a lobe: near the mirror direction (at widths from
// very narrow to wide), anywhere above the surface, and a few below it.
void randomDirections(Rng& rng, glm::vec3& n, glm::vec3& l, glm::vec3& v) {
    n = rng.unitVector();
    l = rng.hemisphere(n);
    if (rng.uniform() < 0.08f) l = -l;
    const float u = rng.uniform();
    if (u < 0.45f) {
        v = perturb(rng, glm::normalize(mirror(l, n)), logUniform(rng, 0.002f, 0.5f));
    } else if (u < 0.92f) {
        v = rng.hemisphere(n);
    } else {
        v = -rng.hemisphere(n);
    }
}

std::vector<ProbeInput> brdfRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int i = 0; i < count; ++i) {
        const Material m = randomMaterial(rng);
        glm::vec3 n, l, v;
        randomDirections(rng, n, l, v);
        inputs.push_back(packBrdf({m, n, l, v}));
    }
    return inputs;
}

// The extreme cases (grazing, L = V = N, L = -V, below, parameter extremes) where the
// answer is well conditioned.
std::vector<ProbeInput> brdfExtreme(unsigned reads) {
    const glm::vec3 z(0, 0, 1), o(0.0f);
    const Material base = baseMaterial();
    auto with = [&](auto change) {
        Material m = base;
        change(m);
        return m;
    };
    const glm::vec3 grazing(1.0f, 0.0f, 1e-7f);       // N·L = 1e-7
    const glm::vec3 grazingMirror(-1.0f, 0.0f, 1e-7f);
    const glm::vec3 tilted(0.6f, 0.0f, 0.8f);
    // 74 degrees from N, on the light's side (R(L).V < 0) and on the mirror side.
    const glm::vec3 sameSide(0.96f, 0.0f, 0.28f), mirrorSide(-0.96f, 0.0f, 0.28f);
    const std::vector<std::pair<unsigned, ProbeInput>> cases = {
        {kDirections, packBrdf({base, z, z, z}, "L = V = N")},
        {kShininess,
         packBrdf({with([](Material& m) { m.shininess = 0.0f; }), z, z, z}, "L = V = N, shininess 0")},
        {kShininess,
         packBrdf({with([](Material& m) { m.shininess = 0.0f; }), z, tilted, glm::vec3(0, 0.6f, 0.8f)},
                  "shininess 0, off the mirror direction")},
        {kShininess,
         packBrdf({with([](Material& m) { m.shininess = 1e6f; }), z, z, z}, "L = V = N, shininess 1e6")},
        {kShininess, packBrdf({with([](Material& m) { m.shininess = 1e6f; }), z, tilted, z},
                              "shininess 1e6, 37 degrees off")},
        {kShininess,
         packBrdf({with([](Material& m) { m.shininess = 1e4f; }), z, z, z}, "L = V = N, shininess 1e4")},
        {kShininess,
         packBrdf({with([](Material& m) { m.shininess = 2.5f; }), z, tilted, sameSide},
                  "shininess 2.5, light 37 and viewer 74 degrees from N on one side (R(L).V < 0)")},
        {kRoughness,
         packBrdf({with([](Material& m) { m.roughness = 1e-4f; }), z, z, z}, "L = V = N, roughness 1e-4")},
        {kRoughness, packBrdf({with([](Material& m) { m.roughness = 1e-4f; }), z, tilted, z},
                              "roughness 1e-4, off the peak")},
        {kRoughness,
         packBrdf({with([](Material& m) { m.roughness = 1.0f; }), z, z, z}, "L = V = N, roughness 1")},
        {kFresnel, packBrdf({with([](Material& m) { m.eta = glm::vec3(1.0f); }), z, tilted, z},
                            "eta = 1 (no interface)")},
        {kFresnel,
         packBrdf({with([](Material& m) { m.eta = glm::vec3(1e-3f); }), z, tilted, z}, "eta = 1e-3")},
        {kFresnel, packBrdf({with([](Material& m) { m.eta = glm::vec3(1e3f); }), z, tilted, z}, "eta = 1e3")},
        {kFresnel, packBrdf({with([](Material& m) { m.k = glm::vec3(1e3f); }), z, tilted, z}, "k = 1e3")},
        {kDirections,
         packBrdf({base, z, tilted, mirrorSide}, "light 37 and viewer 74 degrees from N, on opposite sides")},
        {kDirections, packBrdf({base, z, grazing, grazingMirror},
                               "grazing light at the mirror direction: N.L = N.V = 1e-7")},
        {kDirections, packBrdf({base, z, grazing, z}, "grazing light, viewer at the normal: N.L = 1e-7")},
        {kDirections, packBrdf({base, z, z, grazing}, "light at the normal, grazing viewer: N.V = 1e-7")},
        {kDirections, packBrdf({base, z, grazing, glm::vec3(0.0f, 1.0f, 1e-7f)},
                               "light and viewer grazing, at right angles")},
        {kDirections, packBrdf({base, z, tilted, -tilted}, "L = -V (no half vector; the viewer is below)")},
        {kDirections, packBrdf({base, z, glm::vec3(0.6f, 0.0f, -0.8f), z}, "light below the surface")},
        {kDirections, packBrdf({base, z, tilted, glm::vec3(0.0f, 0.6f, -0.8f)}, "viewer below the surface")},
        {kDirections, packBrdf({base, z, glm::vec3(1, 0, 0), z}, "N.L = 0 exactly")},
        {kDirections, packBrdf({base, o, tilted, z}, "zero-length normal (a broken mesh)")},
    };
    std::vector<ProbeInput> inputs;
    for (const auto& [varies, input] : cases) {
        if ((varies & reads) == varies) inputs.push_back(input);
    }
    return inputs;
}

// The plane of incidence at 30 and 60 degrees, for the lobe plot.
std::vector<ProbeInput> lobeFor(const Material& m) {
    std::vector<ProbeInput> inputs;
    for (const LobeSample& s : lobeSamples({30.0f, 60.0f}))
        inputs.push_back(packBrdf({m, glm::vec3(0, 0, 1), s.l, s.v}, s.label()));
    return inputs;
}

Material lobeMaterial() {
    Material m = baseMaterial();
    m.kd = glm::vec3(0.0f);
    m.ks = glm::vec3(1.0f);
    m.eta = glm::vec3(0.18f, 0.42f, 1.37f);  // gold, roughly
    m.k = glm::vec3(3.42f, 2.35f, 1.77f);
    m.roughness = 0.25f;
    return m;
}

// --- probe construction -----------------------------------------------------

Probe brdfProbe(const char* function, const char* task, const char* glslTag,
                std::initializer_list<const char*> materialShown,
                void (*evaluate)(const CourseApi&, const float*, float*), std::vector<ProbeInput> (*extreme)()) {
    Probe p;
    p.function = function;
    p.task = task;
    p.fields = materialFields(materialShown);
    for (const char* d : {"n", "l", "v"}) p.fields.push_back({d, 3});
    p.outputWidth = 3;
    p.evaluate = evaluate;
    p.random = brdfRandom;
    p.extreme = extreme;
    p.glslFile = "brdf.glsl";
    p.glslCall = std::string(function) + "(m, n, l, v)";
    p.glslTask = glslTag;
    p.lobe = [] { return lobeFor(lobeMaterial()); };
    return p;
}

Probe termProbe(const char* function, const char* task, const char* glslTag, std::vector<Field> fields,
                int outputWidth, void (*evaluate)(const CourseApi&, const float*, float*),
                std::vector<ProbeInput> (*random)(Rng&, int), std::vector<ProbeInput> (*extreme)()) {
    Probe p;
    p.function = function;
    p.task = task;
    p.glslTask = glslTag;
    p.fields = std::move(fields);
    p.outputWidth = outputWidth;
    p.evaluate = evaluate;
    p.random = random;
    p.extreme = extreme;
    p.glslFile = "brdf.glsl";
    p.glslCall = std::string(function) + "(";
    for (const Field& f : p.fields) p.glslCall += std::string(&f == &p.fields.front() ? "" : ", ") + f.name;
    p.glslCall += ")";
    return p;
}

ProbeInput floats(std::initializer_list<float> values, std::string label) {
    ProbeInput in;
    in.values = values;
    in.label = std::move(label);
    return in;
}

}  // namespace a2

std::vector<Probe> assignment2Probes() {
    // In the order of the tasks, A2T1 to A2T12.
    std::vector<Probe> probes = a2::lobeProbes();
    for (Probe& p : a2::microfacetTermProbes()) probes.push_back(std::move(p));
    for (Probe& p : a2::fresnelProbes()) probes.push_back(std::move(p));
    probes.push_back(a2::cookTorranceProbe());
    probes.push_back(a2::wardProbe());
    return probes;
}

}  // namespace cg::grader
