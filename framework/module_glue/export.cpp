// Compiled into every course module: fills the table of cg/course_api.h with this
// module's implementation of the contract.
#include "cg/course_api.h"
#include "cg/brdf.h"
#include "cg/measured.h"
#include "cg/shading.h"
#include "cg/vectors.h"

namespace cg::course {
void resetTodos();
int todoCount();
TodoRecord todoAt(int index);
}  // namespace cg::course

extern "C" __attribute__((visibility("default"))) const cg::CourseApi* cg_course_api() {
    static const cg::CourseApi api = {
        cg::kCourseAbiVersion,
        sizeof(cg::CourseApi),
        &cg::reflection,
        &cg::halfway,
        &cg::faceNormal,
        &cg::interpolate,
        &cg::lambert,
        &cg::phong,
        &cg::phongNormalized,
        &cg::blinnPhong,
        &cg::blinnPhongNormalized,
        &cg::beckmann,
        &cg::geometryCookTorrance,
        &cg::fresnelSchlick,
        &cg::fresnelDielectric,
        &cg::fresnelConductor,
        &cg::cookTorrance,
        &cg::ward,
        &cg::evaluateBrdf,
        &cg::illuminate,
        &cg::flatColour,
        &cg::gouraudVertex,
        &cg::phongVertex,
        &cg::phongFragment,
        &cg::tableLookup,
        &cg::tabulatedBrdf,
        &cg::fitResidual,
        &cg::shBasis,
        &cg::shProject,
        &cg::shEvaluate,
        &cg::shIrradiance,
        &cg::course::resetTodos,
        &cg::course::todoCount,
        &cg::course::todoAt,
    };
    return &api;
}
