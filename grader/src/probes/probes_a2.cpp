// Probes of assignment 2 (assignments/include/cg/brdf.h): inputs that cover the
// parameter ranges of assignments/include/cg/material.h, extreme cases that are well defined (so that every
// correct implementation agrees on them; the broader extremes are checked for finiteness
// by the property tests), and the common mistakes that explain wrong answers.
#include "probes/lobe.h"
#include "cg/math.h"
#include "probes/probes.h"

#include <algorithm>
#include <glm/glm.hpp>

namespace cg::grader {

namespace {


glm::vec3 vec(const float* p) { return glm::vec3(p[0], p[1], p[2]); }
void put(float* out, glm::vec3 v) {
    out[0] = v.x;
    out[1] = v.y;
    out[2] = v.z;
}

// --- the inputs of a BRDF: a material, n, l, v -----------------------------

struct Mnlv {
    Material m;
    glm::vec3 n, l, v;
};
Mnlv unpack(const float* in) {
    return {materialAt(in), vec(in + kMaterialWidth), vec(in + kMaterialWidth + 3), vec(in + kMaterialWidth + 6)};
}
ProbeInput pack(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v, std::string label = "") {
    ProbeInput in;
    appendMaterial(m, in.values);
    for (glm::vec3 d : {n, l, v}) in.values.insert(in.values.end(), {d.x, d.y, d.z});
    in.label = std::move(label);
    return in;
}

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

glm::vec3 perturb(Rng& rng, glm::vec3 d, float angle) {
    glm::vec3 t, b;
    basis(d, t, b);
    const float a = angle * rng.uniform(), phi = 6.2831853f * rng.uniform();
    return glm::normalize(std::cos(a) * d + std::sin(a) * (std::cos(phi) * t + std::sin(phi) * b));
}

glm::vec3 mirror(glm::vec3 l, glm::vec3 n) { return 2.0f * glm::dot(l, n) * n - l; }
glm::vec3 half(glm::vec3 l, glm::vec3 v) {
    const glm::vec3 s = l + v;
    const float length = glm::length(s);
    return length < 1e-6f ? glm::vec3(0.0f) : s / length;
}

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
        inputs.push_back(pack(m, n, l, v));
    }
    return inputs;
}

Material baseMaterial() {
    Material m;
    m.ka = glm::vec3(0.1f);
    m.kd = glm::vec3(0.5f, 0.4f, 0.3f);
    m.ks = glm::vec3(0.6f, 0.5f, 0.4f);
    m.shininess = 20.0f;
    m.roughness = 0.3f;
    m.eta = glm::vec3(1.5f);
    m.k = glm::vec3(0.0f);
    m.alpha = glm::vec2(0.2f, 0.3f);
    return m;
}

// The material parameters an extreme case varies, so that each BRDF gets only the cases
// of what it reads (Phong's test has no "eta = 1e3").
enum Reads : unsigned { kDirections = 0, kShininess = 1, kRoughness = 2, kFresnel = 4 };

// The extreme cases (grazing, L = V = N, L = -V, below, parameter extremes) where the answer is well conditioned, of the
// directions and of the parameters in `reads`.
template <unsigned reads>
std::vector<ProbeInput> brdfExtreme() {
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
        {kDirections, pack(base, z, z, z, "L = V = N")},
        {kShininess, pack(with([](Material& m) { m.shininess = 0.0f; }), z, z, z, "L = V = N, shininess 0")},
        {kShininess, pack(with([](Material& m) { m.shininess = 0.0f; }), z, tilted, glm::vec3(0, 0.6f, 0.8f),
                          "shininess 0, off the mirror direction")},
        {kShininess, pack(with([](Material& m) { m.shininess = 1e6f; }), z, z, z, "L = V = N, shininess 1e6")},
        {kShininess, pack(with([](Material& m) { m.shininess = 1e6f; }), z, tilted, z, "shininess 1e6, 37 degrees off")},
        {kShininess, pack(with([](Material& m) { m.shininess = 1e4f; }), z, z, z, "L = V = N, shininess 1e4")},
        {kShininess, pack(with([](Material& m) { m.shininess = 2.5f; }), z, tilted, sameSide,
                          "shininess 2.5, light 37 and viewer 74 degrees from N on one side (R(L).V < 0)")},
        {kRoughness, pack(with([](Material& m) { m.roughness = 1e-4f; }), z, z, z, "L = V = N, roughness 1e-4")},
        {kRoughness, pack(with([](Material& m) { m.roughness = 1e-4f; }), z, tilted, z, "roughness 1e-4, off the peak")},
        {kRoughness, pack(with([](Material& m) { m.roughness = 1.0f; }), z, z, z, "L = V = N, roughness 1")},
        {kFresnel, pack(with([](Material& m) { m.eta = glm::vec3(1.0f); }), z, tilted, z, "eta = 1 (no interface)")},
        {kFresnel, pack(with([](Material& m) { m.eta = glm::vec3(1e-3f); }), z, tilted, z, "eta = 1e-3")},
        {kFresnel, pack(with([](Material& m) { m.eta = glm::vec3(1e3f); }), z, tilted, z, "eta = 1e3")},
        {kFresnel, pack(with([](Material& m) { m.k = glm::vec3(1e3f); }), z, tilted, z, "k = 1e3")},
        {kDirections, pack(base, z, tilted, mirrorSide, "light 37 and viewer 74 degrees from N, on opposite sides")},
        {kDirections, pack(base, z, grazing, grazingMirror, "grazing light at the mirror direction: N.L = N.V = 1e-7")},
        {kDirections, pack(base, z, grazing, z, "grazing light, viewer at the normal: N.L = 1e-7")},
        {kDirections, pack(base, z, z, grazing, "light at the normal, grazing viewer: N.V = 1e-7")},
        {kDirections, pack(base, z, grazing, glm::vec3(0.0f, 1.0f, 1e-7f), "light and viewer grazing, at right angles")},
        {kDirections, pack(base, z, tilted, -tilted, "L = -V (no half vector; the viewer is below)")},
        {kDirections, pack(base, z, glm::vec3(0.6f, 0.0f, -0.8f), z, "light below the surface")},
        {kDirections, pack(base, z, tilted, glm::vec3(0.0f, 0.6f, -0.8f), "viewer below the surface")},
        {kDirections, pack(base, z, glm::vec3(1, 0, 0), z, "N.L = 0 exactly")},
        {kDirections, pack(base, o, tilted, z, "zero-length normal (a broken mesh)")},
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
    for (const LobeSample& s : lobeSamples({30.0f, 60.0f})) inputs.push_back(pack(m, glm::vec3(0, 0, 1), s.l, s.v, s.label()));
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

// --- reference pieces, for the suspects ------------------------------------

bool above(const Mnlv& x) { return glm::dot(x.n, x.l) > 0.0f && glm::dot(x.n, x.v) > 0.0f; }
float lobe(float c, float s) { return std::pow(std::max(c, 0.0f), s); }
float beckmannOf(float c, float m) {
    if (!(c > 0.0f)) return 0.0f;
    const float c2 = c * c;
    const float e = std::exp(-((1.0f - c2) / c2) / (m * m));
    return e == 0.0f ? 0.0f : e / (kPiF * m * m * c2 * c2);
}
float geometryOf(glm::vec3 n, glm::vec3 h, glm::vec3 l, glm::vec3 v) {
    const float vh = glm::dot(v, h);
    if (!(vh > 0.0f)) return 0.0f;
    const float nh = glm::dot(n, h);
    return std::min({1.0f, 2.0f * nh * glm::dot(n, v) / vh, 2.0f * nh * glm::dot(n, l) / vh});
}
float dielectricOf(float cosI, float eta) {
    if (eta == 1.0f) return 0.0f;
    cosI = std::clamp(cosI, 0.0f, 1.0f);
    const float sin2T = (1.0f - cosI * cosI) / (eta * eta);
    if (sin2T >= 1.0f) return 1.0f;
    const float cosT = std::sqrt(1.0f - sin2T);
    const float rs = (cosI - eta * cosT) / (cosI + eta * cosT), rp = (eta * cosI - cosT) / (eta * cosI + cosT);
    return 0.5f * (rs * rs + rp * rp);
}
float conductorOf(float c, float eta, float k) {
    if (eta == 1.0f && k == 0.0f) return 0.0f;
    c = std::clamp(c, 0.0f, 1.0f);
    const float c2 = c * c, s2 = 1.0f - c2, t0 = eta * eta - k * k - s2;
    const float ab = std::sqrt(t0 * t0 + 4.0f * eta * eta * k * k), t1 = ab + c2;
    const float a = std::sqrt(std::max(0.0f, 0.5f * (ab + t0))), t2 = 2.0f * c * a;
    const float rs = (t1 - t2) / (t1 + t2), t3 = c2 * ab + s2 * s2, t4 = t2 * s2;
    return 0.5f * (rs + rs * (t3 - t4) / (t3 + t4));
}
glm::vec3 conductor3(float c, glm::vec3 eta, glm::vec3 k) {
    return glm::vec3(conductorOf(c, eta.x, k.x), conductorOf(c, eta.y, k.y), conductorOf(c, eta.z, k.z));
}
// Cook-Torrance with a chosen Fresnel cosine and denominator, for its suspects.
enum class Denominator { Contract, NoFour, NlSquared, NlOnly, Pi };
glm::vec3 cookTorranceWith(const Mnlv& x, int fresnelCosine, Denominator form = Denominator::Contract) {
    if (!above(x)) return glm::vec3(0.0f);
    const glm::vec3 h = half(x.l, x.v);
    const float nl = glm::dot(x.n, x.l), nv = glm::dot(x.n, x.v);
    const float c = fresnelCosine == 0 ? glm::dot(x.v, h) : fresnelCosine == 1 ? nl : nv;
    const glm::vec3 f = conductor3(c, x.m.eta, x.m.k);
    const float d = beckmannOf(glm::dot(x.n, h), x.m.roughness), g = geometryOf(x.n, h, x.l, x.v);
    const float four = form == Denominator::NoFour ? 1.0f : form == Denominator::Pi ? kPiF : 4.0f;
    const float denominator = four * nl * (form == Denominator::NlSquared ? nl : form == Denominator::NlOnly ? 1.0f : nv);
    return x.m.kd / kPiF + x.m.ks * f * (d * g / denominator);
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
    return p;
}

#define CG_MNLV(call)                                                                         \
    [](const CourseApi& api, const float* in, float* out) {                                   \
        const Mnlv x = unpack(in);                                                            \
        put(out, api.call(x.m, x.n, x.l, x.v));                                               \
    }

// --- scalar functions: inputs and extremes ---------------------------------

ProbeInput floats(std::initializer_list<float> values, std::string label = "") {
    ProbeInput in;
    in.values = values;
    in.label = std::move(label);
    return in;
}

std::vector<ProbeInput> beckmannRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int i = 0; i < count; ++i) {
        // Mostly near the peak, where the lobe lives; some at any angle; a few below 0.
        const float u = rng.uniform();
        float c = u < 0.6f ? 1.0f - 0.5f * logUniform(rng, 1e-5f, 0.3f) : rng.uniform(0.02f, 1.0f);
        if (u > 0.95f) c = -rng.uniform();
        inputs.push_back(floats({c, logUniform(rng, 0.02f, 1.0f)}));
    }
    return inputs;
}

std::vector<ProbeInput> beckmannExtreme() {
    return {
        floats({1.0f, 0.3f}, "at the peak"),
        floats({1.0f, 1e-4f}, "at the peak, roughness 1e-4"),
        floats({1.0f, 1.0f}, "at the peak, roughness 1"),
        floats({0.5f, 1e-4f}, "60 degrees off, roughness 1e-4"),
        floats({0.5f, 1.0f}, "60 degrees off, roughness 1"),
        floats({0.999f, 0.05f}, "2.6 degrees off, roughness 0.05"),
        floats({1e-7f, 0.3f}, "grazing: cos = 1e-7"),
        floats({1e-7f, 1.0f}, "grazing: cos = 1e-7, roughness 1"),
        floats({0.0f, 0.3f}, "cos = 0"),
        floats({-0.5f, 0.3f}, "below the surface"),
    };
}

std::vector<ProbeInput> geometryRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int i = 0; i < count; ++i) {
        glm::vec3 n, l, v;
        randomDirections(rng, n, l, v);
        if (glm::dot(n, l) <= 0.0f) l = -l;
        if (glm::dot(n, v) <= 0.0f) v = -v;
        const glm::vec3 h = half(l, v);
        ProbeInput in;
        for (glm::vec3 d : {n, h, l, v}) in.values.insert(in.values.end(), {d.x, d.y, d.z});
        inputs.push_back(in);
    }
    return inputs;
}

ProbeInput nhlv(glm::vec3 n, glm::vec3 h, glm::vec3 l, glm::vec3 v, std::string label) {
    ProbeInput in;
    for (glm::vec3 d : {n, h, l, v}) in.values.insert(in.values.end(), {d.x, d.y, d.z});
    in.label = std::move(label);
    return in;
}

std::vector<ProbeInput> geometryExtreme() {
    const glm::vec3 z(0, 0, 1), g(1, 0, 1e-7f), gm(-1, 0, 1e-7f), t(0.6f, 0, 0.8f);
    return {
        nhlv(z, z, z, z, "L = V = N"),
        nhlv(z, half(g, z), g, z, "grazing light: N.L = 1e-7"),
        nhlv(z, half(z, g), z, g, "grazing viewer: N.V = 1e-7"),
        nhlv(z, z, g, gm, "both grazing at the mirror direction"),
        nhlv(z, glm::vec3(0.0f), t, -t, "h = 0 (L = -V)"),
        nhlv(z, half(t, glm::vec3(-0.6f, 0, 0.8f)), t, glm::vec3(-0.6f, 0, 0.8f), "symmetric, 37 degrees"),
    };
}

std::vector<ProbeInput> schlickRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int i = 0; i < count; ++i) {
        inputs.push_back(floats({rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform()}));
    }
    return inputs;
}

std::vector<ProbeInput> schlickExtreme() {
    return {
        floats({1.0f, 0.04f, 0.04f, 0.04f}, "normal incidence"),
        floats({0.0f, 0.04f, 0.04f, 0.04f}, "grazing: cos = 0"),
        floats({1e-7f, 0.04f, 0.5f, 0.9f}, "grazing: cos = 1e-7"),
        floats({0.5f, 0.0f, 0.0f, 0.0f}, "f0 = 0"),
        floats({0.5f, 1.0f, 1.0f, 1.0f}, "f0 = 1"),
    };
}

std::vector<ProbeInput> dielectricRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    while (static_cast<int>(inputs.size()) < count) {
        const float c = rng.uniform(), eta = logUniform(rng, 0.3f, 3.5f);
        // Away from the critical angle, where the reflectance has an infinite slope.
        if (eta < 1.0f) {
            const float critical = std::sqrt(1.0f - eta * eta);
            if (std::fabs(c - critical) < 1e-3f) continue;
        }
        inputs.push_back(floats({c, eta}));
    }
    return inputs;
}

std::vector<ProbeInput> dielectricExtreme() {
    return {
        floats({1.0f, 1.5f}, "glass at normal incidence (0.04)"),
        floats({0.0f, 1.5f}, "glass at grazing incidence"),
        floats({1e-7f, 1.5f}, "glass, cos = 1e-7"),
        floats({0.0f, 1.0f}, "eta = 1 at grazing incidence"),
        floats({0.5f, 1.0f}, "eta = 1 at 60 degrees"),
        floats({1.0f, 1.0f}, "eta = 1 at normal incidence"),
        floats({1.0f, 1e-3f}, "eta = 1e-3 at normal incidence"),
        floats({0.5f, 1e-3f}, "eta = 1e-3 at 60 degrees (total internal reflection)"),
        floats({1.0f, 1e3f}, "eta = 1e3 at normal incidence"),
        floats({1e-7f, 1e3f}, "eta = 1e3, grazing"),
        floats({0.9f, 0.5f}, "eta = 0.5 inside the critical angle"),
        floats({0.8f, 0.5f}, "eta = 0.5 beyond the critical angle (total internal reflection)"),
    };
}

std::vector<ProbeInput> conductorRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int i = 0; i < count; ++i) {
        ProbeInput in;
        in.values.push_back(rng.uniform());
        for (int c = 0; c < 3; ++c) in.values.push_back(rng.uniform(0.05f, 3.0f));
        for (int c = 0; c < 3; ++c) in.values.push_back(rng.uniform() < 0.1f ? 0.0f : rng.uniform(0.0f, 8.0f));
        inputs.push_back(in);
    }
    return inputs;
}

std::vector<ProbeInput> conductorExtreme() {
    const float gn[3] = {0.166f, 0.3455f, 1.502f}, gk[3] = {3.15f, 2.731f, 1.876f};  // gold
    auto at = [&](float c, std::initializer_list<float> eta, std::initializer_list<float> k, std::string label) {
        ProbeInput in;
        in.values.push_back(c);
        in.values.insert(in.values.end(), eta);
        in.values.insert(in.values.end(), k);
        in.label = std::move(label);
        return in;
    };
    return {
        at(1.0f, {gn[0], gn[1], gn[2]}, {gk[0], gk[1], gk[2]}, "gold at normal incidence"),
        at(0.5f, {gn[0], gn[1], gn[2]}, {gk[0], gk[1], gk[2]}, "gold at 60 degrees"),
        at(1e-7f, {gn[0], gn[1], gn[2]}, {gk[0], gk[1], gk[2]}, "gold, cos = 1e-7"),
        at(0.0f, {gn[0], gn[1], gn[2]}, {gk[0], gk[1], gk[2]}, "gold at grazing incidence"),
        at(1.0f, {1e3f, 1e3f, 1e3f}, {1e3f, 1e3f, 1e3f}, "eta = k = 1e3"),
        at(0.5f, {1e-3f, 1e-3f, 1e-3f}, {0.0f, 0.0f, 0.0f}, "eta = 1e-3, k = 0 (total internal reflection)"),
        at(0.5f, {1e-3f, 1e-3f, 1e-3f}, {1e3f, 1e3f, 1e3f}, "eta = 1e-3, k = 1e3"),
        at(0.5f, {1.0f, 1.0f, 1.0f}, {0.0f, 0.0f, 0.0f}, "eta = 1, k = 0 (no interface)"),
        at(0.0f, {1.0f, 1.0f, 1.0f}, {0.0f, 0.0f, 0.0f}, "eta = 1, k = 0, grazing"),
        at(1.0f, {1.5f, 1.5f, 1.5f}, {0.0f, 0.0f, 0.0f}, "k = 0: glass at normal incidence (0.04)"),
    };
}

// --- Ward: a material, n, t, l, v -------------------------------------------

ProbeInput packWard(const Material& m, glm::vec3 n, glm::vec3 t, glm::vec3 l, glm::vec3 v, std::string label = "") {
    ProbeInput in;
    appendMaterial(m, in.values);
    for (glm::vec3 d : {n, t, l, v}) in.values.insert(in.values.end(), {d.x, d.y, d.z});
    in.label = std::move(label);
    return in;
}

std::vector<ProbeInput> wardRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int i = 0; i < count; ++i) {
        const Material m = randomMaterial(rng);
        glm::vec3 n, l, v, t, b;
        randomDirections(rng, n, l, v);
        basis(n, t, b);
        const float phi = 6.2831853f * rng.uniform();
        inputs.push_back(packWard(m, n, glm::normalize(std::cos(phi) * t + std::sin(phi) * b), l, v));
    }
    return inputs;
}

std::vector<ProbeInput> wardExtreme() {
    const glm::vec3 z(0, 0, 1), x(1, 0, 0), tilted(0.6f, 0, 0.8f);
    Material base = baseMaterial(), sharp = baseMaterial();
    sharp.alpha = glm::vec2(1e-4f, 1e-4f);
    return {
        packWard(base, z, x, z, z, "L = V = N"),
        packWard(sharp, z, x, z, z, "L = V = N, alpha = 1e-4"),
        packWard(sharp, z, x, tilted, z, "alpha = 1e-4, off the peak"),
        packWard(base, z, x, glm::vec3(1, 0, 1e-7f), glm::vec3(-1, 0, 1e-7f), "both grazing at the mirror direction"),
        packWard(base, z, x, glm::vec3(1, 0, 1e-7f), z, "grazing light"),
        packWard(base, z, x, tilted, -tilted, "L = -V (the viewer is below)"),
        packWard(base, z, x, glm::vec3(0.6f, 0, -0.8f), z, "light below the surface"),
        packWard(base, glm::vec3(0.0f), x, tilted, z, "zero-length normal (a broken mesh)"),
    };
}

}  // namespace

std::vector<Probe> assignment2Probes() {
    std::vector<Probe> probes;

    Probe lambert = brdfProbe("lambert", "A2T1", "A2G1", {"kd"}, CG_MNLV(lambert), brdfExtreme<kDirections>);
    lambert.lobe = [] {
        Material m = lobeMaterial();
        m.kd = glm::vec3(0.8f);
        return lobeFor(m);
    };
    lambert.suspects = {
        {"returns kd, not kd/π: the contract's kd is the albedo ρ_d (the lecture's slide names k_d = ρ_d/π); "
         "divide by π",
         [](const float* in, float* out) { put(out, above(unpack(in)) ? unpack(in).m.kd : glm::vec3(0.0f)); }},
        {"multiplied by N.L: a BRDF is not multiplied by cos theta (the illumination sum does that)",
         [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.kd / kPiF * glm::dot(x.n, x.l) : glm::vec3(0.0f));
         }},
        {"not 0 when the light or the viewer is below the surface (N.L <= 0 or N.V <= 0)",
         [](const float* in, float* out) { put(out, unpack(in).m.kd / kPiF); }},
        {"ks instead of kd", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks / kPiF : glm::vec3(0.0f));
         }},
    };
    probes.push_back(lambert);

    Probe phong = brdfProbe("phong", "A2T2", "A2G2", {"ks", "shininess"}, CG_MNLV(phong), brdfExtreme<kShininess>);
    phong.dependsOn = {"reflection"};
    phong.lobe = [] { return lobeFor(lobeMaterial()); };
    phong.suspects = {
        {"the exponent is on N.L: Phong's lobe is max(R(L).V, 0)^s, around the mirror direction",
         [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(x.n, x.l), x.m.shininess) : glm::vec3(0.0f));
         }},
        {"N.H (Blinn-Phong) instead of R(L).V", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(x.n, half(x.l, x.v)), x.m.shininess) : glm::vec3(0.0f));
         }},
        {"multiplied by N.L: a BRDF is not multiplied by cos theta",
         [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(mirror(x.l, x.n), x.v), x.m.shininess) * glm::dot(x.n, x.l)
                               : glm::vec3(0.0f));
         }},
        {"not 0 when the light or the viewer is below the surface", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, x.m.ks * lobe(glm::dot(mirror(x.l, x.n), x.v), x.m.shininess));
         }},
        {"the mirror direction is reflected the wrong way (R = L - 2(L.N)N)", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(-mirror(x.l, x.n), x.v), x.m.shininess) : glm::vec3(0.0f));
         }},
        {"the mirror direction lacks the factor 2 (R = (L.N)N - L): see your reflection's own tests",
         [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(glm::dot(x.l, x.n) * x.n - x.l, x.v), x.m.shininess)
                               : glm::vec3(0.0f));
         }},
        {"pow() of a negative number: R(L).V < 0 away from the lobe, and pow(R(L).V, s) is NaN there; "
         "clamp it first, max(R(L).V, 0)^s",
         [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * std::pow(glm::dot(mirror(x.l, x.n), x.v), x.m.shininess) : glm::vec3(0.0f));
         }},
        {"divided by N.L: the lecture's L_r = L_i k_s cos^n(theta_RV) is not reciprocal; the contract's phong is "
         "the reciprocal BRDF ks max(R(L).V, 0)^s, without a 1/(N.L)",
         [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(mirror(x.l, x.n), x.v), x.m.shininess) / glm::dot(x.n, x.l)
                               : glm::vec3(0.0f));
         }},
    };
    probes.push_back(phong);

    Probe phongN = brdfProbe("phongNormalized", "A2T3", "A2G3", {"ks", "shininess"}, CG_MNLV(phongNormalized),
                              brdfExtreme<kShininess>);
    phongN.dependsOn = {"reflection"};
    phongN.lobe = [] { return lobeFor(lobeMaterial()); };
    phongN.suspects = {
        {"(s+1)/(2 pi) normalizes the lobe alone (its integral is 2 pi/(s+1)); weighted by cos theta, as an "
         "albedo is, it needs (s+2)/(2 pi)",
         [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             const float s = x.m.shininess;
             put(out, above(x) ? x.m.ks * ((s + 1.0f) / (2.0f * kPiF)) * lobe(glm::dot(mirror(x.l, x.n), x.v), s)
                               : glm::vec3(0.0f));
         }},
        {"the normalization (s+2)/(2 pi) is missing", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(mirror(x.l, x.n), x.v), x.m.shininess) : glm::vec3(0.0f));
         }},
        {"the normalization is missing its pi: (s+2)/(2 pi)", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             const float s = x.m.shininess;
             put(out, above(x) ? x.m.ks * ((s + 2.0f) / 2.0f) * lobe(glm::dot(mirror(x.l, x.n), x.v), s)
                               : glm::vec3(0.0f));
         }},
        {"the exponent is on N.L instead of R(L).V", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             const float s = x.m.shininess;
             put(out, above(x) ? x.m.ks * ((s + 2.0f) / (2.0f * kPiF)) * lobe(glm::dot(x.n, x.l), s) : glm::vec3(0.0f));
         }},
    };
    probes.push_back(phongN);

    Probe blinn = brdfProbe("blinnPhong", "A2T4", "A2G4", {"ks", "shininess"}, CG_MNLV(blinnPhong), brdfExtreme<kShininess>);
    blinn.dependsOn = {"halfway"};
    blinn.lobe = [] { return lobeFor(lobeMaterial()); };
    blinn.suspects = {
        {"R(L).V (Phong) instead of N.H", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(mirror(x.l, x.n), x.v), x.m.shininess) : glm::vec3(0.0f));
         }},
        {"H is not normalized: N.(L+V) instead of N.H", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(x.n, x.l + x.v), x.m.shininess) : glm::vec3(0.0f));
         }},
        {"the exponent is on N.L instead of N.H", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(x.n, x.l), x.m.shininess) : glm::vec3(0.0f));
         }},
        {"not 0 when the light or the viewer is below the surface", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, x.m.ks * lobe(glm::dot(x.n, half(x.l, x.v)), x.m.shininess));
         }},
        {"halfway(-l, v): l already points from the surface to the light (the lecture's I); H = halfway(l, v)",
         [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(x.n, half(-x.l, x.v)), x.m.shininess) : glm::vec3(0.0f));
         }},
    };
    probes.push_back(blinn);

    Probe blinnN = brdfProbe("blinnPhongNormalized", "A2T5", "A2G5", {"ks", "shininess"},
                               CG_MNLV(blinnPhongNormalized), brdfExtreme<kShininess>);
    blinnN.dependsOn = {"halfway"};
    blinnN.lobe = [] { return lobeFor(lobeMaterial()); };
    blinnN.suspects = {
        {"the contract asks for the exact C(s) = (s+2)(s+4)/(8 pi (2^(-s/2)+s)); the popular (s+8)/(8 pi) "
         "approximates it and overshoots by up to 7.5%",
         [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             const float s = x.m.shininess;
             put(out, above(x) ? x.m.ks * ((s + 8.0f) / (8.0f * kPiF)) * lobe(glm::dot(x.n, half(x.l, x.v)), s)
                               : glm::vec3(0.0f));
         }},
        {"the normalization is missing", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? x.m.ks * lobe(glm::dot(x.n, half(x.l, x.v)), x.m.shininess) : glm::vec3(0.0f));
         }},
        {"(s+2)/(2 pi) is Phong's normalization, not Blinn-Phong's", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             const float s = x.m.shininess;
             put(out, above(x) ? x.m.ks * ((s + 2.0f) / (2.0f * kPiF)) * lobe(glm::dot(x.n, half(x.l, x.v)), s)
                               : glm::vec3(0.0f));
         }},
    };
    probes.push_back(blinnN);

    Probe beckmann;
    beckmann.function = "beckmann";
    beckmann.task = "A2T6";
    beckmann.glslTask = "A2G6";
    beckmann.fields = {{"cosThetaH", 1}, {"m", 1}};
    beckmann.outputWidth = 1;
    beckmann.evaluate = [](const CourseApi& api, const float* in, float* out) { out[0] = api.beckmann(in[0], in[1]); };
    beckmann.random = beckmannRandom;
    beckmann.extreme = beckmannExtreme;
    beckmann.glslFile = "brdf.glsl";
    beckmann.glslCall = "beckmann(cosThetaH, m)";
    beckmann.suspects = {
        {"the cos^4 theta_h in the denominator is missing", [](const float* in, float* out) {
             const float c = in[0], m = in[1];
             out[0] = c > 0.0f ? std::exp(-((1.0f - c * c) / (c * c)) / (m * m)) / (kPiF * m * m) : 0.0f;
         }},
        {"m instead of m^2", [](const float* in, float* out) {
             const float c = in[0], m = in[1];
             out[0] = c > 0.0f ? std::exp(-((1.0f - c * c) / (c * c)) / m) / (kPiF * m * c * c * c * c) : 0.0f;
         }},
        {"tan instead of tan^2 in the exponent", [](const float* in, float* out) {
             const float c = in[0], m = in[1];
             out[0] = c > 0.0f ? std::exp(-std::sqrt((1.0f - c * c) / (c * c)) / (m * m)) / (kPiF * m * m * c * c * c * c)
                               : 0.0f;
         }},
        {"the 1/pi is missing", [](const float* in, float* out) { out[0] = beckmannOf(in[0], in[1]) * kPiF; }},
    };
    probes.push_back(beckmann);

    Probe geometry;
    geometry.function = "geometryCookTorrance";
    geometry.task = "A2T7";
    geometry.glslTask = "A2G7";
    geometry.fields = {{"n", 3}, {"h", 3}, {"l", 3}, {"v", 3}};
    geometry.outputWidth = 1;
    geometry.evaluate = [](const CourseApi& api, const float* in, float* out) {
        out[0] = api.geometryCookTorrance(vec(in), vec(in + 3), vec(in + 6), vec(in + 9));
    };
    geometry.random = geometryRandom;
    geometry.extreme = geometryExtreme;
    geometry.glslFile = "brdf.glsl";
    geometry.glslCall = "geometryCookTorrance(n, h, l, v)";
    geometry.suspects = {
        {"without min(1, ...): G is a fraction of the microfacets and never exceeds 1",
         [](const float* in, float* out) {
             const glm::vec3 n = vec(in), h = vec(in + 3), l = vec(in + 6), v = vec(in + 9);
             const float vh = glm::dot(v, h), nh = glm::dot(n, h);
             out[0] = vh > 0.0f ? std::min(2.0f * nh * glm::dot(n, v) / vh, 2.0f * nh * glm::dot(n, l) / vh) : 0.0f;
         }},
        {"the factor 2 is missing", [](const float* in, float* out) {
             const glm::vec3 n = vec(in), h = vec(in + 3), l = vec(in + 6), v = vec(in + 9);
             const float vh = glm::dot(v, h), nh = glm::dot(n, h);
             out[0] = vh > 0.0f ? std::min({1.0f, nh * glm::dot(n, v) / vh, nh * glm::dot(n, l) / vh}) : 0.0f;
         }},
        {"N.H in the denominator instead of V.H", [](const float* in, float* out) {
             const glm::vec3 n = vec(in), h = vec(in + 3), l = vec(in + 6), v = vec(in + 9);
             const float nh = glm::dot(n, h);
             out[0] = nh > 0.0f ? std::min({1.0f, 2.0f * glm::dot(n, v), 2.0f * glm::dot(n, l)}) : 0.0f;
         }},
    };
    probes.push_back(geometry);

    Probe schlick;
    schlick.function = "fresnelSchlick";
    schlick.task = "A2T8";
    schlick.glslTask = "A2G8";
    schlick.fields = {{"cosTheta", 1}, {"f0", 3}};
    schlick.evaluate = [](const CourseApi& api, const float* in, float* out) {
        put(out, api.fresnelSchlick(in[0], vec(in + 1)));
    };
    schlick.random = schlickRandom;
    schlick.extreme = schlickExtreme;
    schlick.glslFile = "brdf.glsl";
    schlick.glslCall = "fresnelSchlick(cosTheta, f0)";
    schlick.suspects = {
        {"(1 - cos)^4 instead of (1 - cos)^5", [](const float* in, float* out) {
             const float c = 1.0f - in[0];
             put(out, vec(in + 1) + (glm::vec3(1.0f) - vec(in + 1)) * (c * c * c * c));
         }},
        {"the factor (1 - f0) is missing: f0 + (1 - f0)(1 - cos)^5", [](const float* in, float* out) {
             const float c = 1.0f - in[0];
             put(out, vec(in + 1) + glm::vec3(c * c * c * c * c));
         }},
        {"cos^5 instead of (1 - cos)^5", [](const float* in, float* out) {
             const float c = in[0];
             put(out, vec(in + 1) + (glm::vec3(1.0f) - vec(in + 1)) * (c * c * c * c * c));
         }},
    };
    probes.push_back(schlick);

    Probe dielectric;
    dielectric.function = "fresnelDielectric";
    dielectric.task = "A2T9";
    dielectric.glslTask = "A2G9";
    dielectric.fields = {{"cosThetaI", 1}, {"eta", 1}};
    dielectric.outputWidth = 1;
    dielectric.evaluate = [](const CourseApi& api, const float* in, float* out) {
        out[0] = api.fresnelDielectric(in[0], in[1]);
    };
    dielectric.random = dielectricRandom;
    dielectric.extreme = dielectricExtreme;
    dielectric.glslFile = "brdf.glsl";
    dielectric.glslCall = "fresnelDielectric(cosThetaI, eta)";
    dielectric.suspects = {
        {"only the s-polarized reflectance: unpolarized light reflects the mean of r_s^2 and r_p^2",
         [](const float* in, float* out) {
             const float cosI = in[0], eta = in[1];
             const float sin2T = (1.0f - cosI * cosI) / (eta * eta);
             if (sin2T >= 1.0f) {
                 out[0] = 1.0f;
                 return;
             }
             const float cosT = std::sqrt(1.0f - sin2T), rs = (cosI - eta * cosT) / (cosI + eta * cosT);
             out[0] = rs * rs;
         }},
        {"eta is inverted: eta = n_t / n_i (outside to inside), so glass has eta = 1.5",
         [](const float* in, float* out) { out[0] = dielectricOf(in[0], 1.0f / in[1]); }},
        {"the sum of r_s^2 and r_p^2 instead of their mean",
         [](const float* in, float* out) { out[0] = std::min(2.0f * dielectricOf(in[0], in[1]), 2.0f); }},
    };
    probes.push_back(dielectric);

    Probe conductor;
    conductor.function = "fresnelConductor";
    conductor.task = "A2T10";
    conductor.glslTask = "A2G10";
    conductor.fields = {{"cosThetaI", 1}, {"eta", 3}, {"k", 3}};
    conductor.evaluate = [](const CourseApi& api, const float* in, float* out) {
        put(out, api.fresnelConductor(in[0], vec(in + 1), vec(in + 4)));
    };
    conductor.random = conductorRandom;
    conductor.extreme = conductorExtreme;
    conductor.glslFile = "brdf.glsl";
    conductor.glslCall = "fresnelConductor(cosThetaI, eta, k)";
    conductor.suspects = {
        {"k is ignored: that is the dielectric formula; a conductor's index is eta - i k",
         [](const float* in, float* out) {
             put(out, glm::vec3(dielectricOf(in[0], in[1]), dielectricOf(in[0], in[2]), dielectricOf(in[0], in[3])));
         }},
        {"Schlick's approximation instead of the exact formula", [](const float* in, float* out) {
             const glm::vec3 f0 = conductor3(1.0f, vec(in + 1), vec(in + 4));
             const float c = 1.0f - std::clamp(in[0], 0.0f, 1.0f);
             put(out, f0 + (glm::vec3(1.0f) - f0) * (c * c * c * c * c));
         }},
    };
    probes.push_back(conductor);

    Probe ct = brdfProbe("cookTorrance", "A2T11", "A2G11", {"kd", "ks", "roughness", "eta", "k"}, CG_MNLV(cookTorrance),
                         brdfExtreme<kRoughness | kFresnel>);
    ct.dependsOn = {"halfway", "beckmann", "geometryCookTorrance", "fresnelConductor"};
    ct.lobe = [] { return lobeFor(lobeMaterial()); };
    ct.suspects = {
        {"the Fresnel term is given N.L; it takes V.H, the angle at the microfacet",
         [](const float* in, float* out) { put(out, cookTorranceWith(unpack(in), 1)); }},
        {"the Fresnel term is given N.V; it takes V.H, the angle at the microfacet",
         [](const float* in, float* out) { put(out, cookTorranceWith(unpack(in), 2)); }},
        {"the 4 in the denominator 4 (N.L)(N.V) is missing",
         [](const float* in, float* out) { put(out, cookTorranceWith(unpack(in), 0, Denominator::NoFour)); }},
        {"the denominator is 4 (N.L)^2: it is 4 (N.L)(N.V), and without N.V the model is not reciprocal",
         [](const float* in, float* out) { put(out, cookTorranceWith(unpack(in), 0, Denominator::NlSquared)); }},
        {"the denominator is 4 (N.L) alone: it is 4 (N.L)(N.V)",
         [](const float* in, float* out) { put(out, cookTorranceWith(unpack(in), 0, Denominator::NlOnly)); }},
        {"pi (N.L)(N.V) is the denominator of Cook and Torrance (1982); the contract asks for 4 (N.L)(N.V), "
         "with the Beckmann D normalized as in beckmann()",
         [](const float* in, float* out) { put(out, cookTorranceWith(unpack(in), 0, Denominator::Pi)); }},
        {"the diffuse term kd/pi is missing", [](const float* in, float* out) {
             const Mnlv x = unpack(in);
             put(out, above(x) ? cookTorranceWith(x, 0) - x.m.kd / kPiF : glm::vec3(0.0f));
         }},
    };
    probes.push_back(ct);

    Probe ward;
    ward.function = "ward";
    ward.task = "A2T12";
    ward.glslTask = "A2G12";
    ward.fields = materialFields({"kd", "ks", "alpha"});
    for (const char* d : {"n", "t", "l", "v"}) ward.fields.push_back({d, 3});
    ward.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const float* d = in + kMaterialWidth;
        put(out, api.ward(materialAt(in), vec(d), vec(d + 3), vec(d + 6), vec(d + 9)));
    };
    ward.random = wardRandom;
    ward.extreme = wardExtreme;
    ward.glslFile = "brdf.glsl";
    ward.glslCall = "ward(m, n, t, l, v)";
    ward.lobe = [] {
        Material m = lobeMaterial();
        m.alpha = glm::vec2(0.15f, 0.3f);
        std::vector<ProbeInput> inputs;
        for (const LobeSample& s : lobeSamples({30.0f, 60.0f})) {
            inputs.push_back(packWard(m, glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), s.l, s.v, s.label()));
        }
        return inputs;
    };
    ward.suspects = {
        {"the square root of (N.L)(N.V) is missing", [](const float* in, float* out) {
             const Material m = materialAt(in);
             const float* d = in + kMaterialWidth;
             const glm::vec3 n = vec(d), t = vec(d + 3), l = vec(d + 6), v = vec(d + 9);
             const float nl = glm::dot(n, l), nv = glm::dot(n, v);
             if (!(nl > 0.0f && nv > 0.0f)) {
                 put(out, glm::vec3(0.0f));
                 return;
             }
             const glm::vec3 h = l + v, b = glm::cross(n, t);
             const float hn = glm::dot(h, n), x = glm::dot(h, t) / m.alpha.x, y = glm::dot(h, b) / m.alpha.y;
             put(out, m.kd / kPiF + m.ks * (std::exp(-(x * x + y * y) / (hn * hn)) /
                                           (4.0f * kPiF * m.alpha.x * m.alpha.y * nl * nv)));
         }},
    };
    probes.push_back(ward);

    return probes;
}

}  // namespace cg::grader
