#include "cg/environment_light.h"

#include "cg/math.h"
#include "cg/measure.h"
#include "cg/parallel.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <map>
#include <mutex>

namespace cg {

namespace {

// Where the sun stands: above and behind a camera on +z looking at the origin (how most
// scene files place it), so that a sphere in front of the camera shows the sun's
// reflection on its upper half.
const glm::vec3 kSunDirection = glm::normalize(glm::vec3(0.35f, 0.55f, 0.76f));

// The unit direction at lat-long coordinates (u, v): u = 0.5 + atan2(z, x) / 2pi,
// v = theta / pi (0 at the zenith).
glm::vec3 directionAt(float u, float v) {
    const float phi = (u - 0.5f) * 2.0f * kPiF, theta = v * kPiF;
    return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

// max(0, c)^p for the lobes' exponents, all powers of 4: squarings instead of std::pow
// (the filtering evaluates it some 50 million times).
float lobeWeight(float c, int squarings) {
    if (c <= 0.0f) return 0.0f;
    for (int i = 0; i < squarings; ++i) c *= c;
    return c;
}

}  // namespace

glm::vec3 skyRadiance(glm::vec3 d) {
    const glm::vec3 zenith(0.10f, 0.26f, 0.75f);
    const glm::vec3 horizon(0.82f, 0.80f, 0.76f);  // a warm haze
    const glm::vec3 ground(0.34f, 0.28f, 0.22f);
    const float up = std::clamp(d.y, -1.0f, 1.0f);
    glm::vec3 base;
    if (up >= 0.0f) {
        base = glm::mix(horizon, zenith, glm::smoothstep(0.0f, 1.0f, up));
    } else {
        // A checker of unit squares on a ground plane one unit below, softened (a sine, not
        // a step) and faded out towards the horizon, where its squares would be smaller
        // than a texel of the baked map.
        const float below = -up;
        float checker = 0.0f;
        if (below > 1e-4f) {
            const float x = d.x / below, z = d.z / below;
            const float s = std::sin(kPiF * x) * std::sin(kPiF * z);
            checker = std::clamp(4.0f * s, -1.0f, 1.0f) * glm::smoothstep(0.05f, 0.4f, below);
        }
        const glm::vec3 haze = horizon * 0.55f;
        base = glm::mix(haze, ground * (1.0f + 0.3f * checker), glm::smoothstep(0.0f, 0.15f, below));
    }
    // The sun: a disc of 2.5 degrees (a soft edge out to 3.5) and a glow around it, weaker
    // below the horizon (where the ground hides most of it).
    const float c = glm::dot(d, kSunDirection);
    const float disc = glm::smoothstep(std::cos(3.5f * kRadiansPerDegree), std::cos(2.5f * kRadiansPerDegree), c);
    const float g = std::max(c, 0.0f);
    const float g2 = g * g, g4 = g2 * g2, g8 = g4 * g4, g16 = g8 * g8, g32 = g16 * g16, g64 = g32 * g32;
    const glm::vec3 sunColour(1.0f, 0.92f, 0.78f);
    const float glow = 1.5f * g64 + 0.25f * g4 * g2;
    return base + sunColour * (40.0f * disc + glow * (up >= 0.0f ? 1.0f : 0.3f));
}

void environmentUv(glm::vec3 d, float& u, float& v) {
    u = std::atan2(d.z, d.x) / (2.0f * kPiF) + 0.5f;
    v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / kPiF;
}

glm::vec3 LatLongMap::sample(glm::vec3 direction) const {
    float u, v;
    environmentUv(direction, u, v);
    return sampleUv(u, v);
}

glm::vec3 LatLongMap::sampleUv(float u, float v) const {
    const float x = u * float(width) - 0.5f, y = v * float(height - 1);
    const float fx0 = std::floor(x);
    const float fx = x - fx0;
    const int i0 = int(fx0) < 0 ? int(fx0) + width : int(fx0), i1 = i0 + 1 == width ? 0 : i0 + 1;
    const int j0 = std::clamp(int(std::floor(y)), 0, height - 2), j1 = j0 + 1;
    const float fy = y - float(j0);
    const auto at = [&](int i, int j) { return texels[size_t(j) * size_t(width) + size_t(i)]; };
    return glm::mix(glm::mix(at(i0, j0), at(i1, j0), fx), glm::mix(at(i0, j1), at(i1, j1), fx), fy);
}

EnvironmentLight::EnvironmentLight(float intensity) : intensity_(intensity) {
    // The mirror level: each texel the mean of 4 x 4 samples of the sky over it, so that
    // the sun disc (about one texel) keeps its energy wherever it falls. A pole's row is
    // one point: every texel of it the mean of its row.
    constexpr int W = kSharpWidth, H = kSharpHeight;
    LatLongMap& mirror = levels_[0];
    mirror.width = W;
    mirror.height = H;
    mirror.texels.assign(size_t(W) * H, glm::vec3(0.0f));
    constexpr int kSub = 4;
    parallelFor(size_t(H), [&](size_t j) {
        for (int i = 0; i < W; ++i) {
            glm::vec3 sum(0.0f);
            for (int a = 0; a < kSub; ++a) {
                for (int b = 0; b < kSub; ++b) {
                    const float u = (float(i) + (float(b) + 0.5f) / kSub) / W;
                    const float v = std::clamp((float(j) + (float(a) + 0.5f) / kSub - 0.5f) / (H - 1), 0.0f, 1.0f);
                    sum += skyRadiance(directionAt(u, v));
                }
            }
            mirror.texels[j * W + size_t(i)] = intensity * sum / float(kSub * kSub);
        }
    });
    for (const int pole : {0, H - 1}) {
        glm::vec3* row = &mirror.texels[size_t(pole) * W];
        glm::vec3 mean(0.0f);
        for (int i = 0; i < W; ++i) mean += row[i];
        mean /= float(W);
        std::fill(row, row + W, mean);
    }

    // The filtered levels: the normalised convolution of the mirror map with a cosine-power
    // lobe max(0, d.s)^p about the look-up direction d, each source texel weighted by its
    // solid angle (its band of latitude, half a row either side, over its share of the
    // azimuth). A cosine power (a Phong lobe about the reflected direction) because it is
    // what Phong's and Blinn-Phong's exponents are, and Beckmann's roughness maps onto it
    // (environmentResponse); p = 1 is the clamped cosine about the normal, the diffuse
    // irradiance / pi, so the most filtered level is the diffuse term. Exponents a factor 4
    // apart: the lobe's width (about 1/sqrt(p)) halves from one level to the next, and
    // linear blending between neighbours stays close to the lobe in between
    // (bench-environment prints each level's error). Source rows farther in theta than
    // where the lobe's weight falls under 1e-6 cannot contribute more than that and are
    // skipped.
    std::vector<glm::vec3> sourceDirection(mirror.texels.size());
    std::vector<float> sourceWeight(mirror.texels.size());
    const float rowStep = kPiF / float(H - 1);
    for (int j = 0; j < H; ++j) {
        const float theta = float(j) * rowStep;
        const float band = std::cos(std::max(theta - 0.5f * rowStep, 0.0f)) - std::cos(std::min(theta + 0.5f * rowStep, kPiF));
        for (int i = 0; i < W; ++i) {
            sourceDirection[size_t(j) * W + size_t(i)] = directionAt((float(i) + 0.5f) / W, float(j) / float(H - 1));
            sourceWeight[size_t(j) * W + size_t(i)] = band;
        }
    }
    for (int level = 1; level < kLevels; ++level) {
        const float p = kLevelExponents[level];
        const int squarings = int(std::lround(std::log2(p)));
        const float reach = std::acos(std::pow(1e-6f, 1.0f / p));  // radians
        LatLongMap& out = levels_[level];
        out.width = level < kSharpLevels ? kSharpWidth : kBlurredWidth;
        out.height = level < kSharpLevels ? kSharpHeight : kBlurredHeight;
        out.texels.assign(size_t(out.width) * size_t(out.height), glm::vec3(0.0f));
        parallelFor(size_t(out.height), [&](size_t j) {
            const float v = float(j) / float(out.height - 1);
            const float theta = v * kPiF;
            const int rowFirst = std::max(0, int(std::floor((theta - reach) / rowStep)));
            const int rowLast = std::min(H - 1, int(std::ceil((theta + reach) / rowStep)));
            for (int i = 0; i < out.width; ++i) {
                const glm::vec3 d = directionAt((float(i) + 0.5f) / float(out.width), v);
                glm::dvec3 sum(0.0);
                double total = 0.0;
                for (int row = rowFirst; row <= rowLast; ++row) {
                    const size_t first = size_t(row) * W;
                    for (size_t s = first; s < first + W; ++s) {
                        const float w = sourceWeight[s] * lobeWeight(glm::dot(d, sourceDirection[s]), squarings);
                        if (w <= 0.0f) continue;
                        sum += glm::dvec3(mirror.texels[s]) * double(w);
                        total += double(w);
                    }
                }
                out.texels[j * size_t(out.width) + size_t(i)] = total > 0.0 ? glm::vec3(sum / total) : glm::vec3(0.0f);
            }
        });
    }
}

glm::vec3 EnvironmentLight::sample(glm::vec3 direction, float level) const {
    const float l = std::clamp(level, 0.0f, float(kLevels - 1));
    const int lower = std::min(int(l), kLevels - 2);
    const float f = l - float(lower);
    float u, v;
    environmentUv(direction, u, v);
    return glm::mix(levels_[lower].sampleUv(u, v), levels_[lower + 1].sampleUv(u, v), f);
}

std::shared_ptr<const EnvironmentLight> bakedSky(float intensity) {
    static std::mutex mutex;
    static std::map<float, std::weak_ptr<const EnvironmentLight>> baked;
    const std::lock_guard<std::mutex> lock(mutex);
    std::shared_ptr<const EnvironmentLight> light = baked[intensity].lock();
    if (!light) {
        // Forget the bakes nobody holds any more (a fuzzer reads scenes of many intensities).
        for (auto it = baked.begin(); it != baked.end();) it = it->second.expired() ? baked.erase(it) : std::next(it);
        light = std::make_shared<const EnvironmentLight>(intensity);
        baked[intensity] = light;
    }
    return light;
}

float environmentLevel(float phongExponent) {
    const float p = std::max(phongExponent, 1e-6f);
    return std::clamp(std::log(EnvironmentLight::kLevelExponents[0] / p) / std::log(4.0f), 0.0f, float(EnvironmentLight::kLevels - 1));
}


namespace {

// A Blinn-Phong exponent s about the half vector as a Phong exponent about the reflected
// direction: near the peak the reflected direction turns twice as fast as the half vector,
// cos^s(theta / 2) ~ exp(-s theta^2 / 8) ~ cos^(s / 4)(theta).
float halfVectorToReflected(float s) { return s / 4.0f; }

// Beckmann's RMS slope m as a Blinn-Phong exponent: s = 2 / m^2 - 2, the exponent whose
// lobe has Beckmann's width (Walter et al. 2007, eq. 8, hold for either form).
float beckmannToBlinnPhong(float m) { return std::max(2.0f / (m * m) - 2.0f, 0.0f); }

}  // namespace

EnvironmentResponse environmentResponse(ReflectionModel model, const Material& m) {
    EnvironmentResponse r;
    switch (model) {
        case ReflectionModel::Lambert:
            r.kind = EnvironmentKind::Diffuse;
            break;
        case ReflectionModel::Phong:
        case ReflectionModel::PhongNormalized:
            r.kind = EnvironmentKind::Lobe;
            r.level = environmentLevel(m.shininess);
            break;
        case ReflectionModel::BlinnPhong:
        case ReflectionModel::BlinnPhongNormalized:
            r.kind = EnvironmentKind::Lobe;
            r.level = environmentLevel(halfVectorToReflected(m.shininess));
            break;
        case ReflectionModel::Ward:
            r.kind = EnvironmentKind::Lobe;
            r.level = environmentLevel(halfVectorToReflected(beckmannToBlinnPhong(0.5f * (m.alpha.x + m.alpha.y))));
            break;
        case ReflectionModel::CookTorrance: {
            const bool dielectric = m.k == glm::vec3(0.0f);
            r.kind = dielectric && m.kd == glm::vec3(0.0f) ? EnvironmentKind::Glass : EnvironmentKind::Fresnel;
            r.level = environmentLevel(halfVectorToReflected(beckmannToBlinnPhong(m.roughness)));
            break;
        }
        case ReflectionModel::Tabulated:  // the table is the whole BRDF; integrating it is not done here
        case ReflectionModel::Mirror:     // assignment 1's sphere mirrors its own environment
            break;
    }
    return r;
}

glm::vec3 environmentFresnel(float cosTheta, glm::vec3 eta, glm::vec3 k) {
    glm::vec3 f;
    for (int c = 0; c < 3; ++c) f[c] = float(measure::fresnel(double(cosTheta), double(eta[c]), double(k[c])));
    return f;
}

glm::vec3 environmentTerm(const EnvironmentLight& light, const EnvironmentResponse& response, const Material& m,
                          glm::vec3 p, glm::vec3 n, glm::vec3 eye) {
    if (response.kind == EnvironmentKind::None) return glm::vec3(0.0f);
    const float length = glm::length(n);
    if (!(length > 0.0f)) return glm::vec3(0.0f);
    n /= length;
    const glm::vec3 diffuse = m.kd * light.diffuse(n);
    if (response.kind == EnvironmentKind::Diffuse) return diffuse;
    const glm::vec3 v = glm::normalize(eye - p);
    const float cosTheta = glm::dot(n, v);
    const glm::vec3 r = glm::reflect(-v, n);
    const glm::vec3 mirrored = light.sample(r, response.level);
    if (response.kind == EnvironmentKind::Lobe) return m.ks * mirrored + diffuse;
    const glm::vec3 f = environmentFresnel(cosTheta, m.eta, m.k);
    if (response.kind == EnvironmentKind::Fresnel) return m.ks * f * mirrored + diffuse;
    // Glass: what the surface does not reflect it lets through. The ray is followed through
    // the object as if it were a ball (the sphere of the surface's own curvature at this
    // point): refracted in, across the chord to the far side, whose normal is
    // n - 2 (n.t) t, and refracted out; one index (green's) for the path, so there is no
    // dispersion. That gives a ball's inverted view of the sky and ground behind it.
    const float eta = m.eta.g;
    glm::vec3 through(0.0f);
    const glm::vec3 t = glm::refract(-v, n, 1.0f / eta);
    if (glm::dot(t, t) > 0.0f) {
        const glm::vec3 farNormal = n - 2.0f * glm::dot(n, t) * t;
        glm::vec3 out = glm::refract(t, -farNormal, eta);
        if (!(glm::dot(out, out) > 0.0f)) out = glm::reflect(t, -farNormal);
        through = light.sample(glm::normalize(out), response.level);
    }
    return m.ks * f * mirrored + (glm::vec3(1.0f) - f) * through;
}

}  // namespace cg
