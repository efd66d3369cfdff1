// Probes of assignment 2, the lobe models of the lecture: Lambert, Phong and Blinn-Phong
// with their normalized forms, and Ward's anisotropic Gaussian lobe. Each suspect states
// only its formula (the helper in probes_a2.h reads the input and answers 0 below the
// surface, as the contract does, unless the suspect's mistake is that very test).
#include "probes/probes_a2.h"

#include "probes/lobe.h"

namespace cg::grader::a2 {

namespace {

// --- Ward: a material, n, t, l, v -------------------------------------------

std::vector<ProbeInput> wardRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int i = 0; i < count; ++i) {
        const Material m = randomMaterial(rng);
        glm::vec3 n, l, v, t, b;
        randomDirections(rng, n, l, v);
        basis(n, t, b);
        const float phi = 6.2831853f * rng.uniform();
        inputs.push_back(packBrdf({m, n, l, v, glm::normalize(std::cos(phi) * t + std::sin(phi) * b)}));
    }
    return inputs;
}

std::vector<ProbeInput> wardExtreme() {
    const glm::vec3 z(0, 0, 1), x(1, 0, 0), tilted(0.6f, 0, 0.8f);
    Material base = baseMaterial(), sharp = baseMaterial();
    sharp.alpha = glm::vec2(1e-4f, 1e-4f);
    return {
        packBrdf({base, z, z, z, x}, "L = V = N"),
        packBrdf({sharp, z, z, z, x}, "L = V = N, alpha = 1e-4"),
        packBrdf({sharp, z, tilted, z, x}, "alpha = 1e-4, off the peak"),
        packBrdf({base, z, glm::vec3(1, 0, 1e-7f), glm::vec3(-1, 0, 1e-7f), x}, "both grazing at the mirror direction"),
        packBrdf({base, z, glm::vec3(1, 0, 1e-7f), z, x}, "grazing light"),
        packBrdf({base, z, tilted, -tilted, x}, "L = -V (the viewer is below)"),
        packBrdf({base, z, glm::vec3(0.6f, 0, -0.8f), z, x}, "light below the surface"),
        packBrdf({base, glm::vec3(0.0f), tilted, z, x}, "zero-length normal (a broken mesh)"),
    };
}


// The lobes' cosines: R(L).V of Phong and N.H of Blinn-Phong.
float cosRV(const BrdfInput& x) { return glm::dot(mirror(x.l, x.n), x.v); }
float cosNH(const BrdfInput& x) { return glm::dot(x.n, half(x.l, x.v)); }
// ks C max(c, 0)^s: a specular lobe of the cosine c with the normalization C.
glm::vec3 specular(const BrdfInput& x, float c, float normalization = 1.0f) {
    return x.m.ks * normalization * lobe(c, x.m.shininess);
}

}  // namespace

std::vector<Probe> lobeProbes() {
    std::vector<Probe> probes;

    Probe lambert = brdfProbe("lambert", "A2T1", "A2G1", {"kd"}, CG_BRDF_EVALUATE(lambert), brdfExtremeOf<kDirections>);
    lambert.lobe = [] {
        Material m = lobeMaterial();
        m.kd = glm::vec3(0.8f);
        return lobeFor(m);
    };
    lambert.suspects = {
        suspect("returns kd, not kd/π: the contract's kd is the albedo ρ_d (the lecture's slide names k_d = "
                "ρ_d/π); "
                "divide by π",
                [](const Above& x) { return x.m.kd; }),
        suspect("multiplied by N.L: a BRDF is not multiplied by cos theta (the illumination sum does that)",
                [](const Above& x) { return x.m.kd / kPiF * glm::dot(x.n, x.l); }),
        suspect("not 0 when the light or the viewer is below the surface (N.L <= 0 or N.V <= 0)",
                [](const AnySide& x) { return x.m.kd / kPiF; }),
        suspect("ks instead of kd", [](const Above& x) { return x.m.ks / kPiF; }),
    };
    probes.push_back(lambert);

    Probe phong = brdfProbe("phong", "A2T2", "A2G2", {"ks", "shininess"}, CG_BRDF_EVALUATE(phong),
                            brdfExtremeOf<kShininess>);
    phong.dependsOn = {"reflection"};
    phong.suspects = {
        suspect("the exponent is on N.L: Phong's lobe is max(R(L).V, 0)^s, around the mirror direction",
                [](const Above& x) { return specular(x, glm::dot(x.n, x.l)); }),
        suspect("N.H (Blinn-Phong) instead of R(L).V", [](const Above& x) { return specular(x, cosNH(x)); }),
        suspect("multiplied by N.L: a BRDF is not multiplied by cos theta",
                [](const Above& x) { return specular(x, cosRV(x)) * glm::dot(x.n, x.l); }),
        suspect("not 0 when the light or the viewer is below the surface",
                [](const AnySide& x) { return specular(x, cosRV(x)); }),
        suspect("the mirror direction is reflected the wrong way (R = L - 2(L.N)N)",
                [](const Above& x) { return specular(x, glm::dot(-mirror(x.l, x.n), x.v)); }),
        suspect("the mirror direction lacks the factor 2 (R = (L.N)N - L): see your reflection's own tests",
                [](const Above& x) { return specular(x, glm::dot(glm::dot(x.l, x.n) * x.n - x.l, x.v)); }),
        suspect("pow() of a negative number: R(L).V < 0 away from the lobe, and pow(R(L).V, s) is NaN there; "
                "clamp it first, max(R(L).V, 0)^s",
                [](const Above& x) { return x.m.ks * std::pow(cosRV(x), x.m.shininess); }),
        suspect("divided by N.L: the lecture's L_r = L_i k_s cos^n(theta_RV) is not reciprocal; the contract's phong is "
                "the reciprocal BRDF ks max(R(L).V, 0)^s, without a 1/(N.L)",
                [](const Above& x) { return specular(x, cosRV(x)) / glm::dot(x.n, x.l); }),
    };
    probes.push_back(phong);

    Probe phongN = brdfProbe("phongNormalized", "A2T3", "A2G3", {"ks", "shininess"},
                             CG_BRDF_EVALUATE(phongNormalized), brdfExtremeOf<kShininess>);
    phongN.dependsOn = {"reflection"};
    phongN.suspects = {
        suspect("(s+1)/(2 pi) normalizes the lobe alone (its integral is 2 pi/(s+1)); weighted by cos theta, as an "
                "albedo is, it needs (s+2)/(2 pi)",
                [](const Above& x) { return specular(x, cosRV(x), (x.m.shininess + 1.0f) / (2.0f * kPiF)); }),
        suspect("the normalization (s+2)/(2 pi) is missing", [](const Above& x) { return specular(x, cosRV(x)); }),
        suspect("the normalization is missing its pi: (s+2)/(2 pi)",
                [](const Above& x) { return specular(x, cosRV(x), (x.m.shininess + 2.0f) / 2.0f); }),
        suspect("the exponent is on N.L instead of R(L).V",
                [](const Above& x) {
                    return specular(x, glm::dot(x.n, x.l), (x.m.shininess + 2.0f) / (2.0f * kPiF));
                }),
    };
    probes.push_back(phongN);

    Probe blinn = brdfProbe("blinnPhong", "A2T4", "A2G4", {"ks", "shininess"}, CG_BRDF_EVALUATE(blinnPhong),
                            brdfExtremeOf<kShininess>);
    blinn.dependsOn = {"halfway"};
    blinn.suspects = {
        suspect("R(L).V (Phong) instead of N.H", [](const Above& x) { return specular(x, cosRV(x)); }),
        suspect("H is not normalized: N.(L+V) instead of N.H",
                [](const Above& x) { return specular(x, glm::dot(x.n, x.l + x.v)); }),
        suspect("the exponent is on N.L instead of N.H",
                [](const Above& x) { return specular(x, glm::dot(x.n, x.l)); }),
        suspect("not 0 when the light or the viewer is below the surface",
                [](const AnySide& x) { return specular(x, cosNH(x)); }),
        suspect("halfway(-l, v): l already points from the surface to the light (the lecture's I); H = halfway(l, v)",
                [](const Above& x) { return specular(x, glm::dot(x.n, half(-x.l, x.v))); }),
    };
    probes.push_back(blinn);

    Probe blinnN = brdfProbe("blinnPhongNormalized", "A2T5", "A2G5", {"ks", "shininess"},
                             CG_BRDF_EVALUATE(blinnPhongNormalized), brdfExtremeOf<kShininess>);
    blinnN.dependsOn = {"halfway"};
    blinnN.suspects = {
        suspect("the contract asks for the exact C(s) = (s+2)(s+4)/(8 pi (2^(-s/2)+s)); the popular (s+8)/(8 pi) "
                "approximates it and overshoots by up to 7.5%",
                [](const Above& x) { return specular(x, cosNH(x), (x.m.shininess + 8.0f) / (8.0f * kPiF)); }),
        suspect("the normalization is missing", [](const Above& x) { return specular(x, cosNH(x)); }),
        suspect("(s+2)/(2 pi) is Phong's normalization, not Blinn-Phong's",
                [](const Above& x) { return specular(x, cosNH(x), (x.m.shininess + 2.0f) / (2.0f * kPiF)); }),
    };
    probes.push_back(blinnN);

    return probes;
}

Probe wardProbe() {
    Probe ward;
    ward.function = "ward";
    ward.task = "A2T12";
    ward.glslTask = "A2G12";
    ward.fields = materialFields({"kd", "ks", "alpha"});
    for (const char* d : {"n", "t", "l", "v"}) ward.fields.push_back({d, 3});
    ward.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const BrdfInput x = unpackBrdf(in, true);
        put(out, api.ward(x.m, x.n, *x.t, x.l, x.v));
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
            inputs.push_back(packBrdf({m, glm::vec3(0, 0, 1), s.l, s.v, glm::vec3(1, 0, 0)}, s.label()));
        }
        return inputs;
    };
    ward.suspects = {
        suspect("the square root of (N.L)(N.V) is missing",
                [](const WardAbove& w) {
                    const Material& m = w.m;
                    const glm::vec3 n = w.n, t = *w.t, l = w.l, v = w.v;
                    const float nl = glm::dot(n, l), nv = glm::dot(n, v);
                    const glm::vec3 h = l + v, b = glm::cross(n, t);
                    const float hn = glm::dot(h, n), x = glm::dot(h, t) / m.alpha.x, y = glm::dot(h, b) / m.alpha.y;
                    return m.kd / kPiF + m.ks * (std::exp(-(x * x + y * y) / (hn * hn)) /
                                                 (4.0f * kPiF * m.alpha.x * m.alpha.y * nl * nv));
                }),
    };
    return ward;
}

}  // namespace cg::grader::a2
