// Property tests: what a reflection model must (or, as the lecture teaches, does not)
// satisfy, checked without any reference: finiteness and non-negativity at the extreme
// cases (grazing, L = -V, below the surface, parameter extremes, a zero normal),
// reciprocity, isotropy, energy conservation (the directional albedo, judged with its
// statistical error bound), and the Fresnel equations' physics.
// The inputs are made here; the worker evaluates the student's function; the verdict is
// computed here.
#include "probes/albedo.h"
#include "cg/error.h"
#include "cg/math.h"
#include "kinds/kinds.h"
#include "kinds/numeric.h"
#include "kinds/property_a4.h"
#include "worker/client.h"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <functional>
#include <glm/glm.hpp>

namespace cg::grader {

namespace {


std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, pattern, a, b, c, d);
    return buffer;
}

bool isBrdf(const Probe& p) {
    return p.fields.size() >= 3 && std::string(p.fields[0].name) == "m.ka" && p.outputWidth == 3;
}
bool isWard(const Probe& p) { return p.function == "ward"; }

// A BRDF's input (probes.h), with a tangent for Ward.
ProbeInput brdfInput(const Probe& probe, const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v,
                     std::string label = "") {
    BrdfInput x{m, n, l, v};
    if (isWard(probe)) {
        // A tangent perpendicular to n (any, for a zero normal).
        glm::vec3 t = std::fabs(n.x) < 0.9f ? glm::cross(n, glm::vec3(1, 0, 0)) : glm::cross(n, glm::vec3(0, 1, 0));
        x.t = glm::length(t) > 0.0f ? glm::normalize(t) : glm::vec3(1, 0, 0);
    }
    return packBrdf(x, std::move(label));
}

Material material(float ks, float kd) {
    Material m = baseMaterial();
    m.kd = glm::vec3(kd);
    m.ks = glm::vec3(ks);
    return m;
}

// Every combination of the extreme parameters and directions, the
// ill-conditioned ones included: only finiteness and signs are judged here.
std::vector<ProbeInput> stressInputs(const Probe& probe) {
    std::vector<ProbeInput> inputs = probe.extreme();
    if (isBrdf(probe)) {
        struct Named {
            const char* name;
            const char* field;  // the material field it changes (nullptr: none)
            std::function<void(Material&)> set;
        };
        const std::vector<Named> materials = {
            {"default", nullptr, [](Material&) {}},
            {"shininess 0", "m.shininess", [](Material& m) { m.shininess = 0.0f; }},
            {"shininess 1e6", "m.shininess", [](Material& m) { m.shininess = 1e6f; }},
            {"roughness 1e-4", "m.roughness", [](Material& m) { m.roughness = 1e-4f; }},
            {"roughness 1", "m.roughness", [](Material& m) { m.roughness = 1.0f; }},
            {"eta 1", "m.eta", [](Material& m) { m.eta = glm::vec3(1.0f); }},
            {"eta 1e-3", "m.eta", [](Material& m) { m.eta = glm::vec3(1e-3f); }},
            {"eta 1e3", "m.eta", [](Material& m) { m.eta = glm::vec3(1e3f); }},
            {"k 1e3", "m.k", [](Material& m) { m.k = glm::vec3(1e3f); }},
            {"alpha 1e-4", "m.alpha", [](Material& m) { m.alpha = glm::vec2(1e-4f); }},
        };
        // Only the parameters the function reads (its shown fields): Phong's inputs are not
        // labelled "eta 1e3".
        auto reads = [&](const char* field) {
            return !field || std::any_of(probe.fields.begin(), probe.fields.end(), [&](const Field& f) {
                       return f.shown && std::string(f.name) == field;
                   });
        };
        const glm::vec3 z(0, 0, 1), tilted = glm::normalize(glm::vec3(1, 2, 3));
        struct Dirs {
            const char* name;
            glm::vec3 n, l, v;
        };
        const std::vector<Dirs> directions = {
            {"L = V = N", z, z, z},
            {"L = V = N, tilted", tilted, tilted, tilted},
            {"N.L = 1e-7 at the mirror direction", z, glm::vec3(1, 0, 1e-7f), glm::vec3(-1, 0, 1e-7f)},
            {"N.L = 1e-7, V = N", z, glm::vec3(1, 0, 1e-7f), z},
            {"N.V = 1e-7, L = N", z, z, glm::vec3(1, 0, 1e-7f)},
            {"N.L = N.V = 1e-7 at right angles", z, glm::vec3(1, 0, 1e-7f), glm::vec3(0, 1, 1e-7f)},
            {"N.L = 1e-30", z, glm::vec3(1, 0, 1e-30f), glm::vec3(-1, 0, 1e-30f)},
            {"N.L = 0", z, glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0)},
            {"L = -V", z, glm::vec3(0.6f, 0, 0.8f), glm::vec3(-0.6f, 0, -0.8f)},
            {"light below", z, glm::vec3(0.6f, 0, -0.8f), z},
            {"viewer below", z, z, glm::vec3(0, 0.6f, -0.8f)},
            {"zero-length normal", glm::vec3(0.0f), glm::vec3(0.6f, 0, 0.8f), z},
        };
        for (const Named& mat : materials) {
            if (!reads(mat.field)) continue;
            Material m = material(0.6f, 0.4f);
            mat.set(m);
            for (const Dirs& d : directions) {
                inputs.push_back(brdfInput(probe, m, d.n, d.l, d.v, std::string(mat.name) + ", " + d.name));
            }
        }
    } else if (probe.function == "beckmann") {
        for (float m : {1e-4f, 1e-3f, 0.01f, 0.1f, 1.0f}) {
            for (float c : {-1.0f, 0.0f, 1e-30f, 1e-10f, 1e-7f, 1e-3f, 0.5f, 0.99999f, 1.0f}) {
                inputs.push_back({{c, m}, format("cos theta_h = %g, m = %g", c, m)});
            }
        }
    } else if (probe.function == "fresnelDielectric") {
        for (float eta : {1e-3f, 0.5f, 1.0f, 1.0000001f, 1.5f, 1e3f}) {
            for (float c : {0.0f, 1e-7f, 0.3f, 0.8660254f, 0.99f, 1.0f}) {
                inputs.push_back({{c, eta}, format("cos = %g, eta = %g", c, eta)});
            }
        }
    } else if (probe.function == "fresnelConductor") {
        for (float eta : {1e-3f, 1.0f, 1.5f, 1e3f}) {
            for (float k : {0.0f, 1.0f, 1e3f}) {
                for (float c : {0.0f, 1e-7f, 0.5f, 1.0f}) {
                    inputs.push_back({{c, eta, eta, eta, k, k, k}, format("cos = %g, eta = %g, k = %g", c, eta, k)});
                }
            }
        }
    }
    return inputs;
}

// --- energy: the directional albedo rho(l) = ∫ f(l, v) cos theta_v dω_v ---------------

// The estimate: the deterministic rule of albedo.h (a 16 × 16 product rule on the lobe's
// map), and its error estimate: the change from the same rule with 8 × 8 points. bench/albedo_estimators shows why: at
// every lobe of the issue (shininess 1 to 1e4, roughness 1 to 0.01, incidence up to
// 89.9°) this is the cheapest estimator within 0.01 of the exact albedo, where 2048
// importance samples leave standard errors of up to 0.025 at grazing incidence.
constexpr size_t kRulePoints = 16;

struct EnergyCase {
    std::string setting;  // "shininess 100"
    double incidence;     // degrees
    std::vector<double> fine, coarse;  // the two rules' weights, in the batch's order
};

struct EnergyPlan {
    std::vector<EnergyCase> cases;
    Batch batch;
};

// The stiff lobes of the issue: shininess 1 to 1e4, roughness 1 to 0.01, white ks (and
// F = 1 for Cook-Torrance: eta = 1e-3 reflects everything), at incidence up to 89.9°.
EnergyPlan energyPlan(const Probe& probe) {
    struct Setting {
        std::string name;
        Material m;
        LobeShape shape;
    };
    std::vector<Setting> settings;
    if (probe.function == "lambert") {
        settings.push_back({"kd = 1", material(0.0f, 1.0f), {}});
    } else if (probe.function == "cookTorrance") {
        for (float r : {1.0f, 0.3f, 0.1f, 0.03f, 0.01f}) {
            Material m = material(1.0f, 0.0f);
            m.roughness = r;
            m.eta = glm::vec3(1e-3f);
            m.k = glm::vec3(0.0f);
            settings.push_back({format("roughness %g", r), m, {Lobe::Beckmann, 0.0, r}});
        }
    } else {
        const bool blinn = probe.function.find("blinn") != std::string::npos;
        for (float s : {1.0f, 10.0f, 100.0f, 1e3f, 1e4f}) {
            Material m = material(1.0f, 0.0f);
            m.shininess = s;
            settings.push_back({format("shininess %g", s), m, {blinn ? Lobe::BlinnPhong : Lobe::Phong, s, 0.0}});
        }
    }
    EnergyPlan plan;
    plan.batch.probe = &probe;
    const glm::vec3 n(0, 0, 1);
    for (const Setting& setting : settings) {
        for (double incidence : {0.0, 30.0, 60.0, 80.0, 89.0, 89.9}) {
            EnergyCase c;
            c.setting = setting.name;
            c.incidence = incidence;
            const double ti = incidence * kPi / 180.0;
            const glm::dvec3 l(std::sin(ti), 0.0, std::cos(ti));
            for (size_t points : {kRulePoints, kRulePoints / 2}) {
                for (const AlbedoNode& node : albedoQuadrature(setting.shape, l, points)) {
                    (points == kRulePoints ? c.fine : c.coarse).push_back(node.weight);
                    const ProbeInput in = brdfInput(probe, setting.m, n, glm::vec3(l), glm::vec3(node.v));
                    plan.batch.add(in.values.data());
                }
            }
            plan.cases.push_back(std::move(c));
        }
    }
    return plan;
}

// --- the checks ----------------------------------------------------------------------

struct Verdict {
    bool holds = true;
    std::string summary;  // what was found
    std::string details;
};

double relativeDifference(float a, float b) {
    if (!std::isfinite(a) || !std::isfinite(b)) return INFINITY;
    return std::fabs(static_cast<double>(a) - b) / (1e-6 + 1e-3 * std::max(std::fabs(a), std::fabs(b)));
}

// Random BRDF inputs with both directions above the surface.
Batch randomAbove(const Probe& probe, int count, uint64_t seed) {
    Batch b;
    b.probe = &probe;
    Rng rng(seed);
    for (ProbeInput& in : probe.random(rng, count * 2)) {
        const BrdfInput x = unpackBrdf(in.values.data(), isWard(probe));
        if (glm::dot(x.n, x.l) > 0.01f && glm::dot(x.n, x.v) > 0.01f) b.add(in);
        if (static_cast<int>(b.count()) == count) break;
    }
    return b;
}

// The same inputs, with l and v changed by `change`.
Batch transformed(const Batch& source, const std::function<void(glm::vec3 n, glm::vec3& l, glm::vec3& v, Rng&)>& change,
                  uint64_t seed) {
    Batch out = source;
    Rng rng(seed);
    const size_t width = static_cast<size_t>(source.probe->inputWidth());
    for (size_t i = 0; i < out.count(); ++i) {
        float* in = out.inputs.data() + i * width;
        BrdfInput x = unpackBrdf(in, isWard(*source.probe));
        change(x.n, x.l, x.v, rng);
        storeBrdf(x, in);
    }
    return out;
}

Verdict comparePairs(const Batch& a, const std::vector<float>& fa, const std::vector<float>& fb, const char* what) {
    Verdict verdict;
    const int w = a.probe->outputWidth;
    size_t worst = 0, broken = 0;
    double worstDiff = 0.0;
    for (size_t i = 0; i < a.count(); ++i) {
        double diff = 0.0;
        for (int c = 0; c < w; ++c) diff = std::max(diff, relativeDifference(fa[i * w + c], fb[i * w + c]));
        if (diff > 1.0) ++broken;
        if (diff > worstDiff) {
            worstDiff = diff;
            worst = i;
        }
    }
    verdict.holds = broken == 0;
    if (verdict.holds) {
        verdict.summary = std::string(what) + " holds at all " + std::to_string(a.count()) + " inputs";
    } else {
        verdict.summary = std::string(what) + " fails at " + std::to_string(broken) + " of " + std::to_string(a.count()) +
                          " inputs";
        verdict.details = "worst input: " + a.probe->describe(a.inputs.data() + worst * a.probe->inputWidth()) +
                          "\n    f      = " + formatVector(fa.data() + worst * w, w) +
                          "\n    f'     = " + formatVector(fb.data() + worst * w, w) + "\n";
    }
    return verdict;
}

// --- no points without work -----------------------------------------------------------

// A placeholder has most of these properties for free: 0 is finite, non-negative,
// reciprocal and isotropic, and reflects no more than it receives. So a property counts
// only for a function that answers: one that gives a single value (0, another constant)
// at every input tried, ignoring NaN and Inf, or nothing but NaN and Inf, is trivial.
// Every contract function depends on its material or its angles at the inputs tried
// (random materials, and directions below the surface), so a correct one never gives
// one value at all of them; where a test's own inputs cannot show that (Lambert is kd/π
// at every direction above the surface, and the energy test fixes kd = 1), it adds
// probeInputs() to the same request.
struct Trivial {
    std::string returns;  // "0", "(0.25, 0.25, 0.25)", "NaN", "0 or NaN"; "" when not trivial
    bool finite = false;  // some value was finite
    size_t tried = 0;     // inputs of the test's function
    // Where the test's function first gave NaN or Inf: "NaN at n=(0, 0, 1), ..."; "" if nowhere.
    std::string nonFiniteAt;
};

// The first input at which the function of `function` gives NaN or Inf, as
// "NaN at n=..., l=..., v=...", or "".
std::string nonFiniteAt(const std::vector<Batch>& batches, const std::vector<std::vector<float>>& outputs,
                        const std::string& function) {
    for (size_t b = 0; b < batches.size() && b < outputs.size(); ++b) {
        const Probe& probe = *batches[b].probe;
        if (probe.function != function) continue;
        const size_t w = static_cast<size_t>(probe.outputWidth);
        for (size_t i = 0; i < batches[b].count(); ++i) {
            const float* f = outputs[b].data() + i * w;
            const bool nan = std::any_of(f, f + w, [](float x) { return std::isnan(x); });
            if (!nan && std::all_of(f, f + w, [](float x) { return std::isfinite(x); })) continue;
            return std::string(nan ? "NaN" : "Inf") + " at " +
                   probe.describe(batches[b].inputs.data() + i * static_cast<size_t>(probe.inputWidth()));
        }
    }
    return "";
}

// Whether the function of `function` gives at most one finite value in `batches`.
Trivial trivialAnswer(const std::vector<Batch>& batches, const std::vector<std::vector<float>>& outputs,
                      const std::string& function) {
    Trivial t;
    const float* first = nullptr;
    int width = 0;
    bool nan = false, inf = false;
    for (size_t b = 0; b < batches.size() && b < outputs.size(); ++b) {
        if (batches[b].probe->function != function) continue;
        const int w = batches[b].probe->outputWidth;
        t.tried += batches[b].count();
        for (size_t i = 0; i < batches[b].count(); ++i) {
            const float* f = outputs[b].data() + i * static_cast<size_t>(w);
            const bool hasNan = std::any_of(f, f + w, [](float x) { return std::isnan(x); });
            const bool hasInf = std::any_of(f, f + w, [](float x) { return std::isinf(x); });
            nan = nan || hasNan;
            inf = inf || hasInf;
            if (hasNan || hasInf) continue;
            if (!first) {
                first = f;
                width = w;
            } else if (!std::equal(f, f + w, first)) {
                return Trivial{};
            }
        }
    }
    if (t.tried == 0) return t;
    const std::string nonFinite = nan && inf ? "NaN or Inf" : nan ? "NaN" : inf ? "Inf" : "";
    t.finite = first != nullptr;
    if (!first) {
        t.returns = nonFinite;
        return t;
    }
    const bool zero = std::all_of(first, first + width, [](float x) { return x == 0.0f; });
    t.returns = (zero ? std::string("0") : formatVector(first, width)) + (nonFinite.empty() ? "" : " or " + nonFinite);
    return t;
}

// A few inputs that make any correct function of the contract vary: random ones (the
// material's every parameter drawn) and the extreme cases (directions below the surface
// among them).
Batch probeInputs(const Probe& probe, uint64_t seed) {
    Batch b;
    b.probe = &probe;
    Rng rng(seed);
    for (const ProbeInput& in : probe.random(rng, 32)) b.add(in);
    for (const ProbeInput& in : probe.extreme()) b.add(in);
    return b;
}

// Evaluates the batches; on a broken run fills the result and returns false. `trivial`
// gets trivialAnswer() of the test's function.
bool run(const std::vector<Batch>& batches, const RubricTest& test, const GradeOptions& options, WorkerRun& out,
         TestResult& result, Trivial& trivial) {
    if (!evaluate(batches, test.language, test, options, out, result)) {
        markNotImplemented(out.response, test, result);
        return false;
    }
    trivial = trivialAnswer(batches, out.outputs, test.function);
    trivial.nonFiniteAt = nonFiniteAt(batches, out.outputs, test.function);
    return true;
}

}  // namespace

void gradeProperty(const RubricTest& test, const GradeOptions& options, TestResult& result) {
    if (gradePropertyA4(test, options, result)) return;  // assignment 4's functions: property_a4.cpp
    const Probe& probe = findProbe(test.function);
    const std::string& property = test.property;
    Verdict verdict;
    WorkerRun worker;
    Trivial trivial;

    if (property == "finite" || property == "nonnegative") {
        Batch b;
        b.probe = &probe;
        for (const ProbeInput& in : stressInputs(probe)) b.add(in);
        Rng rng(test.seed);
        for (const ProbeInput& in : probe.random(rng, 1000)) b.add(in);
        if (!run({b}, test, options, worker, result, trivial)) return;
        const std::vector<float>& f = worker.outputs[0];
        const int w = probe.outputWidth;
        std::vector<size_t> bad;
        for (size_t i = 0; i < b.count(); ++i) {
            bool ok = true;
            for (int c = 0; c < w; ++c) {
                const float x = f[i * w + c];
                ok = ok && std::isfinite(x) && (property == "finite" || x >= 0.0f);
            }
            if (!ok) bad.push_back(i);
        }
        verdict.holds = bad.empty();
        const char* what = property == "finite" ? "finite (no NaN, no Inf)" : "finite and non-negative";
        if (verdict.holds) {
            verdict.summary = std::string(what) + " at all " + std::to_string(b.count()) +
                              " inputs, the extreme cases included (grazing, L = -V, below the surface, shininess 0 and 1e6, roughness 1e-4 and 1, eta 1e-3 to 1e3, k up to 1e3, a zero normal)";
        } else {
            verdict.summary = std::string("not ") + what + " at " + std::to_string(bad.size()) + " of " +
                              std::to_string(b.count()) + " inputs";
            for (size_t k = 0; k < bad.size() && k < 5; ++k) {
                const size_t i = bad[k];
                verdict.details += "input #" + std::to_string(i) + (b.labels[i].empty() ? "" : " [" + b.labels[i] + "]") +
                                   ": " + probe.describe(b.inputs.data() + i * probe.inputWidth()) + "\n    got " +
                                   formatVector(f.data() + i * w, w) + "\n";
            }
            if (bad.size() > 5) verdict.details += "... and " + std::to_string(bad.size() - 5) + " more\n";
            verdict.details += "guard the degenerate cases: a zero-length vector, a division by a cosine that is 0, "
                               "an exponent that overflows, pow() of a negative number\n";
        }
    } else if (property == "reciprocity" || property == "isotropy") {
        if (!isBrdf(probe) && !isWard(probe)) throw Error(test.id + ": " + property + " is a property of BRDFs");
        const Batch a = randomAbove(probe, test.count > 0 ? test.count : 500, test.seed);
        const Batch b = property == "reciprocity"
                            ? transformed(a, [](glm::vec3, glm::vec3& l, glm::vec3& v, Rng&) { std::swap(l, v); }, 0)
                            : transformed(
                                  a,
                                  [](glm::vec3 n, glm::vec3& l, glm::vec3& v, Rng& rng) {
                                      // Rotate both about n by the same angle (Rodrigues).
                                      const float angle = 6.2831853f * rng.uniform();
                                      auto rotate = [&](glm::vec3 x) {
                                          return x * std::cos(angle) + glm::cross(n, x) * std::sin(angle) +
                                                 n * glm::dot(n, x) * (1.0f - std::cos(angle));
                                      };
                                      l = rotate(l);
                                      v = rotate(v);
                                  },
                                  test.seed + 1);
        if (!run({a, b}, test, options, worker, result, trivial)) return;
        verdict = comparePairs(a, worker.outputs[0], worker.outputs[1],
                               property == "reciprocity" ? "reciprocity f(l, v) = f(v, l)"
                                                         : "isotropy (f unchanged when l and v turn about n)");
    } else if (property == "energy") {
        EnergyPlan plan = energyPlan(probe);
        std::vector<Batch> batches;
        batches.push_back(std::move(plan.batch));
        // Lambert is 1/π at every input of the plan: inputs where it must differ.
        batches.push_back(probeInputs(probe, test.seed));
        if (!run(batches, test, options, worker, result, trivial)) return;
        const std::vector<float>& f = worker.outputs[0];
        // Violated where rho exceeds 1 by more than its error estimate plus 2e-3 (float
        // BRDFs integrate to 1 + 3e-4 where the normalization makes it exactly 1).
        double worstExcess = -INFINITY;
        std::string worstText, table;
        size_t offset = 0;
        bool violated = false;
        for (const EnergyCase& c : plan.cases) {
            auto integrate = [&](const std::vector<double>& weights) {
                double sum = 0.0;
                for (double w : weights) {
                    const float* fv = f.data() + offset * 3;
                    ++offset;
                    // Each channel is judged; white ks makes them equal.
                    const double value = std::max({static_cast<double>(fv[0]), static_cast<double>(fv[1]),
                                                   static_cast<double>(fv[2])});
                    sum += std::isfinite(value) ? w * value : INFINITY;
                }
                return sum;
            };
            const double rho = integrate(c.fine), coarse = integrate(c.coarse);
            const double error = std::fabs(rho - coarse);
            const bool over = !std::isfinite(rho) || rho - 1.0 > error + 2e-3;
            violated = violated || over;
            char text[200];
            std::snprintf(text, sizeof text, "albedo %.4f (+- %.4f) at %s, incidence %g deg", rho, error,
                          c.setting.c_str(), c.incidence);
            table += std::string("    ") + text + (over ? "   > 1" : "") + "\n";
            if (!std::isfinite(rho) || rho - 1.0 > worstExcess) {
                worstExcess = std::isfinite(rho) ? rho - 1.0 : INFINITY;
                worstText = text;
            }
        }
        verdict.holds = !violated;
        verdict.summary = violated ? "does not conserve energy: " + worstText
                                   : "conserves energy: the directional albedo stays <= 1 (largest: " + worstText + ")";
        verdict.details = std::string("directional albedo (") +
                          (probe.function == "lambert" ? "kd = 1" : "ks = 1, kd = 0") +
                          "), by a deterministic rule of " + std::to_string(kRulePoints * kRulePoints) +
                          " directions a case; +- is its change from a rule with a quarter of the points:\n" + table;
    } else if (property == "fresnel_physics") {
        // Glass at normal incidence, Brewster's angle, total internal reflection.
        Batch b;
        b.probe = &probe;
        if (probe.function != "fresnelDielectric") throw Error(test.id + ": fresnel_physics is for fresnelDielectric");
        struct Check {
            const char* what;
            float cosine, eta;
            double expected, tolerance;
        };
        std::vector<Check> checks = {{"glass (eta 1.5) at normal incidence reflects 0.04", 1.0f, 1.5f, 0.04, 1e-4},
                                     {"water (eta 1.333) at normal incidence reflects 0.0204", 1.0f, 1.333f,
                                      std::pow((1.333 - 1.0) / 2.333, 2.0), 1e-4}};
        for (double eta : {1.5, 1.333, 2.42}) {
            // At Brewster's angle tan theta_B = eta the p-polarized reflectance vanishes,
            // so the unpolarized one is half the s-polarized.
            const double tb = std::atan(eta), ci = std::cos(tb), st = std::sin(tb) / eta, ct = std::sqrt(1 - st * st);
            const double rs = (ci - eta * ct) / (ci + eta * ct);
            checks.push_back({"", static_cast<float>(ci), static_cast<float>(eta), 0.5 * rs * rs, 2e-4});
        }
        for (double eta : {1.0 / 1.5, 1.0 / 1.333}) {
            // Beyond the critical angle sin theta_c = eta everything is reflected.
            const double critical = std::asin(eta);
            for (double extra : {0.05, 0.3}) {
                checks.push_back({"", static_cast<float>(std::cos(std::min(critical + extra, 1.5707))),
                                  static_cast<float>(eta), 1.0, 1e-4});
            }
        }
        for (const Check& c : checks) b.add({{c.cosine, c.eta}, c.what});
        if (!run({b}, test, options, worker, result, trivial)) return;
        std::vector<std::string> failures;
        for (size_t i = 0; i < checks.size(); ++i) {
            const Check& c = checks[i];
            const double got = worker.outputs[0][i];
            std::string name = c.what;
            if (name.empty()) {
                name = c.expected == 1.0 ? format("total internal reflection at eta %.4f, %.2f deg", c.eta,
                                                  std::acos(c.cosine) * 180.0 / kPi)
                                         : format("Brewster's angle %.2f deg for eta %.3f: R_p = 0, so F = R_s / 2",
                                                  std::acos(c.cosine) * 180.0 / kPi, c.eta);
            }
            if (!(std::fabs(got - c.expected) <= c.tolerance)) {
                failures.push_back(name + format(": expected %.5f, got %.5f", c.expected, got));
            }
        }
        verdict.holds = failures.empty();
        verdict.summary = verdict.holds ? "0.04 for glass at normal incidence, Brewster's angle (56.31 deg for "
                                          "eta 1.5) and total internal reflection all hold"
                                        : std::to_string(failures.size()) + " of " + std::to_string(checks.size()) +
                                              " Fresnel facts fail";
        for (const std::string& f : failures) verdict.details += f + "\n";
    } else if (property == "conductor_matches_dielectric") {
        if (probe.function != "fresnelConductor") throw Error(test.id + ": " + property + " is for fresnelConductor");
        const Probe& dielectric = findProbe("fresnelDielectric");
        Batch c, d;
        c.probe = &probe;
        d.probe = &dielectric;
        for (float eta : {0.5f, 0.8f, 1.33f, 1.5f, 2.4f, 10.0f}) {
            for (int k = 0; k <= 20; ++k) {
                const float cosine = static_cast<float>(k) / 20.0f;
                c.add({{cosine, eta, eta, eta, 0.0f, 0.0f, 0.0f}, format("cos = %g, eta = %g, k = 0", cosine, eta)});
                d.add({{cosine, eta}, ""});
            }
        }
        if (!run({c, d}, test, options, worker, result, trivial)) return;
        size_t broken = 0;
        std::string first;
        for (size_t i = 0; i < d.count(); ++i) {
            for (int ch = 0; ch < 3; ++ch) {
                if (relativeDifference(worker.outputs[0][i * 3 + ch], worker.outputs[1][i]) > 1.0) {
                    if (!broken++) {
                        first = c.labels[i] + format(": conductor %.5f, dielectric %.5f",
                                                     worker.outputs[0][i * 3 + ch], worker.outputs[1][i]);
                    }
                    break;
                }
            }
        }
        verdict.holds = broken == 0;
        verdict.summary = verdict.holds ? "with k = 0 it equals fresnelDielectric at all " + std::to_string(d.count()) +
                                              " inputs"
                                        : "with k = 0 it differs from fresnelDielectric at " + std::to_string(broken) +
                                              " of " + std::to_string(d.count()) + " inputs";
        if (!verdict.holds) verdict.details = "first: " + first + "\n";
    } else if (property == "schlick_error") {
        // How far Schlick's approximation (with f0 = ((eta-1)/(eta+1))^2) is from the
        // exact formula (the student's own two functions), for the lecture's dielectrics:
        // reported, not judged.
        if (probe.function != "fresnelSchlick") throw Error(test.id + ": " + property + " is for fresnelSchlick");
        const Probe& dielectric = findProbe("fresnelDielectric");
        const std::vector<float> etas = {1.333f, 1.5f, 2.42f};
        Batch exact, approx;
        exact.probe = &dielectric;
        approx.probe = &probe;
        for (float eta : etas) {
            const float f0 = (eta - 1.0f) * (eta - 1.0f) / ((eta + 1.0f) * (eta + 1.0f));
            for (int k = 0; k <= 90; ++k) {
                const float cosine = static_cast<float>(std::cos(k * kPi / 180.0));
                exact.add({{cosine, eta}, ""});
                approx.add({{cosine, f0, f0, f0}, ""});
            }
        }
        if (!run({exact, approx}, test, options, worker, result, trivial)) return;
        bool finite = true;
        for (size_t e = 0; e < etas.size(); ++e) {
            double worst = 0.0, sum = 0.0;
            int worstAngle = 0;
            for (int k = 0; k <= 90; ++k) {
                const size_t i = e * 91 + static_cast<size_t>(k);
                const double err = std::fabs(static_cast<double>(worker.outputs[1][i * 3]) - worker.outputs[0][i]);
                finite = finite && std::isfinite(err);
                sum += err;
                if (err > worst) {
                    worst = err;
                    worstAngle = k;
                }
            }
            verdict.details += format("eta %.3f: largest error %.4f (at %g deg), mean %.5f\n", etas[e], worst,
                                      worstAngle, sum / 91.0);
        }
        result.metrics["schlick"] = verdict.details;
        verdict.holds = finite;
        verdict.summary = finite ? "Schlick against the exact formula (both yours): see the errors below"
                                 : "Schlick or the exact formula returns NaN or Inf";
    } else {
        throw Error(test.id + ": unknown property \"" + property + "\"");
    }

    result.metrics["property"] = property;
    result.metrics["holds"] = verdict.holds;
    const bool pass = verdict.holds == test.expectHolds;
    result.status = pass ? Status::Passed : Status::Failed;
    if (test.expectHolds) {
        result.summary = verdict.summary;
    } else {
        // The lecture's point: this model does not have the property.
        result.summary = verdict.holds ? "expected to fail, as the lecture teaches, but " + verdict.summary
                                       : "as the lecture teaches, " + verdict.summary;
    }
    result.details = verdict.details;
    if (!trivial.nonFiniteAt.empty() && property != "finite" && property != "nonnegative") {
        // A property of a function that gives NaN says nothing: f = NaN "fails" reciprocity.
        // The NaN is the one message; its numeric test shows the inputs and the likely cause.
        result.metrics.erase("holds");
        result.metrics["not_checked"] = trivial.nonFiniteAt;
        result.status = Status::Failed;
        const std::string numericTest = probe.task + "." + probe.function + ".random";
        result.summary = "not checked: " + test.function + " returns " + trivial.nonFiniteAt + "; see " + numericTest;
        result.details = "a function that returns NaN or Inf has no " + property + " to check: fix the NaN first (" +
                         numericTest + " names the inputs and the likely cause), then this test judges " +
                         property + "\n";
    }
    if (!trivial.returns.empty()) {
        // No points for a property of a placeholder, whichever way the check went.
        const char* why = !trivial.finite    ? "no property can be judged"
                          : !pass            ? "a function that ignores its inputs shows nothing of its model"
                          : test.expectHolds ? "the property holds trivially"
                                             : "it breaks the property trivially, not as the lecture's model does";
        // Not judged: the lecture's table of properties leaves the model out.
        result.metrics.erase("holds");
        result.metrics["trivial"] = trivial.returns;
        result.status = Status::Failed;
        result.summary = test.function + " returns " + trivial.returns + " at every input tried: " + why +
                         "; implement the function first";
        result.details = "at all " + std::to_string(trivial.tried) + " inputs of this test; what the check found: " +
                         verdict.summary + "\n" + verdict.details;
    }
    markNotImplemented(worker.response, test, result, true);
}

}  // namespace cg::grader
