// Assignment 1: vectors. Read HANDOUT.md next to this file first.
//
// Each function below returns a placeholder so that everything builds and runs from
// day one. Replace the body, delete the CG_TODO line, rebuild, and run
//     build/student/bin/cg-grade --only A1
// The contract (names, conventions, special cases) is in assignments/include/cg/vectors.h.
#include "cg/vectors.h"

#include "cg/todo.h"

#include <glm/glm.hpp>

namespace cg {

// A1T1: reflection. Return the mirror direction R(L) of l about the normal n.
// Both point away from the surface; so does the result.
glm::vec3 reflection(glm::vec3 l, glm::vec3 n) {
    CG_TODO("A1T1");
    (void)l;
    (void)n;
    return glm::vec3(0.0f);
}

// A1T2: halfway. Return the unit vector halfway between l and v, and vec3(0) when
// they point in opposite directions (there is no half vector then).
glm::vec3 halfway(glm::vec3 l, glm::vec3 v) {
    CG_TODO("A1T2");
    (void)l;
    (void)v;
    return glm::vec3(0.0f);
}

// A1T3: faceNormal. Return the unit normal of the triangle p0, p1, p2, whose vertices
// run counter-clockwise seen from its front, and vec3(0) when it has no area.
glm::vec3 faceNormal(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2) {
    CG_TODO("A1T3");
    (void)p0;
    (void)p1;
    (void)p2;
    return glm::vec3(0.0f);
}

// A1T4: interpolate. Return the value at the point with barycentric coordinates bary
// inside a triangle whose vertices carry the values a, b and c.
glm::vec3 interpolate(glm::vec3 bary, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    CG_TODO("A1T4");
    (void)bary;
    (void)b;
    (void)c;
    return a;
}

}  // namespace cg
