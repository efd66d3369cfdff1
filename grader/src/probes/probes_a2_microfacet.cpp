// Probes of assignment 2, the microfacet terms of the lecture: the Beckmann distribution
// D and Cook-Torrance's geometric attenuation G; and Cook-Torrance, their product with
// the Fresnel term (probes_a2_fresnel.cpp) over 4 (N.L)(N.V).
#include "probes/probes_a2.h"

namespace cg::grader::a2 {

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
namespace {

// --- scalar functions: inputs and extremes ---------------------------------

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

// Cook-Torrance with a chosen Fresnel cosine and denominator, for its suspects.
enum class Denominator { Contract, NoFour, NlSquared, NlOnly, Pi };
glm::vec3 cookTorranceWith(const BrdfInput& x, int fresnelCosine, Denominator form = Denominator::Contract) {
    if (!above(x)) return glm::vec3(0.0f);
    const glm::vec3 h = half(x.l, x.v);
    const float nl = glm::dot(x.n, x.l), nv = glm::dot(x.n, x.v);
    const float c = fresnelCosine == 0 ? glm::dot(x.v, h) : fresnelCosine == 1 ? nl : nv;
    const glm::vec3 f = conductor3(c, x.m.eta, x.m.k);
    const float d = beckmannOf(glm::dot(x.n, h), x.m.roughness), g = geometryOf(x.n, h, x.l, x.v);
    const float four = form == Denominator::NoFour ? 1.0f : form == Denominator::Pi ? kPiF : 4.0f;
    const float denominator = four * nl *
                              (form == Denominator::NlSquared ? nl
                               : form == Denominator::NlOnly  ? 1.0f
                                                              : nv);
    return x.m.kd / kPiF + x.m.ks * f * (d * g / denominator);
}

}  // namespace

std::vector<Probe> microfacetTermProbes() {
    std::vector<Probe> probes;

    Probe beckmann = termProbe(
        "beckmann", "A2T6", "A2G6", {{"cosThetaH", 1}, {"m", 1}}, 1,
        [](const CourseApi& api, const float* in, float* out) { out[0] = api.beckmann(in[0], in[1]); },
        beckmannRandom, beckmannExtreme);
    beckmann.suspects = {
        suspect("the cos^4 theta_h in the denominator is missing",
                [](const BeckmannArgs& x) {
                    const float c = x.cosThetaH, m = x.m;
                    return c > 0.0f ? std::exp(-((1.0f - c * c) / (c * c)) / (m * m)) / (kPiF * m * m) : 0.0f;
                }),
        suspect("m instead of m^2",
                [](const BeckmannArgs& x) {
                    const float c = x.cosThetaH, m = x.m;
                    return c > 0.0f ? std::exp(-((1.0f - c * c) / (c * c)) / m) / (kPiF * m * c * c * c * c) : 0.0f;
                }),
        suspect("tan instead of tan^2 in the exponent",
                [](const BeckmannArgs& x) {
                    const float c = x.cosThetaH, m = x.m;
                    return c > 0.0f ? std::exp(-std::sqrt((1.0f - c * c) / (c * c)) / (m * m)) /
                                          (kPiF * m * m * c * c * c * c)
                                    : 0.0f;
                }),
        suspect("the 1/pi is missing", [](const BeckmannArgs& x) { return beckmannOf(x.cosThetaH, x.m) * kPiF; }),
    };
    probes.push_back(beckmann);

    Probe geometry = termProbe(
        "geometryCookTorrance", "A2T7", "A2G7", {{"n", 3}, {"h", 3}, {"l", 3}, {"v", 3}}, 1,
        [](const CourseApi& api, const float* in, float* out) {
            out[0] = api.geometryCookTorrance(vec(in), vec(in + 3), vec(in + 6), vec(in + 9));
        },
        geometryRandom, geometryExtreme);
    geometry.suspects = {
        suspect("without min(1, ...): G is a fraction of the microfacets and never exceeds 1",
                [](const GeometryArgs& x) {
                    const float vh = glm::dot(x.v, x.h), nh = glm::dot(x.n, x.h);
                    return vh > 0.0f ? std::min(2.0f * nh * glm::dot(x.n, x.v) / vh,
                                                2.0f * nh * glm::dot(x.n, x.l) / vh)
                                     : 0.0f;
                }),
        suspect("the factor 2 is missing",
                [](const GeometryArgs& x) {
                    const float vh = glm::dot(x.v, x.h), nh = glm::dot(x.n, x.h);
                    return vh > 0.0f ? std::min({1.0f, nh * glm::dot(x.n, x.v) / vh, nh * glm::dot(x.n, x.l) / vh})
                                     : 0.0f;
                }),
        suspect("N.H in the denominator instead of V.H",
                [](const GeometryArgs& x) {
                    const float nh = glm::dot(x.n, x.h);
                    return nh > 0.0f ? std::min({1.0f, 2.0f * glm::dot(x.n, x.v), 2.0f * glm::dot(x.n, x.l)}) : 0.0f;
                }),
    };
    probes.push_back(geometry);

    return probes;
}

Probe cookTorranceProbe() {
    Probe ct = brdfProbe("cookTorrance", "A2T11", "A2G11", {"kd", "ks", "roughness", "eta", "k"},
                         CG_BRDF_EVALUATE(cookTorrance), brdfExtremeOf<kRoughness | kFresnel>);
    ct.dependsOn = {"halfway", "beckmann", "geometryCookTorrance", "fresnelConductor"};
    ct.suspects = {
        suspect("the Fresnel term is given N.L; it takes V.H, the angle at the microfacet",
                [](const Above& x) { return cookTorranceWith(x, 1); }),
        suspect("the Fresnel term is given N.V; it takes V.H, the angle at the microfacet",
                [](const Above& x) { return cookTorranceWith(x, 2); }),
        suspect("the 4 in the denominator 4 (N.L)(N.V) is missing",
                [](const Above& x) { return cookTorranceWith(x, 0, Denominator::NoFour); }),
        suspect("the denominator is 4 (N.L)^2: it is 4 (N.L)(N.V), and without N.V the model is not reciprocal",
                [](const Above& x) { return cookTorranceWith(x, 0, Denominator::NlSquared); }),
        suspect("the denominator is 4 (N.L) alone: it is 4 (N.L)(N.V)",
                [](const Above& x) { return cookTorranceWith(x, 0, Denominator::NlOnly); }),
        suspect("pi (N.L)(N.V) is the denominator of Cook and Torrance (1982); the contract asks for 4 (N.L)(N.V), "
                "with the Beckmann D normalized as in beckmann()",
                [](const Above& x) { return cookTorranceWith(x, 0, Denominator::Pi); }),
        suspect("the diffuse term kd/pi is missing",
                [](const Above& x) { return cookTorranceWith(x, 0) - x.m.kd / kPiF; }),
    };
    return ct;
}

}  // namespace cg::grader::a2
