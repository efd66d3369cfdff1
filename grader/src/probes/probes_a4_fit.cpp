// The probe of assignment 4's fit residual (A4T2, assignments/include/cg/measured.h):
// random cells of a table with the model's parameters, both models, dielectric and
// conductor base materials, and measured values kept away from the model's own, so that
// cos θi · (f − measured) never cancels to rounding (the tolerance is assignment 2's, rel
// 1e-3, on f itself). The suspects' BRDFs are written out with assignment 2's formulas
// (probes_a2.h).
#include "probes/probes_a4.h"

#include "probes/probes_a2.h"

#include <cmath>

namespace cg::grader::a4 {

namespace {

// --- fitResidual: model, base material, params, l, v, measured ---------------------------

constexpr int kParams = kFitParameterCount;

struct FitArgs {
    FitModel model;
    Material base;
    std::array<float, kParams> params;
    glm::vec3 l, v, measured;
    static FitArgs read(const float* in) {
        FitArgs x{in[0] >= 0.5f ? FitModel::CookTorrance : FitModel::BlinnPhongNormalized, materialAt(in + 1), {}, {}, {}, {}};
        for (int i = 0; i < kParams; ++i) x.params[static_cast<size_t>(i)] = in[1 + kMaterialWidth + i];
        const float* d = in + 1 + kMaterialWidth + kParams;
        x.l = vec(d);
        x.v = vec(d + 3);
        x.measured = vec(d + 6);
        return x;
    }
    bool applies() const { return true; }
};

// The model's BRDF, written out with the formulas of assignment 2 (probes_a2.h), with the
// suspects' changes: the parameters' RGB groups swapped, the shape in the other field.
struct ModelMistakes {
    bool kdKsSwapped = false;
    bool lambertTwice = false;
    bool shapeInOtherField = false;
    bool unnormalizedBlinn = false;
};

glm::vec3 modelBrdf(const FitArgs& x, const ModelMistakes& mistakes = {}) {
    const glm::vec3 n(0, 0, 1), l = x.l, v = x.v;
    const glm::vec3 a(x.params[0], x.params[1], x.params[2]), b(x.params[3], x.params[4], x.params[5]);
    const glm::vec3 kd = mistakes.kdKsSwapped ? b : a, ks = mistakes.kdKsSwapped ? a : b;
    if (!(l.z > 0.0f && v.z > 0.0f)) return glm::vec3(0.0f);
    const glm::vec3 h = a2::half(l, v);
    const glm::vec3 diffuse = kd / kPiF;
    if (x.model == FitModel::BlinnPhongNormalized) {
        const float s = mistakes.shapeInOtherField ? x.base.shininess : x.params[6];
        const float c = (s + 2.0f) * (s + 4.0f) / (8.0f * kPiF * (std::pow(2.0f, -0.5f * s) + s));
        return diffuse + ks * (mistakes.unnormalizedBlinn ? 1.0f : c) * a2::lobe(h.z, s);
    }
    const float m = mistakes.shapeInOtherField ? x.base.roughness : x.params[6];
    const glm::vec3 f = a2::conductor3(glm::dot(v, h), x.base.eta, x.base.k);
    const glm::vec3 specular = ks * f * a2::beckmannOf(h.z, m) * a2::geometryOf(n, h, l, v) / (4.0f * l.z * v.z);
    return diffuse * (mistakes.lambertTwice ? 2.0f : 1.0f) + specular;
}

ProbeInput fitInput(FitModel model, const Material& base, const std::array<float, kParams>& params, glm::vec3 l,
                    glm::vec3 v, glm::vec3 measured, std::string label = "") {
    ProbeInput in{{model == FitModel::CookTorrance ? 1.0f : 0.0f}, std::move(label)};
    appendMaterial(base, in.values);
    in.values.insert(in.values.end(), params.begin(), params.end());
    for (glm::vec3 d : {l, v, measured}) in.values.insert(in.values.end(), {d.x, d.y, d.z});
    return in;
}

Material randomBase(Rng& rng) {
    Material m = baseMaterial();
    if (rng.uniform() < 0.5f) {
        m.eta = glm::vec3(rng.uniform(1.2f, 2.5f));  // a dielectric
        m.k = glm::vec3(0.0f);
    } else {
        m.eta = glm::vec3(rng.uniform(0.1f, 2.0f), rng.uniform(0.1f, 2.0f), rng.uniform(0.1f, 2.0f));
        m.k = glm::vec3(rng.uniform(1.0f, 5.0f), rng.uniform(1.0f, 5.0f), rng.uniform(1.0f, 5.0f));
    }
    return m;
}

std::vector<ProbeInput> fitRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    const glm::vec3 z(0, 0, 1);
    for (int c = 0; c < count; ++c) {
        const FitModel model = rng.uniform() < 0.5f ? FitModel::BlinnPhongNormalized : FitModel::CookTorrance;
        const Material base = randomBase(rng);
        std::array<float, kParams> p{};
        for (int i = 0; i < 6; ++i) p[static_cast<size_t>(i)] = rng.uniform();
        p[6] = model == FitModel::CookTorrance ? a2::logUniform(rng, 0.05f, 1.0f) : a2::logUniform(rng, 1.0f, 1000.0f);
        glm::vec3 l = rng.hemisphere(z), v = rng.hemisphere(z);
        if (rng.uniform() < 0.5f) {
            // Near the mirror direction, where the lobe lives.
            glm::vec3 t, b;
            a2::basis(a2::mirror(l, z), t, b);
            const float angle = a2::logUniform(rng, 0.002f, 0.5f), phi = rng.uniform(0.0f, 2.0f * kPiF);
            v = glm::normalize(std::cos(angle) * a2::mirror(l, z) + std::sin(angle) * (std::cos(phi) * t + std::sin(phi) * b));
        }
        if (l.z < 0.01f || v.z < 0.01f) {
            --c;  // the samples of a table are above the surface
            continue;
        }
        // The measured value, away from the model's (a factor 0 to 0.7 or 1.3 to 3 per
        // channel), so that the residual never cancels to rounding.
        const glm::vec3 f = modelBrdf(FitArgs{model, base, p, l, v, {}});
        glm::vec3 measured;
        for (int k = 0; k < 3; ++k) {
            const float u = rng.uniform();
            measured[k] = f[k] * (u < 0.5f ? 1.4f * u : 1.3f + 3.4f * (u - 0.5f)) + 0.01f * rng.uniform();
        }
        inputs.push_back(fitInput(model, base, p, l, v, measured));
    }
    return inputs;
}

std::vector<ProbeInput> fitExtreme() {
    std::vector<ProbeInput> inputs;
    const glm::vec3 z(0, 0, 1), tilted(0.6f, 0.0f, 0.8f), mirrored(-0.6f, 0.0f, 0.8f);
    const glm::vec3 grazing(1.0f, 0.0f, 1e-7f), grazingMirror(-1.0f, 0.0f, 1e-7f);
    const glm::vec3 measured(0.3f, 0.2f, 0.1f);
    Material glass = baseMaterial(), gold = baseMaterial(), none = baseMaterial();
    gold.eta = glm::vec3(0.18f, 0.42f, 1.37f);
    gold.k = glm::vec3(3.42f, 2.35f, 1.77f);
    none.eta = glm::vec3(1.0f);
    for (FitModel model : {FitModel::BlinnPhongNormalized, FitModel::CookTorrance}) {
        const bool ct = model == FitModel::CookTorrance;
        const std::string name = ct ? "Cook-Torrance: " : "Blinn-Phong: ";
        const float shape = ct ? 0.3f : 20.0f;
        const std::array<float, kParams> p = {0.5f, 0.4f, 0.3f, 0.6f, 0.5f, 0.4f, shape};
        inputs.push_back(fitInput(model, glass, p, z, z, measured, name + "L = V = N"));
        inputs.push_back(fitInput(model, glass, p, tilted, mirrored, measured, name + "at the mirror direction, 37°"));
        inputs.push_back(fitInput(model, glass, p, tilted, z, measured, name + "viewer at the normal"));
        inputs.push_back(fitInput(model, glass, p, grazing, z, measured, name + "grazing light: cos θi = 1e-7"));
        inputs.push_back(fitInput(model, glass, p, z, grazing, measured, name + "grazing viewer: cos θo = 1e-7"));
        inputs.push_back(fitInput(model, glass, p, grazing, grazingMirror, measured, name + "both grazing, mirror"));
        inputs.push_back(fitInput(model, gold, p, tilted, mirrored, measured, name + "gold (a conductor)"));
        inputs.push_back(fitInput(model, none, p, tilted, mirrored, measured, name + "eta = 1: no Fresnel reflection"));
        inputs.push_back(fitInput(model, glass, {0, 0, 0, 0, 0, 0, shape}, tilted, mirrored, measured,
                                  name + "kd = ks = 0: the residual is -cos θi · measured"));
        inputs.push_back(fitInput(model, glass, p, tilted, mirrored, glm::vec3(0.0f), name + "nothing measured"));
        std::array<float, kParams> low = p, high = p;
        low[6] = ct ? 1e-3f : 0.0f;
        high[6] = ct ? 1.0f : 1e4f;
        inputs.push_back(fitInput(model, glass, low, z, z, measured, name + (ct ? "m = 1e-3 at the peak" : "s = 0 at the peak")));
        inputs.push_back(fitInput(model, glass, low, tilted, z, measured, name + (ct ? "m = 1e-3 off the peak" : "s = 0 off the peak")));
        inputs.push_back(fitInput(model, glass, high, z, z, measured, name + (ct ? "m = 1 at the peak" : "s = 1e4 at the peak")));
        inputs.push_back(fitInput(model, glass, high, tilted, mirrored, measured, name + (ct ? "m = 1 at 37°" : "s = 1e4 at the mirror direction, 37°")));
    }
    return inputs;
}

float cosI(const FitArgs& x) { return x.l.z; }

}  // namespace

Probe fitResidualProbe() {
    using a2::suspect;
    Probe fit;
    fit.function = "fitResidual";
    fit.task = "A4T2";
    fit.fields = {{"model", 1}};
    for (const Field& f : materialFields({"eta", "k"}, "base.")) fit.fields.push_back(f);
    fit.fields.push_back({"params", kParams});
    for (const char* d : {"s.l", "s.v", "s.measured"}) fit.fields.push_back({d, 3});
    fit.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const FitArgs x = FitArgs::read(in);
        put(out, api.fitResidual(x.model, x.base, x.params.data(), FitSample{x.l, x.v, x.measured}));
    };
    fit.random = fitRandom;
    fit.extreme = fitExtreme;
    fit.dependsOn = {"lambert", "blinnPhongNormalized", "cookTorrance"};
    fit.suspects = {
        suspect("the cosine weight is missing: the residual is cos θi · (f_model - measured), so that the fit "
                "matches reflected radiance and the noisy grazing cells do not dominate",
                [](const FitArgs& x) { return modelBrdf(x) - x.measured; }),
        suspect("cos θo (s.v.z) instead of cos θi (s.l.z): the weight is the light's cosine, as in the reflected "
                "radiance f cos θi",
                [](const FitArgs& x) { return x.v.z * (modelBrdf(x) - x.measured); }),
        suspect("the weight is squared: the solver squares the residual itself; the residual is cos θi · (f - measured)",
                [](const FitArgs& x) { return cosI(x) * cosI(x) * (modelBrdf(x) - x.measured); }),
        suspect("the sign: the residual is f_model - measured (a least-squares fit does not care; the contract does)",
                [](const FitArgs& x) { return cosI(x) * (x.measured - modelBrdf(x)); }),
        suspect("Lambert is added twice: cookTorrance already includes kd/π",
                [](const FitArgs& x) { return cosI(x) * (modelBrdf(x, mistake(&ModelMistakes::lambertTwice)) - x.measured); }),
        suspect("kd and ks are swapped: params[0..2] are kd (the Lambert term), params[3..5] ks",
                [](const FitArgs& x) { return cosI(x) * (modelBrdf(x, mistake(&ModelMistakes::kdKsSwapped)) - x.measured); }),
        suspect("params[6] is not used as the lobe's shape: it is Blinn-Phong's shininess, or Cook-Torrance's "
                "roughness m (set that field of the material, not the other)",
                [](const FitArgs& x) { return cosI(x) * (modelBrdf(x, mistake(&ModelMistakes::shapeInOtherField)) - x.measured); }),
        suspect("Blinn-Phong without its normalization: the model is lambert + blinnPhongNormalized (A2T5)",
                [](const FitArgs& x) { return cosI(x) * (modelBrdf(x, mistake(&ModelMistakes::unnormalizedBlinn)) - x.measured); }),
    };
    return fit;
}

}  // namespace cg::grader::a4
