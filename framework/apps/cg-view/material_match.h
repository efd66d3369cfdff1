#pragma once
// The parameters of the two sides of cg-view's --compare models: which fields a model
// reads, the "same physical material" in another model (--match, the panel's "match left"
// button), the right side's parameters from the command line (--right ks=1,m=0.2), and the
// label that names what differs. Pure functions: no window, no module, unit-tested in
// tests/test_material_match.cpp.
#include "cg/material.h"
#include "cg/reflection_models.h"

#include <string>

namespace cg::view {

// The fields of cg::Material a model's f_r reads (the contract's functions, and
// cg/mirror.frag for the mirror): the panel offers only these, so that a slider never
// moves without changing the picture, and the labels name only these. A model added to
// cg/reflection_models.h is a -Wswitch warning in the .cpp until its row is written.
struct UsedParams {
    bool kd = false, ks = false, shininess = false;
    bool microfacet = false;  // Cook-Torrance: roughness (Beckmann m), eta and k (Fresnel)
    bool alpha = false;       // Ward's two roughnesses
    bool table = false;       // the measured table, and nothing else
};
UsedParams usedParams(ReflectionModel model);

// Blinn-Phong's exponent n and Beckmann's RMS slope m of the same highlight width:
// m = sqrt(2 / (n + 2)), n = 2 / m² − 2 (Walter et al. 2007, "Microfacet models for
// refraction through rough surfaces"). Walter derived it between the two *normalized* distributions of
// microfacet normals, (n+2)/(2π) cos^n θh and the contract's beckmann() (cg/brdf.h A2T6:
// ∫ D (N·H) dω_h = 1); a normalization scales a lobe's height, never its width, so the same
// m serves blinn-phong (A2T4, ks (N·H)^s, not normalized) and blinn-phong-normalized (A2T5).
// The half widths at half maximum in θh agree within 8% for n >= 2 and 1.5% for n >= 50
// (tests/test_material_match.cpp measures them). n is clamped to the scene files' [0, 1e6],
// m to their [1e-4, 1].
float beckmannFromShininess(float n);
float shininessFromBeckmann(float m);

// The exact normalization of blinn-phong-normalized, C(s) = (s+2)(s+4) / (8π (2^(−s/2) + s))
// (cg/brdf.h A2T5): the albedo at normal incidence of ks (N·H)^s is ks / C(s).
float blinnPhongNormalization(float s);
// A conductor's (or, k = 0, a dielectric's) Fresnel reflectance at normal incidence,
// ((η−1)² + k²) / ((η+1)² + k²) per channel: what fresnelConductor(1, eta, k) returns.
glm::vec3 fresnelAtNormal(glm::vec3 eta, glm::vec3 k);
// The dielectric index of refraction with that reflectance at normal incidence,
// η = (1 + √F0) / (1 − √F0), clamped to the scene files' [1, 1000] (F0 up to 0.996).
glm::vec3 etaFromF0(glm::vec3 f0);

// Whether matchMaterial knows a mapping from one model to the other: the Blinn-Phong pair
// and Cook-Torrance among themselves, and any model to itself (a copy).
bool canMatch(ReflectionModel from, ReflectionModel to);
// `m` (of model `from`) as the same physical material in `to`: the same highlight width
// (n ↔ m above) and the same specular albedo at normal incidence, kd and every other field
// as they are. Into Cook-Torrance: ks = 1 and a dielectric Fresnel, k = 0 and η from
// F0 = the Blinn-Phong side's specular albedo (ks for blinn-phong-normalized, ks / C(n)
// for blinn-phong), so that the highlight's height follows too and grows towards grazing
// angles as a real dielectric's does. Out of Cook-Torrance: the Blinn-Phong side's albedo
// is ks · F0(η, k) (times C(n) for blinn-phong, clamped to ks <= 1: a classic Blinn-Phong
// this bright and narrow is beyond what a scene file can say). Throws cg::Error where
// canMatch is false, naming the pairs it knows.
Material matchMaterial(ReflectionModel from, const Material& m, ReflectionModel to);

// Sets the fields that `text` names: "ks=0.8,m=0.3" or "kd=0.6:0.1:0.1,shininess=60".
// Keys: ka, kd, ks, eta, k (a number or r:g:b), shininess (or n), roughness (or m), alpha
// (a number or x:y); values within the scene files' ranges. Throws cg::Error naming the
// bad item and what is expected; `m` is unchanged then.
void applyParams(const std::string& text, Material& m);

// For a view's label: the parameters `model` reads whose values differ from the other
// side's, or which the other side's model does not read, as "ks 0.2  n 60"; empty when
// none differs.
std::string differingParams(ReflectionModel model, const Material& m, ReflectionModel other, const Material& o);

}  // namespace cg::view
