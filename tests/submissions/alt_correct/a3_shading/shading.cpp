// Assignment 3, written another way (see README.md): the sums in double, the clip
// position as (viewProjection · model) · position, the centroid as p0 + (e1 + e2)/3,
// Phong's vertex normal handed on already unit, a light's term as E · cos with E formed
// after the cosine test. All of it the contract of assignments/include/cg/shading.h.
#include "cg/shading.h"

#include <cmath>
#include <glm/glm.hpp>

namespace cg {

namespace {

glm::dvec3 wide(glm::vec3 v) { return glm::dvec3(v); }

// One light's term, or nothing when the light is behind the surface.
glm::dvec3 term(const ShadingUniforms& u, glm::dvec3 n, glm::dvec3 l, glm::dvec3 v, glm::dvec3 irradiance) {
    const double cosine = glm::dot(n, l);
    if (!(cosine > 0.0)) return glm::dvec3(0.0);
    const glm::vec3 f = evaluateBrdf(u.reflectionModel, u.material, glm::vec3(n), glm::vec3(l), glm::vec3(v));
    return wide(f) * irradiance * cosine;
}

}  // namespace

glm::vec3 illuminate(const ShadingUniforms& u, glm::vec3 position, glm::vec3 n) {
    const glm::dvec3 p = wide(position), normal = wide(n);
    const glm::dvec3 v = glm::normalize(wide(u.eye) - p);
    glm::dvec3 sum = wide(u.material.ka) * wide(u.ambient);
    for (int i = 0; i < u.pointLightCount; ++i) {
        const glm::dvec3 toLight = wide(u.pointLights[i].position) - p;
        const double d = glm::length(toLight);
        if (d == 0.0) continue;  // a light at the point itself lights nothing
        sum += term(u, normal, toLight / d, v, wide(u.pointLights[i].intensity) / (d * d));
    }
    for (int i = 0; i < u.directionalLightCount; ++i) {
        sum += term(u, normal, wide(u.directionalLights[i].direction), v, wide(u.directionalLights[i].irradiance));
    }
    return glm::vec3(sum);
}

glm::vec3 flatColour(const ShadingUniforms& u, glm::vec3 p0, glm::vec3 p1, glm::vec3 p2) {
    const glm::dmat4 model(u.model);
    const glm::dvec3 w0(model * glm::dvec4(wide(p0), 1.0));
    const glm::dvec3 e1 = glm::dvec3(model * glm::dvec4(wide(p1), 1.0)) - w0;
    const glm::dvec3 e2 = glm::dvec3(model * glm::dvec4(wide(p2), 1.0)) - w0;
    const glm::dvec3 c = glm::cross(e1, e2);
    const double area = glm::length(c);
    if (!(area > 0.0)) return u.material.ka * u.ambient;
    return illuminate(u, glm::vec3(w0 + (e1 + e2) / 3.0), glm::vec3(c / area));
}

Varyings gouraudVertex(const ShadingUniforms& u, const VertexInput& in) {
    Varyings out;
    out.clipPosition = (u.viewProjection * u.model) * glm::vec4(in.position, 1.0f);
    const glm::vec3 world = glm::vec3(u.model * glm::vec4(in.position, 1.0f));
    out.colour = illuminate(u, world, glm::vec3(glm::normalize(glm::dmat3(u.normalMatrix) * wide(in.normal))));
    return out;
}

Varyings phongVertex(const ShadingUniforms& u, const VertexInput& in) {
    Varyings out;
    out.clipPosition = (u.viewProjection * u.model) * glm::vec4(in.position, 1.0f);
    out.worldPosition = glm::vec3(u.model * glm::vec4(in.position, 1.0f));
    out.worldNormal = glm::vec3(glm::normalize(glm::dmat3(u.normalMatrix) * wide(in.normal)));
    return out;
}

glm::vec3 phongFragment(const ShadingUniforms& u, const Varyings& in) {
    const glm::dvec3 n = wide(in.worldNormal);
    const double length2 = glm::dot(n, n);
    if (!(length2 > 0.0)) return u.material.ka * u.ambient;
    return illuminate(u, in.worldPosition, glm::vec3(n / std::sqrt(length2)));
}

}  // namespace cg
