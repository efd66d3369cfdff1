#pragma once
// The packed ShadingUniforms of assignment 3's probes, one table for the C++ probes
// (probes_a3.cpp) and their GLSL twins (probes_a3_glsl.cpp); private to grader/src/probes/.
#include "probes/probes.h"

namespace cg::grader {

inline constexpr int kPointLights = 2;
inline constexpr int kDirectionalLights = 1;

// Field order (stable: the GLSL twins and the references depend on it):
//   u.model 16, u.normalMatrix 9, u.viewProjection 16 (column-major), u.eye 3,
//   u.reflectionModel 1, u.material 19 (cg::Material in order), u.ambient 3,
//   u.pointLightCount 1, u.pointLights[0..1] (position 3, intensity 3),
//   u.directionalLightCount 1, u.directionalLights[0] (direction 3, irradiance 3);
// then the function's own arguments.
inline constexpr int kUniformWidth =
    16 + 9 + 16 + 3 + 1 + kMaterialWidth + 3 + 1 + 6 * kPointLights + 1 + 6 * kDirectionalLights;

// One field of the packed uniforms: its C++ name and width, the uniform of cg/common.glsl
// that carries it, and what it belongs to (a probe prints only what its function reads).
struct UniformField {
    enum Part { Transform, Clip, Lighting, Unread };
    Field field;     // "u.model", 16 (its `shown` is the probe's, see uniformFields)
    GlslField glsl;  // "uModel", "mat4"
    Part part;       // Transform: model and normalMatrix; Clip: viewProjection;
                     // Lighting: eye, model, material, ambient, lights; Unread: by no probe
};
const std::vector<UniformField>& uniformLayout();

}  // namespace cg::grader
