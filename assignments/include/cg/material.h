#pragma once
// The parameters of every reflection model of the lecture (the models: cg/brdf.h). Which
// model a surface uses is the scene's choice; a model reads only the fields it needs.
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace cg {

struct BrdfTable;  // cg/measured.h; declared here so that a material needs none of it

struct Material {
    glm::vec3 ka{0.0f};        // ambient reflectance
    glm::vec3 kd{0.5f};        // diffuse reflectance: the albedo ρ_d of the Lambert term (f_r = kd/π)
    glm::vec3 ks{0.0f};        // specular reflectance
    float shininess = 32.0f;   // Phong / Blinn-Phong exponent s, 0 to 1e6
    float roughness = 0.3f;    // Beckmann RMS slope m, 1e-4 to 1
    glm::vec3 eta{1.5f};       // real part of the index of refraction n_t / n_i, per channel
    glm::vec3 k{0.0f};         // imaginary part (extinction); 0 for dielectrics
    glm::vec2 alpha{0.2f};     // Ward's anisotropic roughness (alpha_x, alpha_y)
    // The measured table of a Tabulated surface (assignment 4), set by the framework from
    // the scene and owned by it; null for every other model. A Tabulated material without
    // a table reflects nothing (black), it does not crash.
    const BrdfTable* table = nullptr;
};

}  // namespace cg
