#pragma once
// The student contract as a table of function pointers. Each course module (one
// implementation of assignments/include/cg: the stubs, the solutions, a submission)
// exports one table through cg_course_api(); the programs load modules at run time
// (cg/course.h), so the submission and the solution can live in one process.
#include "cg/material.h"
#include "cg/measured.h"
#include "cg/shading.h"

#include <glm/vec3.hpp>

namespace cg {

// One CG_TODO a module's code has reached (see assignments/include/cg/todo.h), as it
// crosses the module boundary: strings in the module's own memory. The host copies it
// into a cg::TodoHit (cg/course.h).
struct TodoRecord {
    const char* tag;       // "A1T1"
    const char* file;      // the .cpp file, as the compiler saw it
    int line;
    const char* function;  // "reflection"
};

// Bumped whenever the table's layout changes; a module built against another
// layout is refused when it is loaded.
inline constexpr int kCourseAbiVersion = 4;

struct CourseApi {
    int abiVersion;
    unsigned structSize;

    // Assignment 1: vectors (assignments/include/cg/vectors.h)
    glm::vec3 (*reflection)(glm::vec3 l, glm::vec3 n);
    glm::vec3 (*halfway)(glm::vec3 l, glm::vec3 v);
    glm::vec3 (*faceNormal)(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2);
    glm::vec3 (*interpolate)(glm::vec3 bary, glm::vec3 a, glm::vec3 b, glm::vec3 c);

    // Assignment 2: reflection models (assignments/include/cg/brdf.h)
    glm::vec3 (*lambert)(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);
    glm::vec3 (*phong)(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);
    glm::vec3 (*phongNormalized)(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);
    glm::vec3 (*blinnPhong)(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);
    glm::vec3 (*blinnPhongNormalized)(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);
    float (*beckmann)(float cosThetaH, float m);
    float (*geometryCookTorrance)(glm::vec3 n, glm::vec3 h, glm::vec3 l, glm::vec3 v);
    glm::vec3 (*fresnelSchlick)(float cosTheta, glm::vec3 f0);
    float (*fresnelDielectric)(float cosThetaI, float eta);
    glm::vec3 (*fresnelConductor)(float cosThetaI, glm::vec3 eta, glm::vec3 k);
    glm::vec3 (*cookTorrance)(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);
    glm::vec3 (*ward)(const Material& m, glm::vec3 n, glm::vec3 t, glm::vec3 l, glm::vec3 v);

    // Assignment 3: shading (assignments/include/cg/shading.h)
    glm::vec3 (*evaluateBrdf)(ReflectionModel model, const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v);
    glm::vec3 (*illuminate)(const ShadingUniforms& u, glm::vec3 position, glm::vec3 n);
    glm::vec3 (*flatColour)(const ShadingUniforms& u, glm::vec3 p0, glm::vec3 p1, glm::vec3 p2);
    Varyings (*gouraudVertex)(const ShadingUniforms& u, const VertexInput& in);
    Varyings (*phongVertex)(const ShadingUniforms& u, const VertexInput& in);
    glm::vec3 (*phongFragment)(const ShadingUniforms& u, const Varyings& in);

    // Assignment 4: measured reflectance (assignments/include/cg/measured.h)
    glm::vec3 (*tableLookup)(const BrdfTable& table, float thetaI, float thetaO, float deltaPhi);
    glm::vec3 (*tabulatedBrdf)(const BrdfTable& table, glm::vec3 n, glm::vec3 l, glm::vec3 v);
    glm::vec3 (*fitResidual)(FitModel model, const Material& base, const float* params, const FitSample& s);
    float (*shBasis)(int l, int m, glm::vec3 dir);
    void (*shProject)(const EnvironmentMap& env, int order, glm::vec3* coeffs);
    glm::vec3 (*shEvaluate)(const glm::vec3* coeffs, int order, glm::vec3 dir);
    glm::vec3 (*shIrradiance)(const glm::vec3* coeffs, int order, glm::vec3 n);

    // The CG_TODOs reached since the last resetTodos(), in the order first reached.
    void (*resetTodos)();
    int (*todoCount)();
    TodoRecord (*todoAt)(int index);
};

}  // namespace cg

extern "C" {
typedef const cg::CourseApi* (*CgCourseApiFunction)();
}
#define CG_COURSE_API_SYMBOL "cg_course_api"
