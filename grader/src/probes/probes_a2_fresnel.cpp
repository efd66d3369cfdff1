// Probes of assignment 2, the Fresnel term of the lecture: Schlick's approximation and
// the exact reflectances of a dielectric and of a conductor.
#include "probes/probes_a2.h"

namespace cg::grader::a2 {

namespace {

float conductorOf(float c, float eta, float k) {
    if (eta == 1.0f && k == 0.0f) return 0.0f;
    c = std::clamp(c, 0.0f, 1.0f);
    const float c2 = c * c, s2 = 1.0f - c2, t0 = eta * eta - k * k - s2;
    const float ab = std::sqrt(t0 * t0 + 4.0f * eta * eta * k * k), t1 = ab + c2;
    const float a = std::sqrt(std::max(0.0f, 0.5f * (ab + t0))), t2 = 2.0f * c * a;
    const float rs = (t1 - t2) / (t1 + t2), t3 = c2 * ab + s2 * s2, t4 = t2 * s2;
    return 0.5f * (rs + rs * (t3 - t4) / (t3 + t4));
}

// --- scalar functions: inputs and extremes ---------------------------------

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

}  // namespace

float dielectricOf(float cosI, float eta) {
    if (eta == 1.0f) return 0.0f;
    cosI = std::clamp(cosI, 0.0f, 1.0f);
    const float sin2T = (1.0f - cosI * cosI) / (eta * eta);
    if (sin2T >= 1.0f) return 1.0f;
    const float cosT = std::sqrt(1.0f - sin2T);
    const float rs = (cosI - eta * cosT) / (cosI + eta * cosT), rp = (eta * cosI - cosT) / (eta * cosI + cosT);
    return 0.5f * (rs * rs + rp * rp);
}
glm::vec3 conductor3(float c, glm::vec3 eta, glm::vec3 k) {
    return glm::vec3(conductorOf(c, eta.x, k.x), conductorOf(c, eta.y, k.y), conductorOf(c, eta.z, k.z));
}

std::vector<Probe> fresnelProbes() {
    std::vector<Probe> probes;

    Probe schlick = termProbe(
        "fresnelSchlick", "A2T8", "A2G8", {{"cosTheta", 1}, {"f0", 3}}, 3,
        [](const CourseApi& api, const float* in, float* out) {
            put(out, api.fresnelSchlick(in[0], vec(in + 1)));
        },
        schlickRandom, schlickExtreme);
    schlick.suspects = {
        suspect("(1 - cos)^4 instead of (1 - cos)^5",
                [](const SchlickArgs& x) {
                    const float c = 1.0f - x.cosTheta;
                    return x.f0 + (glm::vec3(1.0f) - x.f0) * (c * c * c * c);
                }),
        suspect("the factor (1 - f0) is missing: f0 + (1 - f0)(1 - cos)^5",
                [](const SchlickArgs& x) {
                    const float c = 1.0f - x.cosTheta;
                    return x.f0 + glm::vec3(c * c * c * c * c);
                }),
        suspect("cos^5 instead of (1 - cos)^5",
                [](const SchlickArgs& x) {
                    const float c = x.cosTheta;
                    return x.f0 + (glm::vec3(1.0f) - x.f0) * (c * c * c * c * c);
                }),
    };
    probes.push_back(schlick);

    Probe dielectric = termProbe(
        "fresnelDielectric", "A2T9", "A2G9", {{"cosThetaI", 1}, {"eta", 1}}, 1,
        [](const CourseApi& api, const float* in, float* out) {
            out[0] = api.fresnelDielectric(in[0], in[1]);
        },
        dielectricRandom, dielectricExtreme);
    dielectric.suspects = {
        suspect("only the s-polarized reflectance: unpolarized light reflects the mean of r_s^2 and r_p^2",
                [](const DielectricArgs& x) {
                    const float cosI = x.cosThetaI, eta = x.eta;
                    const float sin2T = (1.0f - cosI * cosI) / (eta * eta);
                    if (sin2T >= 1.0f) return 1.0f;
                    const float cosT = std::sqrt(1.0f - sin2T), rs = (cosI - eta * cosT) / (cosI + eta * cosT);
                    return rs * rs;
                }),
        suspect("eta is inverted: eta = n_t / n_i (outside to inside), so glass has eta = 1.5",
                [](const DielectricArgs& x) { return dielectricOf(x.cosThetaI, 1.0f / x.eta); }),
        suspect("the sum of r_s^2 and r_p^2 instead of their mean",
                [](const DielectricArgs& x) { return std::min(2.0f * dielectricOf(x.cosThetaI, x.eta), 2.0f); }),
    };
    probes.push_back(dielectric);

    Probe conductor = termProbe(
        "fresnelConductor", "A2T10", "A2G10", {{"cosThetaI", 1}, {"eta", 3}, {"k", 3}}, 3,
        [](const CourseApi& api, const float* in, float* out) {
            put(out, api.fresnelConductor(in[0], vec(in + 1), vec(in + 4)));
        },
        conductorRandom, conductorExtreme);
    conductor.suspects = {
        suspect("k is ignored: that is the dielectric formula; a conductor's index is eta - i k",
                [](const ConductorArgs& x) {
                    const float c = x.cosThetaI;
                    return glm::vec3(dielectricOf(c, x.eta.x), dielectricOf(c, x.eta.y), dielectricOf(c, x.eta.z));
                }),
        suspect("Schlick's approximation instead of the exact formula",
                [](const ConductorArgs& x) {
                    const glm::vec3 f0 = conductor3(1.0f, x.eta, x.k);
                    const float c = 1.0f - std::clamp(x.cosThetaI, 0.0f, 1.0f);
                    return f0 + (glm::vec3(1.0f) - f0) * (c * c * c * c * c);
                }),
    };
    probes.push_back(conductor);

    return probes;
}

}  // namespace cg::grader::a2
