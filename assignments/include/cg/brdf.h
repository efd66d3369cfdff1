#pragma once
// Assignment 2: the lecture's reflection models (a2_brdf/HANDOUT.md: each formula with its
// slide, and where this contract differs from the slides).
//
// Conventions: n, l, v are unit vectors pointing AWAY from the surface point: the normal
// N, towards the light L (the lecture's I), towards the viewer V. A BRDF returns f_r
// in 1/sr as RGB, NOT multiplied by cos θ, and returns 0 where N·L <= 0 or N·V <= 0.
// Every function returns finite values, and every BRDF non-negative values, for all
// unit inputs, the extreme cases included: grazing angles (N·L, N·V down to 1e-7),
// L = V = N, L = −V, shininess 0 and 1e6, roughness 1e-4 and 1, eta from 1e-3 to 1e3,
// k up to 1e3.
#include "cg/material.h"

#include <glm/vec3.hpp>

namespace cg {

// A2T1: the ideal diffuse reflector, kd / π: kd is the albedo ρ_d (the Lambert slide's
// k_d is ρ_d / π, the BRDF itself).
glm::vec3 lambert(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);

// A2T2: Phong's lobe as a reciprocal BRDF (not the slide's L_r = L_i k_s cos^n θ_RV, which
// is not reciprocal), ks · max(R(L)·V, 0)^s with s = m.shininess
// and R(L) = reflection(l, n) of assignment 1. Shininess 0 is the constant lobe ks
// (0^0 = 1).
glm::vec3 phong(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);

// A2T3: the energy-normalized Phong BRDF, ks · (s+2)/(2π) · max(R(L)·V, 0)^s: its albedo at
// normal incidence is ks, since ∫ cos^s θ cos θ dω = 2π/(s+2) over the hemisphere.
glm::vec3 phongNormalized(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);

// A2T4: Blinn-Phong, ks · max(N·H, 0)^s with H = halfway(l, v) of assignment 1.
glm::vec3 blinnPhong(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);

// A2T5: normalized Blinn-Phong, ks · C(s) · max(N·H, 0)^s with the exact
// C(s) = (s+2)(s+4) / (8π (2^(−s/2) + s)), which makes the albedo at normal incidence
// exactly ks. (The popular (s+8)/(8π) is an approximation that overshoots by up to 7.5%.)
glm::vec3 blinnPhongNormalized(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);

// A2T6: the Beckmann distribution of microfacet normals with RMS slope m,
// D = exp(−tan²θh / m²) / (π m² cos⁴θh), normalized so that ∫ D (N·H) dω_h = 1;
// 0 for cosThetaH <= 0.
float beckmann(float cosThetaH, float m);

// A2T7: Cook and Torrance's geometric attenuation (masking and shadowing of V-grooves),
// G = min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H)); 0 where V·H <= 0 (no half vector).
float geometryCookTorrance(glm::vec3 n, glm::vec3 h, glm::vec3 l, glm::vec3 v);

// A2T8: Schlick's approximation of the Fresnel reflectance, f0 + (1 − f0)(1 − cos θ)^5,
// for cosTheta in [0, 1].
glm::vec3 fresnelSchlick(float cosTheta, glm::vec3 f0);

// A2T9: the exact Fresnel reflectance of unpolarized light at a dielectric interface,
// eta = n_t / n_i, cosThetaI in [0, 1]: the mean of the s- and p-polarized
// reflectances; 1 under total internal reflection; 0 at every angle when eta = 1.
float fresnelDielectric(float cosThetaI, float eta);

// A2T10: the exact unpolarized Fresnel reflectance of a conductor with complex index of
// refraction eta − i k (per RGB channel), cosThetaI in [0, 1]; where k = 0 it equals
// fresnelDielectric.
glm::vec3 fresnelConductor(float cosThetaI, glm::vec3 eta, glm::vec3 k);

// A2T11: Cook-Torrance in the microfacet form of Walter et al. (2007),
// kd/π + ks · F · D · G / (4 (N·L)(N·V)) with H = halfway(l, v),
// F = fresnelConductor(V·H, eta, k), D = beckmann(N·H, roughness),
// G = geometryCookTorrance(n, h, l, v).
glm::vec3 cookTorrance(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);

// A2T12 (extension): Ward's anisotropic model (Ward 1992),
// kd/π + ks · exp(−((H·T/αx)² + (H·B/αy)²) / (H·N)²) / (4π αx αy √((N·L)(N·V)))
// with H = L + V (not normalized), T = t (unit, perpendicular to n), B = n × t,
// (αx, αy) = m.alpha.
glm::vec3 ward(const Material& m, glm::vec3 n, glm::vec3 t, glm::vec3 l, glm::vec3 v);

}  // namespace cg
