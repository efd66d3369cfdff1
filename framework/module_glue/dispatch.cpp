// Compiled into every course module: evaluateBrdf of cg/shading.h, the switch from a
// material's model to the module's own assignment 2 functions. Its cases are made from
// the list in cg/reflection_models.h, as cg/brdf_dispatch.glsl is in GLSL.
#include "cg/brdf.h"
#include "cg/measured.h"
#include "cg/reflection_models.h"
#include "cg/shading.h"

#include <glm/glm.hpp>

namespace cg {

namespace {
// Ward's tangent: y projected onto the tangent plane (x where n is parallel to y), so
// that the anisotropy of a scene's Ward material has a fixed, documented direction.
// cgWardTangent in cg/brdf_dispatch.glsl is the same.
glm::vec3 wardTangent(glm::vec3 n) {
    glm::vec3 t = glm::vec3(0.0f, 1.0f, 0.0f) - n.y * n;
    if (glm::dot(t, t) < 1e-8f) t = glm::vec3(1.0f, 0.0f, 0.0f) - n.x * n;
    return glm::normalize(t);
}

// The Tabulated form's call (cg/reflection_models.h): the module's tabulatedBrdf on the
// material's table. A material without one (a probe's, or a scene that named no table)
// reflects nothing rather than handing the student's function a null table.
glm::vec3 tabulatedBrdf(const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    if (m.table == nullptr) return glm::vec3(0.0f);
    return cg::tabulatedBrdf(*m.table, n, l, v);
}
}  // namespace

glm::vec3 evaluateBrdf(ReflectionModel model, const Material& m, glm::vec3 n, glm::vec3 l, glm::vec3 v) {
    // A switch rather than a table of function pointers, so that an enumerator the list
    // lacks is a -Wswitch warning here.
    switch (model) {
#define CG_BRDF_CASE(model, name, function, form) \
    case ReflectionModel::model: return CG_BRDF_CALL_##form(function, wardTangent);
        CG_REFLECTION_MODELS(CG_BRDF_CASE)
#undef CG_BRDF_CASE
    }
    return glm::vec3(0.0f);
}

}  // namespace cg
