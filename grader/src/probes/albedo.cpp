#include "probes/albedo.h"
#include "cg/math.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <vector>

namespace cg::grader {

namespace {
}

double openUniform(Rng& rng) { return (static_cast<double>(rng.next()) + 0.5) / 4294967296.0; }

glm::dvec3 aroundAxis(glm::dvec3 axis, double cosTheta, double phi) {
    const double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
    const glm::dvec3 helper = std::fabs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 t = glm::normalize(glm::cross(axis, helper)), b = glm::cross(axis, t);
    return sinTheta * std::cos(phi) * t + sinTheta * std::sin(phi) * b + cosTheta * axis;
}

glm::dvec3 sampleUniform(Rng& rng) {
    return aroundAxis(glm::dvec3(0, 0, 1), openUniform(rng), 2.0 * kPi * openUniform(rng));
}

// Malley's method: the cosine of a uniform point in the disk's projection.
glm::dvec3 sampleCosine(Rng& rng) {
    return aroundAxis(glm::dvec3(0, 0, 1), std::sqrt(openUniform(rng)), 2.0 * kPi * openUniform(rng));
}

double cosinePdf(glm::dvec3 v) { return std::max(v.z, 0.0) / kPi; }

double beckmannD(double c, double m) {
    if (c <= 0.0) return 0.0;
    const double c2 = c * c;
    return std::exp(-(1.0 - c2) / c2 / (m * m)) / (kPi * m * m * c2 * c2);
}

double lobePdf(const LobeShape& shape, glm::dvec3 l, glm::dvec3 v) {
    const glm::dvec3 n(0, 0, 1);
    switch (shape.kind) {
        case Lobe::Phong: {
            // cos^s of the angle to R(L), normalized over the sphere of directions.
            const glm::dvec3 r = 2.0 * glm::dot(l, n) * n - l;
            const double c = std::max(0.0, glm::dot(r, v));
            return (shape.exponent + 1.0) / (2.0 * kPi) * std::pow(c, shape.exponent);
        }
        case Lobe::BlinnPhong:
        case Lobe::Beckmann: {
            // A density of half vectors, mapped to v = reflect(l, h): dω_v = 4 |l·h| dω_h.
            const glm::dvec3 s = l + v;
            if (glm::length(s) < 1e-12) return 0.0;
            const glm::dvec3 h = glm::normalize(s);
            const double nh = h.z, lh = std::fabs(glm::dot(l, h));
            if (nh <= 0.0 || lh <= 0.0) return 0.0;
            const double pdfH = shape.kind == Lobe::BlinnPhong
                                    ? (shape.exponent + 1.0) / (2.0 * kPi) * std::pow(nh, shape.exponent)
                                    : beckmannD(nh, shape.roughness) * nh;
            return pdfH / (4.0 * lh);
        }
        case Lobe::None: break;
    }
    return cosinePdf(v);
}

glm::dvec3 sampleLobe(const LobeShape& shape, glm::dvec3 l, Rng& rng) {
    const double u1 = openUniform(rng), phi = 2.0 * kPi * openUniform(rng);
    return lobeDirection(shape, l, u1, phi);
}

glm::dvec3 cosineDirection(double u1, double phi) { return aroundAxis(glm::dvec3(0, 0, 1), std::sqrt(u1), phi); }

glm::dvec3 lobeDirection(const LobeShape& shape, glm::dvec3 l, double u1, double phi) {
    const glm::dvec3 n(0, 0, 1);
    switch (shape.kind) {
        case Lobe::Phong:
            return aroundAxis(2.0 * glm::dot(l, n) * n - l, std::pow(u1, 1.0 / (shape.exponent + 1.0)), phi);
        case Lobe::BlinnPhong:
        case Lobe::Beckmann: {
            // Blinn-Phong: cos θh = u^(1/(s+1)); Beckmann: tan²θh = −m² ln u (Walter et al. 2007).
            const double cosH = shape.kind == Lobe::BlinnPhong
                                    ? std::pow(u1, 1.0 / (shape.exponent + 1.0))
                                    : 1.0 / std::sqrt(1.0 - shape.roughness * shape.roughness * std::log(u1));
            const glm::dvec3 h = aroundAxis(n, cosH, phi);
            return 2.0 * glm::dot(l, h) * h - l;
        }
        case Lobe::None: break;
    }
    return cosineDirection(u1, phi);
}

// Newton's method on the roots of the Legendre polynomial P_n from the initial guesses
// cos(π (i + 3/4) / (n + 1/2)) (Numerical Recipes' gauleg), mapped to (0, 1).
QuadratureRule gaussLegendre(size_t n) {
    QuadratureRule rule;
    const double nd = static_cast<double>(n);
    for (size_t i = 0; i < n; ++i) {
        double z = std::cos(kPi * (static_cast<double>(i) + 0.75) / (nd + 0.5)), derivative = 1.0;
        for (int iteration = 0; iteration < 100; ++iteration) {
            double p1 = 1.0, p2 = 0.0;
            for (size_t j = 1; j <= n; ++j) {
                const double p3 = p2, jd = static_cast<double>(j);
                p2 = p1;
                p1 = ((2.0 * jd - 1.0) * z * p2 - (jd - 1.0) * p3) / jd;
            }
            derivative = nd * (z * p1 - p2) / (z * z - 1.0);
            const double step = p1 / derivative;
            z -= step;
            if (std::fabs(step) < 1e-15) break;
        }
        rule.node.push_back(0.5 * (1.0 - z));
        rule.weight.push_back(1.0 / ((1.0 - z * z) * derivative * derivative));
    }
    return rule;
}

std::vector<AlbedoNode> albedoQuadrature(const LobeShape& shape, glm::dvec3 l, size_t n) {
    const QuadratureRule rule = gaussLegendre(n);
    std::vector<AlbedoNode> nodes;
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) {
            const double phi = 2.0 * kPi * (static_cast<double>(j) + 0.5) / static_cast<double>(n);
            const glm::dvec3 v = lobeDirection(shape, l, rule.node[i], phi);
            const double pdf = lobePdf(shape, l, v);
            if (!(v.z > 0.0) || !(pdf > 0.0)) continue;
            nodes.push_back({v, rule.weight[i] / static_cast<double>(n) * v.z / pdf});
        }
    }
    return nodes;
}

}  // namespace cg::grader
