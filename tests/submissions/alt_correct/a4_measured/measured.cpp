// Assignment 4, written another way (see README.md), from the contract alone
// (assignments/include/cg/measured.h): the look-up as one loop over a 2 × 2 × 2 stencil of
// weights and nodes held in std::arrays, in double; the angles of tabulatedBrdf by atan2
// of a cross and a dot product; the residual through the contract's own BRDFs; the SH
// basis as polynomials in x, y, z (the associated Legendre functions without their
// sin^m θ, times the real and imaginary parts of (x + iy)^m, both by recurrences); the
// clamped cosine's coefficients Â_l as 2π ∫_0^1 P_l(t) t dt by Gauss–Legendre quadrature
// rather than their closed form.
#include "cg/measured.h"

#include "cg/brdf.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/glm.hpp>

namespace cg {

namespace {

constexpr double kPiD = 3.14159265358979323846;

// --- A4T1 -----------------------------------------------------------------------------

// One axis of the grid: the lower node of the cell holding `coordinate` (in nodes) and the
// weights of that node and the next.
struct Axis {
    int lower;
    std::array<double, 2> weight;
};

Axis axis(double coordinate, int count) {
    const double top = count - 1;
    const double c = std::min(std::max(coordinate, 0.0), top);
    const int lower = std::min(static_cast<int>(std::floor(c)), count - 2);
    const double t = std::min(std::max(c - lower, 0.0), 1.0);
    return {lower, {1.0 - t, t}};
}

// Any real Δφ as the angle in [0, π] it stands for (period 2π, even).
double foldAzimuth(double deltaPhi) {
    double d = std::fmod(std::fabs(deltaPhi), 2.0 * kPiD);
    if (d > kPiD) d = 2.0 * kPiD - d;
    return std::min(std::max(d, 0.0), kPiD);
}

// A node read through reciprocity.
glm::dvec3 symmetricNode(const BrdfTable& table, int a, int b, int k) {
    return glm::dvec3(a <= b ? table.node(a, b, k) : table.node(b, a, k));
}

// --- A4T3 -----------------------------------------------------------------------------

// Every Y_lm at one direction, for l <= order, at shIndex(l, m).
using Basis = std::array<double, shCoefficientCount(kShMaxOrder)>;

Basis basisAt(glm::dvec3 d, int order) {
    Basis y{};
    // cosPart[m] + i sinPart[m] = (x + iy)^m = sin^m θ (cos mφ + i sin mφ).
    std::array<double, kShMaxOrder + 1> cosPart{}, sinPart{};
    cosPart[0] = 1.0;
    for (int m = 1; m <= order; ++m) {
        cosPart[m] = d.x * cosPart[m - 1] - d.y * sinPart[m - 1];
        sinPart[m] = d.x * sinPart[m - 1] + d.y * cosPart[m - 1];
    }
    for (int m = 0; m <= order; ++m) {
        // q[l] = P_l^m(z) / sin^m θ, a polynomial in z, without the Condon–Shortley phase:
        // q_m = (2m − 1)!!, q_(m+1) = (2m + 1) z q_m, then the three-term recurrence in l.
        std::array<double, kShMaxOrder + 1> q{};
        double start = 1.0;
        for (int k = 1; k <= m; ++k) start *= 2.0 * k - 1.0;
        q[m] = start;
        if (m + 1 <= order) q[m + 1] = (2.0 * m + 1.0) * d.z * start;
        for (int l = m + 2; l <= order; ++l) {
            q[l] = ((2.0 * l - 1.0) * d.z * q[l - 1] - (l + m - 1.0) * q[l - 2]) / (l - m);
        }
        for (int l = m; l <= order; ++l) {
            // K_lm² = (2l + 1)/(4π) · (l − m)!/(l + m)!.
            double ratio = 1.0;
            for (int k = l - m + 1; k <= l + m; ++k) ratio /= k;
            const double k = std::sqrt((2.0 * l + 1.0) / (4.0 * kPiD) * ratio);
            if (m == 0) {
                y[static_cast<size_t>(shIndex(l, 0))] = k * q[l];
            } else {
                const double s = std::sqrt(2.0) * k * q[l];
                y[static_cast<size_t>(shIndex(l, m))] = s * cosPart[m];
                y[static_cast<size_t>(shIndex(l, -m))] = s * sinPart[m];
            }
        }
    }
    return y;
}

// The Legendre polynomial P_l(t).
double legendre(int l, double t) {
    double previous = 1.0, current = t;
    if (l == 0) return previous;
    for (int k = 2; k <= l; ++k) {
        const double next = ((2.0 * k - 1.0) * t * current - (k - 1.0) * previous) / k;
        previous = current;
        current = next;
    }
    return current;
}

// Â_l = 2π ∫_0^1 P_l(t) t dt (the clamped cosine's Funk–Hecke coefficients), by the
// 8-point Gauss–Legendre rule on [0, 1], exact for these polynomials of degree <= 9.
std::array<double, kShMaxOrder + 1> cosineLobe() {
    constexpr int kPoints = 8;
    std::array<double, kPoints> nodes{}, weights{};
    for (int i = 0; i < kPoints; ++i) {
        // Newton's method from the usual first guess for the i-th root of P_8 on [−1, 1].
        double x = std::cos(kPiD * (i + 0.75) / (kPoints + 0.5));
        double derivative = 1.0;
        for (int iteration = 0; iteration < 100; ++iteration) {
            const double p = legendre(kPoints, x), q = legendre(kPoints - 1, x);
            derivative = kPoints * (x * p - q) / (x * x - 1.0);
            const double step = p / derivative;
            x -= step;
            if (std::fabs(step) < 1e-15) break;
        }
        const double p = legendre(kPoints, x), q = legendre(kPoints - 1, x);
        derivative = kPoints * (x * p - q) / (x * x - 1.0);
        nodes[static_cast<size_t>(i)] = 0.5 * (x + 1.0);
        weights[static_cast<size_t>(i)] = 0.5 * 2.0 / ((1.0 - x * x) * derivative * derivative);
    }
    std::array<double, kShMaxOrder + 1> a{};
    for (int l = 0; l <= kShMaxOrder; ++l) {
        double sum = 0.0;
        for (int i = 0; i < kPoints; ++i) {
            const double t = nodes[static_cast<size_t>(i)];
            sum += weights[static_cast<size_t>(i)] * legendre(l, t) * t;
        }
        a[static_cast<size_t>(l)] = 2.0 * kPiD * sum;
    }
    return a;
}

int clampOrder(int order) { return std::min(std::max(order, 0), kShMaxOrder); }

}  // namespace

glm::vec3 tableLookup(const BrdfTable& table, float thetaI, float thetaO, float deltaPhi) {
    const double nodesPerRadian = (table.thetaCount - 1) / (0.5 * kPiD);
    const std::array<Axis, 3> axes = {axis(thetaI * nodesPerRadian, table.thetaCount),
                                      axis(thetaO * nodesPerRadian, table.thetaCount),
                                      axis(foldAzimuth(deltaPhi) * (table.phiCount - 1) / kPiD, table.phiCount)};
    glm::dvec3 sum(0.0);
    for (int corner = 0; corner < 8; ++corner) {
        const std::array<int, 3> bit = {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1};
        double w = 1.0;
        for (size_t a = 0; a < 3; ++a) w *= axes[a].weight[static_cast<size_t>(bit[a])];
        if (w == 0.0) continue;  // a node of weight 0 may lie past the table's end
        sum += w * symmetricNode(table, axes[0].lower + bit[0], axes[1].lower + bit[1], axes[2].lower + bit[2]);
    }
    return glm::vec3(sum);
}

glm::vec3 tabulatedBrdf(const BrdfTable& table, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    const glm::dvec3 nd(n), ld(l), vd(v);
    const double cosI = glm::dot(nd, ld), cosO = glm::dot(nd, vd);
    if (!(cosI > 0.0) || !(cosO > 0.0)) return glm::vec3(0.0f);
    const glm::dvec3 lt = ld - cosI * nd, vt = vd - cosO * nd;  // on the tangent plane
    const double thetaI = std::atan2(glm::length(lt), cosI), thetaO = std::atan2(glm::length(vt), cosO);
    double deltaPhi = 0.0;
    if (glm::length(lt) >= 1e-6 && glm::length(vt) >= 1e-6) {
        deltaPhi = std::atan2(glm::length(glm::cross(lt, vt)), glm::dot(lt, vt));
    }
    return tableLookup(table, static_cast<float>(thetaI), static_cast<float>(thetaO), static_cast<float>(deltaPhi));
}

glm::vec3 fitResidual(FitModel model, const Material& base, const float* params, const FitSample& s) {
    Material m = base;
    for (int c = 0; c < 3; ++c) {
        m.kd[c] = params[c];
        m.ks[c] = params[3 + c];
    }
    const glm::vec3 up(0.0f, 0.0f, 1.0f);
    glm::dvec3 model_f(0.0);
    switch (model) {
        case FitModel::CookTorrance:
            m.roughness = params[6];
            model_f = glm::dvec3(cookTorrance(m, up, s.l, s.v));  // its kd/π is the Lambert term
            break;
        case FitModel::BlinnPhongNormalized:
        default:
            m.shininess = params[6];
            model_f = glm::dvec3(lambert(m, up, s.l, s.v)) + glm::dvec3(blinnPhongNormalized(m, up, s.l, s.v));
            break;
    }
    return glm::vec3(static_cast<double>(s.l.z) * (model_f - glm::dvec3(s.measured)));
}

float shBasis(int l, int m, glm::vec3 dir) {
    if (l < 0 || l > kShMaxOrder || m < -l || m > l) return 0.0f;
    return static_cast<float>(basisAt(glm::dvec3(dir), l)[static_cast<size_t>(shIndex(l, m))]);
}

void shProject(const EnvironmentMap& env, int order, glm::vec3* coeffs) {
    const int o = clampOrder(order), count = shCoefficientCount(o);
    std::array<glm::dvec3, shCoefficientCount(kShMaxOrder)> sum{};
    const double dPhi = 2.0 * kPiD / env.width;
    for (int r = 0; r < env.height; ++r) {
        const double top = kPiD * r / env.height, bottom = kPiD * (r + 1) / env.height;
        const double solidAngle = dPhi * (std::cos(top) - std::cos(bottom));
        const double theta = 0.5 * (top + bottom);
        for (int c = 0; c < env.width; ++c) {
            const double phi = (c + 0.5) * dPhi;
            const glm::dvec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
            const Basis y = basisAt(d, o);
            const glm::dvec3 radiance(env.texel(c, r));
            for (int i = 0; i < count; ++i) sum[static_cast<size_t>(i)] += radiance * (y[static_cast<size_t>(i)] * solidAngle);
        }
    }
    for (int i = 0; i < count; ++i) coeffs[i] = glm::vec3(sum[static_cast<size_t>(i)]);
}

glm::vec3 shEvaluate(const glm::vec3* coeffs, int order, glm::vec3 dir) {
    const int o = clampOrder(order);
    const Basis y = basisAt(glm::dvec3(dir), o);
    glm::dvec3 sum(0.0);
    for (int i = 0; i < shCoefficientCount(o); ++i) sum += glm::dvec3(coeffs[i]) * y[static_cast<size_t>(i)];
    return glm::vec3(sum);
}

glm::vec3 shIrradiance(const glm::vec3* coeffs, int order, glm::vec3 n) {
    static const std::array<double, kShMaxOrder + 1> lobe = cosineLobe();
    const int o = clampOrder(order);
    const Basis y = basisAt(glm::dvec3(n), o);
    glm::dvec3 sum(0.0);
    for (int l = 0; l <= o; ++l) {
        for (int m = -l; m <= l; ++m) {
            const size_t i = static_cast<size_t>(shIndex(l, m));
            sum += glm::dvec3(coeffs[i]) * (lobe[static_cast<size_t>(l)] * y[i]);
        }
    }
    return glm::vec3(sum);
}

}  // namespace cg
