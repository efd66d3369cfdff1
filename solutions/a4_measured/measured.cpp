// Assignment 4: measured reflectance — the staff's solution.
#include "cg/measured.h"

#include "cg/brdf.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <vector>

namespace cg {

namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kHalfPi = 0.5f * kPi;

// A coordinate in node units, clamped to [0, count − 1], split into the lower node of its
// cell and the fraction: the last cell is [count − 2, count − 1], so the far edge is that
// cell at fraction 1, not a cell past the end.
struct Cell {
    int lower;
    float fraction;
};

Cell cellOf(float x, int count) {
    const float last = static_cast<float>(count - 1);
    x = std::isnan(x) ? 0.0f : std::clamp(x, 0.0f, last);
    const int lower = std::min(static_cast<int>(std::floor(x)), count - 2);
    return {lower, x - static_cast<float>(lower)};
}

// Any real Δφ into [0, π]: periodic with 2π, and even (isotropy).
float foldDeltaPhi(float deltaPhi) {
    if (!std::isfinite(deltaPhi)) return 0.0f;
    float phi = std::fmod(std::fabs(deltaPhi), 2.0f * kPi);
    if (phi > kPi) phi = 2.0f * kPi - phi;
    return phi;
}

// A node read through reciprocity: only i <= j is stored.
glm::vec3 reciprocalNode(const BrdfTable& t, int i, int j, int k) {
    return i <= j ? t.node(i, j, k) : t.node(j, i, k);
}

double factorial(int n) {
    double f = 1.0;
    for (int i = 2; i <= n; ++i) f *= i;
    return f;
}

// The associated Legendre function P_l^m(x), m >= 0, without the Condon–Shortley phase,
// by the standard recurrences: P_m^m, then P_{m+1}^m, then upwards in l.
double legendre(int l, int m, double x) {
    const double s = std::sqrt(std::max(0.0, (1.0 - x) * (1.0 + x)));
    double pmm = 1.0;
    for (int i = 1; i <= m; ++i) pmm *= (2.0 * i - 1.0) * s;
    if (l == m) return pmm;
    double pm1 = x * (2.0 * m + 1.0) * pmm;
    if (l == m + 1) return pm1;
    double pl = 0.0;
    for (int ll = m + 2; ll <= l; ++ll) {
        pl = ((2.0 * ll - 1.0) * x * pm1 - (ll + m - 1.0) * pmm) / (ll - m);
        pmm = pm1;
        pm1 = pl;
    }
    return pl;
}

// Â_l of the clamped cosine (Ramamoorthi and Hanrahan 2001, eq. 8–9).
double cosineLobe(int l) {
    if (l == 0) return kPi;
    if (l == 1) return 2.0 * kPi / 3.0;
    if (l % 2 == 1) return 0.0;
    const double sign = (l / 2 - 1) % 2 == 0 ? 1.0 : -1.0;
    const double half = factorial(l / 2);
    return 2.0 * kPi * sign / ((l + 2.0) * (l - 1.0)) * factorial(l) / (std::pow(2.0, l) * half * half);
}

}  // namespace

glm::vec3 tableLookup(const BrdfTable& t, float thetaI, float thetaO, float deltaPhi) {
    const float thetaScale = static_cast<float>(t.thetaCount - 1) / kHalfPi;
    const float phiScale = static_cast<float>(t.phiCount - 1) / kPi;
    const Cell ci = cellOf(thetaI * thetaScale, t.thetaCount);
    const Cell co = cellOf(thetaO * thetaScale, t.thetaCount);
    const Cell cp = cellOf(foldDeltaPhi(deltaPhi) * phiScale, t.phiCount);
    glm::vec3 sum(0.0f);
    for (int di = 0; di < 2; ++di) {
        const float wi = di ? ci.fraction : 1.0f - ci.fraction;
        for (int dj = 0; dj < 2; ++dj) {
            const float wo = dj ? co.fraction : 1.0f - co.fraction;
            for (int dk = 0; dk < 2; ++dk) {
                const float wp = dk ? cp.fraction : 1.0f - cp.fraction;
                const float w = wi * wo * wp;
                // A node of weight 0 is skipped, so a NaN or Inf there cannot reach the sum.
                if (w > 0.0f) sum += w * reciprocalNode(t, ci.lower + di, co.lower + dj, cp.lower + dk);
            }
        }
    }
    return sum;
}

glm::vec3 tabulatedBrdf(const BrdfTable& t, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    const float nl = glm::dot(n, l), nv = glm::dot(n, v);
    if (!(nl > 0.0f && nv > 0.0f)) return glm::vec3(0.0f);
    const float thetaI = std::acos(std::min(nl, 1.0f));
    const float thetaO = std::acos(std::min(nv, 1.0f));
    const glm::vec3 lp = l - nl * n, vp = v - nv * n;
    const float ll = glm::length(lp), lv = glm::length(vp);
    float deltaPhi = 0.0f;
    if (ll >= 1e-6f && lv >= 1e-6f) {
        deltaPhi = std::acos(std::clamp(glm::dot(lp, vp) / (ll * lv), -1.0f, 1.0f));
    }
    return tableLookup(t, thetaI, thetaO, deltaPhi);
}

glm::vec3 fitResidual(FitModel model, const Material& base, const float* params, const FitSample& s) {
    Material m = base;
    m.kd = glm::vec3(params[0], params[1], params[2]);
    m.ks = glm::vec3(params[3], params[4], params[5]);
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    glm::vec3 f(0.0f);
    if (model == FitModel::BlinnPhongNormalized) {
        m.shininess = params[6];
        f = lambert(m, n, s.l, s.v) + blinnPhongNormalized(m, n, s.l, s.v);
    } else {
        m.roughness = params[6];
        f = cookTorrance(m, n, s.l, s.v);  // its diffuse term kd/π is already in it
    }
    return s.l.z * (f - s.measured);
}

float shBasis(int l, int m, glm::vec3 d) {
    if (l < 0 || l > kShMaxOrder || m < -l || m > l) return 0.0f;
    const int am = std::abs(m);
    const double k = std::sqrt((2.0 * l + 1.0) / (4.0 * kPi) * factorial(l - am) / factorial(l + am));
    const double p = legendre(l, am, std::clamp(static_cast<double>(d.z), -1.0, 1.0));
    if (m == 0) return static_cast<float>(k * p);
    // cos(mφ) sin^m θ and sin(mφ) sin^m θ are polynomials in x and y; computing them
    // from atan2 is as good away from the poles, where sin^m θ makes them vanish anyway.
    const double phi = std::atan2(static_cast<double>(d.y), static_cast<double>(d.x));
    const double trig = m > 0 ? std::cos(am * phi) : std::sin(am * phi);
    return static_cast<float>(std::sqrt(2.0) * k * trig * p);
}

void shProject(const EnvironmentMap& env, int order, glm::vec3* coeffs) {
    const int count = shCoefficientCount(order);
    std::vector<glm::dvec3> sum(count, glm::dvec3(0.0));
    const double dPhi = 2.0 * kPi / env.width, dTheta = kPi / env.height;
    for (int r = 0; r < env.height; ++r) {
        const double theta = (r + 0.5) * dTheta;
        const double solidAngle = dPhi * (std::cos(r * dTheta) - std::cos((r + 1) * dTheta));
        for (int c = 0; c < env.width; ++c) {
            const double phi = (c + 0.5) * dPhi;
            const glm::vec3 dir(static_cast<float>(std::sin(theta) * std::cos(phi)),
                                static_cast<float>(std::sin(theta) * std::sin(phi)),
                                static_cast<float>(std::cos(theta)));
            const glm::dvec3 radiance = glm::dvec3(env.texel(c, r)) * solidAngle;
            for (int l = 0; l <= order; ++l) {
                for (int m = -l; m <= l; ++m) sum[shIndex(l, m)] += radiance * static_cast<double>(shBasis(l, m, dir));
            }
        }
    }
    for (int i = 0; i < count; ++i) coeffs[i] = glm::vec3(sum[i]);
}

glm::vec3 shEvaluate(const glm::vec3* coeffs, int order, glm::vec3 dir) {
    glm::vec3 sum(0.0f);
    for (int l = 0; l <= order; ++l) {
        for (int m = -l; m <= l; ++m) sum += coeffs[shIndex(l, m)] * shBasis(l, m, dir);
    }
    return sum;
}

glm::vec3 shIrradiance(const glm::vec3* coeffs, int order, glm::vec3 n) {
    glm::vec3 sum(0.0f);
    for (int l = 0; l <= order; ++l) {
        const float a = static_cast<float>(cosineLobe(l));
        if (a == 0.0f) continue;
        for (int m = -l; m <= l; ++m) sum += a * coeffs[shIndex(l, m)] * shBasis(l, m, n);
    }
    return sum;
}

}  // namespace cg
