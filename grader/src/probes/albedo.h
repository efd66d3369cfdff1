#pragma once
// Sampling directions for estimates of the directional albedo
//     rho(l) = ∫ f(l, v) cos θv dω_v
// in the frame n = +z: cosine-weighted sampling, and importance sampling of the lobes of
// the lecture's models (Phong around R(L), Blinn-Phong and Beckmann through the half
// vector). The grader's energy test and bench/ share them.
#include "probes/rng.h"

#include <glm/vec3.hpp>
#include <vector>

namespace cg::grader {

enum class Lobe { None, Phong, BlinnPhong, Beckmann };

struct LobeShape {
    Lobe kind = Lobe::None;
    double exponent = 0.0;   // Phong, Blinn-Phong: the shininess s
    double roughness = 0.0;  // Beckmann: the RMS slope m
};

// A uniform number in (0, 1), never 0 or 1 (safe for log and pow).
double openUniform(Rng& rng);

// The unit vector at polar angle acos(cosTheta) and azimuth phi around `axis`.
glm::dvec3 aroundAxis(glm::dvec3 axis, double cosTheta, double phi);

glm::dvec3 sampleUniform(Rng& rng);  // uniform on the upper hemisphere: pdf 1/(2π)
glm::dvec3 sampleCosine(Rng& rng);   // pdf cos θ / π
double cosinePdf(glm::dvec3 v);

// Directions distributed like the lobe for the light direction l, and their density per
// solid angle of v (both in the frame n = +z). Samples may fall below the horizon.
glm::dvec3 sampleLobe(const LobeShape& shape, glm::dvec3 l, Rng& rng);
double lobePdf(const LobeShape& shape, glm::dvec3 l, glm::dvec3 v);

// The same maps with their two uniform numbers given (u1 in (0, 1), phi in [0, 2π)):
// u1 sets the polar angle about the lobe's axis (R(L) for Phong, N for the half vector of
// Blinn-Phong and Beckmann, N for cosine sampling), phi the azimuth.
glm::dvec3 lobeDirection(const LobeShape& shape, glm::dvec3 l, double u1, double phi);
glm::dvec3 cosineDirection(double u1, double phi);

// The Beckmann distribution in double precision.
double beckmannD(double cosThetaH, double m);

// Gauss–Legendre nodes and weights on (0, 1).
struct QuadratureRule {
    std::vector<double> node, weight;
};
QuadratureRule gaussLegendre(size_t n);

// A deterministic rule for the directional albedo: rho(l) ≈ Σ weight_i f(l, v_i).
// A product rule (Gauss–Legendre in u1 × the trapezoid rule in the periodic phi, n × n
// points) on the unit square of the lobe's map (of cosine sampling where there is no
// lobe), each point weighted by cos θv / p. The map flattens even s = 1e4 and m = 0.01
// into a smooth integrand; what is left are kinks (the horizon, the min() in G), not
// jumps. bench/albedo_estimators measures it against Monte Carlo estimators: 16 × 16
// points stay within 0.01 of the exact albedo at every lobe of the lecture. (Mixing in a
// cosine rule by the balance heuristic, as MIS does for sampling, spoils that: the
// cosine rule then has to integrate the lobe's narrow peak.) Points below the horizon
// are left out (f cos is 0 there).
struct AlbedoNode {
    glm::dvec3 v;
    double weight;
};
std::vector<AlbedoNode> albedoQuadrature(const LobeShape& shape, glm::dvec3 l, size_t n);

}  // namespace cg::grader
