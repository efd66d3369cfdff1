// Written by the build from framework/include/cg/reflection_models.h, the list of
// reflection models (framework/src/brdf_dispatch_glsl.cpp): edit the list, not this
// file, and build the target update_brdf_dispatch to rewrite it.
//
// evaluateBrdf(): f_r of the model the material names, calling your brdf.glsl. The lobe
// models reflect with a Lambertian diffuse part too (kd/pi + the lobe), as the lecture's
// Phong model does; the others carry their own. The framework #defines CG_MODEL per
// material, so only that model is compiled in; the uber-shader (CG_DYNAMIC, for
// comparison) carries all of them and switches on uReflectionModel.
// framework/module_glue/dispatch.cpp is the same in C++.
#include "brdf.glsl"

#define CG_MODEL_LAMBERT 0
#define CG_MODEL_PHONG 1
#define CG_MODEL_PHONG_NORMALIZED 2
#define CG_MODEL_BLINN_PHONG 3
#define CG_MODEL_BLINN_PHONG_NORMALIZED 4
#define CG_MODEL_COOK_TORRANCE 5
#define CG_MODEL_WARD 6
#define CG_MODEL_TABULATED 7

// Ward's tangent: y projected onto the tangent plane (x where n is parallel to y), as in
// the C++ evaluateBrdf.
vec3 cgWardTangent(vec3 n) {
    vec3 t = vec3(0.0, 1.0, 0.0) - n.y * n;
    if (dot(t, t) < 1e-8) t = vec3(1.0, 0.0, 0.0) - n.x * n;
    return normalize(t);
}

// A measured table's model: your measured.glsl's tabulatedBrdf(n, l, v) reads the table
// the framework binds (cg/brdf_table.glsl), not a field of the material. The framework
// includes measured.glsl and defines CG_TABULATED only for a material with a table.
#ifdef CG_TABULATED
vec3 tabulatedBrdf(Material m, vec3 n, vec3 l, vec3 v) { return tabulatedBrdf(n, l, v); }
#endif

#if defined(CG_DYNAMIC) && !defined(CG_PROBE)  // the grader's probes declare it in cg/common.glsl
uniform int uReflectionModel;
#endif

vec3 evaluateBrdf(Material m, vec3 n, vec3 l, vec3 v) {
#ifdef CG_DYNAMIC
    if (uReflectionModel == CG_MODEL_TABULATED) {
#ifdef CG_TABULATED
        return tabulatedBrdf(m, n, l, v);
#else
        return vec3(0.0);
#endif
    }
    if (uReflectionModel == CG_MODEL_LAMBERT) return lambert(m, n, l, v);
    if (uReflectionModel == CG_MODEL_PHONG) return lambert(m, n, l, v) + phong(m, n, l, v);
    if (uReflectionModel == CG_MODEL_PHONG_NORMALIZED) return lambert(m, n, l, v) + phongNormalized(m, n, l, v);
    if (uReflectionModel == CG_MODEL_BLINN_PHONG) return lambert(m, n, l, v) + blinnPhong(m, n, l, v);
    if (uReflectionModel == CG_MODEL_BLINN_PHONG_NORMALIZED) return lambert(m, n, l, v) + blinnPhongNormalized(m, n, l, v);
    if (uReflectionModel == CG_MODEL_COOK_TORRANCE) return cookTorrance(m, n, l, v);
    return ward(m, n, cgWardTangent(n), l, v);
#elif CG_MODEL == CG_MODEL_TABULATED
#ifdef CG_TABULATED
    return tabulatedBrdf(m, n, l, v);
#else
    return vec3(0.0);
#endif
#elif CG_MODEL == CG_MODEL_LAMBERT
    return lambert(m, n, l, v);
#elif CG_MODEL == CG_MODEL_PHONG
    return lambert(m, n, l, v) + phong(m, n, l, v);
#elif CG_MODEL == CG_MODEL_PHONG_NORMALIZED
    return lambert(m, n, l, v) + phongNormalized(m, n, l, v);
#elif CG_MODEL == CG_MODEL_BLINN_PHONG
    return lambert(m, n, l, v) + blinnPhong(m, n, l, v);
#elif CG_MODEL == CG_MODEL_BLINN_PHONG_NORMALIZED
    return lambert(m, n, l, v) + blinnPhongNormalized(m, n, l, v);
#elif CG_MODEL == CG_MODEL_COOK_TORRANCE
    return cookTorrance(m, n, l, v);
#else
    return ward(m, n, cgWardTangent(n), l, v);
#endif
}
