#pragma once
// Assignment 3's GLSL stages, run numerically like assignment 2's GLSL functions: every
// value of every input comes from a float texture, one input per invocation.
//
//   Uniforms  a function that reads the framework's uniforms (illuminate in shading.glsl):
//             in probe mode (CG_PROBE) cg/common.glsl declares them as plain globals,
//             which the generated fragment shader fills for each fragment before the call.
//   Vertex    a student's vertex shader main() (flat.vert, gouraud.vert, phong.vert),
//             renamed by "#define main cgStudentMain" and called from a generated main()
//             that fills the globals for gl_VertexID; the attributes come from a vertex
//             buffer, gl_Position and the student's outputs are captured by transform
//             feedback under GL_RASTERIZER_DISCARD, one point per input.
//   Fragment  a student's fragment shader main() (phong.frag), renamed the same way: a
//             point per output pixel, from a generated vertex shader that passes the
//             input's varyings; the generated main() fills the globals and calls it, and
//             the student's colour output lands in a float render target.
//
// The student's files are #included (gl::ShaderLibrary), so their compile errors and
// CG_TODOs are reported at their own file and line.
#include "cg/gl/shader.h"
#include "probes/probes.h"

#include <string>
#include <vector>

namespace cg::grader {

// The input texture and the output target, shared with worker/glsl.cpp.
inline constexpr int kGlslTextureWidth = 4096;  // texels per row of the input texture
inline constexpr int kGlslTargetWidth = 1024;   // fragments per row of the output

// GLSL that declares the input texture and cgIn(k), the k-th float of all inputs.
std::string glslInputReader();

// The inputs as a float texture on texture unit 0 (needs a current GL context).
unsigned uploadGlslInputs(const float* values, size_t floats);

// A float render target of one pixel an input, bound, with the viewport set.
struct GlslTarget {
    unsigned colour = 0;
    unsigned framebuffer = 0;
    int height = 0;
};
GlslTarget makeGlslTarget(size_t count);
// The first `width` components of the first `count` pixels; deletes the target.
std::vector<float> readGlslTarget(GlslTarget& target, size_t count, int width);

// The generated shaders of a stage probe (exposed for tests).
std::string glslStageVertexSource(const Probe& probe);
std::string glslStageFragmentSource(const Probe& probe);

// Needs a current GL context; like evaluateGlsl (worker/glsl.h), for a probe whose
// glslStage is not Function. `inputs` are in the probe's own layout.
std::vector<float> evaluateGlslStage(const Probe& probe, const float* inputs, size_t count,
                                     const gl::ShaderLibrary& library, std::vector<TodoHit>& todos);

}  // namespace cg::grader
