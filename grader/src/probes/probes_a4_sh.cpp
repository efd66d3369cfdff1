// Probes of assignment 4's spherical harmonics (A4T3, assignments/include/cg/measured.h):
// the built-in environment maps and coefficient sets that the inputs name by number, the
// staff's SH in double with the switches of its suspects, and the probes of shBasis,
// shProject, shEvaluate and shIrradiance.
//
// shProject's contract weights each texel by its exact solid angle (2π/w)(cos θ_top −
// cos θ_bottom). The popular sin θ Δθ Δφ is that divided by sinc(Δθ/2) ≈ 1 − Δθ²/24:
// every coefficient comes out 0.65% too large on a map 8 texels high and 0.16% on one 16
// high (tests/test_probes_a4.cpp). The decision: that is a mistake here (the contract says
// exact, and it costs nothing), so the tolerance (rel 1e-4, grader/rubric.json) is far
// below it, and a suspect names it.
#include "probes/probes_a4.h"

#include "probes/probes_a2.h"

#include <cmath>
#include <map>
#include <mutex>

namespace cg::grader {
namespace a4 {

namespace {

constexpr int kMaxCoefficients = shCoefficientCount(kShMaxOrder);

glm::dvec3 centre(int c, int r, int width, int height, bool cornerInstead = false, bool fromBottom = false) {
    const double offset = cornerInstead ? 0.0 : 0.5;
    double theta = (r + offset) * kPi / height;
    if (fromBottom) theta = kPi - theta;
    const double phi = (c + offset) * 2.0 * kPi / width;
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

double factorial(int n) {
    double f = 1.0;
    for (int i = 2; i <= n; ++i) f *= i;
    return f;
}

}  // namespace

OwnedMap builtInMap(int kind, int seed) {
    OwnedMap map;
    const bool large = kind == kRandomLarge || kind == kSmoothSky || kind == kSideTexel;
    map.width = large ? 32 : 16;
    map.height = large ? 16 : 8;
    map.texels.assign(static_cast<size_t>(map.width * map.height), glm::vec3(0.0f));
    Rng rng(static_cast<uint64_t>(seed) * 7919u + static_cast<uint64_t>(kind), 77u);
    struct Lobe {
        glm::dvec3 direction;
        double sharpness;
        glm::dvec3 colour;
    };
    std::vector<Lobe> lobes;
    for (int i = 0; kind == kSmoothSky && i < 3; ++i) {
        lobes.push_back({glm::dvec3(rng.unitVector()), rng.uniform(1.0f, 6.0f),
                         glm::dvec3(rng.uniform(0.5f, 2.0f), rng.uniform(0.5f, 2.0f), rng.uniform(0.5f, 2.0f))});
    }
    for (int r = 0; r < map.height; ++r) {
        for (int c = 0; c < map.width; ++c) {
            glm::vec3& t = map.texels[static_cast<size_t>(r * map.width + c)];
            switch (kind) {
                case kRandomSmall:
                case kRandomLarge: t = glm::vec3(rng.uniform(0, 2), rng.uniform(0, 2), rng.uniform(0, 2)); break;
                case kConstant: t = glm::vec3(1.0f, 0.5f, 0.25f); break;
                case kPoleTexel: t = glm::vec3(r == 0 && c == 0 ? 50.0f : 0.0f); break;
                case kSideTexel: t = glm::vec3(r == 7 && c == 5 ? 50.0f : 0.0f); break;
                case kSmoothSky: {
                    glm::dvec3 sum(0.2);
                    const glm::dvec3 d = centre(c, r, map.width, map.height);
                    for (const Lobe& lobe : lobes) {
                        sum += lobe.colour * std::exp(lobe.sharpness * (glm::dot(d, lobe.direction) - 1.0));
                    }
                    t = glm::vec3(sum);
                    break;
                }
                default: break;
            }
        }
    }
    return map;
}

const char* mapName(int kind) {
    static const char* names[kMapKindCount] = {"random 16 x 8",          "random 32 x 16",
                                               "constant 16 x 8",        "one bright texel at the north pole, 16 x 8",
                                               "a smooth sky, 32 x 16", "one bright texel near the equator, 32 x 16"};
    return names[kind >= 0 && kind < kMapKindCount ? kind : 0];
}

double referenceBasis(int l, int m, glm::dvec3 d, const ShMistakes& mistakes) {
    if (l < 0 || l > kShMaxOrder || m < -l || m > l) return 0.0;
    const int am = std::abs(m);
    const double z = std::min(std::max(d.z, -1.0), 1.0), s = std::sqrt(std::max(0.0, (1.0 - z) * (1.0 + z)));
    // P_l^|m|(z) without the Condon–Shortley phase.
    double pmm = 1.0;
    for (int i = 1; i <= am; ++i) pmm *= (2.0 * i - 1.0) * s;
    double p = pmm;
    if (l > am) {
        double previous = pmm, current = z * (2.0 * am + 1.0) * pmm;
        for (int k = am + 2; k <= l; ++k) {
            const double next = ((2.0 * k - 1.0) * z * current - (k + am - 1.0) * previous) / (k - am);
            previous = current;
            current = next;
        }
        p = current;
    }
    if (mistakes.condonShortley && am % 2 == 1) p = -p;
    double k = (2.0 * l + 1.0) / (4.0 * kPi);
    if (!mistakes.noFactorials) k *= factorial(l - am) / factorial(l + am);
    k = std::sqrt(k);
    if (m == 0) return k * p;
    const double phi = std::atan2(d.y, d.x);
    bool cosine = m > 0;
    if (mistakes.cosSinSwapped) cosine = !cosine;
    double trig = cosine ? std::cos(am * phi) : std::sin(am * phi);
    if (mistakes.signedSine && m < 0) trig = -trig;
    return (mistakes.noSqrt2 ? 1.0 : std::sqrt(2.0)) * k * trig * p;
}

Coefficients referenceProject(const EnvironmentMap& env, int order, Weight weight) {
    std::array<glm::dvec3, kMaxCoefficients> sum{};
    const double dPhi = 2.0 * kPi / env.width, dTheta = kPi / env.height;
    for (int r = 0; r < env.height; ++r) {
        const double theta = (r + 0.5) * dTheta;
        double solidAngle = dPhi * (std::cos(r * dTheta) - std::cos((r + 1) * dTheta));
        if (weight == Weight::SinApprox) solidAngle = std::sin(theta) * dTheta * dPhi;
        if (weight == Weight::NoSin) solidAngle = dTheta * dPhi;
        if (weight == Weight::None) solidAngle = 1.0;
        if (weight == Weight::MeanOverSphere) solidAngle /= 4.0 * kPi;
        for (int c = 0; c < env.width; ++c) {
            const glm::dvec3 d = centre(c, r, env.width, env.height, weight == Weight::CornerDirection,
                                        weight == Weight::RowsFromBottom);
            const glm::dvec3 radiance = glm::dvec3(env.texel(c, r)) * solidAngle;
            for (int l = 0; l <= order; ++l) {
                for (int m = -l; m <= l; ++m) sum[static_cast<size_t>(shIndex(l, m))] += radiance * referenceBasis(l, m, d);
            }
        }
    }
    Coefficients out{};
    for (int i = 0; i < shCoefficientCount(order); ++i) out[static_cast<size_t>(i)] = glm::vec3(sum[static_cast<size_t>(i)]);
    return out;
}

double cosineLobe(int l) {
    if (l == 0) return kPi;
    if (l == 1) return 2.0 * kPi / 3.0;
    if (l % 2 == 1) return 0.0;
    const double sign = (l / 2 - 1) % 2 == 0 ? 1.0 : -1.0, half = factorial(l / 2);
    return 2.0 * kPi * sign / ((l + 2.0) * (l - 1.0)) * factorial(l) / (std::pow(2.0, l) * half * half);
}

glm::dvec3 referenceConvolve(const Coefficients& coeffs, int order, glm::dvec3 n,
                             const std::array<double, kShMaxOrder + 1>& lobe) {
    glm::dvec3 sum(0.0);
    for (int l = 0; l <= order; ++l) {
        for (int m = -l; m <= l; ++m) {
            sum += glm::dvec3(coeffs[static_cast<size_t>(shIndex(l, m))]) * (lobe[static_cast<size_t>(l)] * referenceBasis(l, m, n));
        }
    }
    return sum;
}

const Coefficients& coefficientSet(int number) {
    static std::mutex mutex;
    static std::map<int, Coefficients> made;  // a map's elements stay where they are
    const std::lock_guard<std::mutex> lock(mutex);
    auto found = made.find(number);
    if (found != made.end()) return found->second;
    Coefficients c{};
    if (number >= kMapSets) {
        const int kind = (number - kMapSets) / 1000, seed = (number - kMapSets) % 1000;
        c = referenceProject(builtInMap(kind, seed).view(), kShMaxOrder);
    } else if (number >= kUnitSets) {
        c[static_cast<size_t>(std::min(number - kUnitSets, kMaxCoefficients - 1))] = glm::vec3(1.0f);
    } else {
        Rng rng(static_cast<uint64_t>(std::max(number, 0)), 91u);
        for (int l = 0; l <= kShMaxOrder; ++l) {
            for (int m = -l; m <= l; ++m) {
                const float spread = 1.0f / (1.0f + l);
                c[static_cast<size_t>(shIndex(l, m))] = spread * glm::vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
            }
        }
    }
    return made.emplace(number, c).first->second;
}

namespace {

// --- shBasis: l, m, dir -------------------------------------------------------------

struct BasisArgs {
    int l, m;
    glm::dvec3 dir;
    static BasisArgs read(const float* in) {
        return {static_cast<int>(std::lround(in[0])), static_cast<int>(std::lround(in[1])), glm::dvec3(vec(in + 2))};
    }
    bool applies() const { return true; }
    float with(const ShMistakes& mistakes) const { return static_cast<float>(referenceBasis(l, m, dir, mistakes)); }
};

// A random direction, or one of the special ones: the poles, the equator, x = y = 0.
glm::vec3 shDirection(Rng& rng) {
    const float u = rng.uniform();
    if (u < 0.03f) return glm::vec3(0, 0, 1);
    if (u < 0.06f) return glm::vec3(0, 0, -1);
    if (u < 0.1f) {
        const float phi = rng.uniform(0.0f, 2.0f * kPiF);
        return glm::vec3(std::cos(phi), std::sin(phi), 0.0f);
    }
    return rng.unitVector();
}

std::vector<glm::vec3> specialDirections() {
    return {glm::vec3(0, 0, 1),  glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0),
            glm::vec3(-1, 0, 0), glm::normalize(glm::vec3(1, 2, 3)), glm::normalize(glm::vec3(-2, -1, 0.5f))};
}
const char* directionName(size_t i) {
    static const char* names[] = {"+z (north pole)", "-z (south pole)",     "+x (equator, φ = 0)", "+y (equator, φ = 90°)",
                                  "-x (equator, φ = 180°)", "(1, 2, 3)/|.|", "(-2, -1, 0.5)/|.|"};
    return names[i];
}

ProbeInput basisInput(int l, int m, glm::vec3 d, std::string label = "") {
    return {{static_cast<float>(l), static_cast<float>(m), d.x, d.y, d.z}, std::move(label)};
}

std::vector<ProbeInput> basisRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int c = 0; c < count; ++c) {
        const int l = static_cast<int>(rng.next() % (kShMaxOrder + 1));
        const int m = static_cast<int>(rng.next() % static_cast<uint32_t>(2 * l + 1)) - l;
        inputs.push_back(basisInput(l, m, shDirection(rng)));
    }
    return inputs;
}

std::vector<ProbeInput> basisExtreme() {
    std::vector<ProbeInput> inputs;
    const std::vector<glm::vec3> dirs = specialDirections();
    for (size_t d = 0; d < dirs.size(); ++d) {
        for (int l = 0; l <= kShMaxOrder; ++l) {
            for (int m = -l; m <= l; ++m) {
                inputs.push_back(basisInput(l, m, dirs[d], "Y_" + std::to_string(l) + "," + std::to_string(m) + " at " + directionName(d)));
            }
        }
    }
    return inputs;
}

// --- shProject: map, seed, order -----------------------------------------------------

struct ProjectArgs {
    int kind, seed, order;
    static ProjectArgs read(const float* in) {
        return {static_cast<int>(in[0]), static_cast<int>(in[1]), std::min(std::max(static_cast<int>(in[2]), 0), kShMaxOrder)};
    }
};

Suspect projectSuspect(const char* hint, Weight weight) {
    return {hint, [weight](const float* in, float* out) {
                const ProjectArgs x = ProjectArgs::read(in);
                const Coefficients c = referenceProject(builtInMap(x.kind, x.seed).view(), x.order, weight);
                for (int i = 0; i < kMaxCoefficients; ++i) put(out + 3 * i, c[static_cast<size_t>(i)]);
            }};
}

ProbeInput projectInput(int kind, int seed, int order, std::string label = "") {
    return {{static_cast<float>(kind), static_cast<float>(seed), static_cast<float>(order)}, std::move(label)};
}

std::vector<ProbeInput> projectRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    const int kinds[] = {kRandomSmall, kRandomLarge, kSmoothSky};
    for (int c = 0; c < count; ++c) {
        const int kind = kinds[rng.next() % 3];
        inputs.push_back(projectInput(kind, static_cast<int>(rng.next() % 1000), static_cast<int>(rng.next() % (kShMaxOrder + 1))));
    }
    return inputs;
}

std::vector<ProbeInput> projectExtreme() {
    std::vector<ProbeInput> inputs;
    for (int kind : {kConstant, kPoleTexel, kSideTexel, kRandomSmall, kSmoothSky}) {
        for (int order : {0, 1, 2, 8}) {
            inputs.push_back(projectInput(kind, 1, order, std::string(mapName(kind)) + ", order " + std::to_string(order)));
        }
    }
    return inputs;
}

// --- shEvaluate and shIrradiance: coefficient set, order, direction --------------------

struct ExpansionArgs {
    int set, order;
    glm::dvec3 dir;
    static ExpansionArgs read(const float* in) {
        return {static_cast<int>(in[0]), std::min(std::max(static_cast<int>(in[1]), 0), kShMaxOrder), glm::dvec3(vec(in + 2))};
    }
    bool applies() const { return true; }
    glm::vec3 with(std::array<double, kShMaxOrder + 1> lobe, int orderShift = 0) const {
        return glm::vec3(referenceConvolve(coefficientSet(set), order + orderShift, dir, lobe));
    }
};

std::array<double, kShMaxOrder + 1> lobeOf(double (*a)(int)) {
    std::array<double, kShMaxOrder + 1> lobe{};
    for (int l = 0; l <= kShMaxOrder; ++l) lobe[static_cast<size_t>(l)] = a(l);
    return lobe;
}

ProbeInput expansionInput(int set, int order, glm::vec3 d, std::string label = "") {
    return {{static_cast<float>(set), static_cast<float>(order), d.x, d.y, d.z}, std::move(label)};
}

std::vector<ProbeInput> expansionRandom(Rng& rng, int count) {
    std::vector<ProbeInput> inputs;
    for (int c = 0; c < count; ++c) {
        // Random spectra mostly; a fifth the projections of smooth skies (real irradiance).
        const int set = rng.uniform() < 0.8f ? static_cast<int>(rng.next() % 1000)
                                             : kMapSets + 1000 * kSmoothSky + static_cast<int>(rng.next() % 50);
        inputs.push_back(expansionInput(set, static_cast<int>(rng.next() % (kShMaxOrder + 1)), shDirection(rng)));
    }
    return inputs;
}

std::vector<ProbeInput> expansionExtreme() {
    std::vector<ProbeInput> inputs;
    const std::vector<glm::vec3> dirs = specialDirections();
    // One basis function at a time: its band's Â_l alone (shIrradiance) or Y_lm (shEvaluate).
    for (int l = 0; l <= kShMaxOrder; ++l) {
        for (int m : {-l, 0, l}) {
            if (m == l && l == 0) continue;
            for (size_t d : {size_t{0}, size_t{5}}) {
                inputs.push_back(expansionInput(kUnitSets + shIndex(l, m), kShMaxOrder, dirs[d],
                                                "only coefficient (" + std::to_string(l) + ", " + std::to_string(m) +
                                                    ") is 1, order 8, at " + directionName(d)));
            }
        }
    }
    for (int order : {0, 1, 2, 8}) {
        for (size_t d = 0; d < dirs.size(); ++d) {
            inputs.push_back(expansionInput(7, order, dirs[d], "random coefficients, order " + std::to_string(order) + ", at " + directionName(d)));
        }
        for (int kind : {kConstant, kPoleTexel, kSideTexel}) {
            inputs.push_back(expansionInput(kMapSets + 1000 * kind + 1, order, dirs[0],
                                            std::string(mapName(kind)) + ", order " + std::to_string(order) + ", at +z"));
            inputs.push_back(expansionInput(kMapSets + 1000 * kind + 1, order, dirs[1],
                                            std::string(mapName(kind)) + ", order " + std::to_string(order) + ", at -z"));
        }
    }
    return inputs;
}

}  // namespace

std::vector<Probe> shProbes() {
    using a2::suspect;
    std::vector<Probe> probes;

    Probe basis;
    basis.function = "shBasis";
    basis.task = "A4T3";
    basis.fields = {{"l", 1}, {"m", 1}, {"dir", 3}};
    basis.outputWidth = 1;
    basis.evaluate = [](const CourseApi& api, const float* in, float* out) {
        out[0] = api.shBasis(static_cast<int>(std::lround(in[0])), static_cast<int>(std::lround(in[1])), vec(in + 2));
    };
    basis.random = basisRandom;
    basis.extreme = basisExtreme;
    const std::pair<const char*, bool ShMistakes::*> basisSuspects[] = {
        {"the √2 of m != 0 is missing: the real basis is √2 K_lm cos(mφ) P_l^m and √2 K_lm sin(|m|φ) P_l^|m|",
         &ShMistakes::noSqrt2},
        {"the Condon–Shortley phase (−1)^m is in P_l^m (std::assoc_legendre has none, textbook recurrences often do): "
         "the contract's signs are Ramamoorthi and Hanrahan's, Y_11 = +0.488603 x",
         &ShMistakes::condonShortley},
        {"K_lm lacks its factorials: K_lm = √((2l + 1)/(4π) · (l − m)!/(l + m)!)", &ShMistakes::noFactorials},
        {"cos and sin are swapped: m > 0 takes cos(mφ), m < 0 takes sin(|m|φ)", &ShMistakes::cosSinSwapped},
        {"sin(mφ) with the negative m itself flips Y_l,−m: use sin(|m|φ) (Y_1,−1 = +0.488603 y)", &ShMistakes::signedSine},
    };
    for (const auto& [hint, flag] : basisSuspects) {
        basis.suspects.push_back({hint, [flag = flag](const float* in, float* out) {
                                      out[0] = BasisArgs::read(in).with(mistake(flag));
                                  }});
    }
    probes.push_back(basis);

    Probe project;
    project.function = "shProject";
    project.task = "A4T3";
    project.fields = {{"map", 1}, {"seed", 1}, {"order", 1}};
    project.outputWidth = 3 * kMaxCoefficients;
    for (int l = 0; l <= kShMaxOrder; ++l) {
        for (int m = -l; m <= l; ++m) {
            project.outputFields.push_back({lastingName("L" + std::to_string(l) + "," + std::to_string(m)), 3});
        }
    }
    project.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const ProjectArgs x = ProjectArgs::read(in);
        const OwnedMap map = builtInMap(x.kind, x.seed);
        std::array<glm::vec3, kMaxCoefficients> coeffs{};
        api.shProject(map.view(), x.order, coeffs.data());
        // Only the order's coefficients are the answer; the rest stays 0.
        for (int i = 0; i < kMaxCoefficients; ++i) {
            put(out + 3 * i, i < shCoefficientCount(x.order) ? coeffs[static_cast<size_t>(i)] : glm::vec3(0.0f));
        }
    };
    project.random = projectRandom;
    project.extreme = projectExtreme;
    project.dependsOn = {"shBasis"};
    project.suspects = {
        projectSuspect("sin θ Δθ Δφ instead of the exact solid angle (2π/w)(cos θ_top − cos θ_bottom): it is "
                       "about 1 + Δθ²/24 times it, 0.65% too large on a map 8 texels high",
                       Weight::SinApprox),
        projectSuspect("the texel's solid angle lacks sin θ: Δθ Δφ weighs the poles as much as the equator; use "
                       "(2π/w)(cos θ_top − cos θ_bottom)",
                       Weight::NoSin),
        projectSuspect("no solid angle at all: the quadrature is Σ L(ω_t) Y_lm(ω_t) ΔΩ_t", Weight::None),
        projectSuspect("divided by 4π: the coefficient is the integral Σ L Y ΔΩ, not the mean over the sphere",
                       Weight::MeanOverSphere),
        projectSuspect("the texel's corner instead of its centre: ω_t is at θ = (r + 0.5)π/h, φ = (c + 0.5)2π/w",
                       Weight::CornerDirection),
        projectSuspect("the rows run from the bottom: row 0 is around +z (θ = 0 at the top of the map)",
                       Weight::RowsFromBottom),
    };
    probes.push_back(project);

    Probe evaluate;
    evaluate.function = "shEvaluate";
    evaluate.task = "A4T3";
    evaluate.fields = {{"coefficientSet", 1}, {"order", 1}, {"dir", 3}};
    evaluate.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const ExpansionArgs x = ExpansionArgs::read(in);
        put(out, api.shEvaluate(coefficientSet(x.set).data(), x.order, glm::vec3(x.dir)));
    };
    evaluate.random = expansionRandom;
    evaluate.extreme = expansionExtreme;
    evaluate.dependsOn = {"shBasis"};
    evaluate.suspects = {
        suspect("the sum stops below `order`: l runs from 0 to order inclusive, (order + 1)² coefficients",
                [](const ExpansionArgs& x) { return x.with(lobeOf([](int) { return 1.0; }), -1); }),
    };
    probes.push_back(evaluate);

    Probe irradiance = evaluate;
    irradiance.function = "shIrradiance";
    irradiance.fields = {{"coefficientSet", 1}, {"order", 1}, {"n", 3}};
    irradiance.evaluate = [](const CourseApi& api, const float* in, float* out) {
        const ExpansionArgs x = ExpansionArgs::read(in);
        put(out, api.shIrradiance(coefficientSet(x.set).data(), x.order, glm::vec3(x.dir)));
    };
    irradiance.suspects = {
        suspect("no convolution (Â_l = 1): that is the radiance L(n) of the expansion; the irradiance weights band l "
                "by the clamped cosine's Â_l (π, 2π/3, π/4, 0, −π/24, …)",
                [](const ExpansionArgs& x) { return x.with(lobeOf([](int) { return 1.0; })); }),
        suspect("Â_2 is 2π/3 (Â_1's value): Â_2 = π/4",
                [](const ExpansionArgs& x) {
                    return x.with(lobeOf([](int l) { return l == 2 ? 2.0 * kPi / 3.0 : cosineLobe(l); }));
                }),
        suspect("the sign of Â_l for even l >= 4 is wrong: Â_l carries (−1)^(l/2 − 1), so Â_4 = −π/24, Â_6 = +π/64",
                [](const ExpansionArgs& x) {
                    return x.with(lobeOf([](int l) { return l >= 4 ? std::fabs(cosineLobe(l)) : cosineLobe(l); }));
                }),
        suspect("the clamped cosine's own SH coefficients A_l (0.886, 1.023, 0.495, …) instead of the convolution's "
                "Â_l = √(4π/(2l + 1)) A_l (π, 2π/3, π/4, …)",
                [](const ExpansionArgs& x) {
                    return x.with(lobeOf([](int l) { return cosineLobe(l) * std::sqrt((2.0 * l + 1.0) / (4.0 * kPi)); }));
                }),
        suspect("divided by π: that is the radiance a white Lambertian surface reflects, E/π; the irradiance E has no "
                "1/π",
                [](const ExpansionArgs& x) { return x.with(lobeOf([](int l) { return cosineLobe(l) / kPi; })); }),
    };
    probes.push_back(irradiance);
    return probes;
}

}  // namespace a4
}  // namespace cg::grader
