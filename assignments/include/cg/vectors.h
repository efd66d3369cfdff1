#pragma once
// Assignment 1: the vectors of the reflection models.
//
// Conventions: right-handed world space; n, l, v are unit vectors pointing AWAY from the
// surface point: the normal N, the direction towards the light L (the lecture writes I),
// the direction towards the viewer V. a1_vectors/HANDOUT.md has each formula's slide.
#include <glm/vec3.hpp>

namespace cg {

// A1T1: the mirror direction of l about n, R(L) = 2(L·N)N − L.
glm::vec3 reflection(glm::vec3 l, glm::vec3 n);

// A1T2: the half vector H = (L+V)/‖L+V‖; vec3(0) when ‖L+V‖ < 1e-6 (L = −V has none).
glm::vec3 halfway(glm::vec3 l, glm::vec3 v);

// A1T3: the unit normal of the triangle (p0, p1, p2), counter-clockwise seen from its
// front: normalize((p1−p0)×(p2−p0)); vec3(0) for a degenerate triangle.
glm::vec3 faceNormal(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2);

// A1T4: barycentric interpolation, bary.x·a + bary.y·b + bary.z·c.
glm::vec3 interpolate(glm::vec3 bary, glm::vec3 a, glm::vec3 b, glm::vec3 c);

}  // namespace cg
