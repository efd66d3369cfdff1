#pragma once
// Assignment 4: measured reflectance (a4_measured/HANDOUT.md: each formula with its slide,
// and where this contract differs from the slides). Three tasks: looking a measured,
// tabulated BRDF up with filtering (A4T1, and its GLSL twin A4G1), the residual that fits
// a parametric model to such a table (A4T2), and spherical harmonics (A4T3).
//
// Conventions, as in assignment 2: n, l, v are unit vectors pointing away from the surface;
// a BRDF is f_r in 1/sr, RGB, not multiplied by cos θ, 0 unless N·L > 0 and N·V > 0.
#include "cg/material.h"

#include <glm/vec3.hpp>

namespace cg {

// ---------------------------------------------------------------------------------------
// A4T1: the tabulated isotropic BRDF f(θi, θo, Δφ).
//
// An isotropic BRDF depends on three angles (slides 15–16): the polar angles of the light
// and of the viewer, θi and θo in [0, π/2], and the difference of their azimuths Δφ. The
// table holds its values at the nodes of a regular grid (slide 25: m × n measured
// directions), corners included, so θ = 0, θ = 90° and Δφ = 0, π are nodes:
//     θ_i  = i · (π/2) / (thetaCount − 1),  i = 0 … thetaCount − 1   (the light, θi)
//     θ_j  = j · (π/2) / (thetaCount − 1),  j = 0 … thetaCount − 1   (the viewer, θo)
//     Δφ_k = k · π / (phiCount − 1),         k = 0 … phiCount − 1
// Δφ is measured between the projections of L and V on the tangent plane: 0 when they are
// on the same side (back-scattering), π in the mirror configuration (V = R(L)).
//
// The two symmetries of the lecture make the table smaller:
//   - isotropy: f(θi, θo, Δφ) = f(θi, θo, −Δφ), so only Δφ in [0, π] is stored;
//   - reciprocity: f(θi, θo, Δφ) = f(θo, θi, Δφ), so only the nodes with i <= j were
//     measured. A node with i > j holds NaN: read node (j, i, k) instead.
struct BrdfTable {
    int thetaCount = 0;                // nodes in θi and in θo, >= 2
    int phiCount = 0;                  // nodes in Δφ, >= 2
    const glm::vec3* values = nullptr; // thetaCount × thetaCount × phiCount nodes, RGB 1/sr

    // The stored node (i, j, k), as it is (NaN where i > j). i, j in [0, thetaCount), k in
    // [0, phiCount).
    glm::vec3 node(int i, int j, int k) const { return values[(i * thetaCount + j) * phiCount + k]; }
};

// A4T1: the table's value at (thetaI, thetaO, deltaPhi), filtered trilinearly between the
// 8 nodes around it (linear in each of the three coordinates, in the table's units).
// Folds every input into the table first: θ is clamped to [0, π/2]; any real Δφ is
// brought into [0, π] (it is periodic with 2π, and −Δφ is Δφ); a node with i > j is read
// through reciprocity. Exact at the nodes (θ = 90° included), finite everywhere.
glm::vec3 tableLookup(const BrdfTable& table, float thetaI, float thetaO, float deltaPhi);

// A4T1: the tabulated BRDF at unit directions: θi = angle(n, l), θo = angle(n, v), Δφ the
// angle between the projections of l and v on the plane orthogonal to n (0 where either
// projection is shorter than 1e-6: at normal incidence Δφ means nothing), then
// tableLookup. 0 unless N·L > 0 and N·V > 0, like every BRDF of the contract.
glm::vec3 tabulatedBrdf(const BrdfTable& table, glm::vec3 n, glm::vec3 l, glm::vec3 v);

// ---------------------------------------------------------------------------------------
// A4T2: fitting a parametric model to measured data (slide 26: "fit parameters of a model
// to the measurements").
//
// The framework runs the nonlinear least-squares solver (Levenberg–Marquardt); you write
// what it minimises. The parameters of both models are 7 numbers:
//     params[0..2] = kd (RGB albedo of the Lambert term),
//     params[3..5] = ks (RGB),
//     params[6]    = the lobe's shape: Blinn-Phong's shininess s, or Beckmann's RMS slope m.
// The solver keeps them in range (kd, ks >= 0; s >= 0; m in [1e-3, 1]).
enum class FitModel : int {
    BlinnPhongNormalized = 0,  // lambert(kd) + blinnPhongNormalized(ks, s)   (A2T1 + A2T5)
    CookTorrance = 1,          // cookTorrance(kd, ks, m, base's eta and k)    (A2T11)
};
inline constexpr int kFitParameterCount = 7;

// One measured cell as the fit sees it, in the sample's frame: the normal is +z.
struct FitSample {
    glm::vec3 l;         // unit, towards the light, l.z > 0
    glm::vec3 v;         // unit, towards the viewer, v.z > 0
    glm::vec3 measured;  // the table's value there, 1/sr
};

// A4T2: the residual of one cell, per channel: cos θi · (f_model(l, v) − measured), with
// f_model the model's BRDF (your assignment-2 functions) for the material `base` with kd,
// ks and the shape replaced by params (`base` gives the rest, e.g. Cook-Torrance's eta
// and k). The cosine weight makes the fit match reflected radiance, not f itself, which
// the grazing cells (noisy, and where the models differ most) would dominate.
glm::vec3 fitResidual(FitModel model, const Material& base, const float* params, const FitSample& s);

// ---------------------------------------------------------------------------------------
// A4T3: spherical harmonics (slide 27: "project the BRDF, the illumination onto spherical
// harmonics"; Ramamoorthi and Hanrahan 2001 for the irradiance).
//
// The real basis Y_lm, l = 0 … order, m = −l … l, of a unit direction d = (x, y, z) with θ
// from +z and φ from +x towards +y:
//     Y_l0  = K_l0 P_l^0(cos θ)
//     Y_lm  = √2 K_lm cos(mφ) P_l^m(cos θ),    m > 0
//     Y_l−m = √2 K_lm sin(mφ) P_l^m(cos θ),    m > 0
//     K_lm  = √((2l + 1)/(4π) · (l − m)!/(l + m)!)
// with the associated Legendre functions P_l^m WITHOUT the Condon–Shortley phase (−1)^m,
// the signs of Ramamoorthi and Hanrahan: Y_00 = 0.282095, Y_1−1 = 0.488603 y,
// Y_10 = 0.488603 z, Y_11 = 0.488603 x, Y_2−2 = 1.092548 xy, Y_2−1 = 1.092548 yz,
// Y_20 = 0.315392 (3z² − 1), Y_21 = 1.092548 xz, Y_22 = 0.546274 (x² − y²).
// Coefficient (l, m) is at index shIndex(l, m) = l(l + 1) + m; an expansion of order L has
// (L + 1)² coefficients.
inline constexpr int kShMaxOrder = 8;
constexpr int shIndex(int l, int m) { return l * (l + 1) + m; }
constexpr int shCoefficientCount(int order) { return (order + 1) * (order + 1); }

// A latitude-longitude environment map: width × height texels, row-major from the top.
// Texel (column c, row r) covers θ in [r π/h, (r + 1) π/h] (row 0 around +z) and φ in
// [c 2π/w, (c + 1) 2π/w]; its value is the radiance (RGB) in the direction of its centre.
struct EnvironmentMap {
    int width = 0;
    int height = 0;
    const glm::vec3* texels = nullptr;  // texels[r * width + c]

    glm::vec3 texel(int c, int r) const { return texels[r * width + c]; }
};

// A4T3: Y_lm(dir) for 0 <= l <= kShMaxOrder, −l <= m <= l, dir a unit vector.
float shBasis(int l, int m, glm::vec3 dir);

// A4T3: the coefficients of the environment up to `order` (0 … kShMaxOrder), by the
// quadrature of the map's texels: coeffs[shIndex(l, m)] = Σ over texels of
// L(ω_t) Y_lm(ω_t) ΔΩ_t, with ω_t the texel's centre and ΔΩ_t its exact solid angle
// (2π/w)(cos θ_top − cos θ_bottom). Writes shCoefficientCount(order) coefficients.
void shProject(const EnvironmentMap& env, int order, glm::vec3* coeffs);

// A4T3: the expansion's value at dir: Σ_lm coeffs[shIndex(l, m)] Y_lm(dir), l <= order.
glm::vec3 shEvaluate(const glm::vec3* coeffs, int order, glm::vec3 dir);

// A4T3: the irradiance E(n) = ∫ L(ω) max(n·ω, 0) dω of the environment whose radiance has
// the coefficients `coeffs`, at a surface with unit normal n, by the convolution with the
// clamped cosine in SH (Ramamoorthi and Hanrahan 2001, eq. 7–9):
//     E(n) = Σ_lm Â_l L_lm Y_lm(n),   Â_0 = π, Â_1 = 2π/3, Â_l = 0 for odd l > 1,
//     Â_l = 2π (−1)^(l/2 − 1) / ((l + 2)(l − 1)) · l! / (2^l ((l/2)!)²)   for even l >= 2
// (Â_2 = π/4, Â_4 = −π/24). A Lambertian surface of albedo kd reflects kd E(n) / π.
glm::vec3 shIrradiance(const glm::vec3* coeffs, int order, glm::vec3 n);

}  // namespace cg
