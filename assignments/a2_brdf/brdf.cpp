// Assignment 2: reflection models. Read HANDOUT.md next to this file first.
//
// Each function returns a placeholder (black) so that everything builds and runs from
// day one. Replace the body, delete the CG_TODO line, rebuild, and run
//     build/student/bin/cg-grade --only A2T1
// The contract (names, conventions, special cases) is in assignments/include/cg/brdf.h;
// reflection() and halfway() of assignment 1 are yours to use (cg/vectors.h).
#include "cg/brdf.h"

#include "cg/todo.h"
#include "cg/vectors.h"

#include <glm/glm.hpp>

namespace cg {

// A2T1: lambert. The ideal diffuse BRDF (m.kd is the albedo); 0 unless l and v are both above the surface.
glm::vec3 lambert(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    CG_TODO("A2T1");
    (void)m, (void)n, (void)l, (void)v;
    return glm::vec3(0.0f);
}

// A2T2: phong. Phong's lobe around the mirror direction as the BRDF itself (the reciprocal form).
glm::vec3 phong(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    CG_TODO("A2T2");
    (void)m, (void)n, (void)l, (void)v;
    return glm::vec3(0.0f);
}

// A2T3: phongNormalized. The Phong lobe scaled so that it reflects all of ks at normal incidence.
glm::vec3 phongNormalized(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    CG_TODO("A2T3");
    (void)m, (void)n, (void)l, (void)v;
    return glm::vec3(0.0f);
}

// A2T4: blinnPhong. The lobe of the half vector around the normal.
glm::vec3 blinnPhong(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    CG_TODO("A2T4");
    (void)m, (void)n, (void)l, (void)v;
    return glm::vec3(0.0f);
}

// A2T5: blinnPhongNormalized. Blinn-Phong with the exact normalization of the header.
glm::vec3 blinnPhongNormalized(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    CG_TODO("A2T5");
    (void)m, (void)n, (void)l, (void)v;
    return glm::vec3(0.0f);
}

// A2T6: beckmann. The distribution of microfacet normals at angle θh from the normal.
float beckmann(float cosThetaH, float m) {
    CG_TODO("A2T6");
    (void)cosThetaH, (void)m;
    return 0.0f;
}

// A2T7: geometryCookTorrance. The fraction of microfacets neither masked nor shadowed.
float geometryCookTorrance(glm::vec3 n, glm::vec3 h, glm::vec3 l, glm::vec3 v) {
    CG_TODO("A2T7");
    (void)n, (void)h, (void)l, (void)v;
    return 0.0f;
}

// A2T8: fresnelSchlick. Schlick's approximation of the Fresnel reflectance.
glm::vec3 fresnelSchlick(float cosTheta, glm::vec3 f0) {
    CG_TODO("A2T8");
    (void)cosTheta, (void)f0;
    return glm::vec3(0.0f);
}

// A2T9: fresnelDielectric. The exact reflectance of unpolarized light at a dielectric.
float fresnelDielectric(float cosThetaI, float eta) {
    CG_TODO("A2T9");
    (void)cosThetaI, (void)eta;
    return 0.0f;
}

// A2T10: fresnelConductor. The exact reflectance of a conductor, per colour channel.
glm::vec3 fresnelConductor(float cosThetaI, glm::vec3 eta, glm::vec3 k) {
    CG_TODO("A2T10");
    (void)cosThetaI, (void)eta, (void)k;
    return glm::vec3(0.0f);
}

// A2T11: cookTorrance. A diffuse term plus the microfacet specular term built from the
// three functions above.
glm::vec3 cookTorrance(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    CG_TODO("A2T11");
    (void)m, (void)n, (void)l, (void)v;
    return glm::vec3(0.0f);
}

// A2T12 (extension): ward. Ward's anisotropic lobe, stretched along the tangent t.
glm::vec3 ward(const Material& m, glm::vec3 n, glm::vec3 t, glm::vec3 l, glm::vec3 v) {
    CG_TODO("A2T12");
    (void)m, (void)n, (void)t, (void)l, (void)v;
    return glm::vec3(0.0f);
}

}  // namespace cg
