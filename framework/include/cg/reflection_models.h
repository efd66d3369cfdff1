#pragma once
// The one list of the reflection models a material can name. What names or calls a model
// is made from it:
//   - the scene-file names (toString, parseReflectionModel: src/scene.cpp);
//   - evaluateBrdf in C++, compiled into every course module (module_glue/dispatch.cpp);
//   - evaluateBrdf in GLSL, shaders/cg/brdf_dispatch.glsl, both its CG_MODEL branches and
//     its uReflectionModel (uber-shader) branches: the build writes it from this list
//     (src/brdf_dispatch_glsl.cpp) and a test fails when the checked-in copy differs;
//   - the model numbers the GL renderer hands that dispatch (modelNumber, src/gl/renderer.cpp);
//   - the contract functions an image test blames for a scene (grader/src/kinds/image_explain.cpp).
//
// The enum itself is the student contract's (assignments/include/cg/shading.h), and the
// contract includes nothing of the framework, so it cannot be made from this list; the
// static_asserts below and the switch in module_glue/dispatch.cpp (a missing case is a
// -Wswitch warning) hold the two in step.
//
// Adding a model: its enumerator in shading.h (before Mirror), its row here, its function
// in the contract (assignments/include/cg/brdf.h, assignments/shaders/brdf.glsl, the
// stubs, solutions/ and the course-module table in cg/course_api.h); then build the
// target update_brdf_dispatch to rewrite shaders/cg/brdf_dispatch.glsl.
#include "cg/shading.h"

#include <cstddef>

// X(model, scene-file name, the contract function it calls, form): one row per
// enumerator of cg::ReflectionModel, in the enum's order. The form says how the function
// makes f_r (the CG_BRDF_CALL_* macros below).
#define CG_REFLECTION_MODELS(X)                                                      \
    X(Lambert, "lambert", lambert, Alone)                                            \
    X(Phong, "phong", phong, WithDiffuse)                                            \
    X(PhongNormalized, "phong-normalized", phongNormalized, WithDiffuse)             \
    X(BlinnPhong, "blinn-phong", blinnPhong, WithDiffuse)                            \
    X(BlinnPhongNormalized, "blinn-phong-normalized", blinnPhongNormalized, WithDiffuse) \
    X(CookTorrance, "cook-torrance", cookTorrance, Alone)                            \
    X(Ward, "ward", ward, WithTangent)                                               \
    X(Tabulated, "tabulated", tabulatedBrdf, Tabulated)                              \
    X(Mirror, "mirror", reflection, Mirror)

// f_r of each form for a material m and unit n, l, v, written once for C++ and GLSL
// (src/brdf_dispatch_glsl.cpp turns the expansion into text). `tangent` is the
// framework's tangent of n: the anisotropic models need one the scene does not give.
// The lobe models reflect with a Lambertian diffuse part too (kd/pi + the lobe), as the
// lecture's Phong model does; Lambert, Cook-Torrance and Ward carry their own.
#define CG_BRDF_CALL_Alone(function, tangent) function(m, n, l, v)
#define CG_BRDF_CALL_WithDiffuse(function, tangent) lambert(m, n, l, v) + function(m, n, l, v)
#define CG_BRDF_CALL_WithTangent(function, tangent) function(m, n, tangent(n), l, v)
// Assignment 4's measured table: the contract's function takes the table, which is not a
// number of the material. Each side has a framework overload of the same name taking the
// material: in C++ (module_glue/dispatch.cpp) it looks the material's table up (black when
// it has none), in GLSL (cg/brdf_dispatch.glsl) the table bound to uBrdfTable.
#define CG_BRDF_CALL_Tabulated(function, tangent) function(m, n, l, v)
// Assignment 1's mirror: the framework draws the mirror part (cg/mirror.frag, the
// software pipeline) with the student's reflection(); evaluateBrdf gives its Lambert base.
#define CG_BRDF_CALL_Mirror(function, tangent) lambert(m, n, l, v)

namespace cg {

enum class BrdfForm { Alone, WithDiffuse, WithTangent, Tabulated, Mirror };

struct ReflectionModelInfo {
    ReflectionModel model;
    const char* name;      // in scene files: "blinn-phong"
    const char* function;  // the contract function it calls, same name in C++ and GLSL
    BrdfForm form;
};

inline constexpr ReflectionModelInfo kReflectionModels[] = {
#define CG_REFLECTION_MODEL_ROW(model, name, function, form) \
    {ReflectionModel::model, name, #function, BrdfForm::form},
    CG_REFLECTION_MODELS(CG_REFLECTION_MODEL_ROW)
#undef CG_REFLECTION_MODEL_ROW
};
inline constexpr std::size_t kReflectionModelCount = sizeof kReflectionModels / sizeof kReflectionModels[0];

namespace detail {
constexpr bool reflectionModelsInEnumOrder() {
    for (std::size_t i = 0; i < kReflectionModelCount; ++i) {
        if (static_cast<std::size_t>(kReflectionModels[i].model) != i) return false;
    }
    return true;
}
}  // namespace detail
// The row of a model is found by its enum value, and the GLSL dispatch numbers are the
// enum values (the grader's A3 GLSL probes hand uReflectionModel the enum value itself).
static_assert(detail::reflectionModelsInEnumOrder(), "CG_REFLECTION_MODELS must list cg::ReflectionModel in its order");
static_assert(kReflectionModelCount == static_cast<std::size_t>(ReflectionModel::Mirror) + 1,
              "CG_REFLECTION_MODELS must list every cg::ReflectionModel, Mirror last");

// The row of `model`; a value outside the enum gets Lambert's.
constexpr const ReflectionModelInfo& reflectionModelInfo(ReflectionModel model) {
    const std::size_t i = static_cast<std::size_t>(model);
    return kReflectionModels[i < kReflectionModelCount ? i : 0];
}

// Whether f_r adds lambert()'s kd/pi to the model's own function.
constexpr bool addsLambert(BrdfForm form) { return form == BrdfForm::WithDiffuse || form == BrdfForm::Mirror; }

// Whether cg/brdf_dispatch.glsl has a branch of the model's own. Mirror has none: it is
// drawn by cg/mirror.frag, and its Lambert base is Lambert's branch.
constexpr bool hasGlslBranch(BrdfForm form) { return form != BrdfForm::Mirror; }

// The model's number in cg/brdf_dispatch.glsl (CG_MODEL, uReflectionModel).
constexpr int glslModelNumber(ReflectionModel model) {
    const ReflectionModelInfo& info = reflectionModelInfo(model);
    return hasGlslBranch(info.form) ? static_cast<int>(info.model) : static_cast<int>(ReflectionModel::Lambert);
}

}  // namespace cg
