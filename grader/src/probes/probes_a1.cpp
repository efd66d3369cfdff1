// Probes of assignment 1 (assignments/include/cg/vectors.h).
#include "probes/probes.h"

#include <glm/glm.hpp>

namespace cg::grader {

namespace {

ProbeInput input(std::initializer_list<glm::vec3> parts, std::string label = "") {
    ProbeInput in;
    for (const glm::vec3& p : parts) in.values.insert(in.values.end(), {p.x, p.y, p.z});
    in.label = std::move(label);
    return in;
}
// d/|d|, or 0 for d = 0.
glm::vec3 unitOr0(glm::vec3 d) {
    const float length = glm::length(d);
    return length > 0.0f ? d / length : glm::vec3(0.0f);
}
// A unit vector at angle theta (radians) from +z, in the xz plane; for grazing
// angles, cos(theta) is given directly.
glm::vec3 fromCos(float cosTheta) {
    return glm::vec3(std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta)), 0.0f, cosTheta);
}

// --- reflection ------------------------------------------------------------
std::vector<ProbeInput> reflectionRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int i = 0; i < count; ++i) {
        const glm::vec3 n = rng.unitVector();
        inputs.push_back(input({rng.hemisphere(n), n}));
    }
    return inputs;
}

std::vector<ProbeInput> reflectionExtreme() {
    const glm::vec3 z(0, 0, 1);
    const glm::vec3 tilted = glm::normalize(glm::vec3(1, 2, 3));
    return {
        input({z, z}, "L = N"),
        input({tilted, tilted}, "L = N, tilted normal"),
        input({fromCos(1e-7f), z}, "grazing: N.L = 1e-7"),
        input({fromCos(0.0f), z}, "L perpendicular to N"),
        input({-z, z}, "L = -N (light below the surface)"),
        input({fromCos(-0.5f), z}, "light below the surface"),
        input({fromCos(0.5f), glm::vec3(0.0f)}, "zero-length normal (a broken mesh)"),
        input({glm::vec3(0, 1, 0), glm::vec3(0, 1, 0)}, "L = N along +y"),
    };
}

// --- halfway ---------------------------------------------------------------
std::vector<ProbeInput> halfwayRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    while (static_cast<int>(inputs.size()) < count) {
        const glm::vec3 l = rng.unitVector(), v = rng.unitVector();
        // Far from the contract's 1e-6 threshold, where any correct code agrees.
        if (glm::length(l + v) < 1e-3f) continue;
        inputs.push_back(input({l, v}));
    }
    return inputs;
}

std::vector<ProbeInput> halfwayExtreme() {
    const glm::vec3 z(0, 0, 1);
    const glm::vec3 tilted = glm::normalize(glm::vec3(-2, 1, 4));
    return {
        input({z, z}, "L = V = N"),
        input({z, -z}, "L = -V (no half vector)"),
        input({tilted, -tilted}, "L = -V, tilted"),
        input({z, glm::vec3(1e-8f, 0, -1)}, "L almost -V: |L+V| = 1e-8"),
        input({glm::vec3(1, 0, 1e-7f), glm::vec3(-1, 0, 1e-7f)}, "both grazing, opposite: |L+V| = 2e-7"),
        input({glm::vec3(1, 0, 0), glm::vec3(-1, 0, 1e-4f)}, "nearly opposite: |L+V| = 1e-4"),
        input({fromCos(1e-7f), z}, "grazing light: N.L = 1e-7"),
        input({fromCos(1e-7f), glm::vec3(0, 1, 1e-7f)}, "light and viewer both grazing, at right angles"),
    };
}

// --- faceNormal ------------------------------------------------------------
std::vector<ProbeInput> faceNormalRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    while (static_cast<int>(inputs.size()) < count) {
        glm::vec3 p[3];
        for (glm::vec3& q : p) q = glm::vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
        if (glm::length(glm::cross(p[1] - p[0], p[2] - p[0])) < 1e-2f) continue;  // no slivers
        inputs.push_back(input({p[0], p[1], p[2]}));
    }
    return inputs;
}

std::vector<ProbeInput> faceNormalExtreme() {
    const glm::vec3 o(0.0f), x(1, 0, 0), y(0, 1, 0);
    const glm::vec3 far(1e4f, -1e4f, 1e4f);
    return {
        input({o, x, y}, "unit triangle in z = 0"),
        input({o, y, x}, "the same, clockwise (normal -z)"),
        input({o, o, o}, "all three vertices equal (degenerate)"),
        input({x, x, y}, "two vertices equal (degenerate)"),
        input({o, glm::vec3(1, 1, 1), glm::vec3(2, 2, 2)}, "collinear vertices (degenerate)"),
        input({o, x * 1e-3f, y * 1e-3f}, "tiny triangle (edges 1e-3)"),
        input({far, far + x, far + y}, "far from the origin (1e4)"),
        input({o, x * 1e3f, y * 1e3f}, "large triangle (edges 1e3)"),
        input({o, glm::vec3(1, 0, 0), glm::vec3(0.5f, 1e-3f, 0)}, "sliver"),
    };
}

// --- interpolate -----------------------------------------------------------
std::vector<ProbeInput> interpolateRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int i = 0; i < count; ++i) {
        // Uniform in the triangle (the square-root trick), a few just outside it.
        const float r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
        glm::vec3 bary(1.0f - r1, r1 * (1.0f - r2), r1 * r2);
        if (i % 10 == 9) bary = glm::vec3(rng.uniform(-0.5f, 1.5f), rng.uniform(-0.5f, 1.5f), 0.0f);
        if (i % 10 == 9) bary.z = 1.0f - bary.x - bary.y;
        auto value = [&] { return glm::vec3(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10)); };
        const glm::vec3 a = value(), b = value(), c = value();
        inputs.push_back(input({bary, a, b, c}));
    }
    return inputs;
}

std::vector<ProbeInput> interpolateExtreme() {
    const glm::vec3 a(1, 2, 3), b(-4, 5, 6), c(7, -8, 9);
    return {
        input({glm::vec3(1, 0, 0), a, b, c}, "at vertex a"),
        input({glm::vec3(0, 1, 0), a, b, c}, "at vertex b"),
        input({glm::vec3(0, 0, 1), a, b, c}, "at vertex c"),
        input({glm::vec3(1.0f / 3.0f), a, b, c}, "centroid"),
        input({glm::vec3(2, -1, 0), a, b, c}, "outside the triangle"),
        input({glm::vec3(0), a, b, c}, "zero weights"),
        input({glm::vec3(0.25f, 0.25f, 0.5f), a * 1e30f, b * 1e30f, c * 1e30f}, "huge values (1e30)"),
    };
}

}  // namespace

std::vector<Probe> assignment1Probes() {
    std::vector<Probe> probes;

    Probe reflection;
    reflection.function = "reflection";
    reflection.task = "A1T1";
    reflection.fields = {{"l", 3}, {"n", 3}};
    reflection.evaluate = [](const CourseApi& api, const float* in, float* out) {
        put(out, api.reflection(vec(in), vec(in + 3)));
    };
    reflection.glslFile = "vectors.glsl";
    reflection.glslCall = "reflection(l, n)";
    reflection.glslTask = "A1G1";
    reflection.random = reflectionRandom;
    reflection.extreme = reflectionExtreme;
    reflection.suspects = {
        {"the sign is flipped: you return L - 2(L.N)N, GLSL's reflect(L, N), which takes the incident direction "
         "(towards the surface); R(L) = 2(L.N)N - L points away from it",
         [](const float* in, float* out) {
             const glm::vec3 l = vec(in), n = vec(in + 3);
             put(out, l - 2.0f * glm::dot(l, n) * n);
         }},
        {"the factor 2 is missing: R(L) = 2(L.N)N - L",
         [](const float* in, float* out) {
             const glm::vec3 l = vec(in), n = vec(in + 3);
             put(out, glm::dot(l, n) * n - l);
         }},
        {"L is added instead of subtracted: R(L) = 2(L.N)N - L",
         [](const float* in, float* out) {
             const glm::vec3 l = vec(in), n = vec(in + 3);
             put(out, 2.0f * glm::dot(l, n) * n + l);
         }},
        {"the ·N is missing: 2(L.N) is a number, and 2(L.N) - L subtracts L from it; R(L) = 2(L.N)N - L",
         [](const float* in, float* out) {
             const glm::vec3 l = vec(in), n = vec(in + 3);
             put(out, 2.0f * glm::dot(l, n) - l);
         }},
        {"l and n are swapped: reflection(l, n) mirrors l about n, not n about l",
         [](const float* in, float* out) {
             const glm::vec3 l = vec(in), n = vec(in + 3);
             put(out, 2.0f * glm::dot(l, n) * l - n);
         }},
    };
    probes.push_back(reflection);

    Probe halfway;
    halfway.function = "halfway";
    halfway.task = "A1T2";
    halfway.fields = {{"l", 3}, {"v", 3}};
    halfway.evaluate = [](const CourseApi& api, const float* in, float* out) {
        put(out, api.halfway(vec(in), vec(in + 3)));
    };
    halfway.glslFile = "vectors.glsl";
    halfway.glslCall = "halfway(l, v)";
    halfway.glslTask = "A1G2";
    halfway.random = halfwayRandom;
    halfway.extreme = halfwayExtreme;
    halfway.suspects = {
        {"H is not normalized: you return L + V; divide by its length",
         [](const float* in, float* out) { put(out, vec(in) + vec(in + 3)); }},
        {"(L + V) / 2 is not a unit vector; divide by |L + V| instead",
         [](const float* in, float* out) { put(out, 0.5f * (vec(in) + vec(in + 3))); }},
        {"L - V instead of L + V",
         [](const float* in, float* out) { put(out, unitOr0(vec(in) - vec(in + 3))); }},
        {"V - L: l already points from the surface to the light (the lecture's I); H = (L+V)/|L+V|",
         [](const float* in, float* out) { put(out, unitOr0(vec(in + 3) - vec(in))); }},
        {"no guard for L = -V: (L+V)/|L+V| is NaN or Inf where L+V vanishes; return vec3(0) when |L+V| < 1e-6",
         [](const float* in, float* out) {
             const glm::vec3 s = vec(in) + vec(in + 3);
             put(out, s / glm::length(s));
         }},
    };
    probes.push_back(halfway);

    Probe faceNormal;
    faceNormal.function = "faceNormal";
    faceNormal.task = "A1T3";
    faceNormal.fields = {{"p0", 3}, {"p1", 3}, {"p2", 3}};
    faceNormal.evaluate = [](const CourseApi& api, const float* in, float* out) {
        put(out, api.faceNormal(vec(in), vec(in + 3), vec(in + 6)));
    };
    faceNormal.random = faceNormalRandom;
    faceNormal.extreme = faceNormalExtreme;
    faceNormal.suspects = {
        {"the normal points backwards: (p1-p0)x(p2-p0) faces the side from which the vertices run "
         "counter-clockwise; the order of the cross product matters",
         [](const float* in, float* out) {
             put(out, unitOr0(glm::cross(vec(in + 6) - vec(in), vec(in + 3) - vec(in))));
         }},
        {"the normal is not normalized: divide the cross product by its length",
         [](const float* in, float* out) { put(out, glm::cross(vec(in + 3) - vec(in), vec(in + 6) - vec(in))); }},
    };
    probes.push_back(faceNormal);

    Probe interpolate;
    interpolate.function = "interpolate";
    interpolate.task = "A1T4";
    interpolate.fields = {{"bary", 3}, {"a", 3}, {"b", 3}, {"c", 3}};
    interpolate.evaluate = [](const CourseApi& api, const float* in, float* out) {
        put(out, api.interpolate(vec(in), vec(in + 3), vec(in + 6), vec(in + 9)));
    };
    interpolate.random = interpolateRandom;
    interpolate.extreme = interpolateExtreme;
    interpolate.suspects = {
        {"the weights go with the wrong vertices: bary.x weighs a, bary.y b, bary.z c",
         [](const float* in, float* out) {
             put(out, in[2] * vec(in + 3) + in[1] * vec(in + 6) + in[0] * vec(in + 9));
         }},
        {"the plain average (a + b + c) / 3 ignores the barycentric weights",
         [](const float* in, float* out) { put(out, (vec(in + 3) + vec(in + 6) + vec(in + 9)) / 3.0f); }},
    };
    probes.push_back(interpolate);

    return probes;
}

}  // namespace cg::grader
