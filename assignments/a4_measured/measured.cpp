// Assignment 4: measured reflectance. Read HANDOUT.md next to this file first.
//
// Each function returns a placeholder (black, or zero coefficients) so that everything
// builds and runs from day one. Replace the body, delete the CG_TODO line, rebuild, and run
//     build/student/bin/cg-grade --only A4T1
// The contract (the table's layout, the symmetries, the SH signs) is in
// assignments/include/cg/measured.h; your assignment-2 BRDFs are yours to use (cg/brdf.h).
#include "cg/measured.h"

#include "cg/brdf.h"
#include "cg/todo.h"

#include <glm/glm.hpp>

namespace cg {

// A4T1: tableLookup. Trilinear between the 8 nodes around (θi, θo, Δφ), after folding Δφ
// into [0, π] and clamping θ; a node with i > j is read as (j, i) (reciprocity).
glm::vec3 tableLookup(const BrdfTable& table, float thetaI, float thetaO, float deltaPhi) {
    CG_TODO("A4T1");
    (void)table, (void)thetaI, (void)thetaO, (void)deltaPhi;
    return glm::vec3(0.0f);
}

// A4T1: tabulatedBrdf. The three angles of l and v about n, then tableLookup.
glm::vec3 tabulatedBrdf(const BrdfTable& table, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    CG_TODO("A4T1");
    (void)table, (void)n, (void)l, (void)v;
    return glm::vec3(0.0f);
}

// A4T2: fitResidual. cos θi · (model BRDF with these parameters − the measured value).
glm::vec3 fitResidual(FitModel model, const Material& base, const float* params, const FitSample& s) {
    CG_TODO("A4T2");
    (void)model, (void)base, (void)params, (void)s;
    return glm::vec3(0.0f);
}

// A4T3: shBasis. The real spherical harmonic Y_lm at a unit direction.
float shBasis(int l, int m, glm::vec3 dir) {
    CG_TODO("A4T3");
    (void)l, (void)m, (void)dir;
    return 0.0f;
}

// A4T3: shProject. The environment's SH coefficients by quadrature over its texels.
void shProject(const EnvironmentMap& env, int order, glm::vec3* coeffs) {
    CG_TODO("A4T3");
    (void)env;
    for (int i = 0; i < shCoefficientCount(order); ++i) coeffs[i] = glm::vec3(0.0f);
}

// A4T3: shEvaluate. The expansion's value in a direction.
glm::vec3 shEvaluate(const glm::vec3* coeffs, int order, glm::vec3 dir) {
    CG_TODO("A4T3");
    (void)coeffs, (void)order, (void)dir;
    return glm::vec3(0.0f);
}

// A4T3: shIrradiance. The irradiance at normal n: the coefficients convolved with the
// clamped cosine (Â_l).
glm::vec3 shIrradiance(const glm::vec3* coeffs, int order, glm::vec3 n) {
    CG_TODO("A4T3");
    (void)coeffs, (void)order, (void)n;
    return glm::vec3(0.0f);
}

}  // namespace cg
