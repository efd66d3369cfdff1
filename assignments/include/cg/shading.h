#pragma once
// Assignment 3: lighting and shading, for the software pipeline. The same stages exist in
// GLSL (assignments/shaders/*.vert, *.frag, shading.glsl); a3_shading/HANDOUT.md shows
// which function runs where, like a vertex and a fragment shader.
//
// Conventions: world space, unit n, l, v pointing away from the surface (l towards the light).
// A point light of radiant intensity I at distance d gives the irradiance E = I / d² on a
// surface facing it; a directional light gives E as it is.
#include "cg/material.h"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace cg {

// The reflection models a material can name. Tabulated is assignment 4's measured BRDF
// (tabulatedBrdf of cg/measured.h, on the material's table). Mirror is assignment 1's
// demonstration, drawn by the framework (a Lambert base plus the environment seen by
// reflection()).
enum class ReflectionModel {
    Lambert,
    Phong,
    PhongNormalized,
    BlinnPhong,
    BlinnPhongNormalized,
    CookTorrance,
    Ward,
    Tabulated,
    Mirror,
};
enum class ShadingMode { Flat, Gouraud, Phong };

struct PointLight {
    glm::vec3 position;   // world space
    glm::vec3 intensity;  // radiant intensity I, W/sr
};

struct DirectionalLight {
    glm::vec3 direction;   // L: unit, TOWARDS the light
    glm::vec3 irradiance;  // E on a surface facing the light, W/m²
};

// What one draw's stages see, like a shader's uniforms.
struct ShadingUniforms {
    glm::mat4 model{1.0f};           // object to world
    glm::mat3 normalMatrix{1.0f};    // inverse transpose of model's upper 3×3: normals to world
    glm::mat4 viewProjection{1.0f};  // world to clip
    glm::vec3 eye{0.0f};             // the camera's position, world space
    ReflectionModel reflectionModel = ReflectionModel::Lambert;
    Material material;
    glm::vec3 ambient{0.0f};         // ambient radiance L_a
    const PointLight* pointLights = nullptr;
    int pointLightCount = 0;
    const DirectionalLight* directionalLights = nullptr;
    int directionalLightCount = 0;
};

// A vertex as the mesh stores it (object space).
struct VertexInput {
    glm::vec3 position;
    glm::vec3 normal;  // unit
};

// What a vertex stage hands on. The rasterizer interpolates (perspective-correct) the
// fields its mode uses, and only those: colour for Gouraud, worldPosition and
// worldNormal for Phong.
struct Varyings {
    glm::vec4 clipPosition{0.0f};  // always: viewProjection · model · position
    glm::vec3 worldPosition{0.0f};
    glm::vec3 worldNormal{0.0f};
    glm::vec3 colour{0.0f};
};

// Given (the framework's, compiled into your module): f_r of the model the material names,
// calling your assignment 2 functions. The lobe models reflect with a Lambertian diffuse
// part too, as the lecture's Phong model does: f_r = lambert + phong (or phongNormalized,
// blinnPhong, blinnPhongNormalized); Cook-Torrance and Ward carry their own kd/π. Ward
// takes as its tangent the direction perpendicular to n in the plane of n and the
// world's y axis.
glm::vec3 evaluateBrdf(ReflectionModel model, const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);

// A3T1: the illumination sum at a surface point (world space, n unit): the outgoing
// radiance towards the eye, ka·L_a + Σ_lights f_r(l, v) · E · max(N·L, 0).
glm::vec3 illuminate(const ShadingUniforms& u, glm::vec3 position, glm::vec3 n);

// A3T2: flat shading: one colour per triangle, the illumination at its centroid with its
// face normal (not at one of its vertices, as OpenGL's flat interpolation would). p0, p1,
// p2 are its corners in object space, counter-clockwise.
glm::vec3 flatColour(const ShadingUniforms& u, glm::vec3 p0, glm::vec3 p1, glm::vec3 p2);

// A3T3: Gouraud shading's vertex stage: the illumination at the vertex, in colour (the
// rasterizer interpolates it; the fragment stage just takes it).
Varyings gouraudVertex(const ShadingUniforms& u, const VertexInput& in);

// A3T4: Phong shading's vertex stage: the world-space position and normal, to be
// interpolated ...
Varyings phongVertex(const ShadingUniforms& u, const VertexInput& in);
// ... and its fragment stage: the illumination with the interpolated normal.
glm::vec3 phongFragment(const ShadingUniforms& u, const Varyings& in);

}  // namespace cg
