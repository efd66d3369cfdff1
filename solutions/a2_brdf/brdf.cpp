// Assignment 2: reflection models (staff solution).
#include "cg/brdf.h"

#include "cg/vectors.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace cg {

namespace {

constexpr float kPi = 3.14159265358979323846f;

// The BRDF is 0 unless both the light and the viewer are above the surface (cg/brdf.h).
bool aboveSurface(glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    return glm::dot(n, l) > 0.0f && glm::dot(n, v) > 0.0f;
}

// max(c, 0)^s with C's convention 0^0 = 1, so that shininess 0 is the constant lobe.
float lobe(float c, float s) { return std::pow(std::max(c, 0.0f), s); }

}  // namespace

glm::vec3 lambert(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    if (!aboveSurface(n, l, v)) return glm::vec3(0.0f);
    return m.kd / kPi;
}

glm::vec3 phong(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    if (!aboveSurface(n, l, v)) return glm::vec3(0.0f);
    return m.ks * lobe(glm::dot(reflection(l, n), v), m.shininess);
}

// (s+2)/(2π) makes the albedo at normal incidence exactly ks: ∫ cos^s α cos θ dω = 2π/(s+2).
glm::vec3 phongNormalized(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    if (!aboveSurface(n, l, v)) return glm::vec3(0.0f);
    const float s = m.shininess;
    return m.ks * ((s + 2.0f) / (2.0f * kPi)) * lobe(glm::dot(reflection(l, n), v), s);
}

glm::vec3 blinnPhong(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    if (!aboveSurface(n, l, v)) return glm::vec3(0.0f);
    return m.ks * lobe(glm::dot(n, halfway(l, v)), m.shininess);
}

// The exact normalization of the Blinn-Phong lobe at normal incidence (for shininess
// 1e6 the power of two underflows to 0, which is its value).
glm::vec3 blinnPhongNormalized(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    if (!aboveSurface(n, l, v)) return glm::vec3(0.0f);
    const float s = m.shininess;
    const float c = (s + 2.0f) * (s + 4.0f) / (8.0f * kPi * (std::exp2(-0.5f * s) + s));
    return m.ks * c * lobe(glm::dot(n, halfway(l, v)), s);
}

// Beckmann (1963), as in Cook and Torrance (1982): tan²θ = (1 − cos²θ)/cos²θ.
float beckmann(float cosThetaH, float m) {
    if (!(cosThetaH > 0.0f)) return 0.0f;
    const float cos2 = cosThetaH * cosThetaH;
    const float tan2 = (1.0f - cos2) / cos2;
    const float m2 = m * m;
    const float e = std::exp(-tan2 / m2);
    // Near the horizon the exponential underflows before cos⁴ does: 0, not 0/0.
    if (e == 0.0f) return 0.0f;
    return e / (kPi * m2 * cos2 * cos2);
}

float geometryCookTorrance(glm::vec3 n, glm::vec3 h, glm::vec3 l, glm::vec3 v) {
    const float vh = glm::dot(v, h);
    if (!(vh > 0.0f)) return 0.0f;  // h = 0 (L = −V) or a microfacet facing away
    const float nh = glm::dot(n, h);
    return std::min({1.0f, 2.0f * nh * glm::dot(n, v) / vh, 2.0f * nh * glm::dot(n, l) / vh});
}

glm::vec3 fresnelSchlick(float cosTheta, glm::vec3 f0) {
    const float c = 1.0f - std::clamp(cosTheta, 0.0f, 1.0f);
    const float c5 = (c * c) * (c * c) * c;
    return f0 + (glm::vec3(1.0f) - f0) * c5;
}

// Snell's law gives the refracted angle, the Fresnel equations the two polarizations
// (Hecht, Optics, 4.5); unpolarized light reflects their mean.
float fresnelDielectric(float cosThetaI, float eta) {
    if (eta == 1.0f) return 0.0f;  // no interface; also avoids 0/0 at grazing incidence
    const float cosI = std::clamp(cosThetaI, 0.0f, 1.0f);
    const float sin2I = std::max(0.0f, 1.0f - cosI * cosI);
    const float sin2T = sin2I / (eta * eta);
    if (sin2T >= 1.0f) return 1.0f;  // total internal reflection
    const float cosT = std::sqrt(1.0f - sin2T);
    const float rs = (cosI - eta * cosT) / (cosI + eta * cosT);
    const float rp = (eta * cosI - cosT) / (eta * cosI + cosT);
    return 0.5f * (rs * rs + rp * rp);
}

namespace {

// One channel of the conductor's Fresnel reflectance, in the closed form of pbrt
// (Pharr, Jakob, Humphreys, 3rd ed., 8.2.1) for the index eta − i k.
float fresnelConductor1(float cosI, float eta, float k) {
    if (eta == 1.0f && k == 0.0f) return 0.0f;  // no interface
    const float cos2 = cosI * cosI;
    const float sin2 = 1.0f - cos2;
    const float eta2 = eta * eta, k2 = k * k;
    const float t0 = eta2 - k2 - sin2;
    const float a2plusb2 = std::sqrt(t0 * t0 + 4.0f * eta2 * k2);
    const float t1 = a2plusb2 + cos2;
    const float a = std::sqrt(std::max(0.0f, 0.5f * (a2plusb2 + t0)));
    const float t2 = 2.0f * cosI * a;
    const float rs = (t1 - t2) / (t1 + t2);
    const float t3 = cos2 * a2plusb2 + sin2 * sin2;
    const float t4 = t2 * sin2;
    const float rp = rs * (t3 - t4) / (t3 + t4);
    return 0.5f * (rp + rs);
}

}  // namespace

glm::vec3 fresnelConductor(float cosThetaI, glm::vec3 eta, glm::vec3 k) {
    const float c = std::clamp(cosThetaI, 0.0f, 1.0f);
    return glm::vec3(fresnelConductor1(c, eta.x, k.x), fresnelConductor1(c, eta.y, k.y),
                     fresnelConductor1(c, eta.z, k.z));
}

glm::vec3 cookTorrance(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    const float nl = glm::dot(n, l), nv = glm::dot(n, v);
    if (!(nl > 0.0f && nv > 0.0f)) return glm::vec3(0.0f);
    const glm::vec3 h = halfway(l, v);
    const glm::vec3 f = fresnelConductor(glm::dot(v, h), m.eta, m.k);
    const float d = beckmann(glm::dot(n, h), m.roughness);
    const float g = geometryCookTorrance(n, h, l, v);
    // At grazing angles (N.L N.V below ~1e-38) the denominator underflows to 0 while D G
    // is 0 too: the specular term is 0 there, not 0/0.
    const float dg = d * g;
    const float specular = dg > 0.0f ? dg / (4.0f * nl * nv) : 0.0f;
    return m.kd / kPi + m.ks * f * specular;
}

glm::vec3 ward(const Material& m, glm::vec3 n, glm::vec3 t, glm::vec3 l, glm::vec3 v) {
    const float nl = glm::dot(n, l), nv = glm::dot(n, v);
    if (!(nl > 0.0f && nv > 0.0f)) return glm::vec3(0.0f);
    const glm::vec3 h = l + v;  // its length cancels in the ratios below
    const glm::vec3 b = glm::cross(n, t);
    const float hn = glm::dot(h, n);
    const float denominator = 4.0f * kPi * m.alpha.x * m.alpha.y * std::sqrt(nl * nv);
    // Both directions at the horizon (N.L N.V or (H.N)^2 underflow to 0): Ward's lobe
    // has no finite value there; keep the diffuse term.
    if (!(denominator > 0.0f) || !(hn * hn > 0.0f)) return m.kd / kPi;
    const float x = glm::dot(h, t) / m.alpha.x, y = glm::dot(h, b) / m.alpha.y;
    const float e = std::exp(-(x * x + y * y) / (hn * hn));
    return m.kd / kPi + m.ks * (e / denominator);
}

}  // namespace cg
